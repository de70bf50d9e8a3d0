/* link_fe.c -- mesh and assemble the extended link (fm_linkfe.h). */
#include "fm_linkfe.h"

#include "fm_fem.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void fm_linkfe_free(fm_linkfe *fe) {
  if (!fe)
    return;
  free(fe->x);
  free(fe->dof_u);
  free(fe->dof_w);
  free(fe->dof_t);
  free(fe->ri);
  free(fe->ci);
  free(fe->kv);
  free(fe->mv);
  free(fe->gv);
  free(fe->el_ei);
  free(fe->el_ea);
  free(fe->el_rho);
  free(fe);
}

/* Breakpoints of the mesh: segment ends and point positions (points within
 * 1e-12 L of one are merged onto it).  Fills bp (sorted, bp[0] = 0) and, per
 * interval, its segment; returns the count of intervals. */
static int breakpoints(const fm_link *l, double *bp, int *seg) {
  double len = fm_link_length(l), tol = 1e-12 * len, a = 0.0;
  int nb = 0;
  bp[0] = 0.0;
  for (int s = 0; s < l->nseg; s++) {
    double b = s == l->nseg - 1 ? len : a + l->seg[s].length;
    for (int p = 0; p < l->npts; p++) {
      double x = l->pts[p].x;
      if (x > a + tol && x < b - tol && x > bp[nb] + tol) {
        seg[nb] = s;
        bp[++nb] = x;
      }
    }
    seg[nb] = s;
    bp[++nb] = b;
    a = b;
  }
  return nb;
}

/* Elements of interval i: the segment's count in proportion, at least 1. */
static long interval_elements(const fm_link *l, const double *bp, const int *seg, int i) {
  const fm_segment *s = &l->seg[seg[i]];
  double share = (bp[i + 1] - bp[i]) / s->length;
  long e = lround((double)s->elements * share);
  return e < 1 ? 1 : e;
}

double fm_linkfe_bytes(const fm_link *l) {
  double nel = 0.0;
  for (int s = 0; s < l->nseg; s++)
    nel += (double)l->seg[s].elements;
  nel += l->npts;
  /* per element: about 3 x (16 + 4) coordinate entries of (2 ints + 3 doubles) */
  return nel * 60.0 * 32.0 + nel * 40.0;
}

typedef struct {
  fm_linkfe *fe;
  long cap;
  int fail;
  int off; /* no coordinate lists: add() keeps nothing */
} builder;

static void add(builder *b, int i, int j, double k, double m, double g) {
  if (b->off || i < 0 || j < 0 || (k == 0.0 && m == 0.0 && g == 0.0))
    return;
  if (i > j) {
    int t = i;
    i = j;
    j = t;
  }
  fm_linkfe *fe = b->fe;
  if (fe->nz == b->cap) {
    long cap = b->cap ? 2 * b->cap : 1024;
    int *ri = realloc(fe->ri, (size_t)cap * sizeof(int));
    if (ri)
      fe->ri = ri;
    int *ci = realloc(fe->ci, (size_t)cap * sizeof(int));
    if (ci)
      fe->ci = ci;
    double *kv = realloc(fe->kv, (size_t)cap * sizeof(double));
    if (kv)
      fe->kv = kv;
    double *mv = realloc(fe->mv, (size_t)cap * sizeof(double));
    if (mv)
      fe->mv = mv;
    double *gv = realloc(fe->gv, (size_t)cap * sizeof(double));
    if (gv)
      fe->gv = gv;
    if (!ri || !ci || !kv || !mv || !gv) {
      b->fail = 1;
      return;
    }
    b->cap = cap;
  }
  fe->ri[fe->nz] = i;
  fe->ci[fe->nz] = j;
  fe->kv[fe->nz] = k;
  fe->mv[fe->nz] = m;
  fe->gv[fe->nz] = g;
  fe->nz++;
}

/* Add a dense symmetric block (row-major, size n) on DOFs d (-1: fixed). */
static void add_block(builder *b, const int *d, int n, const double *k, const double *m,
                      const double *g) {
  for (int r = 0; r < n; r++)
    for (int c = 0; c < n; c++) {
      if (d[r] < 0 || d[c] < 0 || d[r] > d[c] || (d[r] == d[c] && r > c))
        continue; /* upper triangle once; tied DOFs (d[r] == d[c], r != c) sum both */
      double f = (d[r] == d[c] && r != c) ? 2.0 : 1.0;
      add(b, d[r], d[c], k ? f * k[n * r + c] : 0.0, m ? f * m[n * r + c] : 0.0,
          g ? f * g[n * r + c] : 0.0);
    }
}

fm_linkfe *fm_linkfe_new(const fm_link *l, fm_error *err) { return fm_linkfe_build(l, 1, err); }

fm_linkfe *fm_linkfe_build(const fm_link *l, int lists, fm_error *err) {
  double bp[2 * FM_MAX_SEGMENTS + FM_MAX_POINTS + 2];
  int seg[2 * FM_MAX_SEGMENTS + FM_MAX_POINTS + 2];
  int nint = breakpoints(l, bp, seg);
  long nel = 0;
  for (int i = 0; i < nint; i++)
    nel += interval_elements(l, bp, seg, i);
  if (nel > FM_MAX_ELEMENTS)
    return fm_fail(err, FM_EINPUT, "%ld elements in all: at most %ld", nel, FM_MAX_ELEMENTS),
           NULL;
  /* before allocating (as fm_run_modal does): up to 3 DOFs a node, the bands
   * of K, M and G (at most 6 entries a DOF each) and the solvers' work, about
   * 40 doubles a DOF */
  char what[64];
  snprintf(what, sizeof what, "%ld elements", nel);
  if (fm_memory_check(3.0 * (double)nel * 8.0 * (3.0 * 6.0 + 40.0), what, err))
    return NULL;
  fm_linkfe *fe = calloc(1, sizeof *fe);
  builder b = {fe, 0, 0, !lists};
  if (!fe)
    goto nomem;
  int nn = (int)nel + 1, axial = fm_link_axial(l), clamped = isinf(l->kt);
  fe->nnodes = nn;
  fe->nel = (int)nel;
  fe->compression = fm_link_compression(l);
  fe->link = *l;
  fe->ei_min = INFINITY;
  for (int s = 0; s < l->nseg; s++)
    fe->ei_min = fmin(fe->ei_min, l->seg[s].ei);
  fe->x = malloc((size_t)nn * sizeof(double));
  fe->dof_u = malloc((size_t)nn * sizeof(int));
  fe->dof_w = malloc((size_t)nn * sizeof(int));
  fe->dof_t = malloc((size_t)nn * sizeof(int));
  int *eseg = malloc((size_t)nel * sizeof(int));
  fe->el_ei = malloc((size_t)nel * sizeof(double));
  fe->el_ea = malloc((size_t)nel * sizeof(double));
  fe->el_rho = malloc((size_t)nel * sizeof(double));
  if (!fe->x || !fe->dof_u || !fe->dof_w || !fe->dof_t || !eseg || !fe->el_ei || !fe->el_ea ||
      !fe->el_rho) {
    free(eseg);
    goto nomem;
  }
  /* nodes and DOFs */
  int n = 0, k = 0;
  fe->x[0] = 0.0;
  fe->dof_u[0] = -1;
  fe->dof_w[0] = -1;
  fe->dof_t[0] = clamped ? -1 : n++;
  for (int i = 0; i < nint; i++) {
    long ne = interval_elements(l, bp, seg, i);
    for (long e = 0; e < ne; e++, k++) {
      int j = k + 1;
      eseg[k] = seg[i];
      fe->x[j] = e == ne - 1 ? bp[i + 1] : bp[i] + (bp[i + 1] - bp[i]) * (double)(e + 1) / (double)ne;
      if (!axial)
        fe->dof_u[j] = -1;
      else if (isinf(l->seg[seg[i]].ea))
        fe->dof_u[j] = fe->dof_u[j - 1]; /* moves with its root-side node */
      else
        fe->dof_u[j] = n++;
      fe->dof_w[j] = n++;
      fe->dof_t[j] = n++;
    }
  }
  fe->n = n;
  /* the coordinate lists at their final size (growing them by doubling would
   * hold up to twice that, and both copies while moving): per element at
   * most 10 + 3 upper-triangle entries (beam, rod), 3 a point, 1 the hub,
   * 6 + 6 the payload and the cables */
  b.cap = lists ? 13L * nel + 3L * l->npts + 16 : 0;
  fe->ri = malloc((size_t)(b.cap + 1) * sizeof(int));
  fe->ci = malloc((size_t)(b.cap + 1) * sizeof(int));
  fe->kv = malloc((size_t)(b.cap + 1) * sizeof(double));
  fe->mv = malloc((size_t)(b.cap + 1) * sizeof(double));
  fe->gv = malloc((size_t)(b.cap + 1) * sizeof(double));
  fe->has_lists = lists;
  if (!fe->ri || !fe->ci || !fe->kv || !fe->mv || !fe->gv) {
    free(eseg);
    goto nomem;
  }
  /* elements */
  for (int e = 0; e < fe->nel; e++) {
    const fm_segment *s = &l->seg[eseg[e]];
    fe->el_ei[e] = s->ei;
    fe->el_ea[e] = s->ea;
    fe->el_rho[e] = s->rho;
    double h = fe->x[e + 1] - fe->x[e], ke[16], me[16], ge[16];
    fm_element_stiffness(h, s->ei, ke);
    fm_element_mass(h, s->rho, me);
    const double c = 1.0 / (30.0 * h), h2 = h * h;
    const double g0[16] = {36, 3 * h, -36, 3 * h, 3 * h, 4 * h2, -3 * h, -h2,
                           -36, -3 * h, 36, -3 * h, 3 * h, -h2, -3 * h, 4 * h2};
    for (int i = 0; i < 16; i++) {
      ge[i] = -c * g0[i]; /* compression softens */
      ke[i] += fe->compression * ge[i];
    }
    int d[4] = {fe->dof_w[e], fe->dof_t[e], fe->dof_w[e + 1], fe->dof_t[e + 1]};
    add_block(&b, d, 4, ke, me, ge);
    int du[2] = {fe->dof_u[e], fe->dof_u[e + 1]};
    if (axial && (du[0] >= 0 || du[1] >= 0)) {
      double ka[4] = {0, 0, 0, 0}, ma[4];
      if (!isinf(s->ea)) {
        double a = s->ea / h;
        ka[0] = ka[3] = a;
        ka[1] = ka[2] = -a;
      }
      ma[0] = ma[3] = s->rho * h / 3.0;
      ma[1] = ma[2] = s->rho * h / 6.0;
      add_block(&b, du, 2, ka, ma, NULL);
    }
  }
  free(eseg);
  /* points: on the node at their position */
  for (int p = 0; p < l->npts; p++) {
    int j = 1;
    for (int q = 1; q < nn; q++)
      if (fabs(fe->x[q] - l->pts[p].x) < fabs(fe->x[j] - l->pts[p].x))
        j = q;
    fe->pt_node[p] = j;
    add(&b, fe->dof_w[j], fe->dof_w[j], l->pts[p].k, l->pts[p].mass, 0.0);
    add(&b, fe->dof_u[j], fe->dof_u[j], 0.0, l->pts[p].mass, 0.0);
    add(&b, fe->dof_t[j], fe->dof_t[j], 0.0, l->pts[p].inertia, 0.0);
  }
  /* hub */
  if (!clamped)
    add(&b, fe->dof_t[0], fe->dof_t[0], l->kt, l->jm, 0.0);
  /* payload and cables at the tip */
  int t = nn - 1;
  double mt[9], kc[9];
  fm_link_tip_mass(l, mt);
  int dt[3] = {fe->dof_u[t], fe->dof_w[t], fe->dof_t[t]};
  add_block(&b, dt, 3, NULL, mt, NULL);
  fm_link_cable_stiffness(l, kc);
  int dc[3] = {fe->dof_u[t], fe->dof_w[t], fe->dof_t[0]};
  add_block(&b, dc, 3, kc, NULL, NULL);
  if (b.fail)
    goto nomem;
  return fe;
nomem:
  fm_linkfe_free(fe);
  fm_fail(err, FM_ESYS, "out of memory assembling the link (%ld elements)", nel);
  return NULL;
}

static double at(const double *x, int d) { return d >= 0 ? x[d] : 0.0; }

double fm_linkfe_energy(const fm_linkfe *fe, const double *x) {
  return fm_linkfe_energy_geo(fe, x, NULL);
}

double fm_linkfe_energy_geo(const fm_linkfe *fe, const double *x, double *geo) {
  const fm_link *l = &fe->link;
  double sum = 0.0, g = 0.0;
  for (int e = 0; e < fe->nel; e++) {
    double h = fe->x[e + 1] - fe->x[e];
    double c = (at(x, fe->dof_w[e + 1]) - at(x, fe->dof_w[e])) / h;
    double p = at(x, fe->dof_t[e]) - c, q = at(x, fe->dof_t[e + 1]) - c;
    sum += fe->el_ei[e] / h * (3.0 * (p + q) * (p + q) + (p - q) * (p - q));
    if (fe->compression != 0.0) {
      double ge = h * (c * c + (2.0 * p * p - p * q + 2.0 * q * q) / 15.0);
      sum -= fe->compression * ge;
      g += ge;
    }
    if (!isinf(fe->el_ea[e])) {
      double du = at(x, fe->dof_u[e + 1]) - at(x, fe->dof_u[e]);
      sum += fe->el_ea[e] / h * du * du;
    }
  }
  for (int p = 0; p < l->npts; p++) {
    double w = at(x, fe->dof_w[fe->pt_node[p]]);
    sum += l->pts[p].k * w * w;
  }
  if (!isinf(l->kt)) {
    double t = at(x, fe->dof_t[0]);
    sum += l->kt * t * t;
  }
  double kc[9];
  fm_link_cable_stiffness(l, kc);
  int t = fe->nnodes - 1;
  double v[3] = {at(x, fe->dof_u[t]), at(x, fe->dof_w[t]), at(x, fe->dof_t[0])};
  for (int r = 0; r < 3; r++)
    for (int c = 0; c < 3; c++)
      sum += v[r] * kc[3 * r + c] * v[c];
  if (geo)
    *geo = g;
  return sum;
}

double fm_linkfe_energy_bending(const fm_linkfe *fe, const double *x) {
  double sum = 0.0;
  for (int e = 0; e < fe->nel; e++) {
    double h = fe->x[e + 1] - fe->x[e];
    double c = (at(x, fe->dof_w[e + 1]) - at(x, fe->dof_w[e])) / h;
    double p = at(x, fe->dof_t[e]) - c, q = at(x, fe->dof_t[e + 1]) - c;
    sum += fe->el_ei[e] / h * (3.0 * (p + q) * (p + q) + (p - q) * (p - q));
  }
  return sum;
}

double fm_linkfe_lambda_scale(const fm_linkfe *fe) {
  const fm_link *l = &fe->link;
  double len = fe->x[fe->nnodes - 1], mass = l->mp;
  for (int s = 0; s < l->nseg; s++)
    mass += l->seg[s].rho * l->seg[s].length;
  for (int p = 0; p < l->npts; p++)
    mass += l->pts[p].mass;
  double sc = fe->ei_min / (mass * len * len * len);
  return isfinite(sc) && sc > 0.0 ? sc : 1.0;
}
void fm_linkfe_interp(const fm_linkfe *c, const double *xc, const fm_linkfe *f, double *xf) {
  fm_linkfe_interp_cols(c, xc, (size_t)c->n, 1, f, xf, (size_t)f->n);
}

/* Nodes per block of fm_linkfe_interp_cols: their weights stay in cache
 * while every column uses them. */
#define INTERP_BLOCK 256

void fm_linkfe_interp_cols(const fm_linkfe *c, const double *xc, size_t ldc, int p,
                           const fm_linkfe *f, double *xf, size_t ldf) {
  double wt[INTERP_BLOCK][10]; /* w from (wa, ta, wb, tb), theta from them, u from (ua, ub) */
  int el[INTERP_BLOCK];
  if (f->dof_t[0] >= 0)
    for (int q = 0; q < p; q++)
      xf[(size_t)q * ldf + (size_t)f->dof_t[0]] = at(xc + (size_t)q * ldc, c->dof_t[0]);
  int e = 0;
  for (int j0 = 1; j0 < f->nnodes; j0 += INTERP_BLOCK) {
    const int j1 = j0 + INTERP_BLOCK < f->nnodes ? j0 + INTERP_BLOCK : f->nnodes;
    for (int j = j0; j < j1; j++) {
      double x = f->x[j];
      while (e < c->nel - 1 && x > c->x[e + 1])
        e++;
      double a = c->x[e], h = c->x[e + 1] - a, s = fmin(1.0, fmax(0.0, (x - a) / h));
      double s2 = s * s, s3 = s2 * s, *w = wt[j - j0];
      w[0] = 1 - 3 * s2 + 2 * s3;
      w[1] = h * (s - 2 * s2 + s3);
      w[2] = 3 * s2 - 2 * s3;
      w[3] = h * (s3 - s2);
      w[4] = (6 * s2 - 6 * s) / h;
      w[5] = 1 - 4 * s + 3 * s2;
      w[6] = (6 * s - 6 * s2) / h;
      w[7] = 3 * s2 - 2 * s;
      w[8] = 1 - s;
      w[9] = s;
      el[j - j0] = e;
    }
    for (int q = 0; q < p; q++) {
      const double *xq = xc + (size_t)q * ldc;
      double *yq = xf + (size_t)q * ldf;
      for (int j = j0; j < j1; j++) {
        const double *w = wt[j - j0];
        const int ej = el[j - j0];
        double wa = at(xq, c->dof_w[ej]), ta = at(xq, c->dof_t[ej]);
        double wb = at(xq, c->dof_w[ej + 1]), tb = at(xq, c->dof_t[ej + 1]);
        yq[f->dof_w[j]] = w[0] * wa + w[1] * ta + w[2] * wb + w[3] * tb;
        yq[f->dof_t[j]] = w[4] * wa + w[5] * ta + w[6] * wb + w[7] * tb;
        if (f->dof_u[j] >= 0)
          yq[f->dof_u[j]] = w[8] * at(xq, c->dof_u[ej]) + w[9] * at(xq, c->dof_u[ej + 1]);
      }
    }
  }
}

fm_linkfe *fm_linkfe_coarse(const fm_linkfe *fe, long target, int lists, fm_error *err) {
  fm_link l = fe->link;
  long total = 0;
  for (int s = 0; s < l.nseg; s++)
    total += l.seg[s].elements;
  for (int s = 0; total > target && s < l.nseg; s++) {
    long e = lround((double)l.seg[s].elements * (double)target / (double)total);
    l.seg[s].elements = e < 2 ? 2 : e;
  }
  return fm_linkfe_build(&l, lists, err);
}

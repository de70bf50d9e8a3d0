/*
 * link_flex.c -- K^{-1} of the extended link by statics, Woodbury and
 * conjugate gradients in flexibility space (fm_linkflex.h).
 *
 * The cantilever part (flex_base) is fem/flex.c's: shear and bending moment
 * summed from the tip, the linear curvature integrated twice from the root,
 * exact for nodal loads on Hermite elements; the root turns by
 * theta_0 = (M_root + C_0) / k_root, which rotates everything beyond it
 * rigidly (the forward sweep simply starts with slope theta_0).  Axial rods
 * are the same in one dimension: axial force summed from the tip, u
 * integrated from the root, h/EA per element (0 for a rigid segment, whose
 * nodes share one u).  Every running sum is compensated (Neumaier), so the
 * round-off stays that of a few sums whatever the number of elements.
 */
#include "fm_linkflex.h"

#include "fm_ksum.h"
#include "fm_link.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define MAX_LOW (FM_MAX_POINTS + 4) /* Woodbury columns: springs, u_L, w_L, theta_0 */
#define CG_MAXIT 500

struct fm_linkflex {
  const fm_linkfe *fe;
  int n, nel, nn;
  double *h;      /* element lengths, m [nel] */
  double *ea_inv; /* h / EA per element, m/N (0: rigid) [nel] */
  int root;       /* DOF of theta_0, -1 when clamped */
  double k_root;  /* root spring of K_0, N m/rad */
  double k_art;   /* artificial part of it (free hub), N m/rad */
  double *rigid;  /* rigid rotation [n], or NULL */
  int m;          /* Woodbury columns */
  int dof[MAX_LOW];
  double c[MAX_LOW * MAX_LOW];  /* C, row-major m x m */
  double s[MAX_LOW * MAX_LOW];  /* LU of S = I + C U^T Z, column-major */
  lapack_int piv[MAX_LOW];
  double *z;      /* K_0^{-1} U, n x m column-major */
  double comp;    /* compression N, N */
  long *rp;       /* M as full symmetric CSR [n + 1] */
  int *ci;
  double *mv;
  int cg_steps;   /* statistics of the CG solves (written by solve) */
  double cg_resid;
};


static double at(const double *x, int d) { return d >= 0 ? x[d] : 0.0; }

/* x <- K_0^{-1} x.  work: 3 nel doubles. */
static void flex_base(const fm_linkflex *f, double *x, double *work) {
  const fm_linkfe *fe = f->fe;
  const int ne = f->nel;
  double *mleft = work, *mright = work + ne, *nax = work + 2 * ne;
  ksum v = {0, 0}, ml = {0, 0}, na = {0, 0};
  for (int e = ne - 1; e >= 0; e--) {
    int j = e + 1, du = fe->dof_u[j];
    kadd(&v, at(x, fe->dof_w[j]));
    kadd(&ml, at(x, fe->dof_t[j]));
    mright[e] = kval(&ml);
    kadd(&ml, f->h[e] * kval(&v));
    mleft[e] = kval(&ml);
    if (du >= 0 && du != fe->dof_u[j - 1]) /* the first node of its u group */
      kadd(&na, x[du]);
    nax[e] = kval(&na);
  }
  double theta0 = 0.0;
  if (f->root >= 0) {
    ksum mr = ml;
    kadd(&mr, x[f->root]);
    theta0 = kval(&mr) / f->k_root;
    x[f->root] = theta0;
  }
  ksum w = {0, 0}, t = {theta0, 0}, u = {0, 0};
  for (int e = 0; e < ne; e++) {
    int j = e + 1;
    double h = f->h[e], c = 1.0 / fe->el_ei[e], l = mleft[e], r = mright[e];
    kadd(&w, h * kval(&t));
    kadd(&w, h * h * (2.0 * l + r) * c / 6.0);
    kadd(&t, h * (l + r) * c / 2.0);
    x[fe->dof_w[j]] = kval(&w);
    x[fe->dof_t[j]] = kval(&t);
    if (fe->dof_u[j] >= 0) {
      kadd(&u, nax[e] * f->ea_inv[e]);
      x[fe->dof_u[j]] = kval(&u);
    }
  }
}

/* x <- A_1 x = (K_0 + U C U^T)^{-1} x. */
static void flex_lowrank(const fm_linkflex *f, double *x, double *work) {
  flex_base(f, x, work);
  if (f->m == 0)
    return;
  const int m = f->m;
  double t[MAX_LOW];
  for (int i = 0; i < m; i++) {
    t[i] = 0.0;
    for (int j = 0; j < m; j++)
      t[i] += f->c[i * m + j] * x[f->dof[j]];
  }
  LAPACKE_dgetrs(LAPACK_COL_MAJOR, 'N', m, 1, f->s, m, f->piv, t, m);
  for (int j = 0; j < m; j++) {
    const double *zj = f->z + (size_t)j * (size_t)f->n;
    for (int i = 0; i < f->n; i++)
      x[i] -= t[j] * zj[i];
  }
}

/* y = G x, the geometric stiffness of a unit compression (K = K_1 - N G). */
static void geo_mv(const fm_linkflex *f, const double *x, double *y) {
  const fm_linkfe *fe = f->fe;
  memset(y, 0, (size_t)f->n * sizeof *y);
  for (int e = 0; e < f->nel; e++) {
    double h = f->h[e], c = 1.0 / (30.0 * h), h2 = h * h;
    const double g[16] = {36, 3 * h, -36, 3 * h, 3 * h, 4 * h2, -3 * h, -h2,
                          -36, -3 * h, 36, -3 * h, 3 * h, -h2, -3 * h, 4 * h2};
    int d[4] = {fe->dof_w[e], fe->dof_t[e], fe->dof_w[e + 1], fe->dof_t[e + 1]};
    double v[4] = {at(x, d[0]), at(x, d[1]), at(x, d[2]), at(x, d[3])};
    for (int r = 0; r < 4; r++)
      if (d[r] >= 0)
        y[d[r]] += c * (g[4 * r] * v[0] + g[4 * r + 1] * v[1] + g[4 * r + 2] * v[2] +
                        g[4 * r + 3] * v[3]);
  }
}

/* x^T G x from the element sums of squares (as fm_linkfe_energy). */
static double geo_energy(const fm_linkflex *f, const double *x) {
  const fm_linkfe *fe = f->fe;
  ksum s = {0, 0};
  for (int e = 0; e < f->nel; e++) {
    double h = f->h[e];
    double c = (at(x, fe->dof_w[e + 1]) - at(x, fe->dof_w[e])) / h;
    double p = at(x, fe->dof_t[e]) - c, q = at(x, fe->dof_t[e + 1]) - c;
    kadd(&s, h * (c * c + (2.0 * p * p - p * q + 2.0 * q * q) / 15.0));
  }
  return kval(&s);
}

/* x^T K x of the operator's K (the link's, plus the artificial root spring
 * of a free hub). */
static double k_energy(const fm_linkflex *f, const double *x) {
  double e = fm_linkfe_energy(f->fe, x);
  if (f->rigid)
    e += f->k_art * x[f->root] * x[f->root];
  return e;
}

void fm_linkflex_solve(const fm_linkflex *f, double *x, double *work) {
  double *base = work, *r = work + 3 * f->nel, *p = r + f->n, *q = p + f->n, *g = q + f->n;
  const size_t bytes = (size_t)f->n * sizeof *x;
  flex_lowrank(f, x, base); /* b = A_1 f */
  if (!(f->comp > 0.0))
    return;
  /* CG on (I - N A_1 G) y = b in the K_1 inner product; <p, B p>_1 is p's
   * energy under the full K, <r, r>_1 = r^T K r + N r^T G r. */
  fm_linkflex *mut = (fm_linkflex *)f; /* statistics only */
  memcpy(r, x, bytes);
  memcpy(p, x, bytes);
  memset(x, 0, bytes);
  double rr = k_energy(f, r) + f->comp * geo_energy(f, r), rr0 = rr;
  int it = 0;
  for (; it < CG_MAXIT && rr > 1e-32 * rr0 && rr > 0.0; it++) {
    geo_mv(f, p, g);
    flex_lowrank(f, g, base);
    for (int i = 0; i < f->n; i++)
      q[i] = p[i] - f->comp * g[i];
    double pq = k_energy(f, p), alpha = rr / pq;
    for (int i = 0; i < f->n; i++) {
      x[i] += alpha * p[i];
      r[i] -= alpha * q[i];
    }
    double rn = k_energy(f, r) + f->comp * geo_energy(f, r), beta = rn / rr;
    rr = rn;
    for (int i = 0; i < f->n; i++)
      p[i] = r[i] + beta * p[i];
  }
  if (it > mut->cg_steps)
    mut->cg_steps = it;
  double rel = rr0 > 0.0 ? sqrt(fmax(rr, 0.0) / rr0) : 0.0;
  if (rel > mut->cg_resid)
    mut->cg_resid = rel;
}

size_t fm_linkflex_work(const fm_linkflex *f) { return 3 * (size_t)f->nel + 4 * (size_t)f->n; }

const double *fm_linkflex_rigid(const fm_linkflex *f) { return f->rigid; }

void fm_linkflex_stats(const fm_linkflex *f, int *cg_steps, double *cg_resid) {
  *cg_steps = f->cg_steps;
  *cg_resid = f->cg_resid;
}

void fm_linkflex_mass_rows(const fm_linkflex *f, const double *x, int ldx, int p, int r0, int r1,
                           double *y, int ldy) {
  for (int c = 0; c < p; c++) {
    const double *xc = x + (size_t)c * (size_t)ldx;
    double *yc = y + (size_t)c * (size_t)ldy;
    for (int i = r0; i < r1; i++) {
      double s = 0.0;
      for (long k = f->rp[i]; k < f->rp[i + 1]; k++)
        s += f->mv[k] * xc[f->ci[k]];
      yc[i - r0] = s;
    }
  }
}

void fm_linkflex_free(fm_linkflex *f) {
  if (!f)
    return;
  free(f->h);
  free(f->ea_inv);
  free(f->rigid);
  free(f->z);
  free(f->rp);
  free(f->ci);
  free(f->mv);
  free(f);
}

/* The column of DOF d in the Woodbury set, added if new. */
static int low_index(fm_linkflex *f, int d) {
  for (int i = 0; i < f->m; i++)
    if (f->dof[i] == d)
      return i;
  f->dof[f->m] = d;
  return f->m++;
}

/* C as filled with dense indices ci[] into a row-major m x m after the set is known. */
static fm_status mass_csr(fm_linkflex *f, fm_error *err) {
  const fm_linkfe *fe = f->fe;
  f->rp = calloc((size_t)f->n + 1, sizeof *f->rp);
  long nnz = 0;
  for (long q = 0; q < fe->nz; q++)
    if (fe->mv[q] != 0.0)
      nnz += fe->ri[q] == fe->ci[q] ? 1 : 2;
  f->ci = malloc((size_t)(nnz ? nnz : 1) * sizeof *f->ci);
  f->mv = malloc((size_t)(nnz ? nnz : 1) * sizeof *f->mv);
  long *next = malloc(((size_t)f->n + 1) * sizeof *next);
  if (!f->rp || !f->ci || !f->mv || !next) {
    free(next);
    return fm_fail(err, FM_ESYS, "out of memory for the mass matrix (%d DOFs)", f->n);
  }
  for (long q = 0; q < fe->nz; q++)
    if (fe->mv[q] != 0.0) {
      f->rp[fe->ri[q] + 1]++;
      if (fe->ri[q] != fe->ci[q])
        f->rp[fe->ci[q] + 1]++;
    }
  for (int i = 0; i < f->n; i++)
    f->rp[i + 1] += f->rp[i];
  memcpy(next, f->rp, ((size_t)f->n + 1) * sizeof *next);
  for (long q = 0; q < fe->nz; q++)
    if (fe->mv[q] != 0.0) {
      int i = fe->ri[q], j = fe->ci[q];
      f->ci[next[i]] = j;
      f->mv[next[i]++] = fe->mv[q];
      if (i != j) {
        f->ci[next[j]] = i;
        f->mv[next[j]++] = fe->mv[q];
      }
    }
  free(next);
  return FM_OK;
}

fm_linkflex *fm_linkflex_new(const fm_linkfe *fe, fm_error *err) {
  fm_linkflex *f = calloc(1, sizeof *f);
  if (!f)
    return fm_fail(err, FM_ESYS, "out of memory"), NULL;
  const fm_link *l = &fe->link;
  f->fe = fe;
  f->n = fe->n;
  f->nel = fe->nel;
  f->nn = fe->nnodes;
  f->root = fe->dof_t[0];
  f->comp = fe->compression;
  f->h = malloc((size_t)fe->nel * sizeof *f->h);
  f->ea_inv = malloc((size_t)fe->nel * sizeof *f->ea_inv);
  double *work = NULL, *col = NULL;
  if (!f->h || !f->ea_inv)
    goto nomem;
  for (int e = 0; e < fe->nel; e++) {
    f->h[e] = fe->x[e + 1] - fe->x[e];
    f->ea_inv[e] = isinf(fe->el_ea[e]) ? 0.0 : f->h[e] / fe->el_ea[e];
  }
  if (mass_csr(f, err))
    goto fail;
  /* the lumped stiffness: springs and the cables, theta_0 theta_0 to K_0 */
  const double len = fm_link_length(l);
  double kc[9], spring_rot = 0.0;
  int springs = 0;
  fm_link_cable_stiffness(l, kc);
  double cmat[MAX_LOW][MAX_LOW];
  memset(cmat, 0, sizeof cmat);
  for (int p = 0; p < l->npts; p++)
    if (l->pts[p].k > 0.0) {
      int node = fe->pt_node[p], i = low_index(f, fe->dof_w[node]);
      cmat[i][i] += l->pts[p].k;
      spring_rot += l->pts[p].k * fe->x[node] * fe->x[node];
      springs = 1;
    }
  const int t = fe->nnodes - 1;
  const int dc[3] = {fe->dof_u[t], fe->dof_w[t], f->root};
  for (int r = 0; r < 3; r++)
    for (int c = 0; c < 3; c++) {
      if (dc[r] < 0 || dc[c] < 0 || kc[3 * r + c] == 0.0 || (r == 2 && c == 2))
        continue;
      int i = low_index(f, dc[r]), j = low_index(f, dc[c]);
      cmat[i][j] += kc[3 * r + c];
    }
  if (f->root >= 0) {
    const double kb = l->kt + (l->has_cable ? kc[8] : 0.0), scale = fe->ei_min / len;
    if (l->kt == 0.0 && !springs) { /* free hub: a rigid rotation */
      f->k_art = scale;
      f->k_root = kb + f->k_art;
      f->rigid = calloc((size_t)f->n, sizeof *f->rigid);
      if (!f->rigid)
        goto nomem;
      f->rigid[f->root] = 1.0;
      for (int j = 1; j < fe->nnodes; j++) {
        f->rigid[fe->dof_w[j]] = fe->x[j];
        f->rigid[fe->dof_t[j]] = 1.0;
      }
    } else if (kb >= 1e-6 * scale) {
      f->k_root = kb;
    } else { /* nearly free, held by ground springs: K_0 on a root spring,
                removed again by the Woodbury step */
      f->k_root = spring_rot > 0.0 ? spring_rot : scale;
      int i = low_index(f, f->root);
      cmat[i][i] += kb - f->k_root;
    }
  }
  const int m = f->m;
  for (int i = 0; i < m; i++)
    for (int j = 0; j < m; j++)
      f->c[i * m + j] = 0.5 * (cmat[i][j] + cmat[j][i]);
  if (m > 0) {
    f->z = fm_alloc((size_t)f->n * (size_t)m * sizeof *f->z);
    work = malloc(3 * (size_t)f->nel * sizeof *work);
    if (!f->z || !work)
      goto nomem;
    for (int j = 0; j < m; j++) {
      col = f->z + (size_t)j * (size_t)f->n;
      memset(col, 0, (size_t)f->n * sizeof *col);
      col[f->dof[j]] = 1.0;
      flex_base(f, col, work);
    }
    /* S = I + C U^T Z, column-major */
    for (int i = 0; i < m; i++)
      for (int k = 0; k < m; k++) {
        double s = i == k ? 1.0 : 0.0;
        for (int j = 0; j < m; j++)
          s += f->c[i * m + j] * f->z[(size_t)k * (size_t)f->n + (size_t)f->dof[j]];
        f->s[i + k * m] = s;
      }
    double norm = 0.0;
    for (int i = 0; i < m * m; i++)
      norm = fmax(norm, fabs(f->s[i]));
    lapack_int info = LAPACKE_dgetrf(LAPACK_COL_MAJOR, m, m, f->s, m, f->piv);
    double pmin = INFINITY;
    for (int i = 0; info == 0 && i < m; i++)
      pmin = fmin(pmin, fabs(f->s[i + i * m]));
    if (info != 0 || !(pmin > 1e-13 * norm)) {
      fm_fail(err, FM_ENUM,
              "the springs and cables make the link's stiffness singular (capacitance pivot "
              "%.3g of %.3g): a mechanism the statics operator cannot solve",
              info ? 0.0 : pmin, norm);
      goto fail;
    }
  }
  free(work);
  return f;
nomem:
  fm_fail(err, FM_ESYS, "out of memory for the statics operator (%d DOFs)", fe->n);
fail:
  free(work);
  fm_linkflex_free(f);
  return NULL;
}

int fm_linkflex_n(const fm_linkflex *f) { return f->n; }

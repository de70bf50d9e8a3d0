/*
 * link_flex.c -- K^{-1} of the extended link by statics and Woodbury
 * (fm_linkflex.h).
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
 *
 * The compression N of a pre-tensioned link (K_0 - N G, G the consistent
 * geometric stiffness) is solved by the same sweeps (flex_comp): G leaves
 * an element's shear balance alone (G annihilates a translation) and adds
 * -N (w_2 - w_1) to its moment balance (G r_e = (-1, 0, 1, 0) for the
 * element's rigid rotation r_e), so the moment at node j from the tip is
 * the sum of flex_base plus N (w_L - w_j), the P-delta term.  Each element's
 * deformation delta = (w_2 - w_1 - h theta_1, theta_2 - theta_1) then solves
 * the 2x2 (K_e - N G_e)_22 delta + (0, N delta_w) = (V + N theta_1,
 * M_2 + N (w_L - w_1 - h theta_1)), whose right side holds only loads and
 * moments (no cancellation of K's large entries), and the sweep is affine in
 * the one unknown w_L: x = x_a + w_L x_b with x_b, the response to a unit
 * w_L in the P-delta term and in the cables' transverse tip spring k_tip
 * (kept in the sweep rather than in the Woodbury set, so that the sweep's
 * operator buckles where the cable-stayed link does, not at the bare
 * cantilever's load pi^2 EI / (4 L^2)), made once, and
 * w_L = w_a(L) / (1 - w_b(L)) (w_b(L) -> 1 where the sweep's operator is
 * singular).
 */
#include "fm_linkflex.h"

#include "fm_ksum.h"
#include "fm_link.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define MAX_LOW (FM_MAX_POINTS + 4) /* Woodbury columns: springs, u_L, w_L, theta_0 */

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
  double c[MAX_LOW * MAX_LOW]; /* C, row-major m x m */
  double s[MAX_LOW * MAX_LOW]; /* LU of S = I + C U^T Z, column-major */
  lapack_int piv[MAX_LOW];
  /* (Z = K_0^{-1} U is not kept: Z s is one more statics solve of the load U s) */
  double comp; /* compression N, N */
  double k_tip; /* with compression: the cables' w_L w_L stiffness, in the sweep */
  double *xb;   /* with compression: the sweep's response to a unit w_L [n] */
  double wb_l;  /* its w_L */
  /* M is applied element by element; the rows of DOFs shared by several
   * nodes (the u of an axially rigid segment) are kept whole instead */
  int nshared;
  int *sh_dof; /* those DOFs [nshared] */
  long *sh_rp; /* their rows, CSR [nshared + 1] */
  int *sh_ci;
  double *sh_v;
  unsigned char *is_shared; /* [n] */
};

static double at(const double *x, int d) {
  return d >= 0 ? x[d] : 0.0;
}

/* The sums from the tip of loads x: per element e the bending moment at
 * its right node mright[e], at its left node mleft[e] (or, shear, the shear
 * force V_e), the axial force nax[e]; the moment at the root (less the root
 * DOF's own load) is returned. */
static ksum tip_sums(const fm_linkflex *f, const double *x, double *work, int shear) {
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
    mleft[e] = shear ? kval(&v) : kval(&ml);
    if (du >= 0 && du != fe->dof_u[j - 1]) /* the first node of its u group */
      kadd(&na, x[du]);
    nax[e] = kval(&na);
  }
  return ml;
}

/* The axial sweep from the root: u of every node from nax (tip_sums). */
static void axial_sweep(const fm_linkflex *f, double *x, const double *nax) {
  const fm_linkfe *fe = f->fe;
  ksum u = {0, 0};
  for (int e = 0; e < f->nel; e++) {
    int j = e + 1;
    if (fe->dof_u[j] >= 0) {
      kadd(&u, nax[e] * f->ea_inv[e]);
      x[fe->dof_u[j]] = kval(&u);
    }
  }
}

/* x <- K_0^{-1} x.  work: 3 nel doubles. */
static void flex_base(const fm_linkflex *f, double *x, double *work) {
  const fm_linkfe *fe = f->fe;
  const int ne = f->nel;
  double *mleft = work, *mright = work + ne, *nax = work + 2 * ne;
  ksum ml = tip_sums(f, x, work, 0);
  double theta0 = 0.0;
  if (f->root >= 0) {
    ksum mr = ml;
    kadd(&mr, x[f->root]);
    theta0 = kval(&mr) / f->k_root;
    x[f->root] = theta0;
  }
  ksum w = {0, 0}, t = {theta0, 0};
  for (int e = 0; e < ne; e++) {
    int j = e + 1;
    double h = f->h[e], c = 1.0 / fe->el_ei[e], l = mleft[e], r = mright[e];
    kadd(&w, h * kval(&t));
    kadd(&w, h * h * (2.0 * l + r) * c / 6.0);
    kadd(&t, h * (l + r) * c / 2.0);
    x[fe->dof_w[j]] = kval(&w);
    x[fe->dof_t[j]] = kval(&t);
  }
  axial_sweep(f, x, nax);
}

/* The P-delta sweep from the root (file comment) with w_L = wl: theta_0 =
 * (the root moment + N wl) / k_root, then per element the 2x2 for delta.
 * shear[e], mright[e]: tip_sums' with shear on; m_root its return plus the
 * root DOF's load.  Writes w and theta of every node (and theta_0). */
static void comp_sweep(const fm_linkflex *f, double *x, const double *shear, const double *mright,
                       double m_root, double wl) {
  const fm_linkfe *fe = f->fe;
  const double nc = f->comp;
  double theta0 = 0.0;
  if (f->root >= 0) {
    theta0 = (m_root + nc * wl) / f->k_root;
    x[f->root] = theta0;
  }
  ksum w = {0, 0}, t = {theta0, 0};
  for (int e = 0; e < f->nel; e++) {
    int j = e + 1;
    const double h = f->h[e], a = fe->el_ei[e] / (h * h * h);
    /* (K_e - N G_e) on the right node's (w, theta), plus N in the moment
     * row's w column (the P-delta term of w_2 moved to the left) */
    const double a11 = 12.0 * a - 1.2 * nc / h, a12 = -6.0 * a * h + 0.1 * nc,
                 a21 = a12 + nc, a22 = 4.0 * a * h * h - 2.0 * nc * h / 15.0;
    const double w1 = kval(&w), t1 = kval(&t);
    const double b1 = shear[e] + nc * t1, b2 = mright[e] + nc * (wl - w1 - h * t1);
    const double det = a11 * a22 - a12 * a21;
    const double dw = (a22 * b1 - a12 * b2) / det, dt = (a11 * b2 - a21 * b1) / det;
    kadd(&w, h * t1);
    kadd(&w, dw);
    kadd(&t, dt);
    x[fe->dof_w[j]] = kval(&w);
    x[fe->dof_t[j]] = kval(&t);
  }
}

/* x <- (K_0 + k_tip e_L e_L^T - N G)^{-1} x (file comment); flex_base
 * without compression.  work: 3 nel doubles. */
static void flex_comp(const fm_linkflex *f, double *x, double *work) {
  if (!(f->comp > 0.0)) {
    flex_base(f, x, work);
    return;
  }
  const int ne = f->nel;
  ksum ml = tip_sums(f, x, work, 1);
  if (f->root >= 0)
    kadd(&ml, x[f->root]);
  comp_sweep(f, x, work, work + ne, kval(&ml), 0.0);
  axial_sweep(f, x, work + 2 * ne);
  const fm_linkfe *fe = f->fe;
  const double wl = x[fe->dof_w[fe->nnodes - 1]] / (1.0 - f->wb_l);
  if (f->root >= 0)
    x[f->root] += wl * f->xb[f->root];
  for (int j = 1; j < fe->nnodes; j++) {
    x[fe->dof_w[j]] += wl * f->xb[fe->dof_w[j]];
    x[fe->dof_t[j]] += wl * f->xb[fe->dof_t[j]];
  }
}

/* x <- K^{-1} x = (K_0 - N G + U C U^T)^{-1} x: y = (K_0 - N G)^{-1} x,
 * then x = y - (K_0 - N G)^{-1} U s with S s = C U^T y.  work: 3 nel + n
 * doubles. */
static void flex_lowrank(const fm_linkflex *f, double *x, double *work) {
  flex_comp(f, x, work);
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
  double *load = work + 3 * (size_t)f->nel;
  memset(load, 0, (size_t)f->n * sizeof *load);
  for (int j = 0; j < m; j++)
    load[f->dof[j]] += t[j];
  flex_comp(f, load, work);
  for (int i = 0; i < f->n; i++)
    x[i] -= load[i];
}

void fm_linkflex_solve(const fm_linkflex *f, double *x, double *work) {
  flex_lowrank(f, x, work);
}

size_t fm_linkflex_work(const fm_linkflex *f) {
  return 3 * (size_t)f->nel + (size_t)f->n;
}

const double *fm_linkflex_rigid(const fm_linkflex *f) {
  return f->rigid;
}

double fm_linkflex_pdelta(const fm_linkflex *f) {
  return f->comp > 0.0 ? 1.0 / fabs(1.0 - f->wb_l) : 1.0;
}

/* First node whose DOFs reach row r (the DOFs are numbered node by node). */
static int first_node(const fm_linkfe *fe, int r) {
  int lo = 0, hi = fe->nnodes - 1;
  while (lo < hi) {
    int mid = (lo + hi) / 2;
    int top = fe->dof_t[mid] >= 0 ? fe->dof_t[mid] : -1;
    if (top < r)
      lo = mid + 1;
    else
      hi = mid;
  }
  return lo;
}

void fm_linkflex_mass_rows(const fm_linkflex *f, const double *x, int ldx, int p, int r0, int r1,
                           double *y, int ldy) {
  const fm_linkfe *fe = f->fe;
  const fm_link *l = &fe->link;
  for (int c = 0; c < p; c++)
    memset(y + (size_t)c * (size_t)ldy, 0, (size_t)(r1 - r0) * sizeof *y);
  if (r1 <= r0)
    return;
  const int j0 = first_node(fe, r0), j1 = first_node(fe, r1 - 1);
  const unsigned char *sh = f->is_shared;
#define IN(d) ((d) >= r0 && (d) < r1 && !(sh && sh[d]))
  int e0 = j0 > 0 ? j0 - 1 : 0, e1 = j1 < f->nel ? j1 : f->nel - 1;
  double me[16] = {0}, mr = 0.0, ph = -1.0, prho = -1.0; /* kept while h and rho repeat */
  for (int e = e0; e <= e1; e++) {
    const double h = f->h[e];
    if (h != ph || fe->el_rho[e] != prho) {
      const double cm = fe->el_rho[e] * h / 420.0, h2 = h * h;
      const double v[16] = {156 * cm,     22 * h * cm,  54 * cm,      -13 * h * cm,
                            22 * h * cm,  4 * h2 * cm,  13 * h * cm,  -3 * h2 * cm,
                            54 * cm,      13 * h * cm,  156 * cm,     -22 * h * cm,
                            -13 * h * cm, -3 * h2 * cm, -22 * h * cm, 4 * h2 * cm};
      memcpy(me, v, sizeof me);
      mr = fe->el_rho[e] * h;
      ph = h;
      prho = fe->el_rho[e];
    }
    const int d[4] = {fe->dof_w[e], fe->dof_t[e], fe->dof_w[e + 1], fe->dof_t[e + 1]};
    const int du[2] = {fe->dof_u[e], fe->dof_u[e + 1]};
    for (int c = 0; c < p; c++) {
      const double *xc = x + (size_t)c * (size_t)ldx;
      double *yc = y + (size_t)c * (size_t)ldy - r0;
      double v[4] = {at(xc, d[0]), at(xc, d[1]), at(xc, d[2]), at(xc, d[3])};
      for (int r = 0; r < 4; r++)
        if (IN(d[r]))
          yc[d[r]] +=
              me[4 * r] * v[0] + me[4 * r + 1] * v[1] + me[4 * r + 2] * v[2] + me[4 * r + 3] * v[3];
      if (du[0] >= 0 || du[1] >= 0) {
        double ua = at(xc, du[0]), ub = at(xc, du[1]);
        if (IN(du[0]))
          yc[du[0]] += mr * (ua / 3.0 + ub / 6.0);
        if (IN(du[1]))
          yc[du[1]] += mr * (ua / 6.0 + ub / 3.0);
      }
    }
  }
  /* lumped masses on the nodes j0..j1 */
  for (int c = 0; c < p; c++) {
    const double *xc = x + (size_t)c * (size_t)ldx;
    double *yc = y + (size_t)c * (size_t)ldy - r0;
    if (j0 == 0 && IN(fe->dof_t[0]))
      yc[fe->dof_t[0]] += l->jm * xc[fe->dof_t[0]];
    for (int q = 0; q < l->npts; q++) {
      int j = fe->pt_node[q];
      if (j < j0 || j > j1)
        continue;
      if (IN(fe->dof_w[j]))
        yc[fe->dof_w[j]] += l->pts[q].mass * xc[fe->dof_w[j]];
      if (IN(fe->dof_u[j]))
        yc[fe->dof_u[j]] += l->pts[q].mass * xc[fe->dof_u[j]];
      if (IN(fe->dof_t[j]))
        yc[fe->dof_t[j]] += l->pts[q].inertia * xc[fe->dof_t[j]];
    }
    const int t = fe->nnodes - 1;
    if (j1 == t) {
      double mt[9];
      fm_link_tip_mass(l, mt);
      const int dt[3] = {fe->dof_u[t], fe->dof_w[t], fe->dof_t[t]};
      double v[3] = {at(xc, dt[0]), at(xc, dt[1]), at(xc, dt[2])};
      for (int r = 0; r < 3; r++)
        if (IN(dt[r]))
          yc[dt[r]] += mt[3 * r] * v[0] + mt[3 * r + 1] * v[1] + mt[3 * r + 2] * v[2];
    }
    for (int k = 0; k < f->nshared; k++) { /* the shared rows, whole */
      int d = f->sh_dof[k];
      if (d < r0 || d >= r1)
        continue;
      double sum = 0.0;
      for (long q = f->sh_rp[k]; q < f->sh_rp[k + 1]; q++)
        sum += f->sh_v[q] * xc[f->sh_ci[q]];
      yc[d] += sum;
    }
  }
#undef IN
}

/* The rows of M of the DOFs that several nodes share, from the element data
 * (fm_linkflex's comment).  Each shared u couples itself, the u of the
 * flexible elements at its group's ends, and at the tip the payload's
 * rotation. */
static fm_status shared_rows(fm_linkflex *f, fm_error *err) {
  const fm_linkfe *fe = f->fe;
  const fm_link *l = &fe->link;
  f->is_shared = calloc((size_t)f->n, 1);
  if (!f->is_shared)
    return fm_fail(err, FM_ESYS, "out of memory");
  for (int j = 1; j < fe->nnodes; j++)
    if (fe->dof_u[j] >= 0 && fe->dof_u[j] == fe->dof_u[j - 1] && !f->is_shared[fe->dof_u[j]]) {
      f->is_shared[fe->dof_u[j]] = 1;
      f->nshared++;
    }
  if (f->nshared == 0) {
    free(f->is_shared);
    f->is_shared = NULL;
    return FM_OK;
  }
  const int ns = f->nshared, width = 8; /* itself, two neighbours, tip terms */
  f->sh_dof = malloc((size_t)ns * sizeof *f->sh_dof);
  f->sh_rp = malloc(((size_t)ns + 1) * sizeof *f->sh_rp);
  f->sh_ci = malloc((size_t)ns * (size_t)width * sizeof *f->sh_ci);
  f->sh_v = calloc((size_t)ns * (size_t)width, sizeof *f->sh_v);
  if (!f->sh_dof || !f->sh_rp || !f->sh_ci || !f->sh_v)
    return fm_fail(err, FM_ESYS, "out of memory");
  int k = 0;
  for (int d = 0; d < f->n; d++)
    if (f->is_shared[d])
      f->sh_dof[k++] = d;
  long *cnt = calloc((size_t)ns, sizeof *cnt);
  if (!cnt)
    return fm_fail(err, FM_ESYS, "out of memory");
    /* add v to row (shared DOF) d, column c */
#define ADD(d, c, v)                                                                               \
  do {                                                                                             \
    int k_ = 0;                                                                                    \
    while (f->sh_dof[k_] != (d))                                                                   \
      k_++;                                                                                        \
    long q_ = (long)k_ * width, e_ = q_ + cnt[k_];                                                 \
    for (; q_ < e_ && f->sh_ci[q_] != (c); q_++)                                                   \
      ;                                                                                            \
    if (q_ == e_) {                                                                                \
      f->sh_ci[q_] = (c);                                                                          \
      cnt[k_]++;                                                                                   \
    }                                                                                              \
    f->sh_v[q_] += (v);                                                                            \
  } while (0)
  for (int e = 0; e < f->nel; e++) {
    const int du[2] = {fe->dof_u[e], fe->dof_u[e + 1]};
    const double mr = fe->el_rho[e] * f->h[e];
    const double mm[4] = {mr / 3.0, mr / 6.0, mr / 6.0, mr / 3.0};
    for (int r = 0; r < 2; r++)
      for (int c = 0; c < 2; c++)
        if (du[r] >= 0 && du[c] >= 0 && f->is_shared[du[r]])
          ADD(du[r], du[c], mm[2 * r + c]);
  }
  for (int q = 0; q < l->npts; q++) {
    int d = fe->dof_u[fe->pt_node[q]];
    if (d >= 0 && f->is_shared[d])
      ADD(d, d, l->pts[q].mass);
  }
  const int t = fe->nnodes - 1, dt[3] = {fe->dof_u[t], fe->dof_w[t], fe->dof_t[t]};
  if (dt[0] >= 0 && f->is_shared[dt[0]]) {
    double mt[9];
    fm_link_tip_mass(l, mt);
    for (int c = 0; c < 3; c++)
      if (dt[c] >= 0 && mt[c] != 0.0)
        ADD(dt[0], dt[c], mt[c]);
  }
#undef ADD
  /* compact into CSR */
  long w = 0;
  for (int i = 0; i < ns; i++) {
    f->sh_rp[i] = w;
    for (long q = 0; q < cnt[i]; q++, w++) {
      f->sh_ci[w] = f->sh_ci[(long)i * width + q];
      f->sh_v[w] = f->sh_v[(long)i * width + q];
    }
  }
  f->sh_rp[ns] = w;
  free(cnt);
  return FM_OK;
}

void fm_linkflex_free(fm_linkflex *f) {
  if (!f)
    return;
  free(f->h);
  free(f->ea_inv);
  free(f->rigid);
  free(f->sh_dof);
  free(f->sh_rp);
  free(f->sh_ci);
  free(f->sh_v);
  free(f->is_shared);
  free(f->xb);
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
  if (shared_rows(f, err))
    goto fail;
  /* the lumped stiffness: springs and the cables, theta_0 theta_0 to K_0 */
  const double len = fm_link_length(l);
  double kc[9], spring_rot = 0.0;
  fm_link_cable_stiffness(l, kc);
  double cmat[MAX_LOW][MAX_LOW];
  memset(cmat, 0, sizeof cmat);
  for (int p = 0; p < l->npts; p++)
    if (l->pts[p].k > 0.0) {
      int node = fe->pt_node[p], i = low_index(f, fe->dof_w[node]);
      cmat[i][i] += l->pts[p].k;
      spring_rot += l->pts[p].k * fe->x[node] * fe->x[node];
    }
  const int t = fe->nnodes - 1;
  const int dc[3] = {fe->dof_u[t], fe->dof_w[t], f->root};
  for (int r = 0; r < 3; r++)
    for (int c = 0; c < 3; c++) {
      if (dc[r] < 0 || dc[c] < 0 || kc[3 * r + c] == 0.0 || (r == 2 && c == 2))
        continue;
      if (r == 1 && c == 1 && f->comp > 0.0) { /* the sweep's tip spring */
        f->k_tip = kc[4];
        continue;
      }
      int i = low_index(f, dc[r]), j = low_index(f, dc[c]);
      cmat[i][j] += kc[3 * r + c];
    }
  if (f->root >= 0) {
    const double kb = l->kt + (l->has_cable ? kc[8] : 0.0), scale = fe->ei_min / len;
    if (fm_link_hub_mode(l)) { /* free hub: a rigid rotation */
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
  if (m > 0 || f->comp > 0.0) {
    col = malloc((size_t)f->n * sizeof *col);
    work = calloc(3 * (size_t)f->nel, sizeof *work);
    if (!col || !work)
      goto nomem;
  }
  if (f->comp > 0.0) { /* the response to a unit w_L in the P-delta term */
    if (!(f->xb = calloc((size_t)f->n, sizeof *f->xb)))
      goto nomem;
    memset(col, 0, (size_t)f->n * sizeof *col); /* the tip spring's pull, -k_tip w_L */
    col[fe->dof_w[fe->nnodes - 1]] = -f->k_tip;
    ksum mr = tip_sums(f, col, work, 1);
    comp_sweep(f, f->xb, work, work + fe->nel, kval(&mr), 1.0);
    f->wb_l = f->xb[fe->dof_w[fe->nnodes - 1]];
    if (!(fabs(1.0 - f->wb_l) > 1e-12)) {
      fm_fail(err, FM_ENUM,
              "the compression N = %.6g N makes the link's statics operator singular (P-delta "
              "amplification 1/(1 - %.17g))",
              f->comp, f->wb_l);
      goto fail;
    }
  }
  if (m > 0) {
    /* S = I + C U^T Z, column-major, Z's columns one at a time */
    double uz[MAX_LOW * MAX_LOW];
    for (int k = 0; k < m; k++) {
      memset(col, 0, (size_t)f->n * sizeof *col);
      col[f->dof[k]] = 1.0;
      flex_comp(f, col, work);
      for (int j = 0; j < m; j++)
        uz[j + k * m] = col[f->dof[j]];
    }
    for (int i = 0; i < m; i++)
      for (int k = 0; k < m; k++) {
        double s = i == k ? 1.0 : 0.0;
        for (int j = 0; j < m; j++)
          s += f->c[i * m + j] * uz[j + k * m];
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
  free(col);
  return f;
nomem:
  fm_fail(err, FM_ESYS, "out of memory for the statics operator (%d DOFs)", fe->n);
fail:
  free(work);
  free(col);
  fm_linkflex_free(f);
  return NULL;
}

int fm_linkflex_n(const fm_linkflex *f) {
  return f->n;
}

/*
 * link_modes.c -- eigen solution, inertia counts and the buckling check of
 * the extended link's FE model (fm_linkmodes.h).
 */
#include "fm_linkmodes.h"

#include "fm_linkflex.h"
#include "fm_modal.h"
#include "fm_shift.h"

#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- eigen solvers ---------------------------------------------------- */

/* The lowest p modes as the largest of the inverted pencil
 *   M x = mu (K + sigma M) x,  lambda = 1/mu - sigma,
 * sigma = 1e-3 of the scale (it makes a free hub's K + sigma M definite).
 * Asking dsygvx for the dominant mu rather than the smallest lambda keeps the
 * lowest modes clear of K's conditioning: (K, M) directly gave errors growing
 * like eps ||K|| / lambda_1 (2e-4 on 400 elements), this pencil 2e-9. */
/* x^T M x from the coordinate list. */
static double list_mass_energy(const fm_linkfe *fe, const double *x) {
  double sum = 0.0;
  for (long q = 0; q < fe->nz; q++) {
    double a = fe->mv[q] * x[fe->ri[q]] * x[fe->ci[q]];
    sum += fe->ri[q] == fe->ci[q] ? a : 2.0 * a;
  }
  return sum;
}

static fm_status dense_modes(const fm_linkfe *fe, int p, double *lambda, double *x,
                             fm_error *err) {
  const int n = fe->n;
  size_t nn = (size_t)n * (size_t)n;
  double sigma = 1e-3 * fm_linkfe_lambda_scale(fe);
  double *a = calloc(nn, sizeof(double)), *b = calloc(nn, sizeof(double));
  double *w = malloc((size_t)n * sizeof(double)), *z = malloc((size_t)n * (size_t)p * sizeof(double));
  lapack_int *ifail = malloc((size_t)n * sizeof(lapack_int)), found = 0;
  fm_status st = FM_OK;
  if (!a || !b || !w || !z || !ifail) {
    st = fm_fail(err, FM_ESYS, "out of memory for the dense solver (%d DOFs)", n);
    goto done;
  }
  for (long q = 0; q < fe->nz; q++) { /* upper triangle, column-major */
    size_t o = (size_t)fe->ri[q] + (size_t)fe->ci[q] * (size_t)n;
    a[o] += fe->mv[q];
    b[o] += fe->kv[q] + sigma * fe->mv[q];
  }
  lapack_int info = LAPACKE_dsygvx(LAPACK_COL_MAJOR, 1, 'V', 'I', 'U', n, a, n, b, n, 0.0, 0.0,
                                   n - p + 1, n, 2.0 * LAPACKE_dlamch('S'), &found, w, z, n, ifail);
  if (info != 0 || found != p) {
    st = fm_fail(err, FM_ENUM, "dense eigensolver dsygvx failed (info %d, %d of %d modes)%s",
                 (int)info, (int)found, p,
                 info > n ? ": K + sigma M is not positive definite (the link is buckled)" : "");
    goto done;
  }
  for (int j = 0; j < p; j++) { /* mu descending = lambda ascending */
    int src = p - 1 - j;
    lambda[j] = 1.0 / w[src] - sigma;
    if (x) {
      const double *zs = z + (size_t)src * (size_t)n;
      double *xj = x + (size_t)j * (size_t)n;
      memcpy(xj, zs, (size_t)n * sizeof(double));
      double m = list_mass_energy(fe, xj);
      for (int i = 0; i < n; i++)
        xj[i] /= sqrt(m);
    }
  }
done:
  free(a);
  free(b);
  free(w);
  free(z);
  free(ifail);
  return st;
}

/* M of an assembled link from its coordinate lists: rows [r0, r1) of M X
 * (one pass over the lists per column; the callers here take all rows). */
static void list_mass_rows(const void *ctx, const double *x, int ldx, int p, int r0, int r1,
                           double *y, int ldy) {
  const fm_linkfe *fe = ctx;
  for (int j = 0; j < p; j++) {
    const double *xj = x + (size_t)j * (size_t)ldx;
    double *yj = y + (size_t)j * (size_t)ldy;
    memset(yj, 0, (size_t)(r1 - r0) * sizeof *yj);
    for (long q = 0; q < fe->nz; q++) {
      int i = fe->ri[q], c = fe->ci[q];
      if (i >= r0 && i < r1)
        yj[i - r0] += fe->mv[q] * xj[c];
      if (i != c && c >= r0 && c < r1)
        yj[c - r0] += fe->mv[q] * xj[i];
    }
  }
}

/* The assembled link as an operator for shift-invert Lanczos: M from the
 * lists; the inverse is always a factored shift (fm_shift_new_lists). */
static fm_op list_op(const fm_linkfe *fe) { return (fm_op){fe->n, fe, list_mass_rows, NULL, 0}; }

static fm_shift *list_shift(const fm_linkfe *fe, double sigma, fm_error *err) {
  return fm_shift_new_lists(fe->n, fe->nz, fe->ri, fe->ci, fe->kv, fe->mv, sigma, err);
}

/* The lowest p modes by ARPACK shift-invert Lanczos on CHOLMOD's LDL^T of
 * K - sigma M, sigma below the spectrum (all eigenvalues are >= 0) and small
 * against the first. */
static fm_status sparse_modes(const fm_linkfe *fe, int p, double *lambda, double *x,
                              fm_error *err) {
  if (p >= fe->n)
    return fm_fail(err, FM_EINPUT, "%d modes need more than %d DOFs", p, fe->n);
  const double sigma = -1e-2 * fm_linkfe_lambda_scale(fe);
  fm_shift *f = list_shift(fe, sigma, err);
  if (!f)
    return err->status;
  /* K - sigma M is positive definite: a negative pivot means the
   * factorization has broken down (an element too short for double) */
  long neg = fm_shift_inertia(f);
  double *xs = x ? x : malloc((size_t)fe->n * (size_t)p * sizeof *xs);
  fm_status st = FM_OK;
  if (neg != 0)
    st = fm_fail(err, FM_ENUM,
                 "factorization of K - sigma M failed (sigma = %.3g: %ld negative pivots of a "
                 "positive definite matrix)",
                 sigma, neg);
  else if (!xs)
    st = fm_fail(err, FM_ESYS, "out of memory for the sparse solver (%d DOFs)", fe->n);
  else {
    fm_op op = list_op(fe);
    st = fm_lanczos_op(&op, f, p, 500, 1e-13, xs, lambda, err);
  }
  if (xs != x)
    free(xs);
  fm_shift_free(f);
  return st;
}

/* The start: the lowest p pairs of fe by dsygvx or ARPACK on the assembled
 * matrices (accurate where fe is small). */
static fm_status start_modes(const fm_linkfe *fe, int p, double *lambda, double *x,
                             const char **method, fm_error *err) {
  int dense = fe->n <= FM_LINK_DENSE_MAX || p >= fe->n - 1;
  if (method)
    *method = dense ? "dense-dsygvx" : "sparse-arpack-cholmod";
  return dense ? dense_modes(fe, p, lambda, x, err) : sparse_modes(fe, p, lambda, x, err);
}

/* The refinement's operator: M and K^{-1} of the link (fm_linkflex), in the
 * M-orthogonal complement of a free hub's rigid rotation. */
typedef struct {
  const fm_linkflex *f;
  const double *r; /* rigid rotation, or NULL */
  double *mr;      /* M r */
  double rmr;      /* r^T M r */
} link_op;

static void op_mass_rows(const void *ctx, const double *x, int ldx, int p, int r0, int r1,
                         double *y, int ldy) {
  const link_op *o = ctx;
  fm_linkflex_mass_rows(o->f, x, ldx, p, r0, r1, y, ldy);
}

/* The operator of f; mr: n doubles for M r when f has a rigid rotation. */
static link_op link_op_make(const fm_linkflex *f, double *mr) {
  const double *r = fm_linkflex_rigid(f);
  link_op o = {f, r, mr, 0.0};
  if (r) {
    const int n = fm_linkflex_n(f);
    fm_linkflex_mass_rows(f, r, n, 1, 0, n, mr, n);
    for (int i = 0; i < n; i++)
      o.rmr += r[i] * mr[i];
  }
  return o;
}

/* x <- M-orthogonal projection of x off r. */
static void deflate(const link_op *o, double *x, int n) {
  if (!o->r)
    return;
  double a = 0.0;
  for (int i = 0; i < n; i++)
    a += o->mr[i] * x[i];
  a /= o->rmr;
  for (int i = 0; i < n; i++)
    x[i] -= a * o->r[i];
}

static void op_solve(const void *ctx, double *x, double *work) {
  const link_op *o = ctx;
  fm_linkflex_solve(o->f, x, work);
  deflate(o, x, fm_linkflex_n(o->f));
}

static int guards(int k);

/* The start without a factorization: p - nr shapes w = sin((j - 1/2) pi x / L)
 * (j = 1, 2, ...; their slopes on theta, a ramp on u), refined on the
 * statics operator of fe until converged; column 0 is the rigid rotation
 * when nr = 1. */
static fm_status smooth_start(const fm_linkfe *fe, int p, int nr, double *lam, double *x,
                              fm_error *err) {
  const size_t n = (size_t)fe->n;
  fm_linkflex *f = fm_linkflex_new(fe, err);
  if (!f)
    return err->status;
  const double *r = fm_linkflex_rigid(f), len = fe->x[fe->nnodes - 1];
  const int k = p - nr;
  double *mr = r ? malloc(n * sizeof *mr) : NULL, *est = malloc((size_t)p * sizeof *est);
  fm_status st = FM_OK;
  if ((r && !mr) || !est) {
    st = fm_fail(err, FM_ESYS, "out of memory for the start");
    goto done;
  }
  link_op o = link_op_make(f, mr);
  double *xe = x + (size_t)nr * n;
  for (int j = 0; j < k; j++) {
    double *c = xe + (size_t)j * n, a = (j + 0.5) * FM_PI / len;
    memset(c, 0, n * sizeof *c);
    if (fe->dof_t[0] >= 0)
      c[fe->dof_t[0]] = a;
    for (int q = 1; q < fe->nnodes; q++) {
      c[fe->dof_w[q]] = sin(a * fe->x[q]);
      c[fe->dof_t[q]] = a * cos(a * fe->x[q]);
      if (fe->dof_u[q] >= 0)
        c[fe->dof_u[q]] = (j % 3 == 2) * fe->x[q] / len;
    }
    deflate(&o, c, (int)n);
    lam[nr + j] = 1.0;
  }
  fm_op op = {fe->n, &o, op_mass_rows, op_solve, fm_linkflex_work(f)};
  int kk = k - guards(1) > 0 ? k - guards(1) : k, iters, conv;
  fm_solve_opts so = fm_solve_opts_default(kk);
  so.maxit = 500;
  so.tol = 1e-10; /* the start's job: the refinement on the mesh does the rest */
  if ((st = fm_refine(&op, xe, lam + nr, k, kk, &so, est, NULL, NULL, &iters, &conv, err)))
    goto done;
  if (r) {
    lam[0] = 0.0;
    for (size_t i = 0; i < n; i++)
      x[i] = r[i] / sqrt(o.rmr);
  }
done:
  free(mr);
  free(est);
  fm_linkflex_free(f);
  return st;
}

/* The unit of a mode's scaled residual (fm_linkfe_info.resid): the
 * accuracy promised, the refinement's vector tolerance, or the bound it
 * reported (vec_est, NAN if none) where it stopped at its round-off floor
 * above that (as modal/solvers/checks.c: a payload with Gamma_p = 1e6 leaves mode 1
 * at 1e-9). */
static double resid_unit(int n, double l1, double l, double vec_est) {
  double unit = fmax((double)n * DBL_EPSILON, fm_vector_tol(l1, l));
  if (isfinite(vec_est) && vec_est < 1e-6)
    unit = fmax(unit, vec_est);
  return unit;
}

/* The scaled residual of each mode (fm_linkfe_info.resid). */
static fm_status residuals(const fm_linkfe *fe, const fm_linkflex *f, const double *lambda,
                           const double *x, int p, int nr, const double *vec_est, double *resid,
                           fm_error *err) {
  const size_t n = (size_t)fe->n;
  const double *r = fm_linkflex_rigid(f);
  double *y = malloc(n * sizeof *y), *z = malloc(n * sizeof *z), *mz = malloc(n * sizeof *mz);
  double *mr = r ? malloc(n * sizeof *mr) : NULL;
  double *work = malloc(fm_linkflex_work(f) * sizeof *work);
  fm_status st = FM_OK;
  if (!y || !z || !mz || !work || (r && !mr)) {
    st = fm_fail(err, FM_ESYS, "out of memory for the residuals (%d DOFs)", fe->n);
    goto done;
  }
  link_op o = link_op_make(f, mr);
  const double top = fabs(lambda[p - 1]), l1 = nr < p ? lambda[nr] : top;
  for (int j = 0; j < p; j++) {
    const double *xj = x + (size_t)j * n, l = lambda[j];
    fm_linkflex_mass_rows(f, xj, (int)n, 1, 0, (int)n, y, (int)n);
    double xmx = 0.0;
    for (size_t i = 0; i < n; i++)
      xmx += xj[i] * y[i];
    if (j < nr) { /* the rigid mode: its energy against the top mode's */
      resid[j] = fabs(fm_linkfe_energy(fe, xj)) / (top * xmx * (double)n * DBL_EPSILON);
      continue;
    }
    memcpy(z, y, n * sizeof *z);
    op_solve(&o, z, work);
    for (size_t i = 0; i < n; i++)
      z[i] -= xj[i] / l;
    fm_linkflex_mass_rows(f, z, (int)n, 1, 0, (int)n, mz, (int)n);
    double rmr = 0.0;
    for (size_t i = 0; i < n; i++)
      rmr += z[i] * mz[i];
    resid[j] = sqrt(fabs(rmr) / xmx) * fabs(l) / resid_unit(fe->n, l1, l, vec_est ? vec_est[j] : NAN);
  }
done:
  free(y);
  free(z);
  free(mz);
  free(mr);
  free(work);
  return st;
}

/* Vectors refined beside the k wanted: mode k converges like
 * (lambda_k / lambda_{q+1}) per sweep.  On large meshes started from the
 * interpolated modes of a coarser one, two guards only (the modes are
 * already close; the guards' job left is the gap in the error bound): that
 * is most of the memory there (as modal/solvers/modes.c's FM_LEAN_N). */
static int guards(int k) { return k / 2 > 4 ? k / 2 : 4; }
#define LEAN_N 200000
static int vectors(int n, int nr, int k, int from_coarse) {
  int q = from_coarse && n >= LEAN_N ? k + 2 : k + guards(k);
  return q > n - nr - 1 ? n - nr - 1 : q;
}

/* Meshes of at most START_ELEMENTS x 2 elements start from a solver on the
 * assembled matrices; finer ones from their coarsening (N/2), recursively,
 * each level's modes interpolated onto the next and refined there: one or
 * two sweeps a level, so the whole cascade costs about twice the finest
 * level (as the paper path's, modal/solvers/modes.c). */
#define START_ELEMENTS 300

/* The workspace (doubles) that level() uses on a mesh of n DOFs and nel
 * elements, q vectors: this level's Z and refinement scratch, or the coarse
 * level's modes and its own workspace, whichever is more (one after the
 * other), as modal/solvers/modes.c's work_size.  The coarse mesh's DOFs are estimated from above (half the
 * intervals, each segment's rounded up); where the estimate falls short,
 * level() allocates instead (correct, only slower). */
static size_t level_work(int n, int nel, int nseg, int nr, int k, int q) {
  /* Z, and the refinement's scratch (fm_refine_twork: 3 n + fm_linkflex_work) */
  size_t here = (size_t)n * (size_t)q + 4 * (size_t)n + 3 * (size_t)nel;
  if (nel <= 2 * START_ELEMENTS || n <= FM_LINK_DENSE_MAX)
    return here;
  const int nelc = nel / 2, nc = n / 2 + 3 * nseg + 8;
  const int qc = vectors(nc, nr, k, nelc > 2 * START_ELEMENTS);
  size_t below = (size_t)nc * (size_t)qc + level_work(nc, nelc, nseg, nr, k, qc);
  return here > below ? here : below;
}

/* The q lowest elastic pairs of fe into x (n x q) and lam, the first k
 * refined to tol; est (q, may be NULL) their bounds, res (k, may be NULL)
 * the refinement's last residuals (fm_refine_res).  *fout (may be NULL)
 * receives fe's operator.  work (cap doubles, may be NULL): the cascade's
 * workspace (level_work); what it cannot hold is allocated. */
static fm_status level(const fm_linkfe *fe, int k, int q, double tol, double *x, double *lam,
                       double *vec_est, double *res, double *est, fm_linkfe_info *info,
                       fm_linkflex **fout, double *work, size_t cap, fm_error *err) {
  const size_t n = (size_t)fe->n;
  fm_status st = FM_OK;
  fm_linkflex *f = fm_linkflex_new(fe, err);
  if (!f)
    return err->status;
  const double *r = fm_linkflex_rigid(f);
  const int nr = r ? 1 : 0;
  fm_linkfe *c = NULL, *listed = NULL;
  double *xs = NULL, *ls = NULL, *mr = r ? malloc(n * sizeof *mr) : NULL;
  double *e2 = malloc((size_t)q * sizeof *e2);
  if ((r && !mr) || !e2) {
    st = fm_fail(err, FM_ESYS, "out of memory for %d modes of %d DOFs", q, fe->n);
    goto done;
  }
  link_op o = link_op_make(f, mr);
  const int small = fe->nel <= 2 * START_ELEMENTS || fe->n <= FM_LINK_DENSE_MAX;
  if (small) { /* start here, on the assembled matrices */
    const fm_linkfe *sm = fe;
    if (!fe->has_lists && !(sm = listed = fm_linkfe_coarse(fe, fe->nel, 1, err))) {
      st = err->status;
      goto done;
    }
    const int ps = q + nr;
    xs = malloc(n * (size_t)ps * sizeof *xs);
    ls = malloc((size_t)ps * sizeof *ls);
    if (!xs || !ls) {
      st = fm_fail(err, FM_ESYS, "out of memory for %d modes of %d DOFs", ps, fe->n);
      goto done;
    }
    if ((st = start_modes(sm, ps, ls, xs, &info->start, err)) == FM_ENUM) {
      /* a factorization the mesh defeats (an element 1e-7 m long: K's
       * entries EI/h^3 ~ 1e20): subspace iteration on its statics operator
       * from smooth shapes instead */
      memset(err, 0, sizeof *err);
      st = smooth_start(sm, ps, nr, ls, xs, err);
      info->start = "statics-subspace";
    }
    if (st)
      goto done;
    info->start_elements = fe->nel;
    memcpy(x, xs + (size_t)nr * n, n * (size_t)q * sizeof *x);
    memcpy(lam, ls + nr, (size_t)q * sizeof *lam);
  } else { /* start from the coarsening */
    long half = fe->nel / 2;
    if (!(c = fm_linkfe_coarse(fe, half, 0, err))) {
      st = err->status;
      goto done;
    }
    const int qc = vectors(c->n, nr, k, c->nel > 2 * START_ELEMENTS);
    const size_t nxc = (size_t)c->n * (size_t)qc;
    /* the coarse modes and the coarse level's workspace in this one's,
     * where they fit (it is this level's Z only after them) */
    const int inside = work && nxc <= cap;
    double *xc = inside ? work : (xs = fm_alloc(nxc * sizeof *xs));
    ls = malloc((size_t)qc * sizeof *ls);
    if (!xc || !ls || qc < q) {
      st = fm_fail(err, FM_ESYS, "out of memory for %d modes of %d DOFs", qc, c->n);
      goto done;
    }
    if ((st = level(c, k, qc, 1e-10, xc, ls, NULL, NULL, NULL, info, NULL,
                    inside ? work + nxc : NULL, inside ? cap - nxc : 0, err)))
      goto done;
    fm_linkfe_interp_cols(c, xc, (size_t)c->n, q, fe, x, n);
    memcpy(lam, ls, (size_t)q * sizeof *lam);
    free(xs);
    xs = NULL;
    fm_linkfe_free(c);
    c = NULL;
  }
  for (int j = 0; j < q; j++)
    deflate(&o, x + (size_t)j * n, (int)n);
  fm_op op = {fe->n, &o, op_mass_rows, op_solve, fm_linkflex_work(f)};
  fm_solve_opts so = fm_solve_opts_default(k);
  so.tol = tol;
  int iters = 0, conv = 0;
  /* Z and the scratch in the workspace, else fm_refine allocates them */
  const int fits = work && n * (size_t)q + fm_refine_twork(&op) <= cap;
  if ((st = fm_refine_res(&op, x, lam, q, k, &so, est ? est : e2, vec_est, res,
                          fits ? work : NULL, fits ? work + n * (size_t)q : NULL, &iters, &conv,
                          err)))
    goto done;
  if (est) { /* the top level */
    info->iterations = iters;
    info->converged = conv;
    info->pdelta = fm_linkflex_pdelta(f);
  }
done:
  if (fout && !st)
    *fout = f;
  else
    fm_linkflex_free(f);
  fm_linkfe_free(c);
  fm_linkfe_free(listed);
  free(xs);
  free(ls);
  free(mr);
  free(e2);
  return st;
}

/* y = A x for A = kv or mv of the lists (symmetric, upper triangle). */
static void list_mv(const fm_linkfe *fe, const double *v, const double *x, double *y) {
  memset(y, 0, (size_t)fe->n * sizeof *y);
  for (long q = 0; q < fe->nz; q++) {
    int i = fe->ri[q], c = fe->ci[q];
    y[i] += v[q] * x[c];
    if (i != c)
      y[c] += v[q] * x[i];
  }
}

/* ||A||_1 (= ||A||_inf) of the symmetric lists v; col: n doubles of scratch. */
static double list_norm1(const fm_linkfe *fe, const double *v, double *col) {
  memset(col, 0, (size_t)fe->n * sizeof *col);
  for (long q = 0; q < fe->nz; q++) {
    col[fe->ci[q]] += fabs(v[q]);
    if (fe->ri[q] != fe->ci[q])
      col[fe->ri[q]] += fabs(v[q]);
  }
  double m = 0.0;
  for (int i = 0; i < fe->n; i++)
    m = fmax(m, col[i]);
  return m;
}

/* resid[j] for j in [j0, p): ||K x - l M x||_inf / ((||K||_1 + |l| ||M||_1)
 * ||x||_inf n eps) (LAPACK's xSGT01 form) from fe's lists. */
static fm_status sliced_residuals(const fm_linkfe *fe, const double *lambda, const double *x,
                                  int j0, int p, double *resid, fm_error *err) {
  const size_t n = (size_t)fe->n;
  double *kx = malloc(n * sizeof *kx), *mx = malloc(n * sizeof *mx);
  if (!kx || !mx) {
    free(kx);
    free(mx);
    return fm_fail(err, FM_ESYS, "out of memory for the residuals (%d DOFs)", fe->n);
  }
  const double kn = list_norm1(fe, fe->kv, kx), mn = list_norm1(fe, fe->mv, kx);
  for (int j = j0; j < p; j++) {
    const double *xj = x + (size_t)j * n, l = lambda[j];
    list_mv(fe, fe->kv, xj, kx);
    list_mv(fe, fe->mv, xj, mx);
    double rn = 0.0, xn = 0.0;
    for (size_t i = 0; i < n; i++) {
      rn = fmax(rn, fabs(kx[i] - l * mx[i]));
      xn = fmax(xn, fabs(xj[i]));
    }
    resid[j] = rn / ((kn + fabs(l) * mn) * xn * (double)n * DBL_EPSILON);
  }
  free(kx);
  free(mx);
  return FM_OK;
}

/* The slicer of an assembled link (fm_slicer): its element-sum energies,
 * its double-double Sturm count and CHOLMOD shifts of its lists. */
static double slicer_energy(const void *ctx, const double *x) {
  return fm_linkfe_energy(ctx, x);
}
static long slicer_count(const void *ctx, double sigma) {
  long c = -1;
  fm_error e = {0};
  return fm_linkfe_count(ctx, sigma, &c, &e) == FM_OK ? c : -1;
}
static fm_shift *slicer_shift(const void *ctx, double sigma, fm_error *err) {
  return list_shift(ctx, sigma, err);
}

/* Many modes (as modal/solvers/modes.c): the lowest FM_SLICE by the cascade, where
 * precision is hardest, the rest by spectrum slicing (modal/solvers/slice.c) on the
 * assembled matrices, each window's count exact, so none is missed. */
static fm_status sliced_modes(const fm_linkfe *fe, int p, double *lambda, double *x,
                              fm_linkfe_info *info, fm_error *err) {
  const size_t n = (size_t)fe->n;
  const int k0 = FM_SLICE;
  fm_linkfe *listed = NULL;
  double *xs = x ? x : fm_alloc(n * (size_t)p * sizeof *xs);
  double *est = malloc((size_t)p * sizeof *est), *vest = malloc((size_t)p * sizeof *vest);
  double *resid = malloc((size_t)p * sizeof *resid);
  fm_status st = FM_OK;
  if (!xs || !est || !vest || !resid) {
    st = fm_fail(err, FM_ESYS, "out of memory for %d modes of %d DOFs", p, fe->n);
    goto done;
  }
  fm_linkfe_info i0 = {.est = est, .resid = resid};
  if ((st = fm_linkfe_modes(fe, k0, lambda, xs, &i0, err)))
    goto done;
  const fm_linkfe *sm = fe;
  if (!fe->has_lists && !(sm = listed = fm_linkfe_coarse(fe, fe->nel, 1, err))) {
    st = err->status;
    goto done;
  }
  /* the windows start between mode k0 and the next, which the count must
   * confirm (the guard's Ritz value bounds it from above) */
  const double top = lambda[k0 - 1];
  double lo = 0.5 * (top + (isfinite(i0.next) && i0.next > top ? i0.next : 1.01 * top));
  long below = slicer_count(sm, lo);
  for (int t = 0; t < 3 && below > k0; t++)
    below = slicer_count(sm, lo = top + 1e-3 * (lo - top));
  if (below != k0) {
    st = fm_fail(err, FM_ENUM,
                 "Sturm check: %ld eigenvalues below %.6g rad^2/s^2, %d computed: a mode was "
                 "missed",
                 below, lo, k0);
    goto done;
  }
  for (int j = 0; j < k0; j++)
    vest[j] = NAN;
  fm_op op = list_op(sm);
  fm_slicer sl = {&op, sm, slicer_energy, slicer_count, slicer_shift};
  fm_solve_opts so = fm_solve_opts_default(p);
  double next = INFINITY;
  int windows = 0;
  if ((st = fm_slice_run(&sl, &so, p, k0, lo, xs, lambda, est, vest, &next, &windows, err)))
    goto done;
  /* the sliced modes come from a shifted factorization and the stiffness-
   * form quotient, not from the statics operator (whose round-off on a high
   * mode is eps lambda_j / lambda_1): their residual is LAPACK's form in K
   * and M, as modal/solvers/checks.c's for the paper's sliced modes */
  if ((st = sliced_residuals(sm, lambda, xs, k0, p, resid, err)))
    goto done;
  double *want_est = info->est, *want_resid = info->resid;
  *info = i0;
  info->est = want_est;
  info->resid = want_resid;
  info->next = next;
  info->windows = windows;
  for (int j = 0; j < p; j++) {
    if (info->est)
      info->est[j] = est[j];
    if (info->resid)
      info->resid[j] = resid[j];
  }
done:
  if (xs != x)
    free(xs);
  free(est);
  free(vest);
  free(resid);
  fm_linkfe_free(listed);
  return st;
}

fm_status fm_linkfe_modes(const fm_linkfe *fe, int p, double *lambda, double *x,
                          fm_linkfe_info *info, fm_error *err) {
  if (p < 1 || p > fe->n)
    return fm_fail(err, FM_EINPUT, "%d modes asked of a model with %d DOFs", p, fe->n);
  if (p > FM_SLICE_MIN && p < fe->n - 2 * FM_SLICE) {
    fm_linkfe_info dummy = {0};
    return sliced_modes(fe, p, lambda, x, info ? info : &dummy, err);
  }
  fm_linkfe_info dummy = {0};
  if (!info)
    info = &dummy;
  double *want_est = info->est, *want_resid = info->resid;
  memset(info, 0, sizeof *info);
  info->est = want_est;
  info->resid = want_resid;
  info->next = INFINITY;
  const size_t n = (size_t)fe->n;
  const int nr = fm_link_hub_mode(&fe->link), k = p - nr;
  const int q = vectors(fe->n, nr, k, fe->nel > 2 * START_ELEMENTS);
  fm_status st = FM_OK;
  fm_linkflex *f = NULL;
  fm_linkfe *listed = NULL;
  double *xr = NULL, *lr = NULL, *est = NULL, *vest = NULL, *mr = NULL, *res = NULL;
  double *work = NULL;
  if (k < 1 || q < k) { /* too few DOFs to refine: the start is the answer */
    const fm_linkfe *sm = fe;
    if (!fe->has_lists && !(sm = listed = fm_linkfe_coarse(fe, fe->nel, 1, err)))
      return err->status;
    xr = malloc(n * (size_t)p * sizeof *xr);
    if (!xr) {
      st = fm_fail(err, FM_ESYS, "out of memory for %d modes", p);
      goto done;
    }
    if ((st = start_modes(sm, p, lambda, xr, &info->start, err)))
      goto done;
    info->converged = 1;
    info->start_elements = fe->nel;
    for (int j = 0; info->est && j < p; j++)
      info->est[j] = fm_roundoff_floor(fe->n);
    if (!(f = fm_linkflex_new(fe, err))) {
      st = err->status;
      goto done;
    }
    if (info->resid && (st = residuals(fe, f, lambda, xr, p, fm_link_hub_mode(&fe->link), NULL, info->resid, err)))
      goto done;
    if (x)
      memcpy(x, xr, n * (size_t)p * sizeof *x);
    goto done;
  }
  xr = fm_alloc(n * (size_t)q * sizeof *xr);
  lr = malloc((size_t)q * sizeof *lr);
  est = malloc((size_t)q * sizeof *est);
  vest = malloc((size_t)q * sizeof *vest);
  res = malloc((size_t)q * sizeof *res);
  const size_t cap = level_work(fe->n, fe->nel, fe->link.nseg, nr, k, q);
  work = fm_alloc(cap * sizeof *work);
  if (!xr || !lr || !est || !vest || !res || !work) {
    st = fm_fail(err, FM_ESYS, "out of memory for %d modes of %d DOFs", q, fe->n);
    goto done;
  }
  st = level(fe, k, q, fm_solve_opts_default(k).tol, xr, lr, vest, res, est, info, &f, work, cap,
             err);
  free(work);
  work = NULL;
  if (st)
    goto done;
  const double *r = fm_linkflex_rigid(f);
  if (r) {
    if (!(mr = malloc(n * sizeof *mr))) {
      st = fm_fail(err, FM_ESYS, "out of memory");
      goto done;
    }
    link_op o = link_op_make(f, mr);
    /* the hub mode: rigid when free, else kt / J to first order in kt
     * (the rest of K adds nothing on r: the cables and the compression
     * cancel on a rigid rotation) */
    lambda[0] = fe->link.kt > 0.0 ? fe->link.kt / o.rmr : 0.0;
    if (x)
      for (size_t i = 0; i < n; i++)
        x[i] = r[i] / sqrt(o.rmr);
    if (info->est)
      info->est[0] = 0.0;
    if (info->resid) /* K r = 0: its energy against the top mode's */
      info->resid[0] =
          fabs(fm_linkfe_energy(fe, r)) / (lr[k - 1] * o.rmr * (double)n * DBL_EPSILON);
  }
  for (int j = 0; j < k; j++) {
    lambda[nr + j] = lr[j];
    if (info->est)
      info->est[nr + j] = est[j];
    if (x)
      memcpy(x + (size_t)(nr + j) * n, xr + (size_t)j * n, n * sizeof *x);
  }
  /* the elastic modes' residuals: those of the refinement's last test,
   * ||K^{-1} M x - x / l||_M / ||x||_M (no more solves) */
  for (int j = 0; info->resid && j < k; j++)
    info->resid[nr + j] = res[j] * fabs(lr[j]) / resid_unit(fe->n, lr[0], lr[j], vest[j]);
  info->next = q > k ? lr[k] : INFINITY;
done:
  fm_linkflex_free(f);
  fm_linkfe_free(listed);
  free(xr);
  free(lr);
  free(vest);
  free(est);
  free(mr);
  free(res);
  free(work);
  return st;
}

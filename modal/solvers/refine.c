/*
 * refine.c -- subspace iteration on A = K^{-1} M with the statics solve and
 * Rayleigh-Ritz, the step that gives every path its accuracy on fine meshes.
 *
 * Each sweep first tests the current pairs: with y = M x and z = A x
 * (fm_flex_solve, no factorization), rho = y.z / y.x and r = z - rho x,
 * |1/lambda_exact - rho| <= min(||r||_M, ||r||_M^2 / gap) (Krylov-Weinstein,
 * Kato-Temple), gap the distance to the nearest other Ritz value of A.  That
 * bound, relative, is the error estimate.  If it is not yet below the
 * tolerance, Rayleigh-Ritz on span(Z) with Kr = Z^T M X (= Z^T K Z) and
 * Mr = Z^T M Z (LAPACK dsygv) gives the next X = Z C.  Because A is applied
 * without K's conditioning, the bound is honest on meshes where a
 * factorization of K is not.
 *
 * The eigenvalue returned is 1/rho, not the Rayleigh-Ritz value: the small
 * dense solve perturbs lambda_1 by about eps * lambda_p / lambda_1 (the spread
 * of the subspace), while rho is a ratio of two dot products.  Measured on the
 * Table 1 link at 10^6 elements: Ritz value 4e-12 off the determinant, 1/rho
 * 8e-16 (and the stiffness-form quotient ||Gx||^2 / x^T M x 2e-8).
 *
 * Memory: X and Z (n x p each) and four n-vectors; the Gram matrices are
 * accumulated over row blocks of M Z, never stored whole.
 */
#include "fm_modal.h"

#include <cblas.h>
#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define ROWBLOCK 512

static void system_mass_rows(const void *ctx, const double *x, int ldx, int p, int r0, int r1,
                             double *y, int ldy) {
  fm_matrix_rows(ctx, FM_MASS, x, ldx, p, r0, r1, y, ldy);
}
static void system_solve(const void *ctx, double *x, double *work) {
  fm_flex_solve(ctx, x, work);
}

fm_op fm_system_op(const fm_system *s) {
  return (fm_op){s->n, s, system_mass_rows, system_solve, (size_t)s->n};
}

void fm_op_mass(const fm_op *op, const double *x, double *y) {
  op->mass_rows(op->ctx, x, op->n, 1, 0, op->n, y, op->n);
}

/* Kr = Z^T M X and Mr = Z^T M Z, over row blocks of W = M Z. */
static void grams(const fm_op *op, const double *x, const double *z, int p, double *kr,
                  double *mr, double *w) {
  const int n = op->n;
  memset(kr, 0, (size_t)p * (size_t)p * sizeof *kr);
  memset(mr, 0, (size_t)p * (size_t)p * sizeof *mr);
  for (int i0 = 0; i0 < n; i0 += ROWBLOCK) {
    int i1 = i0 + ROWBLOCK < n ? i0 + ROWBLOCK : n, b = i1 - i0;
    op->mass_rows(op->ctx, z, n, p, i0, i1, w, ROWBLOCK);
    cblas_dgemm(CblasColMajor, CblasTrans, CblasNoTrans, p, p, b, 1.0, w, ROWBLOCK, x + i0, n,
                1.0, kr, p);
    cblas_dgemm(CblasColMajor, CblasTrans, CblasNoTrans, p, p, b, 1.0, w, ROWBLOCK, z + i0, n,
                1.0, mr, p);
  }
  for (int j = 0; j < p; j++)
    for (int i = 0; i < j; i++) {
      kr[i + j * p] = kr[j + i * p] = 0.5 * (kr[i + j * p] + kr[j + i * p]);
      mr[i + j * p] = mr[j + i * p] = 0.5 * (mr[i + j * p] + mr[j + i * p]);
    }
}

/* z = A x for column j; for j < k also the quotient and its bound. */
static void test_column(const fm_op *op, const double *xj, double *zj, const double *lam,
                        int p, int j, double *tmp, double *nu, double *est, double *ang,
                        double *res) {
  const size_t n = (size_t)op->n;
  double *y = tmp, *r = tmp + n, *mr = tmp + 2 * n, *work = tmp + 3 * n;
  fm_op_mass(op, xj, y);
  memcpy(zj, y, n * sizeof *zj);
  op->solve(op->ctx, zj, work);
  if (!nu)
    return;
  double rho, xmx, rn = fm_op_residual(op, xj, y, zj, r, mr, &rho, &xmx), gap = INFINITY;
  for (int i = 0; i < p; i++)
    if (i != j && lam[i] > 0.0)
      gap = fmin(gap, fabs(rho - 1.0 / lam[i]));
  double b = fm_kato_temple(rn, gap);
  nu[j] = rho;
  est[j] = b / rho;
  ang[j] = fmin(1.0, rn / gap); /* sin of the angle to the eigenvector (Davis-Kahan) */
  res[j] = rn;
}

/* sum x_i y_i as if in twice the working precision (Ogita, Rump & Oishi,
 * "Accurate sum and dot product", SIAM J. Sci. Comput. 26, 2005, Dot2:
 * TwoProduct by fma, TwoSum, the errors summed apart), in four independent
 * lanes whose partial sums are combined by the same TwoSum.  The quotient rho
 * is the returned eigenvalue, so its accuracy must not depend on which BLAS
 * the process runs on: the netlib reference ddot sums in order, and its error
 * on 8x10^4 DOFs (1.9e-14 in a frequency) was four times the floor below,
 * which OpenBLAS's blocked ddot stays under.  On x86-64 a second clone uses
 * the FMA instruction where the CPU has it (fma() is otherwise a libm call,
 * 8x slower); measured on 2x10^6 entries: 2.5 ms against 2.0 ms for a plain
 * dot product. */
#if defined(__x86_64__) && defined(__GNUC__)
#define FMA_CLONES __attribute__((target_clones("fma", "default")))
#else
#define FMA_CLONES
#endif
FMA_CLONES static double dot2(size_t n, const double *x, const double *y) {
  double p[4] = {0, 0, 0, 0}, c[4] = {0, 0, 0, 0};
  size_t i = 0;
  for (; i + 4 <= n; i += 4)
    for (size_t l = 0; l < 4; l++) {
      double h = x[i + l] * y[i + l], e = fma(x[i + l], y[i + l], -h);
      double q = p[l] + h, t = q - p[l];
      c[l] += ((p[l] - (q - t)) + (h - t)) + e;
      p[l] = q;
    }
  for (; i < n; i++) {
    double h = x[i] * y[i], e = fma(x[i], y[i], -h);
    double q = p[0] + h, t = q - p[0];
    c[0] += ((p[0] - (q - t)) + (h - t)) + e;
    p[0] = q;
  }
  double s = 0.0, cs = 0.0;
  for (int l = 0; l < 4; l++) {
    double q = s + p[l], t = q - s;
    cs += ((s - (q - t)) + (p[l] - t)) + c[l];
    s = q;
  }
  return s + cs;
}

double fm_op_residual(const fm_op *op, const double *x, const double *y, const double *z,
                      double *r, double *mr, double *rho, double *xmx) {
  const size_t n = (size_t)op->n;
  *xmx = dot2(n, y, x);
  *rho = dot2(n, y, z) / *xmx;
  for (size_t i = 0; i < n; i++)
    r[i] = z[i] - *rho * x[i];
  fm_op_mass(op, r, mr);
  return sqrt(fabs(cblas_ddot((int)n, r, 1, mr, 1)) / *xmx);
}

double fm_vector_tol(double lambda1, double lambdaj) {
  return fmin(1e-8, fmax(FM_VECTOR_TOL, 64.0 * DBL_EPSILON * lambdaj / lambda1));
}

double fm_roundoff_floor(int n) { return DBL_EPSILON * (32.0 + sqrt((double)n) / 32.0); }

fm_status fm_refine(const fm_op *op, double *x, double *lam, int p, int k,
                    const fm_solve_opts *opts, double *est, double *vec_est, double *zwork,
                    int *iters, int *converged, fm_error *err) {
  return fm_refine_res(op, x, lam, p, k, opts, est, vec_est, NULL, zwork, NULL, iters, converged,
                       err);
}

size_t fm_refine_twork(const fm_op *op) { return 3 * (size_t)op->n + op->work_n; }

fm_status fm_refine_res(const fm_op *op, double *x, double *lam, int p, int k,
                        const fm_solve_opts *opts, double *est, double *vec_est, double *res,
                        double *zwork, double *twork, int *iters, int *converged, fm_error *err) {
  const size_t n = (size_t)op->n, np = n * (size_t)p;
  fm_status st = FM_OK;
  double *zown = zwork ? NULL : fm_alloc(np * sizeof *zown), *z = zwork ? zwork : zown;
  double *town = twork ? NULL : fm_alloc(fm_refine_twork(op) * sizeof *town);
  double *tmp = twork ? twork : town;
  double *kr = malloc((size_t)p * (size_t)p * sizeof *kr);
  double *mr = malloc((size_t)p * (size_t)p * sizeof *mr);
  double *w = malloc((size_t)ROWBLOCK * (size_t)p * sizeof *w);
  double *nu = malloc((size_t)p * sizeof *nu), *ang = malloc((size_t)p * sizeof *ang);
  double *nu_scale = malloc((size_t)p * sizeof *nu_scale), *rn = malloc((size_t)p * sizeof *rn);
  if (!z || !tmp || !kr || !mr || !w || !nu || !ang || !nu_scale || !rn) {
    st = fm_fail(err, FM_ESYS, "out of memory refining %d modes of %zu DOFs", p, n);
    goto done;
  }
  /* Round-off floor of the flexibility quotient: its dot products and the
   * compensated statics solve.  Calibrated against the determinant (largest
   * error seen from N = 10^2 to 10^6: 49 eps, at 10^6); the bound is not meaningful
   * below it, so no estimate claims less. */
  const double floor_ = fm_roundoff_floor(op->n);
  *converged = 0;
  *iters = 0;
  double best = INFINITY;
  int stall = 0;
  for (int it = 0;; it++) {
    double worst = 0.0, worst_ang = 0.0;
    for (int j = 0; j < k; j++) {
      test_column(op, x + (size_t)j * n, z + (size_t)j * n, lam, p, j, tmp, nu, est, ang, rn);
      worst = fmax(worst, est[j]);
      /* the angle bound's floor grows like eps lambda_j / lambda_1 (~ (bL)^4:
       * the statics solve's cancellation for oscillating loads) */
      double vtol = fm_vector_tol(1.0 / nu[0], 1.0 / nu[j]);
      worst_ang = fmax(worst_ang, ang[j] / vtol);
    }
    *iters = it;
    /* Converged: every eigenvalue bound at the tolerance (or the round-off
     * floor).  Keep sweeping while the vectors still improve: their angle
     * bound (scaled by its tolerance, worst_ang) must reach 1 or stop halving. */
    *converged = worst <= fmax(opts->tol, floor_);
    if (*converged && worst_ang <= 1.0)
      break;
    stall = worst_ang < 0.5 * best ? 0 : stall + 1;
    best = fmin(best, worst_ang);
    if (stall >= 2) /* the vectors are at their round-off floor */
      break;
    if (it >= opts->maxit) { /* stopped by the cap with the vectors still improving */
      *converged = 0;
      break;
    }
    for (int j = k; j < p; j++) /* the guard columns, for Rayleigh-Ritz */
      test_column(op, x + (size_t)j * n, z + (size_t)j * n, lam, p, j, tmp, NULL, NULL, NULL,
                  NULL);
    grams(op, x, z, p, kr, mr, w);
    /* Scale the columns of Z to unit M-norm: ||z_j||_M ~ 1/lambda_j spans the
     * subspace's spectrum, and an unscaled Mr (spread squared) would spoil
     * dsygv's Cholesky step for any but a narrow block. */
    for (int j = 0; j < p; j++)
      nu_scale[j] = mr[j + j * p] > 0.0 ? 1.0 / sqrt(mr[j + j * p]) : 1.0;
    for (int j = 0; j < p; j++)
      for (int i = 0; i < p; i++) {
        kr[i + j * p] *= nu_scale[i] * nu_scale[j];
        mr[i + j * p] *= nu_scale[i] * nu_scale[j];
      }
    lapack_int info = LAPACKE_dsygv(LAPACK_COL_MAJOR, 1, 'V', 'U', p, kr, p, mr, p, lam);
    if (info != 0) {
      st = fm_fail(err, FM_ENUM,
                   "Rayleigh-Ritz step failed (dsygv info %d): the subspace lost rank "
                   "or the mass matrix is not positive definite",
                   (int)info);
      goto done;
    }
    for (int j = 0; j < p; j++) /* C <- D C */
      for (int i = 0; i < p; i++)
        kr[i + j * p] *= nu_scale[i];
    cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, (int)n, p, p, 1.0, z, (int)n, kr, p,
                0.0, x, (int)n); /* X = Z C */
  }
  for (int j = 0; j < k; j++) {
    lam[j] = 1.0 / nu[j];
    est[j] = fmax(est[j], floor_);
    if (vec_est)
      vec_est[j] = ang[j];
    if (res)
      res[j] = rn[j];
  }
done:
  free(zown);
  free(town);
  free(kr);
  free(mr);
  free(w);
  free(nu);
  free(ang);
  free(nu_scale);
  free(rn);
  return st;
}

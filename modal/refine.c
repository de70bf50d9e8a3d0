/*
 * refine.c -- subspace iteration on A = K^{-1} M with the statics solve and
 * Rayleigh-Ritz, the step that gives every path its accuracy on fine meshes.
 *
 * Each sweep: Y = M X, Z = K^{-1} Y by fm_flex_solve (no factorization),
 * then Rayleigh-Ritz on span(Z) with Kr = Z^T Y (= Z^T K Z) and Mr = Z^T M Z,
 * solved by LAPACK dsygv; X = Z C.  Before each Rayleigh-Ritz the current
 * pairs are tested: with x M-normalised, rho = x^T M A x and r = A x - rho x,
 * |1/lambda_exact - rho| <= min(||r||_M, ||r||_M^2 / gap) (Krylov-Weinstein,
 * Kato-Temple), gap the distance to the nearest other Ritz value of A.  That
 * bound, relative, is err_est.  Because A is applied without K's conditioning,
 * the bound is honest on meshes where a factorization of K is not.
 *
 * The eigenvalue returned is 1/rho, not the Rayleigh-Ritz value: the small
 * dense solve perturbs lambda_1 by about eps * lambda_p / lambda_1 (the spread
 * of the subspace), while rho is a ratio of two dot products.  Measured on the
 * Table 1 link at 10^6 elements: Ritz value 4e-12 off the determinant, 1/rho
 * 8e-16 (and the stiffness-form quotient ||Gx||^2 / x^T M x 2e-8).
 */
#include "fm_modal.h"

#include <cblas.h>
#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* z_j = K^{-1} M x_j, y_j = M x_j for the p columns. */
static void apply(const fm_system *s, const double *x, double *y, double *z, int p,
                  double *work) {
  const size_t n = (size_t)s->n;
  for (int j = 0; j < p; j++) {
    fm_band_mv(s->m, x + (size_t)j * n, y + (size_t)j * n);
    memcpy(z + (size_t)j * n, y + (size_t)j * n, n * sizeof *z);
    fm_flex_solve(s, z + (size_t)j * n, work);
  }
}

/* For each of the first k columns: the flexibility Rayleigh quotient
 * rho = x^T M A x / x^T M x (~ 1/lambda; a ratio of two well-conditioned dot
 * products, free of the eigenvalue spread that limits the small dense
 * Rayleigh-Ritz solve) into nu, and the relative error bound of the file
 * comment into est. */
static void bounds(const fm_system *s, const double *x, const double *y, const double *z,
                   const double *lam, int p, int k, double *r, double *mr, double *nu,
                   double *est) {
  const size_t n = (size_t)s->n;
  for (int j = 0; j < k; j++) {
    const double *xj = x + (size_t)j * n, *zj = z + (size_t)j * n, *yj = y + (size_t)j * n;
    double xmx = cblas_ddot((int)n, yj, 1, xj, 1);
    double rho = cblas_ddot((int)n, yj, 1, zj, 1) / xmx;
    for (size_t i = 0; i < n; i++)
      r[i] = zj[i] - rho * xj[i];
    fm_band_mv(s->m, r, mr);
    double rn = sqrt(fabs(cblas_ddot((int)n, r, 1, mr, 1)) / xmx), gap = INFINITY;
    for (int i = 0; i < p; i++)
      if (i != j)
        gap = fmin(gap, fabs(rho - 1.0 / lam[i]));
    double b = gap > rn ? fmin(rn, rn * rn / gap) : rn;
    nu[j] = rho;
    est[j] = b / rho;
  }
}

fm_status fm_refine(const fm_system *s, double *x, int p, const fm_solve_opts *opts,
                    fm_modes *md, fm_error *err) {
  const int k = md->nmodes;
  const size_t n = (size_t)s->n, np = n * (size_t)p;
  fm_status st = FM_OK;
  double *y = malloc(np * sizeof *y), *z = malloc(np * sizeof *z);
  double *kr = malloc((size_t)p * (size_t)p * sizeof *kr);
  double *mr = malloc((size_t)p * (size_t)p * sizeof *mr);
  double *lam = malloc((size_t)p * sizeof *lam), *est = malloc((size_t)p * sizeof *est);
  double *nu = malloc((size_t)p * sizeof *nu);
  double *work = malloc(2 * n * sizeof *work);
  if (!y || !z || !kr || !mr || !lam || !est || !nu || !work) {
    st = fm_fail(err, FM_ESYS, "out of memory refining %d modes of %zu DOFs", p, n);
    goto done;
  }
  md->converged = 0;
  int have = 0;    /* x holds Rayleigh-Ritz pairs with eigenvalues lam */
  int have_nu = 0; /* nu and est describe the current x */
  double best = INFINITY;
  int stall = 0;
  for (int it = 0; it <= opts->maxit; it++) {
    apply(s, x, y, z, p, work);
    if (have) {
      bounds(s, x, y, z, lam, p, k, work, work + n, nu, est);
      double worst = 0.0;
      for (int j = 0; j < k; j++)
        worst = fmax(worst, est[j]);
      md->iterations = it;
      have_nu = 1;
      if (worst <= opts->tol) {
        md->converged = 1;
        break;
      }
      /* Round-off floor: stop when the bound no longer improves. */
      stall = worst < 0.5 * best ? 0 : stall + 1;
      best = fmin(best, worst);
      if (stall >= 2 || it == opts->maxit)
        break;
    }
    /* Rayleigh-Ritz on span(Z): Kr = Z^T Y, Mr = Z^T M Z. */
    cblas_dgemm(CblasColMajor, CblasTrans, CblasNoTrans, p, p, (int)n, 1.0, z, (int)n, y,
                (int)n, 0.0, kr, p);
    for (int j = 0; j < p; j++)
      fm_band_mv(s->m, z + (size_t)j * n, y + (size_t)j * n); /* y now holds M Z */
    cblas_dgemm(CblasColMajor, CblasTrans, CblasNoTrans, p, p, (int)n, 1.0, z, (int)n, y,
                (int)n, 0.0, mr, p);
    for (int j = 0; j < p; j++)
      for (int i = 0; i < j; i++)
        kr[i + j * p] = kr[j + i * p] = 0.5 * (kr[i + j * p] + kr[j + i * p]);
    lapack_int info = LAPACKE_dsygv(LAPACK_COL_MAJOR, 1, 'V', 'U', p, kr, p, mr, p, lam);
    if (info != 0) {
      st = fm_fail(err, FM_ENUM,
                   "Rayleigh-Ritz step failed (dsygv info %d): the subspace lost rank "
                   "or the mass matrix is not positive definite",
                   (int)info);
      goto done;
    }
    /* X = Z C: C (p x p) is in kr. */
    cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, (int)n, p, p, 1.0, z, (int)n, kr,
                p, 0.0, x, (int)n);
    have = 1;
    have_nu = 0;
  }
  if (!have) {
    st = fm_fail(err, FM_ENUM, "no refinement iteration was run (maxit %d)", opts->maxit);
    goto done;
  }
  if (!have_nu) { /* the loop ended on a Rayleigh-Ritz step: test its pairs */
    apply(s, x, y, z, p, work);
    bounds(s, x, y, z, lam, p, k, work, work + n, nu, est);
    have_nu = 1;
  }
  /* Round-off floor of the flexibility quotient: its dot products and the
   * compensated statics solve.  Calibrated in bench/ against the determinant
   * (largest error seen from N = 10^2 to 10^6: 26 eps); below it the bound
   * above is not meaningful, so err_est never claims less. */
  double floor_ = DBL_EPSILON * (16.0 + sqrt((double)n) / 64.0);
  if (!md->converged) {
    int ok = 1;
    for (int j = 0; j < k; j++)
      ok &= est[j] <= fmax(opts->tol, floor_);
    md->converged = ok;
  }
  for (int j = 0; j < k; j++)
    est[j] = fmax(est[j], floor_);
  for (int j = 0; j < k; j++) {
    memcpy(md->x + (size_t)j * n, x + (size_t)j * n, n * sizeof *x);
    md->lambda[j] = have_nu ? 1.0 / nu[j] : lam[j];
    md->err_est[j] = est[j];
  }
done:
  free(y);
  free(z);
  free(kr);
  free(mr);
  free(lam);
  free(est);
  free(nu);
  free(work);
  return st;
}

/*
 * slice.c -- many modes by spectrum slicing.  The lowest modes come from the
 * cascade (modes.c), where precision is hardest; the spectrum above is cut
 * into windows of about FM_SLICE modes.  For each window [lo, hi):
 *   - the Sturm count at hi (double-double, fm_sturm_count) says exactly how
 *     many eigenvalues it holds;
 *   - K - sigma M is factored at the window's centre (CHOLMOD, fm_shift.h)
 *     and ARPACK returns the eigenpairs nearest sigma;
 *   - those inside the window must be exactly as many as the count says
 *     (else ARPACK is asked for more), so no mode is missed between windows.
 * Window edges are placed by extrapolating omega^(1/2) (~ bL), which grows
 * almost linearly with the mode number, and corrected by the counts.
 * Each returned eigenvalue is the stiffness-form Rayleigh quotient, with an
 * estimate combining the Krylov-Weinstein/Kato-Temple bound of refine.c on the
 * shifted operator and the gap between that quotient and the shifted
 * flexibility quotient sigma + 1/rho (which carries the factorization's
 * backward error).
 */
#include "fm_modal.h"
#include "fm_shift.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Quotient, bound and angle of each of the m pairs (x, lam) of one window,
 * with the shifted operator. */
static fm_status window_bounds(const fm_slicer *sl, fm_shift *f, double *x, int m, double *lam,
                               double *est, double *ang, fm_error *err) {
  const fm_op *op = sl->op;
  const size_t n = (size_t)op->n;
  const double sigma = fm_shift_sigma(f);
  double *y = fm_alloc(4 * n * sizeof *y), *z = y + n, *r = y + 2 * n, *mr = y + 3 * n;
  double *nu = malloc((size_t)m * sizeof *nu);
  if (!y || !nu) {
    free(y);
    free(nu);
    return fm_fail(err, FM_ESYS, "out of memory");
  }
  for (int j = 0; j < m; j++)
    nu[j] = 1.0 / (lam[j] - sigma);
  for (int j = 0; j < m; j++) {
    double *xj = x + (size_t)j * n;
    fm_op_mass(op, xj, y);
    memcpy(z, y, n * sizeof *z);
    if (fm_shift_solve(f, z) != 0) {
      free(y);
      free(nu);
      return fm_fail(err, FM_ENUM, "solve with K - sigma M failed (sigma = %g)", sigma);
    }
    double rho, xmx, rn = fm_op_residual(op, xj, y, z, r, mr, &rho, &xmx), gap = INFINITY;
    for (int i = 0; i < m; i++)
      if (i != j)
        gap = fmin(gap, fabs(rho - nu[i]));
    double b = fm_kato_temple(rn, gap);
    /* Two independent values: the shifted quotient carries the factorization's
     * backward error (up to eps lambda_max absolute), the stiffness-form
     * quotient x^T K x / x^T M x (from element sums) does not and is
     * quadratic in the vector's error; report the latter, and their gap as
     * part of the estimate. */
    double l_shift = sigma + 1.0 / rho, l_energy = sl->energy(sl->ctx, xj) / xmx;
    lam[j] = l_energy;
    est[j] = fmax(b / (rho * rho), fabs(l_energy - l_shift)) / fabs(l_energy);
    est[j] = fmax(est[j], fm_roundoff_floor(op->n));
    ang[j] = fmin(1.0, rn / gap);
  }
  free(y);
  free(nu);
  return FM_OK;
}

fm_status fm_slice_run(const fm_slicer *sl, const fm_solve_opts *opts, int k, int b, double lo,
                       double *x, double *lambda, double *err_est, double *vec_est, double *next,
                       int *windows, fm_error *err) {
  const int ndof = sl->op->n;
  const size_t n = (size_t)ndof;
  fm_status st = FM_OK;
  while (b < k) {
    /* Predict the window's top from the spacing of sqrt(omega) ~ bL. */
    int back = b >= 11 ? 10 : b - 1;
    double w1 = pow(lambda[b - 1], 0.25), w0 = pow(lambda[b - 1 - back], 0.25);
    double dw = back > 0 ? (w1 - w0) / back : w1;
    int want = k - b < FM_SLICE ? k - b : FM_SLICE;
    double hi = pow(w1 + (want + 0.5) * dw, 4.0);
    long c = sl->count(sl->ctx, hi);
    for (int t = 0; t < 20 && (c < 0 || c - b < want || c - b > 2 * FM_SLICE); t++) {
      if (c >= 0 && c - b > 2 * FM_SLICE)
        hi = pow(w1 + 0.5 * (pow(hi, 0.25) - w1), 4.0);
      else
        hi = pow(pow(hi, 0.25) + ((double)(want - (c - b)) + 1.0) * dw, 4.0);
      c = sl->count(sl->ctx, hi);
    }
    int m = (int)(c - b);
    if (c < 0 || m < 1 || m > 4 * FM_SLICE)
      return fm_fail(err, FM_ENUM, "spectrum slicing: cannot place a window above mode %d", b);
    double sigma = 0.5 * (lo + hi);
    fm_shift *f = sl->shift(sl->ctx, sigma, err);
    if (!f)
      return err->status;
    int nev = m + 10, got = 0;
    double *xs = NULL, *ls = NULL;
    for (int t = 0; t < 4 && got != m; t++) {
      if (nev > ndof - 2)
        nev = ndof - 2;
      free(xs);
      free(ls);
      xs = fm_alloc(n * (size_t)nev * sizeof *xs);
      ls = malloc((size_t)nev * sizeof *ls);
      if (!xs || !ls) {
        st = fm_fail(err, FM_ESYS, "out of memory for a window of %d modes", nev);
        break;
      }
      st = fm_lanczos_op(sl->op, f, nev, opts->lanczos_maxit, 1e-12, xs, ls, err);
      if (st)
        break;
      /* keep the pairs inside (lo, hi), packed at the front */
      got = 0;
      for (int j = 0; j < nev; j++)
        if (ls[j] > lo && ls[j] < hi) {
          if (got != j) {
            memcpy(xs + (size_t)got * n, xs + (size_t)j * n, n * sizeof *xs);
            ls[got] = ls[j];
          }
          got++;
        }
      nev += m / 2 + 10;
    }
    if (!st && got != m)
      st = fm_fail(err, FM_ENUM,
                   "spectrum slicing: %d eigenvalues in (%.6g, %.6g) by the Sturm count, "
                   "Lanczos found %d",
                   m, lo, hi, got);
    double *ang = st ? NULL : malloc((size_t)m * sizeof *ang);
    double *est = st ? NULL : malloc((size_t)m * sizeof *est);
    if (!st && (!ang || !est))
      st = fm_fail(err, FM_ESYS, "out of memory");
    if (!st)
      st = window_bounds(sl, f, xs, m, ls, est, ang, err);
    if (!st) {
      int take = m < k - b ? m : k - b;
      for (int j = 0; j < take; j++) {
        if (x)
          memcpy(x + (size_t)(b + j) * n, xs + (size_t)j * n, n * sizeof *xs);
        lambda[b + j] = ls[j];
        err_est[b + j] = est[j];
        if (vec_est)
          vec_est[b + j] = ang[j];
      }
      if (b + m > k && next) /* an eigenvalue beyond the last wanted: the Sturm check's bound */
        *next = ls[k - b];
      b += take;
      lo = hi;
      if (windows)
        (*windows)++;
    }
    free(ang);
    free(est);
    free(xs);
    free(ls);
    fm_shift_free(f);
    if (st)
      return st;
  }
  return FM_OK;
}

/* The slicer of an fm_system: its energies, its double-double Sturm count
 * and its banded CHOLMOD shift. */
static double system_energy(const void *ctx, const double *x) { return fm_energy(ctx, x, x); }
static long system_count(const void *ctx, double sigma) { return fm_sturm_count(ctx, sigma); }
static fm_shift *system_shift(const void *ctx, double sigma, fm_error *err) {
  return fm_shift_new(ctx, sigma, err);
}

fm_status fm_slice_extend(const fm_system *s, const fm_solve_opts *opts, fm_modes *md, int b,
                          double lo, fm_error *err) {
  fm_op op = fm_system_op(s);
  fm_slicer sl = {&op, s, system_energy, system_count, system_shift};
  return fm_slice_run(&sl, opts, md->nmodes, b, lo, md->x, md->lambda, md->err_est, md->vec_est,
                      &md->sturm_next, &md->windows, err);
}

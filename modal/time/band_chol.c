/*
 * band_chol.c -- the Cholesky factorisation U^T U of a symmetric positive
 * definite band (fm_band, LAPACK's 'U' layout) and its solves, for the
 * time loop (integrate.c).
 *
 * Why not LAPACK: the Newton matrix of the FE link has kd = 3 and 200
 * unknowns; LAPACKE_dpbtrf/dpbtrs check every entry for NaN on each call,
 * and OpenBLAS's dtbsv, dsyr and dscal behind them allocate a buffer and
 * dispatch a kernel per column, which cost more than the 4 multiplications
 * each column needs (perf on the default run: 45 % of the time in dtbsv,
 * daxpy, ddot, blas_memory_alloc and the NaN checks).  These are the loops
 * of LAPACK's dpbtf2 and of dtbsv (U^T then U), in their order of
 * operations, on the same storage: the history is the one LAPACK gave, bit
 * for bit.  (Multiplying by the pivots' reciprocals instead of dividing was
 * 10 % faster, the division's latency pacing the sweeps, but moved the
 * default run's overshoot and peak tensions by 1e-10 relative: the cables'
 * slack/taut switches amplify round-off.)
 */
#include "transient_internal.h"

#include <math.h>

int fm_sim_band_factor(fm_band *b) {
  const int n = b->n, kd = b->kd, ld = kd + 1;
  double *ab = b->ab;
  for (int j = 0; j < n; j++) {
    double *cj = ab + (size_t)j * (size_t)ld;
    double ajj = cj[kd];
    if (!(ajj > 0.0))
      return j + 1;
    ajj = sqrt(ajj);
    cj[kd] = ajj;
    const int kn = kd < n - 1 - j ? kd : n - 1 - j;
    if (kn == 0)
      continue;
    /* row j right of the diagonal: U(j, j + c) at column j + c, row kd - c */
    const double rs = 1.0 / ajj;
    for (int c = 1; c <= kn; c++)
      ab[(size_t)(j + c) * (size_t)ld + (size_t)(kd - c)] *= rs;
    /* the trailing kn x kn block less x x^T, x = that row */
    for (int c = 1; c <= kn; c++) {
      double *col = ab + (size_t)(j + c) * (size_t)ld;
      const double xc = col[kd - c];
      for (int r = 1; r <= c; r++)
        col[kd - c + r] -= xc * ab[(size_t)(j + r) * (size_t)ld + (size_t)(kd - r)];
    }
  }
  return 0;
}

void fm_sim_band_solve(const fm_band *f, double *x, int nrhs) {
  const int n = f->n, kd = f->kd, ld = kd + 1;
  const double *ab = f->ab;
  for (int k = 0; k < nrhs; k++) {
    double *b = x + (size_t)k * (size_t)n;
    for (int i = 0; i < n; i++) { /* U^T y = b */
      const double *ci = ab + (size_t)i * (size_t)ld;
      const int len = i < kd ? i : kd;
      double s = 0.0;
      for (int r = 0; r < len; r++)
        s += ci[kd - len + r] * b[i - len + r];
      b[i] -= s;
      b[i] /= ci[kd];
    }
    for (int i = n - 1; i >= 0; i--) { /* U x = y */
      const double *ci = ab + (size_t)i * (size_t)ld;
      const int len = i < kd ? i : kd;
      b[i] /= ci[kd];
      const double bi = -b[i];
      for (int r = 0; r < len; r++)
        b[i - len + r] += bi * ci[kd - len + r];
    }
  }
}

/* checks.c -- the LAPACK-style scaled residual and M-orthonormality of each
 * returned mode, from the assembled K and M. */
#include "fm_modal.h"

#include <cblas.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>

fm_status fm_modes_check(const fm_system *s, fm_modes *md, fm_error *err) {
  const size_t n = (size_t)md->n;
  const int k = md->nmodes;
  double *kx = malloc(n * sizeof *kx), *mx = malloc(n * (size_t)k * sizeof *mx);
  if (!kx || !mx) {
    free(kx);
    free(mx);
    return fm_fail(err, FM_ESYS, "out of memory checking %d modes", k);
  }
  double knorm = fm_band_norm1(s->k), mnorm = fm_band_norm1(s->m);
  for (int j = 0; j < k; j++) {
    const double *x = md->x + (size_t)j * n;
    double l = md->lambda[j], rn = 0.0, xn = 0.0;
    fm_band_mv(s->k, x, kx);
    fm_band_mv(s->m, x, mx + (size_t)j * n);
    for (size_t i = 0; i < n; i++) {
      rn = fmax(rn, fabs(kx[i] - l * mx[(size_t)j * n + i]));
      xn = fmax(xn, fabs(x[i]));
    }
    md->resid[j] = rn / ((knorm + fabs(l) * mnorm) * xn * (double)n * DBL_EPSILON);
  }
  for (int i = 0; i < k; i++) {
    double worst = 0.0;
    for (int j = 0; j < k; j++) {
      double g = cblas_ddot((int)n, md->x + (size_t)i * n, 1, mx + (size_t)j * n, 1) - (i == j ? 1.0 : 0.0);
      worst = fmax(worst, fabs(g));
    }
    md->orth[i] = worst;
  }
  free(kx);
  free(mx);
  return FM_OK;
}

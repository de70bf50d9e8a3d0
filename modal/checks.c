/* checks.c -- the LAPACK-style scaled residual and M-orthonormality of each
 * returned mode, from K and M formed element by element. */
#include "fm_modal.h"

#include <cblas.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define ROWBLOCK 512

fm_status fm_modes_check(const fm_system *s, fm_modes *md, fm_error *err) {
  const size_t n = (size_t)md->n;
  const int k = md->nmodes;
  double *kx = fm_alloc(n * sizeof *kx), *mx = fm_alloc(n * sizeof *mx);
  double *g = calloc((size_t)k * (size_t)k, sizeof *g);
  double *w = malloc((size_t)ROWBLOCK * (size_t)k * sizeof *w);
  if (!kx || !mx || !g || !w) {
    free(kx);
    free(mx);
    free(g);
    free(w);
    return fm_fail(err, FM_ESYS, "out of memory checking %d modes", k);
  }
  double knorm = fm_matrix_norm1(s, FM_STIFFNESS), mnorm = fm_matrix_norm1(s, FM_MASS);
  for (int j = 0; j < k; j++) {
    const double *x = md->x + (size_t)j * n;
    double l = md->lambda[j], rn = 0.0, xn = 0.0;
    fm_matrix_mv(s, FM_STIFFNESS, x, kx);
    fm_matrix_mv(s, FM_MASS, x, mx);
    for (size_t i = 0; i < n; i++) {
      double ri = fabs(kx[i] - l * mx[i]), xi = fabs(x[i]);
      rn = ri > rn ? ri : rn;
      xn = xi > xn ? xi : xn;
    }
    md->resid[j] = rn / ((knorm + fabs(l) * mnorm) * xn * (double)n * DBL_EPSILON);
  }
  /* G = X^T M X over row blocks of M X */
  for (int i0 = 0; i0 < (int)n; i0 += ROWBLOCK) {
    int i1 = i0 + ROWBLOCK < (int)n ? i0 + ROWBLOCK : (int)n;
    fm_matrix_rows(s, FM_MASS, md->x, (int)n, k, i0, i1, w, ROWBLOCK);
    cblas_dgemm(CblasColMajor, CblasTrans, CblasNoTrans, k, k, i1 - i0, 1.0, md->x + i0,
                (int)n, w, ROWBLOCK, 1.0, g, k);
  }
  for (int i = 0; i < k; i++) {
    double worst = 0.0;
    for (int j = 0; j < k; j++)
      worst = fmax(worst, fabs(g[i + j * k] - (i == j ? 1.0 : 0.0)));
    md->orth[i] = worst;
  }
  free(kx);
  free(mx);
  free(g);
  free(w);
  return FM_OK;
}

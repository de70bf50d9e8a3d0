/* checks.c -- the LAPACK-style scaled residual and M-orthonormality of each
 * returned mode.
 *
 * The residual is that of the statics operator A = K^{-1} M the solver
 * works with (fm_flex_solve, no factorization), in the M inner product where
 * A is self-adjoint and ||A||_M = 1/lambda_1:
 *
 *   resid_j = ||A x - x / lambda_j||_M / (||A||_M ||x||_M n eps),
 *
 * LAPACK's test-suite scaling (xSYT21/xSGT01: ||A x - x mu|| / (||A|| ||x||
 * n eps)) of the eigenpair (1/lambda_j, x) of A.  The form in K and M,
 * ||K x - lambda M x|| / ((||K|| + |lambda| ||M||) ||x|| n eps), is not used:
 * K's norm grows as N^3 and its products carry K's conditioning (~N^4), so on
 * fine meshes or heavy payloads it measured the vector's harmless 1e-11 angle
 * error as 44 (Gamma_p = 10, 1000 elements) while the frequencies were right
 * to 1e-11; A's residual of the same pairs is 25 eps / (n eps) = 0.013.  A
 * wrong eigenvalue or a vector off its eigenvector still shows: lambda off
 * by 1e-9 on mode 1, or a vector 1e-8 off its direction, gives ~1e4. */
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
  /* z = A M x, r = z - x / lambda, and its M-image: four n-vectors, and the
   * statics solve's 2 nel (= n) doubles of work */
  double *z = fm_alloc(n * sizeof *z), *mx = fm_alloc(n * sizeof *mx);
  double *r = fm_alloc(n * sizeof *r), *mr = fm_alloc(n * sizeof *mr);
  double *work = fm_alloc(n * sizeof *work);
  double *g = calloc((size_t)k * (size_t)k, sizeof *g);
  double *w = malloc((size_t)ROWBLOCK * (size_t)k * sizeof *w);
  if (!z || !mx || !r || !mr || !work || !g || !w) {
    free(z);
    free(mx);
    free(r);
    free(mr);
    free(work);
    free(g);
    free(w);
    return fm_fail(err, FM_ESYS, "out of memory checking %d modes", k);
  }
  /* ||A||_M = 1/lambda_1: the returned modes are the lowest, mode 1 first */
  double anorm = k > 0 && md->lambda[0] > 0.0 ? 1.0 / md->lambda[0] : NAN;
  for (int j = 0; j < k; j++) {
    const double *x = md->x + (size_t)j * n;
    double l = md->lambda[j];
    fm_matrix_mv(s, FM_MASS, x, mx);
    memcpy(z, mx, n * sizeof *z);
    fm_flex_solve(s, z, work);
    double xmx = 0.0, rmr = 0.0;
    for (size_t i = 0; i < n; i++) {
      r[i] = z[i] - x[i] / l;
      xmx += x[i] * mx[i];
    }
    fm_matrix_mv(s, FM_MASS, r, mr);
    for (size_t i = 0; i < n; i++)
      rmr += r[i] * mr[i];
    double rn = sqrt(fabs(rmr)), xn = sqrt(fabs(xmx));
    /* NAN (a failed check) for a non-positive eigenvalue or a zero vector */
    md->resid[j] = l > 0.0 && xn > 0.0 ? rn / (anorm * xn * (double)n * DBL_EPSILON) : NAN;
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
  free(z);
  free(mx);
  free(r);
  free(mr);
  free(work);
  free(g);
  free(w);
  return FM_OK;
}

/* checks.c -- the scaled residual and M-orthonormality of each returned mode.
 *
 * The residual is that of the statics operator A = K^{-1} M the solver
 * works with (fm_flex_solve, no factorization), in the M inner product where
 * A is self-adjoint, relative to the mode's own eigenvalue 1/lambda_j of A:
 *
 *   resid_j = ||A x - x / lambda_j||_M / (||x||_M / lambda_j  max(n eps, vtol_j)),
 *
 * LAPACK's test-suite form (xSYT21/xSGT01: ||A x - x mu|| / (||A|| ||x||
 * n eps)) with |mu| in place of ||A|| = 1/lambda_1 (that one hides the
 * errors of every mode but the first behind lambda_j / lambda_1 when the
 * payload's inertia pulls mode 1 down, Gamma_p = 10: 590 for mode 2), and n eps raised to the
 * accuracy the refinement accepts for the vector, vtol_j = fm_vector_tol
 * (1e-11 for mode 1): the backward error ||A x - x/l||_M / (||A||_M ||x||_M)
 * is about the sine of the vector's angle error, and an iterative solver's
 * vectors are accurate to its tolerance, not to n eps (300 modes by slicing
 * at 2000 elements: mode 1 at 1.6e-10, its Rayleigh-Ritz floor).  The form in K and M,
 * ||K x - lambda M x|| / ((||K|| + |lambda| ||M||) ||x|| n eps), is not used:
 * K's norm grows as N^3 and its products carry K's conditioning (~N^4), so on
 * fine meshes or heavy payloads it measured the vector's harmless 1e-11 angle
 * error as 44 (Gamma_p = 10, 1000 elements) while the frequencies were right
 * to 1e-11; A's backward error of the same pairs is 25 eps.  A wrong
 * eigenvalue or a vector off its eigenvector still shows: lambda_1 off by
 * 1e-8, or a vector 1e-8 off its direction, gives ~1e3. */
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
  double knorm = fm_matrix_norm1(s, FM_STIFFNESS), mnorm = fm_matrix_norm1(s, FM_MASS);
  for (int j = 0; j < k; j++) {
    const double *x = md->x + (size_t)j * n;
    double l = md->lambda[j];
    fm_matrix_mv(s, FM_MASS, x, mx);
    if (md->windows > 0 && j >= md->sliced_from) {
      /* modes of a slicing window come from a shifted factorization and the
       * stiffness-form quotient, not from A: LAPACK's form in K and M */
      fm_matrix_mv(s, FM_STIFFNESS, x, z);
      double rn = 0.0, xn = 0.0;
      for (size_t i = 0; i < n; i++) {
        rn = fmax(rn, fabs(z[i] - l * mx[i]));
        xn = fmax(xn, fabs(x[i]));
      }
      md->resid[j] = rn / ((knorm + fabs(l) * mnorm) * xn * (double)n * DBL_EPSILON);
      continue;
    }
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
    /* the accuracy promised: the refinement's tolerance, or the bound it
     * reported where it stopped at its round-off floor above that (large
     * blocks: 300 modes by slicing at 2000 elements, 1e-10) */
    double unit = fmax((double)n * DBL_EPSILON, fm_vector_tol(md->lambda[0], l));
    if (md->vec_est && isfinite(md->vec_est[j]) && md->vec_est[j] < 1e-6)
      unit = fmax(unit, md->vec_est[j]);
    md->resid[j] = l > 0.0 && xn > 0.0 ? rn * l / (xn * unit) : NAN;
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

/* plant_zeros.c -- the reduced plant's transmission zeros (fm_plant.h): the
 * finite generalized eigenvalues of the Rosenbrock system matrix. */
#include "fm_plant.h"

#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>

/* Upper half-plane first by |s|; a real pair -sigma before +sigma. */
static int cmp_zero(const void *pa, const void *pb) {
  double complex a = *(const double complex *)pa, b = *(const double complex *)pb;
  double ma = cabs(a), mb = cabs(b);
  if (ma != mb)
    return (ma > mb) - (ma < mb);
  return (creal(a) > creal(b)) - (creal(a) < creal(b));
}

fm_status fm_plant_zeros(const fm_plant *p, int k, double complex **zeros, int *nzeros,
                         fm_error *err) {
  *zeros = NULL;
  *nzeros = 0;
  if (k < 0 || k >= p->ny)
    return fm_fail(err, FM_EINPUT, "plant zeros: output %d of %d", k, p->ny);
  const int nx = p->nx, n = nx + 1;
  const size_t nn = (size_t)n * (size_t)n;
  double *m = calloc(nn, sizeof *m), *e = calloc(nn, sizeof *e);
  double *ar = malloc((size_t)n * sizeof *ar), *ai = malloc((size_t)n * sizeof *ai),
         *be = malloc((size_t)n * sizeof *be);
  double complex *z = malloc((size_t)n * sizeof *z);
  fm_status st = FM_OK;
  if (!m || !e || !ar || !ai || !be || !z) {
    st = fm_fail(err, FM_ESYS, "plant zeros: out of memory (%d states)", nx);
    goto done;
  }
  /* column-major M = [A B; C D], E = [I 0; 0 0]: M v = s E v */
  for (int i = 0; i < nx; i++) {
    for (int j = 0; j < nx; j++)
      m[(size_t)i + (size_t)j * (size_t)n] = p->a[(size_t)i * (size_t)nx + (size_t)j];
    m[(size_t)i + (size_t)nx * (size_t)n] = p->b[i];
    m[(size_t)nx + (size_t)i * (size_t)n] = p->c[(size_t)k * (size_t)nx + (size_t)i];
    e[(size_t)i * (size_t)(n + 1)] = 1.0;
  }
  m[nn - 1] = p->d[k];
  lapack_int info =
      LAPACKE_dggev(LAPACK_COL_MAJOR, 'N', 'N', n, m, n, e, n, ar, ai, be, NULL, 1, NULL, 1);
  if (info != 0) {
    st = fm_fail(err, info < 0 ? FM_ESYS : FM_ENUM, "plant zeros: dggev failed (info %d)",
                 (int)info);
    goto done;
  }
  /* QZ: beta_j is a diagonal entry of Q^T E Z (Q, Z orthogonal), so
   * |beta_j| <= ||E||_2 = 1; an infinite eigenvalue's beta is round-off of
   * E's singular part, O(n eps).  Infinite: |beta| <= FM_PLANT_ZERO_BETA. */
  int nz = 0;
  for (int j = 0; j < n; j++) {
    if (!(fabs(be[j]) > FM_PLANT_ZERO_BETA))
      continue;
    double complex s = (ar[j] + I * ai[j]) / be[j];
    if (cimag(s) < 0.0)
      continue; /* the conjugate of one kept */
    z[nz++] = cimag(s) > 0.0 ? s : creal(s);
  }
  qsort(z, (size_t)nz, sizeof *z, cmp_zero);
  *zeros = z;
  *nzeros = nz;
  z = NULL;
done:
  free(m);
  free(e);
  free(ar);
  free(ai);
  free(be);
  free(z);
  return st;
}

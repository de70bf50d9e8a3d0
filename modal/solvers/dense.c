/* dense.c -- starting modes from LAPACK's banded generalized symmetric-definite
 * driver dsbgvx, asked for modes 1..p only (RANGE = 'I'). */
#include "fm_modal.h"

#include <lapacke.h>
#include <stdlib.h>
#include <string.h>

fm_status fm_dense_start(const fm_system *s, int p, double *x, double *lambda, fm_error *err) {
  const int n = s->n, kd = FM_KD, ld = kd + 1;
  size_t nb = (size_t)ld * (size_t)n;
  fm_status st = FM_OK;
  double *ab = malloc(nb * sizeof *ab), *bb = malloc(nb * sizeof *bb);
  double *q = malloc((size_t)n * (size_t)n * sizeof *q), *w = malloc((size_t)n * sizeof *w);
  lapack_int *ifail = malloc((size_t)n * sizeof *ifail), m = 0;
  if (!ab || !bb || !q || !w || !ifail) {
    st = fm_fail(err, FM_ESYS, "out of memory for the dense solver (%d DOFs)", n);
    goto done;
  }
  fm_matrix_band(s, FM_STIFFNESS, ab);
  fm_matrix_band(s, FM_MASS, bb);
  double abstol = 2.0 * LAPACKE_dlamch('S');
  lapack_int info = LAPACKE_dsbgvx(LAPACK_COL_MAJOR, 'V', 'I', 'U', n, kd, kd, ab, ld, bb, ld, q,
                                   n, 0.0, 0.0, 1, p, abstol, &m, w, x, n, ifail);
  if (info != 0 || m != p) {
    st = fm_fail(err, FM_ENUM,
                 "dense eigensolver dsbgvx failed (info %d, %d of %d modes): %s", (int)info,
                 (int)m, p,
                 info > n ? "the mass matrix is not positive definite" : "no convergence");
    goto done;
  }
  memcpy(lambda, w, (size_t)p * sizeof *w);
done:
  free(ab);
  free(bb);
  free(q);
  free(w);
  free(ifail);
  return st;
}

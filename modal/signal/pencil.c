/*
 * pencil.c -- matrix pencil poles of one or several channels at every model
 * order of a sweep (identify_internal.h; Hua & Sarkar 1990, IEEE Trans.
 * ASSP 38(5) 814-824, with the channels' Hankel matrices stacked as in the
 * multi-output pencil).
 *
 * Each channel gives a Hankel matrix of n - L rows [y_i .. y_{i+L}]; they are
 * stacked, so the right singular vectors, hence the poles, are common to all
 * channels while each keeps its own residues.  The stack (C (n - L) rows)
 * is never stored: blocks of BLOCK rows are folded into the triangular
 * factor R ((L + 1) x (L + 1)) with dtpqrt, as fit.c does; R has the same
 * right singular vectors and singular values as the stack, and dgesdd on R
 * costs O(L^3) however long the record.  For an order M, V' holds the first
 * M right singular vectors (the rank-M signal subspace); V1, V2 are V'
 * without its last, first row, and the poles are the eigenvalues (dgeev) of
 * the least-squares solution X of V1 X = V2 (dgels).
 */
#include "identify_internal.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define BLOCK 512

/* R of the stacked Hankel matrices, q = L + 1 columns, into R (ld q). */
static int hankel_r(const double *const *y, int C, long n, int q, double *R, double *blk,
                    double *tq, double *wq, int nb) {
  memset(R, 0, (size_t)q * (size_t)q * sizeof *R);
  const long rows = n - q + 1;
  for (int c = 0; c < C; c++)
    for (long i0 = 0; i0 < rows; i0 += BLOCK) {
      int m = (int)(rows - i0 < BLOCK ? rows - i0 : BLOCK);
      for (int j = 0; j < q; j++)
        memcpy(blk + (size_t)j * BLOCK, y[c] + i0 + j, (size_t)m * sizeof *blk);
      if (LAPACKE_dtpqrt_work(LAPACK_COL_MAJOR, m, q, 0, nb, R, q, blk, BLOCK, tq, nb, wq) != 0)
        return -1;
    }
  return 0;
}

/* The M poles of order M from VT (q x q, ld q: row j is the j-th right
 * singular vector) appended to out[*np..]; 0 on success. */
static int order_poles(const double *VT, int q, int M, double dt, double *V1, double *V2,
                       double *wr, double *wi, fm_pole *out, int *np) {
  const int L = q - 1;
  for (int j = 0; j < M; j++)
    for (int i = 0; i < L; i++) {
      V1[(size_t)j * (size_t)L + (size_t)i] = VT[(size_t)i * (size_t)q + (size_t)j];
      V2[(size_t)j * (size_t)L + (size_t)i] = VT[(size_t)(i + 1) * (size_t)q + (size_t)j];
    }
  if (LAPACKE_dgels(LAPACK_COL_MAJOR, 'N', L, M, M, V1, L, V2, L) != 0)
    return -1;
  /* X = V2[0..M-1, 0..M-1] (ld L) */
  for (int j = 0; j < M; j++)
    memmove(V1 + (size_t)j * (size_t)M, V2 + (size_t)j * (size_t)L, (size_t)M * sizeof *V1);
  if (LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'N', M, V1, M, wr, wi, NULL, 1, NULL, 1) != 0)
    return -1;
  for (int k = 0; k < M; k++) {
    if (wi[k] < 0.0 || (wi[k] == 0.0 && !(wr[k] > 0.0)))
      continue; /* the conjugate of one kept, or a pole at z <= 0 (the Nyquist line) */
    double re = log(hypot(wr[k], wi[k])) / dt, im = atan2(wi[k], wr[k]) / dt;
    fm_pole p = {M, im / (2.0 * FM_PI), -re, -re / hypot(re, im), wi[k] == 0.0, 0, 0, -1, 0};
    if (isfinite(p.freq) && isfinite(p.sigma))
      out[(*np)++] = p;
  }
  return 0;
}

fm_status fm_pencil_poles(const double *const *y, int C, long n, double dt, int max_order, int lags,
                          fm_pole **out, int *np, fm_error *err) {
  *out = NULL;
  *np = 0;
  const int q = lags + 1, nb = q < 32 ? q : 32;
  int top = max_order < lags - 1 ? max_order : lags - 1;
  top -= top % 2;
  double *R = malloc((size_t)q * (size_t)q * sizeof *R);
  double *blk = malloc((size_t)BLOCK * (size_t)q * sizeof *blk);
  double *tq = malloc((size_t)nb * (size_t)q * sizeof *tq);
  double *wq = malloc((size_t)nb * (size_t)q * sizeof *wq);
  double *s = malloc((size_t)q * sizeof *s), *VT = malloc((size_t)q * (size_t)q * sizeof *VT);
  double *V1 = malloc((size_t)lags * (size_t)(top + 2) * sizeof *V1);
  double *V2 = malloc((size_t)lags * (size_t)(top + 2) * sizeof *V2);
  double *w = malloc((size_t)2 * (size_t)(top + 2) * sizeof *w);
  fm_pole *p = malloc(((size_t)top * (size_t)top / 4 + (size_t)top + 1) * sizeof *p);
  fm_status st = FM_OK;
  if (!R || !blk || !tq || !wq || !s || !VT || !V1 || !V2 || !w || !p) {
    st = fm_fail(err, FM_ESYS, "out of memory for the matrix pencil (%d lags)", lags);
    goto done;
  }
  if (hankel_r(y, C, n, q, R, blk, tq, wq, nb) ||
      LAPACKE_dgesdd(LAPACK_COL_MAJOR, 'O', q, q, R, q, s, NULL, q, VT, q) != 0) {
    st = fm_fail(err, FM_ENUM, "the SVD of the %d-lag Hankel matrix failed", lags);
    goto done;
  }
  for (int M = 2; M <= top; M += 2)
    if (order_poles(VT, q, M, dt, V1, V2, w, w + top + 2, p, np)) {
      st = fm_fail(err, FM_ENUM, "the pencil's eigenvalues at order %d failed", M);
      goto done;
    }
  *out = p;
  p = NULL;
done:
  free(R);
  free(blk);
  free(tq);
  free(wq);
  free(s);
  free(VT);
  free(V1);
  free(V2);
  free(w);
  free(p);
  return st;
}

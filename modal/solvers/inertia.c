/* inertia.c -- negative eigenvalues of a symmetric matrix (fm_inertia.h). */
#include "fm_inertia.h"

#include <lapacke.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

int fm_negcount2(double a, double b, double d) {
  double det = a * d - b * b;
  if (det < 0.0)
    return 1;
  if (det > 0.0)
    return a < 0.0 ? 2 : 0;
  return (a + d) < 0.0 ? 1 : 0;
}

fm_status fm_inertia_dense(double *a, int n, long *neg, fm_error *err) {
  *neg = 0;
  if (n == 0)
    return FM_OK;
  lapack_int *ipiv = malloc((size_t)n * sizeof *ipiv);
  if (!ipiv)
    return fm_fail(err, FM_ESYS, "inertia: out of memory (%d DOFs)", n);
  lapack_int info = LAPACKE_dsytrf(LAPACK_COL_MAJOR, 'L', n, a, n, ipiv);
  if (info < 0) {
    free(ipiv);
    return fm_fail(err, info == LAPACK_WORK_MEMORY_ERROR ? FM_ESYS : FM_ENUM,
                   "inertia: dsytrf failed (info %d)", (int)info);
  }
  /* info > 0: an exactly zero pivot; it is not negative */
  long cnt = 0;
  for (int k = 0; k < n;) {
    double d = a[(size_t)k + (size_t)k * (size_t)n];
    if (ipiv[k] > 0 || k + 1 == n) {
      cnt += d < 0.0;
      k++;
    } else {
      double b = a[(size_t)(k + 1) + (size_t)k * (size_t)n];
      double e = a[(size_t)(k + 1) + (size_t)(k + 1) * (size_t)n];
      cnt += fm_negcount2(d, b, e);
      k += 2;
    }
  }
  free(ipiv);
  *neg = cnt;
  return FM_OK;
}

int fm_inertia_banded(const double *a, int n, long *neg) {
  /* the structure: how far each DOF's entries reach, and the largest entry */
  int *reach = calloc((size_t)n, sizeof *reach);
  int *order = malloc((size_t)n * sizeof *order);
  double *band = NULL, *cb = NULL, *db = NULL;
  int rc = -1;
  if (!reach || !order)
    goto done;
  double amax = 0.0;
  for (int j = 0; j < n; j++) {
    const double *col = a + (size_t)j * (size_t)n;
    const int top = j + FM_INERTIA_BAND < n ? j + FM_INERTIA_BAND + 1 : n;
    uint64_t far = 0; /* any nonzero below the band (the sign bit shifted out) */
    for (int i = top; i < n; i++) {
      uint64_t bits;
      memcpy(&bits, &col[i], sizeof bits);
      far |= bits << 1;
    }
    for (int i = j; i < (far ? n : top); i++) {
      double v = col[i];
      if (v != 0.0) {
        amax = fmax(amax, fabs(v));
        if (i - j > reach[j])
          reach[j] = i - j;
        if (i - j > reach[i])
          reach[i] = i - j;
      }
    }
  }
  rc = 1;
  int nb = 0, nw = 0;
  for (int j = 0; j < n; j++)
    if (reach[j] > FM_INERTIA_BAND)
      nw++;
  if (nw > FM_INERTIA_BORDER || !(amax > 0.0) || !isfinite(amax))
    goto done;
  for (int j = 0; j < n; j++)
    if (reach[j] <= FM_INERTIA_BAND)
      order[nb++] = j;
  for (int j = 0, w = nb; j < n; j++)
    if (reach[j] > FM_INERTIA_BAND)
      order[w++] = j;
  int kd = 0; /* the banded block's bandwidth in the new order */
  for (int q = 0; q < nb; q++)
    for (int p = q + 1; p < nb && p - q <= 2 * FM_INERTIA_BAND; p++)
      if (a[(size_t)order[p] + (size_t)order[q] * (size_t)n] != 0.0 && p - q > kd)
        kd = p - q;
  const size_t ldb = (size_t)kd + 1;
  band = calloc(ldb * (size_t)(nb > 0 ? nb : 1), sizeof *band); /* B(i, j) at [i - j + j ldb] */
  cb = calloc((size_t)(nb > 0 ? nb : 1) * (size_t)(nw > 0 ? nw : 1),
              sizeof *cb); /* C(i, p) at [i + p nb] */
  db = calloc((size_t)(nw > 0 ? nw : 1) * (size_t)(nw > 0 ? nw : 1),
              sizeof *db); /* D, column-major */
  if (!band || !cb || !db) {
    rc = -1;
    goto done;
  }
  for (int q = 0; q < nb; q++) {
    for (int p = q; p < nb && p - q <= kd; p++)
      band[(size_t)(p - q) + (size_t)q * ldb] = a[(size_t)order[p] + (size_t)order[q] * (size_t)n];
    for (int p = 0; p < nw; p++) {
      int r = order[nb + p], c = order[q];
      cb[(size_t)q + (size_t)p * (size_t)nb] =
          r > c ? a[(size_t)r + (size_t)c * (size_t)n] : a[(size_t)c + (size_t)r * (size_t)n];
    }
  }
  for (int q = 0; q < nw; q++)
    for (int p = 0; p < nw; p++) {
      int r = order[nb + p], c = order[nb + q];
      db[(size_t)p + (size_t)q * (size_t)nw] =
          r > c ? a[(size_t)r + (size_t)c * (size_t)n] : a[(size_t)c + (size_t)r * (size_t)n];
    }
  /* LDL^T of the band, without pivoting; the border follows as C and the
   * Schur complement D - C^T B^{-1} C */
  const double lim = FM_INERTIA_GROWTH * amax;
  long cnt = 0;
  for (int k = 0; k < nb; k++) {
    double d = band[(size_t)k * ldb];
    if (d == 0.0 || !isfinite(d))
      goto done;
    if (d < 0.0)
      cnt++;
    const int last = k + kd < nb - 1 ? k + kd : nb - 1;
    for (int j = k + 1; j <= last; j++) {
      double ljk = band[(size_t)(j - k) + (size_t)k * ldb] / d;
      if (ljk == 0.0)
        continue;
      for (int i = j; i <= last; i++) {
        double *bij = &band[(size_t)(i - j) + (size_t)j * ldb];
        *bij -= band[(size_t)(i - k) + (size_t)k * ldb] * ljk;
        if (!(fabs(*bij) <= lim))
          goto done;
      }
      for (int p = 0; p < nw; p++) {
        double *cjp = &cb[(size_t)j + (size_t)p * (size_t)nb];
        *cjp -= cb[(size_t)k + (size_t)p * (size_t)nb] * ljk;
        if (!(fabs(*cjp) <= lim))
          goto done;
      }
    }
    for (int q = 0; q < nw; q++) {
      double ckq = cb[(size_t)k + (size_t)q * (size_t)nb] / d;
      if (ckq == 0.0)
        continue;
      for (int p = q; p < nw; p++) {
        double *dpq = &db[(size_t)p + (size_t)q * (size_t)nw];
        *dpq -= cb[(size_t)k + (size_t)p * (size_t)nb] * ckq;
        if (!(fabs(*dpq) <= lim))
          goto done;
      }
    }
  }
  long cw = 0;
  fm_error e;
  if (fm_inertia_dense(db, nw, &cw, &e)) {
    rc = e.status == FM_ESYS ? -1 : 1;
    goto done;
  }
  *neg = cnt + cw;
  rc = 0;
done:
  free(reach);
  free(order);
  free(band);
  free(cb);
  free(db);
  return rc;
}

/* base.c -- the error record and the symmetric band matrix (fm_base.h). */
#include "fm_base.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

fm_status fm_fail(fm_error *err, fm_status code, const char *fmt, ...) {
  if (err && err->status == FM_OK) {
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err->msg, sizeof err->msg, fmt, ap);
    va_end(ap);
    err->status = code;
  }
  return code;
}

fm_band *fm_band_new(int n, int kd) {
  if (n < 1 || kd < 0)
    return NULL;
  fm_band *b = malloc(sizeof *b);
  if (!b)
    return NULL;
  b->n = n;
  b->kd = kd;
  b->ab = calloc((size_t)(kd + 1) * (size_t)n, sizeof(double));
  if (!b->ab) {
    free(b);
    return NULL;
  }
  return b;
}

void fm_band_free(fm_band *b) {
  if (!b)
    return;
  free(b->ab);
  free(b);
}

void fm_band_mv(const fm_band *b, const double *x, double *y) {
  const int n = b->n, kd = b->kd, ld = kd + 1;
  for (int i = 0; i < n; i++)
    y[i] = 0.0;
  for (int j = 0; j < n; j++) {
    const double *col = &b->ab[(size_t)j * (size_t)ld];
    int i0 = j - kd < 0 ? 0 : j - kd;
    y[j] += col[kd] * x[j];
    for (int i = i0; i < j; i++) {
      double a = col[kd + i - j];
      y[i] += a * x[j];
      y[j] += a * x[i];
    }
  }
}

double fm_band_norm1(const fm_band *b) {
  const int n = b->n, kd = b->kd, ld = kd + 1;
  double *s = calloc((size_t)n, sizeof *s), best = 0.0;
  if (!s)
    return NAN;
  for (int j = 0; j < n; j++) {
    const double *col = &b->ab[(size_t)j * (size_t)ld];
    int i0 = j - kd < 0 ? 0 : j - kd;
    s[j] += fabs(col[kd]);
    for (int i = i0; i < j; i++) {
      s[i] += fabs(col[kd + i - j]);
      s[j] += fabs(col[kd + i - j]);
    }
  }
  for (int j = 0; j < n; j++)
    best = s[j] > best ? s[j] : best;
  free(s);
  return best;
}

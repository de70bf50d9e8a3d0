/* base.c -- the error record, large allocations and the symmetric band matrix
 * (fm_base.h). */
#define _DEFAULT_SOURCE /* madvise(MADV_HUGEPAGE) */
#include "fm_base.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>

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

void *fm_alloc(size_t bytes) {
  const size_t huge = (size_t)2 << 20;
  if (bytes < 2 * huge)
    return malloc(bytes ? bytes : 1);
  void *p = NULL;
  size_t rounded = (bytes + huge - 1) / huge * huge;
  if (posix_memalign(&p, huge, rounded) != 0)
    return NULL;
#ifdef MADV_HUGEPAGE
  madvise(p, rounded, MADV_HUGEPAGE);
#endif
  return p;
}

void *fm_calloc(size_t count, size_t size) {
  if (size && count > (size_t)-1 / size)
    return NULL;
  void *p = fm_alloc(count * size);
  if (p)
    memset(p, 0, count * size);
  return p;
}

fm_band *fm_band_new(int n, int kd) {
  if (n < 1 || kd < 0)
    return NULL;
  fm_band *b = malloc(sizeof *b);
  if (!b)
    return NULL;
  b->n = n;
  b->kd = kd;
  b->ab = fm_calloc((size_t)(kd + 1) * (size_t)n, sizeof(double));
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

/* Row by row (a gather: each y[i] one sum in registers, the time loop's
 * hot product), its terms in the order of the column sweep it replaced:
 * the diagonal, the band above it in column i, then row i right of it. */
void fm_band_mv(const fm_band *b, const double *x, double *y) {
  const int n = b->n, kd = b->kd, ld = kd + 1;
  const double *ab = b->ab;
  for (int i = 0; i < n; i++) {
    const double *col = ab + (size_t)i * (size_t)ld;
    const int r0 = i - kd < 0 ? 0 : i - kd, j1 = i + kd < n - 1 ? i + kd : n - 1;
    double s = col[kd] * x[i];
    for (int r = r0; r < i; r++)
      s += col[kd + r - i] * x[r];
    for (int j = i + 1; j <= j1; j++)
      s += ab[(size_t)j * (size_t)ld + (size_t)(kd + i - j)] * x[j];
    y[i] = s;
  }
}

double fm_band_norm1(const fm_band *b) {
  const int n = b->n, kd = b->kd, ld = kd + 1;
  double *s = fm_calloc((size_t)n, sizeof *s), best = 0.0;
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

fm_status fm_memory_check(double need, const char *what, fm_error *err) {
  long pages = sysconf(_SC_PHYS_PAGES), psize = sysconf(_SC_PAGESIZE);
  double have = pages > 0 && psize > 0 ? (double)pages * (double)psize : INFINITY;
  const int limits[] = {RLIMIT_AS, RLIMIT_DATA};
  for (int i = 0; i < 2; i++) {
    struct rlimit rl;
    if (getrlimit(limits[i], &rl) == 0 && rl.rlim_cur != RLIM_INFINITY &&
        (double)rl.rlim_cur < have)
      have = (double)rl.rlim_cur;
  }
  if (need > 0.8 * have)
    return fm_fail(err, FM_EINPUT, "%s need about %.3g GB; this %s %.3g GB", what, need / 1e9,
                   have == (double)pages * (double)psize ? "machine has" : "process may use",
                   have / 1e9);
  return FM_OK;
}

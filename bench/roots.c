/* roots.c -- time the frequency determinant's first 1000 roots (steel link
 * with cables, Table 1), median of 21 runs, and check none is missed by
 * counting on both sides of every root.  usage: bench_roots [nroots] */
#include "fm_analytic.h"

#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int cmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

int main(int argc, char **argv) {
  int nr = argc > 1 ? atoi(argv[1]) : 1000;
  fm_model m = fm_model_default();
  m.length = 0.6, m.ei = 0.1775, m.rho = 0.164, m.mp = 0.01, m.jp = 3.537e-3; /* Table 1 */
  m.has_cable = 1, m.k = 3700, m.d = 0.1;
  fm_det_params p = fm_det_params_of(&m);
  double *x = malloc((size_t)nr * sizeof *x), t[21];
  fm_error e = {0};
  for (int r = 0; r < 21; r++) {
    double t0 = now();
    if (fm_det_roots(&p, nr, x, &e) != FM_OK) {
      fprintf(stderr, "%s\n", e.msg);
      return 1;
    }
    t[r] = now() - t0;
  }
  qsort(t, 21, sizeof *t, cmp);
  int missed = 0;
  for (int i = 0; i < nr; i++)
    missed += fm_det_count(&p, x[i] * (1 - 1e-10)) != i || fm_det_count(&p, x[i] * (1 + 1e-10)) != i + 1;
  printf("first %d roots: median %.3f ms (min %.3f, max %.3f) over 21 runs; root %d: bL = %.10f, "
         "f = %.6f Hz; roots whose count does not step by one: %d\n",
         nr, 1e3 * t[10], 1e3 * t[0], 1e3 * t[20], nr, x[nr - 1], fm_det_hz(&m, x[nr - 1]), missed);
  free(x);
  return missed != 0;
}

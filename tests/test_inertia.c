/* test_inertia.c -- the negative-eigenvalue count of a symmetric matrix
 * (modal/solvers/fm_inertia.h), banded-with-border LDL^T and dense Bunch-Kaufman,
 * against the eigenvalues themselves (LAPACK dsyev, a different algorithm),
 * and the banded path's refusals (zero pivot, growth, too wide a border),
 * where the caller must fall back to the dense count. */
#include "fm_inertia.h"
#include "fm_test.h"

#include <lapacke.h>
#include <string.h>

/* A reproducible uniform number in [-1, 1) (xorshift64*). */
static double urand(unsigned long long *s) {
  *s ^= *s >> 12;
  *s ^= *s << 25;
  *s ^= *s >> 27;
  return (double)((*s * 2685821657736338717ULL) >> 11) / 4503599627370496.0 - 1.0;
}

static void put(double *a, int n, int i, int j, double v) {
  a[(size_t)i + (size_t)j * (size_t)n] = v;
  a[(size_t)j + (size_t)i * (size_t)n] = v;
}

/* Negative eigenvalues by dsyev, and the smallest |eigenvalue|. */
static long eig_neg(const double *a, int n, double *gap) {
  double *c = malloc((size_t)n * (size_t)n * sizeof *c), *w = malloc((size_t)n * sizeof *w);
  ck_assert(c && w);
  memcpy(c, a, (size_t)n * (size_t)n * sizeof *c);
  ck_assert_int_eq(LAPACKE_dsyev(LAPACK_COL_MAJOR, 'N', 'L', n, c, n, w), 0);
  long neg = 0;
  *gap = INFINITY;
  for (int i = 0; i < n; i++) {
    neg += w[i] < 0.0;
    *gap = fmin(*gap, fabs(w[i]));
  }
  free(c);
  free(w);
  return neg;
}

/* A chain like the exact solver's: bandwidth kd, indefinite (the diagonal
 * shifted by -shift), with border DOFs at the positions given coupled to the
 * far end of the chain. */
static double *chain(int n, int kd, double shift, const int *border, int nb,
                     unsigned long long seed) {
  double *a = calloc((size_t)n * (size_t)n, sizeof *a);
  ck_assert(a);
  for (int j = 0; j < n; j++) {
    put(a, n, j, j, 4.0 + urand(&seed) - shift);
    for (int i = j + 1; i <= j + kd && i < n; i++)
      put(a, n, i, j, urand(&seed));
  }
  for (int b = 0; b < nb; b++)
    for (int k = 0; k < 4; k++) {
      put(a, n, border[b], n - 1 - k, urand(&seed));
      put(a, n, border[b], k, urand(&seed));
    }
  return a;
}

/* (a) 40 random chains, 300 DOFs, bandwidths 2..9, 0..3 border DOFs, shifts
 * that put 0 .. ~half of the spectrum below zero: the banded count equals
 * dsyev's, and so does the dense one.  The banded path must be taken (rc 0)
 * in at least 20 of the 40 (measured 22: it refuses where a pivot nearly
 * vanishes and the entries grow past FM_INERTIA_GROWTH, as they do often in
 * a random indefinite matrix). */
START_TEST(random_chains) {
  unsigned long long seed = 0x9e3779b97f4a7c15ULL;
  int taken = 0;
  for (int c = 0; c < 40; c++) {
    const int n = 300, kd = 2 + c % 8, nb = c % 4;
    const int border[3] = {0, 150, 299};
    double shift = 4.0 * (c % 5) / 2.0;
    double *a = chain(n, kd, shift, border, nb, seed + (unsigned long long)c * 7919);
    double gap;
    long want = eig_neg(a, n, &gap), got = -1, dense = -1;
    int rc = fm_inertia_banded(a, n, &got);
    ck_assert_int_ge(rc, 0);
    if (rc == 0) {
      taken++;
      ck_assert_msg(got == want, "chain %d (kd %d, border %d, shift %g): banded %ld, dsyev %ld", c,
                    kd, nb, shift, got, want);
    }
    fm_error e;
    ck_assert_int_eq(fm_inertia_dense(a, n, &dense, &e), FM_OK);
    ck_assert_msg(dense == want, "chain %d: dense %ld, dsyev %ld", c, dense, want);
    free(a);
  }
  ck_assert_msg(taken >= 20, "the banded count was taken in %d of 40 chains", taken);
}
END_TEST

/* (b) The refusals: an exactly zero first pivot, a pivot of 1e-12 under
 * unit off-diagonals (growth 1e12), and 65 border DOFs return 1 and leave
 * the matrix unchanged; the dense count still gets them right. */
START_TEST(refusals) {
  const int n = 100;
  double *a = chain(n, 3, 0.0, NULL, 0, 42);
  a[0] = 0.0;
  double *copy = malloc((size_t)n * (size_t)n * sizeof *copy);
  ck_assert(copy);
  memcpy(copy, a, (size_t)n * (size_t)n * sizeof *a);
  long got = -7, dense = -1;
  double gap;
  ck_assert_int_eq(fm_inertia_banded(a, n, &got), 1);
  ck_assert_int_eq(got, -7);
  ck_assert(memcmp(copy, a, (size_t)n * (size_t)n * sizeof *a) == 0);
  long want = eig_neg(a, n, &gap);
  fm_error e;
  ck_assert_int_eq(fm_inertia_dense(copy, n, &dense, &e), FM_OK);
  ck_assert_int_eq(dense, want);
  free(a);

  a = chain(n, 3, 0.0, NULL, 0, 43);
  a[0] = 1e-12;
  ck_assert_int_eq(fm_inertia_banded(a, n, &got), 1);
  free(a);

  const int wide = 200;
  a = calloc((size_t)wide * (size_t)wide, sizeof *a);
  ck_assert(a);
  for (int j = 0; j < wide; j++)
    put(a, wide, j, j, 1.0 + j);
  for (int j = 0; j < FM_INERTIA_BORDER + 1; j++)
    put(a, wide, j, wide - 1 - j, 1e-3); /* 65 DOFs reach beyond the band, on each side */
  ck_assert_int_eq(fm_inertia_banded(a, wide, &got), 1);
  free(a);
  free(copy);
}
END_TEST

static Suite *suite(void) {
  Suite *s = suite_create("inertia");
  TCase *t = tcase_create("core");
  tcase_add_test(t, random_chains);
  tcase_add_test(t, refusals);
  suite_add_tcase(s, t);
  return s;
}
FM_RUN_SUITE(suite)

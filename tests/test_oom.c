/* test_oom.c -- every allocation of the library fails in turn: each failure
 * must end in FM_ESYS with a message (or, where the code can do without the
 * memory, in a correct result), never in a crash, a leak (run under ASan) or
 * wrong numbers.  The library's malloc family is wrapped at link time
 * (-Wl,--wrap=...); allocations inside LAPACK, ARPACK and CHOLMOD are not. */
#include "fm_identify.h"
#include "fm_io.h"
#include "fm_run.h"
#include "fm_test.h"

#include <stdio.h>
#include <string.h>

void *__real_malloc(size_t);
void *__real_calloc(size_t, size_t);
void *__real_realloc(void *, size_t);
int __real_posix_memalign(void **, size_t, size_t);
void *__wrap_malloc(size_t n);
void *__wrap_calloc(size_t c, size_t n);
void *__wrap_realloc(void *p, size_t n);
int __wrap_posix_memalign(void **p, size_t a, size_t n);

static long countdown = -1; /* allocations left before one fails; -1: never */
static int alloc_failed;

static int fail_now(void) {
  if (countdown < 0)
    return 0;
  if (countdown-- == 0) {
    alloc_failed = 1;
    return 1;
  }
  return 0;
}
void *__wrap_malloc(size_t n) { return fail_now() ? NULL : __real_malloc(n); }
void *__wrap_calloc(size_t c, size_t n) { return fail_now() ? NULL : __real_calloc(c, n); }
void *__wrap_realloc(void *p, size_t n) { return fail_now() ? NULL : __real_realloc(p, n); }
int __wrap_posix_memalign(void **p, size_t a, size_t n) {
  return fail_now() ? 12 /* ENOMEM */ : __real_posix_memalign(p, a, n);
}

/* Run one analysis with allocation k failing; return 1 once no allocation
 * was alloc_failed (the run got through). */
static int one(fm_model m, int k, const double *want, int nmodes) {
  fm_solve_opts o = fm_solve_opts_default(nmodes);
  fm_modal_result *r = NULL;
  fm_error e = {0};
  countdown = k;
  alloc_failed = 0;
  fm_status st = fm_run_modal(&m, &o, &r, &e);
  char *text = st == FM_OK ? fm_render_modal(r, NULL, FM_FMT_JSON) : NULL;
  countdown = -1;
  if (st == FM_OK) {
    /* a run that survived a alloc_failed allocation must still be right */
    for (int j = 0; j < nmodes; j++)
      ck_assert_msg(fabs(r->fe_hz[j] - want[j]) <= 1e-9 * want[j],
                    "allocation %d alloc_failed: mode %d %.12g Hz, want %.12g", k, j + 1, r->fe_hz[j],
                    want[j]);
  } else {
    ck_assert_msg(st == FM_ESYS && e.msg[0], "allocation %d alloc_failed: status %d, message '%s'", k,
                  st, e.msg);
    ck_assert_ptr_null(r);
  }
  free(text);
  fm_modal_result_free(r);
  return !alloc_failed;
}

static void sweep(fm_model m, int nmodes) {
  double want[400];
  fm_solve_opts o = fm_solve_opts_default(nmodes);
  fm_modal_result *r = NULL;
  fm_error e = {0};
  ck_assert_int_eq(fm_run_modal(&m, &o, &r, &e), FM_OK);
  for (int j = 0; j < nmodes; j++)
    want[j] = r->fe_hz[j];
  fm_modal_result_free(r);
  int k = 0;
  while (!one(m, k, want, nmodes))
    k++;
  ck_assert_msg(k > 10, "only %d allocations seen", k);
}

START_TEST(oom_dense) { sweep(fm_test_table1(1, 20), 5); }
END_TEST
START_TEST(oom_cascade) { sweep(fm_test_table1(1, 600), 5); }
END_TEST
START_TEST(oom_slicing) { sweep(fm_test_table1(1, 200), 160); }
END_TEST

/* The identification (issue 17's pencil, two channels, and the FFT method):
 * every allocation failing in turn ends in FM_ESYS or in the right modes. */
START_TEST(oom_identify) {
  enum { N = 1200 };
  static double y[2][N];
  for (int i = 0; i < N; i++) {
    double t = i / 200.0, e = exp(-0.3 * t);
    y[0][i] = e * cos(2 * FM_PI * 4.0 * t) + 0.5 * exp(-0.5 * t) * cos(2 * FM_PI * 11.0 * t) + 0.1;
    y[1][i] = -0.5 * e * cos(2 * FM_PI * 4.0 * t + 1) + exp(-0.5 * t) * sin(2 * FM_PI * 11.0 * t);
  }
  const double *yc[2] = {y[0], y[1]};
  for (int method = 0; method < 2; method++) {
    fm_identify_opts o = fm_identify_opts_default();
    o.method = method ? FM_ID_FFT : FM_ID_PENCIL;
    int done = 0;
    for (int k = 0; !done && k < 5000; k++) {
      fm_identification *id = NULL;
      fm_error e = {0};
      countdown = k;
      alloc_failed = 0;
      fm_status st = fm_identify_multi(yc, method ? 1 : 2, N, 1.0 / 200.0, &o, &id, &e);
      countdown = -1;
      if (st == FM_OK) {
        ck_assert_msg(id->fit_converged && id->ncomp == 2, "allocation %d failed: converged %d, "
                      "%d components", k, id->fit_converged, id->ncomp);
        for (int c = 0; c < 2; c++) {
          double f = id->comp[c].freq, want = f < 7.0 ? 4.0 : 11.0;
          ck_assert_msg(fabs(f - want) < 1e-9 * want, "allocation %d failed: f %.12g, want %g", k,
                        f, want);
        }
      } else
        ck_assert_msg(st == FM_ESYS && e.msg[0] && !id, "allocation %d failed: status %d, '%s'", k,
                      st, e.msg);
      fm_identification_free(id);
      done = !alloc_failed;
    }
    ck_assert_msg(done, "method %d: still failing after 5000 allocations", method);
  }
}
END_TEST

START_TEST(oom_deck) {
  const char deck[] = "[link]\nlength = 0.6\nEI = 0.1775\nrho = 0.164\n[cable]\nk = 1\nD = 1\n";
  for (int k = 0;; k++) {
    fm_deck d;
    fm_error e = {0};
    countdown = k;
    alloc_failed = 0;
    fm_status st = fm_deck_read_mem("oom.ini", deck, sizeof deck - 1, &d, &e);
    countdown = -1;
    ck_assert_msg(st == FM_OK || st == FM_ESYS, "allocation %d: status %d (%s)", k, st, e.msg);
    if (!alloc_failed)
      break;
  }
}
END_TEST

static Suite *suite(void) {
  Suite *s = suite_create("oom");
  TCase *t = tcase_create("core");
  tcase_set_timeout(t, 300);
  tcase_add_test(t, oom_dense);
  tcase_add_test(t, oom_cascade);
  tcase_add_test(t, oom_slicing);
  tcase_add_test(t, oom_deck);
  tcase_add_test(t, oom_identify);
  suite_add_tcase(s, t);
  return s;
}
FM_RUN_SUITE(suite)

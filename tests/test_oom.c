/* test_oom.c -- every allocation of the library fails in turn: each failure
 * must end in FM_ESYS with a message (or, where the code can do without the
 * memory, in a correct result), never in a crash, a leak (run under ASan) or
 * wrong numbers.  The library's malloc family is wrapped at link time
 * (-Wl,--wrap=...); allocations inside LAPACK, ARPACK and CHOLMOD are not. */
#define _GNU_SOURCE /* vasprintf */
#include "fm_identify.h"
#include "fm_io.h"
#include "fm_plantio.h"
#include "fm_run.h"
#include "fm_study.h"
#include "fm_table.h"
#include "fm_transient.h"
#include "fm_test.h"

#include <dirent.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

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
/* the C library's allocating string functions, as the library calls them */
char *__real_strdup(const char *);
char *__real_strndup(const char *, size_t);
char *__wrap_strdup(const char *s);
char *__wrap_strndup(const char *s, size_t n);
int __wrap_asprintf(char **out, const char *fmt, ...);
char *__wrap_strdup(const char *s) { return fail_now() ? NULL : __real_strdup(s); }
char *__wrap_strndup(const char *s, size_t n) { return fail_now() ? NULL : __real_strndup(s, n); }
int __wrap_asprintf(char **out, const char *fmt, ...) {
  if (fail_now())
    return -1;
  va_list ap;
  va_start(ap, fmt);
  int r = vasprintf(out, fmt, ap);
  va_end(ap);
  return r;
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

/* simulate, on the full FE model and in a modal basis with modal damping:
 * every allocation failing in turn ends in FM_ESYS with a message, or in
 * the same run as without the failure (steps, peak and overshoot). */
static void sim_sweep(int basis) {
  fm_model m = fm_test_table1(1, 10);
  fm_sim_opts o = fm_sim_opts_default();
  o.t_end = 1.5;
  o.basis = basis;
  o.zeta = basis ? 0.02 : 0.0;
  fm_sim_result *ref = NULL;
  fm_error e = {0};
  ck_assert_msg(fm_simulate(&m, &o, &ref, &e) == FM_OK, "%s", e.msg);
  int k = 0;
  for (;; k++) {
    fm_sim_result *r = NULL;
    memset(&e, 0, sizeof e);
    countdown = k;
    alloc_failed = 0;
    fm_status st = fm_simulate(&m, &o, &r, &e);
    countdown = -1;
    if (st == FM_OK)
      ck_assert_msg(r->nsteps == ref->nsteps && r->peak_move == ref->peak_move &&
                        r->peak_free == ref->peak_free,
                    "allocation %d failed: %ld steps, peaks %.17g %.17g; without the failure %ld, "
                    "%.17g %.17g",
                    k, r->nsteps, r->peak_move, r->peak_free, ref->nsteps, ref->peak_move,
                    ref->peak_free);
    else
      ck_assert_msg(st == FM_ESYS && e.msg[0] && r == NULL,
                    "allocation %d failed: status %d, message '%s'", k, st, e.msg);
    fm_sim_result_free(r);
    if (!alloc_failed)
      break;
  }
  ck_assert_msg(k > 10, "only %d allocations seen", k);
  fm_sim_result_free(ref);
}

START_TEST(oom_simulate_full) { sim_sweep(0); }
END_TEST
START_TEST(oom_simulate_modal) { sim_sweep(4); }
END_TEST

/* The convergence study: FM_ESYS, or the same frequencies as without the
 * failure. */
START_TEST(oom_converge) {
  fm_model m = fm_test_table1(1, 8);
  fm_converge_result *ref = NULL, *r = NULL;
  fm_error e = {0};
  ck_assert_msg(fm_converge(&m, 4, 16, 3, 1e-6, NULL, NULL, &ref, &e) == FM_OK, "%s", e.msg);
  for (int k = 0;; k++) {
    memset(&e, 0, sizeof e);
    countdown = k;
    alloc_failed = 0;
    fm_status st = fm_converge(&m, 4, 16, 3, 1e-6, NULL, NULL, &r, &e);
    countdown = -1;
    if (st == FM_OK) {
      for (int i = 0; i < ref->nmeshes * ref->nmodes; i++)
        ck_assert_msg(r->hz[i] == ref->hz[i], "allocation %d failed: hz[%d] %.17g, want %.17g", k,
                      i, r->hz[i], ref->hz[i]);
    } else
      ck_assert_msg(st == FM_ESYS && e.msg[0] && r == NULL,
                    "allocation %d failed: status %d, message '%s'", k, st, e.msg);
    fm_converge_result_free(r);
    r = NULL;
    if (!alloc_failed)
      break;
  }
  fm_converge_result_free(ref);
}
END_TEST

/* A table from memory: FM_ESYS with "out of memory reading NAME", or the
 * table's three rows. */
START_TEST(oom_table) {
  const char csv[] = "t,theta\n0,0\n0.5,45\n1,90\n";
  for (int k = 0;; k++) {
    fm_table *t = NULL;
    fm_error e = {0};
    countdown = k;
    alloc_failed = 0;
    fm_status st = fm_table_read_mem("tab.csv", csv, sizeof csv - 1, &t, &e);
    countdown = -1;
    if (st == FM_OK)
      ck_assert_msg(t->nrows == 3 && t->ncols == 2 && t->data[5] == 90.0,
                    "allocation %d failed: %ld rows, %d columns", k, t->nrows, t->ncols);
    else
      ck_assert_msg(st == FM_ESYS && strstr(e.msg, "out of memory reading tab.csv"),
                    "allocation %d failed: status %d, message '%s'", k, st, e.msg);
    fm_table_free(t);
    if (!alloc_failed)
      break;
  }
}
END_TEST

/* Names in directory d besides . and .. */
static int entries(const char *d) {
  DIR *dp = opendir(d);
  int n = 0;
  for (struct dirent *x; dp && (x = readdir(dp));)
    n += strcmp(x->d_name, ".") && strcmp(x->d_name, "..");
  if (dp)
    closedir(dp);
  return n;
}

static void put(const char *path, const char *text) {
  FILE *f = fopen(path, "w");
  ck_assert_ptr_nonnull(f);
  fputs(text, f);
  fclose(f);
}

/* The state-space plant of a free hub (rigid mode, inertia relief), rendered
 * and written as a MAT-file: every failure is FM_ESYS, every survivor the
 * same matrices. */
static int plant_once(const fm_link *l, const fm_plant_opts *o, long k, const fm_plant *want,
                      const char *mat) {
  fm_plant *p = NULL;
  fm_error e = {0};
  countdown = k;
  alloc_failed = 0;
  fm_status st = fm_plant_new(l, o, &p, &e);
  char *text = st == FM_OK ? fm_render_plant(p, NULL, FM_FMT_CSV) : NULL;
  fm_status sm = st == FM_OK ? fm_plant_write_mat(p, mat, &e) : FM_OK;
  countdown = -1;
  if (st == FM_OK) {
    for (int i = 0; i < p->nx * p->nx; i++)
      ck_assert_msg(p->a[i] == want->a[i], "allocation %ld failed: A[%d]", k, i);
    for (int i = 0; i < p->ny; i++)
      ck_assert_msg(p->d[i] == want->d[i], "allocation %ld failed: D[%d]", k, i);
    ck_assert_msg(sm == FM_OK || (sm == FM_ESYS && e.msg[0]), "allocation %ld: mat %d", k, sm);
  } else {
    ck_assert_msg(st == FM_ESYS && e.msg[0], "allocation %ld failed: status %d, message '%s'", k,
                  st, e.msg);
    ck_assert_ptr_null(p);
  }
  free(text);
  fm_plant_free(p);
  return !alloc_failed;
}

START_TEST(oom_plant) {
  fm_model m = fm_test_table1(1, 10);
  fm_link l = fm_link_from_model(&m);
  l.kt = 0.0;
  l.jm = 1e-4;
  fm_plant_opts o;
  fm_plant_opts_init(&o, FM_IN_HUB_TORQUE, 3);
  o.zeta[0] = 0.01;
  o.nout = 3;
  o.out[0].kind = FM_OUT_HUB_ANGLE;
  o.out[1].kind = FM_OUT_TIP_POSITION;
  o.out[2].kind = FM_OUT_TIP_ACCELERATION;
  fm_plant *want = NULL;
  fm_error e = {0};
  ck_assert_int_eq(fm_plant_new(&l, &o, &want, &e), FM_OK);
  char mat[] = "/tmp/flexmodal-oom-XXXXXX.mat";
  int fd = mkstemps(mat, 4);
  ck_assert_int_ge(fd, 0);
  close(fd);
  long k = 0;
  while (!plant_once(&l, &o, k, want, mat))
    k++;
  ck_assert_msg(k > 10, "only %ld allocations seen", k);
  unlink(mat);
  fm_plant_free(want);
}
END_TEST

/* An output set of two files (one existing, one new behind a symlink) and an
 * input: every allocation failing in turn ends in FM_ESYS "out of memory"
 * with nothing created or replaced, or in both files landed; never a
 * temporary left behind. */
START_TEST(oom_outset) {
  char dir[] = "/tmp/fm-oomset-XXXXXX", a[64], b[64], ln[64], in[64], buf[32];
  ck_assert_ptr_nonnull(mkdtemp(dir));
  snprintf(a, sizeof a, "%s/a.txt", dir);
  snprintf(b, sizeof b, "%s/b.txt", dir);
  snprintf(ln, sizeof ln, "%s/b-link", dir);
  snprintf(in, sizeof in, "%s/deck.ini", dir);
  ck_assert_int_eq(symlink("b.txt", ln), 0);
  put(in, "[link]\n");
  for (int k = 0;; k++) {
    put(a, "old\n");
    unlink(b);
    fm_error e = {0};
    countdown = k;
    alloc_failed = 0;
    fm_outset *s = fm_outset_new();
    fm_outset_input(s, in, "deck");
    int ia = fm_outset_output(s, a, "-o"), ib = fm_outset_output(s, ln, "--out");
    fm_status st = fm_outset_check(s, &e);
    if (!st)
      st = fm_outset_text(s, ia, "new\n", &e);
    if (!st)
      st = fm_outset_text(s, ib, "new\n", &e);
    if (!st)
      st = fm_outset_commit(s, &e);
    fm_outset_free(s);
    countdown = -1;
    FILE *f = fopen(a, "r");
    ck_assert_ptr_nonnull(f);
    buf[fread(buf, 1, sizeof buf - 1, f)] = '\0';
    fclose(f);
    if (st == FM_OK)
      ck_assert_msg(!strcmp(buf, "new\n") && access(b, F_OK) == 0,
                    "allocation %d failed, commit OK: a.txt '%s', b.txt %s", k, buf,
                    access(b, F_OK) ? "missing" : "there");
    else
      ck_assert_msg(st == FM_ESYS && !strcmp(e.msg, "out of memory") && !strcmp(buf, "old\n") &&
                        access(b, F_OK) != 0,
                    "allocation %d failed: status %d '%s', a.txt '%s', b.txt %s", k, st, e.msg,
                    buf, access(b, F_OK) ? "missing" : "there");
    int n = entries(dir);
    ck_assert_msg(n == 3 + (st == FM_OK), "allocation %d failed: %d entries in %s", k, n, dir);
    if (!alloc_failed)
      break;
  }
  unlink(a);
  unlink(b);
  unlink(ln);
  unlink(in);
  ck_assert_int_eq(rmdir(dir), 0);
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
  tcase_add_test(t, oom_simulate_full);
  tcase_add_test(t, oom_simulate_modal);
  tcase_add_test(t, oom_converge);
  tcase_add_test(t, oom_table);
  tcase_add_test(t, oom_outset);
  tcase_add_test(t, oom_plant);
  suite_add_tcase(s, t);
  return s;
}
FM_RUN_SUITE(suite)

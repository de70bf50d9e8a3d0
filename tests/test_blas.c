/* test_blas.c -- one BLAS/LAPACK build per process (fm_blas.h): the classifier
 * on the layouts Debian installs, and this test process itself computing a
 * LAPACK result against its closed form. */
#include "fm_blas.h"
#include "fm_test.h"

#include <lapacke.h>
#include <string.h>

static void expect_build(const char *path, int impl, const char *build) {
  char got[4096] = "";
  int r = fm_blas_build_of(path, got, sizeof got);
  ck_assert_msg(r == impl, "%s: implementation %d, expected %d", path, r, impl);
  if (impl)
    ck_assert_msg(!strcmp(got, build), "%s: build '%s', expected '%s'", path, got, build);
}

START_TEST(classifier) {
  /* Debian's layouts under /usr/lib/x86_64-linux-gnu: an OpenBLAS variant's
   * three objects are one build, another variant is another, the netlib
   * reference's blas/ and lapack/ are one; interfaces and other libraries are
   * no implementation ("" build) */
  static const struct {
    const char *object, *build;
  } cases[] = {
      {"openblas-pthread/libblas.so.3", "openblas-pthread"},
      {"openblas-pthread/liblapack.so.3", "openblas-pthread"},
      {"openblas-pthread/libopenblasp-r0.3.21.so", "openblas-pthread"},
      {"openblas-serial/libopenblas-r0.3.21.so", "openblas-serial"},
      {"blas/libblas.so.3.11.0", "{blas,lapack}"},
      {"lapack/liblapack.so.3.11.0", "{blas,lapack}"},
      {"liblapacke.so.3.11.0", ""},
      {"libcholmod.so.3.0.14", ""},
      {"libarpack.so.2.1.0", ""},
  };
  const char *d = "/usr/lib/x86_64-linux-gnu/";
  for (size_t i = 0; i < sizeof cases / sizeof *cases; i++) {
    char path[512], build[512];
    snprintf(path, sizeof path, "%s%s", d, cases[i].object);
    snprintf(build, sizeof build, "%s%s", d, cases[i].build);
    expect_build(path, *cases[i].build != '\0', build);
  }
}
END_TEST

START_TEST(static_blas_is_a_build_of_its_own) {
  /* a BLAS linked into the executable plus the shared one of this process:
   * two builds */
  char desc[4096];
  int shared = fm_blas_builds(NULL, desc, sizeof desc);
  int with_static = fm_blas_builds("OpenBLAS (static)", desc, sizeof desc);
  ck_assert_msg(with_static == shared + 1, "static + %d shared gave %d builds (%s)", shared,
                with_static, desc);
}
END_TEST

START_TEST(this_process_computes_on_one_build) {
  /* eigenvalues of the 3x3 second-difference matrix tridiag(-1, 2, -1):
   * 2 - 2 cos(k pi / 4), k = 1..3 (closed form) */
  double a[9] = {2, -1, 0, -1, 2, -1, 0, -1, 2}, w[3];
  ck_assert_int_eq(LAPACKE_dsyev(LAPACK_COL_MAJOR, 'N', 'U', 3, a, 3, w), 0);
  for (int k = 1; k <= 3; k++) {
    double exact = 2.0 - 2.0 * cos(k * FM_PI / 4.0);
    ck_assert_msg(fabs(w[k - 1] - exact) < 1e-14, "dsyev eigenvalue %d: %.17g vs closed form %.17g",
                  k, w[k - 1], exact);
  }
  char desc[4096];
  int builds = fm_blas_builds(NULL, desc, sizeof desc);
  ck_assert_msg(builds == 1, "%d BLAS/LAPACK builds loaded, expected exactly 1: %s", builds, desc);
}
END_TEST

static Suite *make(void) {
  Suite *s = suite_create("blas");
  TCase *tc = tcase_create("one build");
  tcase_add_test(tc, classifier);
  tcase_add_test(tc, static_blas_is_a_build_of_its_own);
  tcase_add_test(tc, this_process_computes_on_one_build);
  suite_add_tcase(s, tc);
  return s;
}

FM_RUN_SUITE(make)

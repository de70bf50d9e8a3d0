/* fm_test.h -- helpers shared by the Check suites. */
#ifndef FM_TEST_H
#define FM_TEST_H

#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "fm_blas.h"
#include "fm_io.h"
#include "fm_link.h"
#include "fm_model.h"

/* The paper's Table 1 link (REFERENCE.md), with or without cables. */
static inline fm_model fm_test_table1(int cable, long elements) {
  fm_model m = fm_model_default();
  m.length = 0.6;   /* m */
  m.ei = 0.1775;    /* N m^2 */
  m.rho = 0.164;    /* kg/m */
  m.mp = 0.01;      /* kg */
  m.jp = 3.537e-3;  /* kg m^2 */
  m.has_cable = cable;
  m.k = 3700;       /* N/m */
  m.d = 0.1;        /* m */
  m.elements = elements;
  return m;
}

/* Issue 12's all-features link on the Table 1 steel link with cables: two
 * segments (per_segment elements each), a point with mass and spring, kt and
 * jm, an offset payload, T0 = 0.2 N, axial rods. */
static inline fm_link fm_test_all_features(long per_segment) {
  fm_model m = fm_test_table1(1, per_segment);
  fm_link l = fm_link_from_model(&m);
  l.nseg = 2;
  l.seg[0].length = 0.35;
  l.seg[1] = l.seg[0];
  l.seg[1].length = 0.25;
  l.seg[1].ei = 0.09;
  l.seg[1].rho = 0.12;
  l.seg[0].ea = 4.3e6;
  l.seg[1].ea = 2.2e6;
  l.npts = 1;
  l.pts[0] = (fm_point){0.2, 0.005, 1e-6, 150.0};
  l.kt = 50.0;
  l.jm = 1e-4;
  l.ex = 0.01;
  l.ey = 0.005;
  l.t0 = 0.2;
  return l;
}

#ifdef FM_MESHES
/* The bundled deck meshes/NAME.ini (FM_MESHES), read or the test fails; with
 * elements > 0 the model's mesh is set to it.  Its [motion] is the caller's
 * (fm_motion_clear). */
static inline fm_deck fm_test_deck(const char *name, long elements) {
  char path[512];
  snprintf(path, sizeof path, "%s/%s.ini", FM_MESHES, name);
  fm_deck d;
  fm_error e = {0};
  ck_assert_msg(fm_deck_read(path, &d, &e) == FM_OK, "deck %s: %s", path, e.msg);
  if (elements > 0)
    d.model.elements = elements;
  return d;
}
#endif

/* Every suite first reports the BLAS/LAPACK it runs on and fails, before any
 * test, when the process holds two builds (fm_blas.h): numbers computed on a
 * mixed BLAS mean nothing. */
#define FM_RUN_SUITE(make)                                                                   \
  int main(void) {                                                                           \
    char blas_[4096];                                                                        \
    int builds_ = fm_blas_builds(NULL, blas_, sizeof blas_);                                 \
    printf("BLAS/LAPACK builds in this process: %d (%s)\n", builds_, blas_);                 \
    if (builds_ > 1) {                                                                       \
      fprintf(stderr, "FAIL: %d BLAS/LAPACK builds in one process, expected 1: %s\n",        \
              builds_, blas_);                                                               \
      return EXIT_FAILURE;                                                                   \
    }                                                                                        \
    SRunner *sr = srunner_create(make());                                                    \
    srunner_run_all(sr, CK_NORMAL);                                                          \
    int failed = srunner_ntests_failed(sr);                                                  \
    srunner_free(sr);                                                                        \
    return failed ? EXIT_FAILURE : EXIT_SUCCESS;                                             \
  }

#endif

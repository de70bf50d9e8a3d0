/* fm_test.h -- helpers shared by the Check suites. */
#ifndef FM_TEST_H
#define FM_TEST_H

#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "fm_blas.h"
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

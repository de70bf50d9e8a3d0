/* test_determinant.c -- the paper's frequency determinant (Eq. 35,
 * modal/exact/analytic.c) against the dynamic-stiffness exact solution
 * (modal/exact/exact.c), two methods that share no code: the determinant is a
 * closed form in bL, the exact solution assembles beam-column members and
 * counts roots by Wittrick-Williams.  Swept over payloads and cables far
 * beyond Table 1, where the first root's bL goes down to 0.04 and the
 * determinant's cancelling terms must be taken by their series. */
#include "fm_analytic.h"
#include "fm_exact.h"
#include "fm_link.h"
#include "fm_test.h"

#include <float.h>

/* A link of unit length, EI and rho, so that Mp = mp, Gamma_p = Jp, and the
 * cable's tip stiffness kc = k D^2/(D^2 + L^2) = k/2 with D = L. */
static fm_model unit_link(double mp, double jp, double kc) {
  fm_model m = fm_model_default();
  m.length = 1.0;
  m.ei = 1.0;
  m.rho = 1.0;
  m.mp = mp;
  m.jp = jp;
  m.has_cable = kc > 0.0;
  m.k = 2.0 * kc;
  m.d = 1.0;
  return m;
}

/* Largest relative difference over modes 1..nm between the two. */
static double compare(double mp, double jp, double kc, int nm, int *worst_mode) {
  fm_model m = unit_link(mp, jp, kc);
  fm_det_params p = fm_det_params_of(&m);
  double x[8], w[8];
  fm_error e = {0};
  ck_assert_msg(fm_det_roots(&p, nm, x, &e) == FM_OK, "Mp %g Gamma_p %g Kc %g: %s", mp, jp, kc,
                e.msg);
  fm_link l = fm_link_from_model(&m);
  int nrigid = 0;
  ck_assert_msg(fm_exact_modes(&l, nm, w, &nrigid, &e) == FM_OK, "exact: %s", e.msg);
  ck_assert_int_eq(nrigid, 0);
  double worst = 0.0;
  for (int j = 0; j < nm; j++) {
    double f_det = fm_det_hz(&m, x[j]), f_exact = w[j] / (2.0 * FM_PI);
    ck_assert_msg(isfinite(f_det) && f_det > 0.0, "Mp %g Gamma_p %g Kc %g: mode %d at %g Hz", mp,
                  jp, kc, j + 1, f_det);
    double d = fabs(f_det - f_exact) / f_exact;
    if (d > worst) {
      worst = d;
      *worst_mode = j + 1;
    }
  }
  return worst;
}

/* Mp and Gamma_p over 0, 1e-6 .. 1e6 and Kc over 0 .. 1e8: modes 1-5 of the
 * determinant equal the exact solution's to 1e-10 (the exact solver's own
 * root tolerance; both are exact, so the difference is round-off). */
START_TEST(determinant_equals_exact_solution) {
  const double v[] = {0.0, 1e-6, 1e-3, 1.0, 1e3, 1e6};
  const double kc[] = {0.0, 1.0, 1e2, 1e4, 1e6, 1e8};
  double worst = 0.0, wmp = 0, wjp = 0, wkc = 0;
  int wmode = 0;
  for (size_t a = 0; a < 6; a++)
    for (size_t b = 0; b < 6; b++)
      for (size_t c = 0; c < 6; c++) {
        int mode = 0;
        double d = compare(v[a], v[b], kc[c], 5, &mode);
        if (d > worst) {
          worst = d;
          wmp = v[a];
          wjp = v[b];
          wkc = kc[c];
          wmode = mode;
        }
      }
  printf("determinant vs exact: max rel diff %.2e (Mp %g, Gamma_p %g, Kc %g, mode %d)\n", worst,
         wmp, wjp, wkc, wmode);
  ck_assert_msg(worst < 1e-10,
                "determinant vs dynamic stiffness: %.3e at Mp %g, Gamma_p %g, Kc %g, mode %d "
                "> 1e-10",
                worst, wmp, wjp, wkc, wmode);
}
END_TEST

/* Issue 12's case: Table 1's link with Jp = 3 kg m^2 (Gamma_p = 84.7) and
 * its cables.  Mode 1 is 0.0965305 Hz by FE and by the exact solution; the
 * determinant gave 4.45e-122 Hz when it started Brent from F(0) = 0 * inf. */
START_TEST(heavy_rotary_payload_mode1) {
  fm_model m = fm_test_table1(1, 100);
  m.jp = 3.0;
  fm_det_params p = fm_det_params_of(&m);
  double x[1], w[1];
  fm_error e = {0};
  ck_assert_int_eq(fm_det_roots(&p, 1, x, &e), FM_OK);
  fm_link l = fm_link_from_model(&m);
  int nrigid = 0;
  ck_assert_int_eq(fm_exact_modes(&l, 1, w, &nrigid, &e), FM_OK);
  double f = fm_det_hz(&m, x[0]), fx = w[0] / (2.0 * FM_PI);
  ck_assert_msg(fabs(f - fx) / fx < 1e-10, "mode 1: determinant %.10g Hz vs exact %.10g Hz", f,
                fx);
  ck_assert_msg(fabs(f - 0.0965305) < 1e-7, "mode 1: %.10g Hz vs 0.0965305 Hz (issue 12)", f);
}
END_TEST

static Suite *make(void) {
  Suite *s = suite_create("determinant");
  TCase *tc = tcase_create("against the exact solution");
  tcase_set_timeout(tc, 120);
  tcase_add_test(tc, determinant_equals_exact_solution);
  tcase_add_test(tc, heavy_rotary_payload_mode1);
  suite_add_tcase(s, tc);
  return s;
}

FM_RUN_SUITE(make)

/* test_fit.c -- the frequency fit of link unknowns (fm_fit.h): recovery of a
 * known pre-tension and hub stiffness, the identifiability flag, bounds. */
#include "fm_fit.h"
#include "fm_linkmodes.h"
#include "fm_test.h"

/* Table 1 steel with cables, t0 = 0.3 N, kt = 40 N m/rad, jm = 1e-4 kg m^2
 * (the "truth"), 100 elements. */
static fm_link truth(void) {
  fm_model m = fm_test_table1(1, 100);
  fm_link l = fm_link_from_model(&m);
  l.t0 = 0.3;
  l.kt = 40.0;
  l.jm = 1e-4;
  return l;
}

static fm_fit_problem measured(const fm_link *l, int nmodes) {
  fm_fit_problem p = fm_fit_problem_default();
  double hz[8];
  fm_error err = {0};
  ck_assert_msg(fm_link_frequencies(l, nmodes, hz, &err) == FM_OK, "%s", err.msg);
  p.nmeas = nmodes;
  for (int i = 0; i < nmodes; i++) {
    p.meas_hz[i] = hz[i];
    p.mode[i] = i + 1;
  }
  return p;
}

START_TEST(recovers_t0_kt) {
  fm_link t = truth();
  fm_fit_problem p = measured(&t, 3);
  p.npar = 2;
  p.par[0] = FM_FIT_T0;
  p.par[1] = FM_FIT_KT;
  fm_link start = t;
  start.t0 = 0.05;
  start.kt = 500.0;
  fm_fit_result r;
  fm_error err = {0};
  ck_assert_msg(fm_fit_link(&start, &p, &r, &err) == FM_OK, "%s", err.msg);
  ck_assert_msg(r.identifiable, "flagged: %s", r.why);
  double e0 = fabs(r.est[0] - 0.3) / 0.3, e1 = fabs(r.est[1] - 40.0) / 40.0;
  ck_assert_msg(e0 < 1e-6, "t0: fitted %.10g vs true 0.3 N, rel %.2e > tol 1e-6", r.est[0], e0);
  ck_assert_msg(e1 < 1e-6, "kt: fitted %.10g vs true 40 N m/rad, rel %.2e > tol 1e-6", r.est[1],
                e1);
  ck_assert_msg(r.cost < 1e-12, "sum r^2 at the truth %.3g > 1e-12", r.cost);
  ck_assert_msg(isfinite(r.se_prior[0]) && r.se_prior[0] > 0, "a-priori SE of t0 %g",
                r.se_prior[0]);
  ck_assert_msg(isfinite(r.se[0]), "a-posteriori SE of t0 with m = 3 > n = 2: %g", r.se[0]);
  ck_assert_msg(fabs(r.corr[1] - r.corr[2]) < 1e-12 && fabs(r.corr[0] - 1.0) < 1e-15,
                "correlation matrix symmetric with unit diagonal");
  ck_assert_msg(r.max_exact_diff < 1e-6, "FE vs exact at the estimates %.2e > 1e-6",
                r.max_exact_diff);
  ck_assert_msg(r.final_elements == 100 && r.search_elements < 100, "meshes: search %ld, final %ld",
                r.search_elements, r.final_elements);
}
END_TEST

START_TEST(one_measurement_two_unknowns) {
  fm_link t = truth();
  fm_fit_problem p = measured(&t, 1);
  p.npar = 2;
  p.par[0] = FM_FIT_T0;
  p.par[1] = FM_FIT_KT;
  p.restarts = 2;
  fm_fit_result r;
  fm_error err = {0};
  ck_assert_msg(fm_fit_link(&t, &p, &r, &err) == FM_OK, "%s", err.msg);
  ck_assert_msg(!r.identifiable, "1 measurement, 2 unknowns not flagged");
  ck_assert_msg(strstr(r.why, "fewer measurements"), "why: '%s'", r.why);
  ck_assert_msg(isnan(r.se[0]) && isnan(r.se_prior[1]), "no standard errors when flagged");
}
END_TEST

/* Two modes, and the hub inertia jm and mass mp that mode 1 and 2 barely
 * tell apart from each other in this range: J^T J singular or not, the
 * degenerate case of ei_scale with k in a no-cable link is zero column. */
START_TEST(zero_column_flagged) {
  fm_model m = fm_test_table1(0, 40);
  fm_link l = fm_link_from_model(&m); /* clamped: jm has no effect */
  fm_fit_problem p = measured(&l, 2);
  p.npar = 2;
  p.par[0] = FM_FIT_EI_SCALE;
  p.par[1] = FM_FIT_JM;
  p.restarts = 1;
  fm_fit_result r;
  fm_error err = {0};
  ck_assert_msg(fm_fit_link(&l, &p, &r, &err) == FM_OK, "%s", err.msg);
  ck_assert_msg(!r.identifiable && strstr(r.why, "jm"), "clamped hub: jm not flagged ('%s')",
                r.why);
}
END_TEST

START_TEST(bounds_respected) {
  fm_link t = truth();
  fm_fit_problem p = measured(&t, 3);
  p.npar = 2;
  p.par[0] = FM_FIT_T0;
  p.par[1] = FM_FIT_KT;
  p.lo[FM_FIT_KT] = 100.0; /* the truth (40) is outside */
  p.hi[FM_FIT_KT] = 1000.0;
  p.lo[FM_FIT_T0] = 0.0;
  p.hi[FM_FIT_T0] = 0.2; /* and so is t0 = 0.3 */
  p.restarts = 4;
  fm_fit_result r;
  fm_error err = {0};
  ck_assert_msg(fm_fit_link(&t, &p, &r, &err) == FM_OK, "%s", err.msg);
  ck_assert_msg(r.est[0] >= 0.0 && r.est[0] <= 0.2, "t0 = %g outside [0, 0.2]", r.est[0]);
  ck_assert_msg(r.est[1] >= 100.0 && r.est[1] <= 1000.0, "kt = %g outside [100, 1000]", r.est[1]);
  ck_assert_msg(r.at_bound[0] != 0 || r.at_bound[1] != 0, "no bound active (t0 %g, kt %g)",
                r.est[0], r.est[1]);
  for (int k = 0; k < r.nminima; k++)
    ck_assert_msg(r.minima[k].v[1] >= 100.0 && r.minima[k].v[1] <= 1000.0,
                  "search minimum %d: kt = %g outside", k, r.minima[k].v[1]);
  /* the t0 bound is kept below the critical pre-tension */
  p = measured(&t, 3);
  p.npar = 1;
  p.par[0] = FM_FIT_T0;
  p.lo[FM_FIT_T0] = 0.0;
  p.hi[FM_FIT_T0] = 1e6;
  p.restarts = 0;
  ck_assert_msg(fm_fit_link(&t, &p, &r, &err) == FM_OK, "%s", err.msg);
  double tc;
  ck_assert(fm_link_t0_critical(&t, &tc, &err) == FM_OK);
  ck_assert_msg(r.hi[0] < tc, "t0 upper bound %g not below the critical %g N", r.hi[0], tc);
  ck_assert_msg(r.nwarn > 0, "lowering the t0 bound is not reported");
}
END_TEST

START_TEST(bad_problems) {
  fm_link t = truth();
  fm_fit_problem p = measured(&t, 2);
  fm_fit_result r;
  fm_error err = {0};
  p.npar = 1;
  p.par[0] = FM_FIT_KT;
  p.lo[FM_FIT_KT] = 10;
  p.hi[FM_FIT_KT] = 5;
  ck_assert_int_eq(fm_fit_link(&t, &p, &r, &err), FM_EINPUT);
  ck_assert_msg(strstr(err.msg, "lo < hi"), "%s", err.msg);
  memset(&err, 0, sizeof err);
  p = measured(&t, 2);
  p.npar = 1;
  p.par[0] = FM_FIT_KT;
  p.meas_hz[1] = -3;
  ck_assert_int_eq(fm_fit_link(&t, &p, &r, &err), FM_EINPUT);
  memset(&err, 0, sizeof err);
  fm_model m = fm_test_table1(0, 20);
  fm_link nc = fm_link_from_model(&m);
  p = measured(&nc, 1);
  p.npar = 1;
  p.par[0] = FM_FIT_T0;
  ck_assert_int_eq(fm_fit_link(&nc, &p, &r, &err), FM_EINPUT);
  ck_assert_msg(strstr(err.msg, "needs a link with cables"), "%s", err.msg);
}
END_TEST

static Suite *make(void) {
  Suite *s = suite_create("fit");
  TCase *tc = tcase_create("fit");
  tcase_set_timeout(tc, 120);
  tcase_add_test(tc, recovers_t0_kt);
  tcase_add_test(tc, one_measurement_two_unknowns);
  tcase_add_test(tc, zero_column_flagged);
  tcase_add_test(tc, bounds_respected);
  tcase_add_test(tc, bad_problems);
  suite_add_tcase(s, tc);
  return s;
}

FM_RUN_SUITE(make)

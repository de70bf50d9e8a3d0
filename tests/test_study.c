/* test_study.c -- the studies against independent references: the observed
 * order of convergence, the paper's Sect. 5 findings from the computed sweep
 * data, the completeness of the hub participation, the validation report. */
#include "fm_studyio.h"
#include "fm_test.h"

#include <string.h>

/* Acceptance: observed order in [3.8, 4.2] for modes 1-5 on the meshes where
 * discretization dominates (past the pre-asymptotic 4 -> 8 step of mode 5, and
 * short of round-off). */
START_TEST(converge_order) {
  fm_model m = fm_test_table1(1, 100);
  fm_converge_result *r = NULL;
  fm_error e = {0};
  ck_assert_int_eq(fm_converge(&m, 4, 4096, 5, 1e-6, NULL, NULL, &r, &e), FM_OK);
  ck_assert_int_eq(r->nmeshes, 11);
  int checked = 0;
  for (int i = 2; i < r->nmeshes; i++)
    for (int j = 0; j < 5; j++) {
      double o = r->order[(size_t)i * 5 + (size_t)j];
      if (!isfinite(o))
        continue;
      ck_assert_msg(o > 3.8 && o < 4.2, "mode %d, %ld elements: observed order %.3f not in [3.8, 4.2]",
                    j + 1, r->elements[i], o);
      checked++;
    }
  ck_assert_msg(checked >= 35, "only %d orders in the discretization range", checked);
  /* round-off is flagged on the finest meshes for the lowest mode */
  ck_assert_msg(r->roundoff[(size_t)(r->nmeshes - 1) * 5], "4096 elements, mode 1 not at round-off");
  ck_assert_msg(r->recommended == 64 && r->predicted > 32 && r->predicted <= 64,
                "recommended %ld, predicted %ld (want 64, 33..64 for tol 1e-6)", r->recommended,
                r->predicted);
  fm_converge_result_free(r);
}
END_TEST

/* d ln f / d ln p at the deck's value, from the sweep's own data (central
 * difference on a +-1 % sweep). */
static void elasticity(fm_param p, double e[3]) {
  fm_model m = fm_test_table1(1, 100);
  double v0 = fm_param_get(&m, p), v[2] = {0.99 * v0, 1.01 * v0}, fe[6], an[6];
  fm_error err = {0};
  ck_assert_int_eq(fm_sweep(&m, p, v, 2, 3, NULL, NULL, fe, an, &err), FM_OK);
  for (int j = 0; j < 3; j++)
    e[j] = (log(fe[3 + j]) - log(fe[j])) / (log(v[1]) - log(v[0]));
}

/* Sect. 5: all three frequencies fall with Mp and Gamma_p and rise with K;
 * mode 1 depends mostly on Gamma_p, most so in [0, 1]; modes 2 and 3 mostly
 * on Mp and K. */
START_TEST(sweep_findings) {
  fm_model m = fm_test_table1(1, 100);
  const fm_param ps[3] = {FM_P_MP, FM_P_GAMMA, FM_P_K};
  const double top[3] = {2.0, 2.0, 10000.0};
  for (int q = 0; q < 3; q++) {
    double v[21], fe[63], an[63];
    for (int i = 0; i < 21; i++)
      v[i] = top[q] * i / 20.0;
    fm_error e = {0};
    ck_assert_int_eq(fm_sweep(&m, ps[q], v, 21, 3, NULL, NULL, fe, an, &e), FM_OK);
    for (int i = 1; i < 21; i++)
      for (int j = 0; j < 3; j++) {
        double d = fe[3 * i + j] - fe[3 * (i - 1) + j];
        ck_assert_msg(q == 2 ? d > 0 : d < 0, "%s: mode %d does not %s between %g and %g",
                      fm_param_name(ps[q]), j + 1, q == 2 ? "rise" : "fall", v[i - 1], v[i]);
        ck_assert_msg(fabs(fe[3 * i + j] - an[3 * i + j]) < 1e-6 * an[3 * i + j],
                      "FE and determinant differ at %s = %g", fm_param_name(ps[q]), v[i]);
      }
    if (q == 1) { /* mode 1 falls faster over Gamma_p in [0, 1] than in [1, 2] */
      double first = fe[0] - fe[3 * 10], second = fe[3 * 10] - fe[3 * 20];
      ck_assert_msg(first > 5 * second, "mode 1 drop over Gamma_p: [0,1] %.4f Hz, [1,2] %.4f Hz",
                    first, second);
    }
  }
  double em[3], eg[3], ek[3];
  elasticity(FM_P_MP, em);
  elasticity(FM_P_GAMMA, eg);
  elasticity(FM_P_K, ek);
  ck_assert_msg(fabs(eg[0]) > 10 * fabs(em[0]) && fabs(eg[0]) > 10 * fabs(ek[0]),
                "mode 1 sensitivities: Gamma_p %.4f, Mp %.4f, K %.4f", eg[0], em[0], ek[0]);
  for (int j = 1; j < 3; j++)
    ck_assert_msg(fabs(em[j]) > fabs(eg[j]) && fabs(ek[j]) > fabs(eg[j]),
                  "mode %d sensitivities: Mp %.4f, K %.4f, Gamma_p %.4f", j + 1, em[j], ek[j],
                  eg[j]);
}
END_TEST

/* The effective inertias of all modes of the FE model sum to its rigid rotary
 * inertia about the hub, rho L^3/3 + mp L^2 + Jp, less the root element's
 * share, which vanishes like h^3: checked on 40 and 80 elements. */
static double completeness_gap(long nel) {
  fm_model m = fm_test_table1(1, nel);
  int k = 2 * (int)nel; /* all of them */
  m.modes = k;
  fm_solve_opts o = fm_solve_opts_default(k);
  o.solver = FM_SOLVER_DENSE;
  fm_modal_result *r = NULL;
  fm_error e = {0};
  ck_assert_int_eq(fm_run_modal(&m, &o, &r, &e), FM_OK);
  double *g = malloc((size_t)k * sizeof *g), *me = malloc((size_t)k * sizeof *me), total, sum = 0;
  fm_hub_participation(r->sys, r->modes, g, me, &total);
  for (int j = 0; j < k; j++)
    sum += me[j];
  double want = m.rho * pow(m.length, 3) / 3.0 + m.mp * m.length * m.length + m.jp;
  ck_assert_msg(fabs(total - want) < 1e-13 * want, "r^T M r = %.17g, want %.17g", total, want);
  free(g);
  free(me);
  fm_modal_result_free(r);
  return (total - sum) / total;
}

START_TEST(participation_complete) {
  double g40 = completeness_gap(40), g80 = completeness_gap(80);
  ck_assert_msg(g40 > 0 && g40 < 1e-5, "40 elements: sum of effective inertias %.3e short", g40);
  ck_assert_msg(g80 > 0 && g80 < g40 / 6.0, "80 elements: gap %.3e, not ~h^3 below %.3e", g80, g40);
}
END_TEST

/* The shipped data validate: every computed value within the printed
 * precision but the known misprint; Eq. 36 gives 8.62 rad/s = 1.372 Hz. */
START_TEST(validate_shipped) {
  fm_validation *v = NULL;
  fm_error e = {0};
  ck_assert_msg(fm_validate(FM_MESHES, FM_TESTDATA "/paper_reference.csv", &v, &e) == FM_OK, "%s",
                e.msg);
  ck_assert_msg(v->failures == 0, "%d values outside the printed precision", v->failures);
  int known = 0, eq36 = 0;
  for (int i = 0; i < v->n; i++) {
    known += v->rows[i].status == FM_V_KNOWN;
    if (strstr(v->rows[i].what, "Eq. 36")) {
      eq36 = 1;
      ck_assert_msg(fabs(v->rows[i].ours - 1.372) < 5e-4, "Eq. 36: %.5f Hz", v->rows[i].ours);
    }
  }
  ck_assert_msg(known == 1 && eq36, "known exceptions %d (want 1), Eq. 36 row %d", known, eq36);
  /* chi of Eq. 37 from the FE frequencies: steel mode 1 (2.7242 - 1.0446)/1.0446 */
  ck_assert_msg(fabs(v->chi[0][0] - (2.724224 - 1.044648) / 1.044648) < 1e-5, "chi steel 1 %.6f",
                v->chi[0][0]);
  char *json = fm_render_validation(v, FM_FMT_JSON);
  ck_assert(json && strstr(json, "\"failures\":\t0"));
  free(json);
  fm_validation_free(v);
}
END_TEST

static Suite *suite(void) {
  Suite *s = suite_create("study");
  TCase *t = tcase_create("core");
  tcase_set_timeout(t, 120);
  tcase_add_test(t, converge_order);
  tcase_add_test(t, sweep_findings);
  tcase_add_test(t, participation_complete);
  tcase_add_test(t, validate_shipped);
  suite_add_tcase(s, t);
  return s;
}
FM_RUN_SUITE(suite)

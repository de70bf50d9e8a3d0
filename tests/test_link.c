/* test_link.c -- the extended link's FE model (segments, points, hub
 * compliance, payload offset, pre-tension, axial flexibility) against the
 * exact dynamic-stiffness solution, the paper's model in every limit, the
 * classical pinned-free link with hub inertia, and the buckling check. */
#include "fm_exact.h"
#include "fm_linkmodes.h"
#include "fm_run.h"
#include "fm_test.h"

#include <stdio.h>
#include <string.h>

/* Table 1 with cables as a link of nseg equal segments, el elements each. */
static fm_link table1(int nseg, long el) {
  fm_model m = fm_test_table1(1, el);
  fm_link l = fm_link_from_model(&m);
  l.nseg = nseg;
  for (int s = 0; s < nseg; s++) {
    l.seg[s] = l.seg[0];
    l.seg[s].length = 0.6 / nseg;
    l.seg[s].elements = el;
  }
  return l;
}

static fm_link_result *run(const fm_link *l, int nmodes) {
  fm_link_result *r = NULL;
  fm_error e = {0};
  ck_assert_msg(fm_run_link(l, nmodes, &r, &e) == FM_OK, "fm_run_link: %s", e.msg);
  return r;
}

/* Acceptance: each option in its limit (T0 = 0, kt -> infinity, zero offset,
 * one segment as three) gives the base model's FE frequencies to 1e-9. */
START_TEST(limits_reproduce_paper) {
  fm_model m = fm_test_table1(1, 102);
  fm_solve_opts so = fm_solve_opts_default(5);
  fm_modal_result *base = NULL;
  fm_error e = {0};
  ck_assert_int_eq(fm_run_modal(&m, &so, &base, &e), FM_OK);
  for (int c = 0; c < 4; c++) {
    fm_link l = table1(c == 3 ? 3 : 1, c == 3 ? 34 : 102);
    if (c == 0)
      l.t0 = 0.0;
    if (c == 1) {
      l.kt = 1e12;
      l.jm = 1e-4;
    }
    if (c == 2)
      l.ex = l.ey = 0.0;
    fm_link_result *r = run(&l, 5);
    for (int j = 0; j < 5; j++)
      ck_assert_msg(fabs(r->fe_hz[j] / base->fe_hz[j] - 1) < 1e-9, "case %d mode %d: %.12g vs %.12g",
                    c, j + 1, r->fe_hz[j], base->fe_hz[j]);
    fm_link_result_free(r);
  }
  fm_modal_result_free(base);
}
END_TEST

/* Acceptance: FE against the exact solution better than 1e-6 for modes 1-5
 * at 100 elements per segment, and the FE Sturm count equals the
 * Wittrick-Williams count, for every option and their combination. */
START_TEST(fe_matches_exact) {
  fm_link l = table1(1, 100);
  const char *what = "";
  switch (_i) {
  case 0:
    what = "pre-tension 0.3 N, rigid axial";
    l.t0 = 0.3;
    break;
  case 1:
    what = "pre-tension 0.3 N, EA = 4.3e6 N";
    l.t0 = 0.3;
    l.seg[0].ea = 4.3e6;
    break;
  case 2:
    what = "hub spring kt = 50 N m/rad, jm = 1e-4";
    l.kt = 50.0;
    l.jm = 1e-4;
    break;
  case 3:
    what = "free hub, jm = 1e-4";
    l.kt = 0.0;
    l.jm = 1e-4;
    break;
  case 4:
    what = "payload offset (0.01, 0.005) m, EA finite";
    l.ex = 0.01;
    l.ey = 0.005;
    l.seg[0].ea = 4.3e6;
    break;
  case 5:
    what = "payload offset (0.01, 0.005) m, rigid axial";
    l.ex = 0.01;
    l.ey = 0.005;
    break;
  case 6:
    what = "stepped: three segments, mid-span mass and spring";
    l = table1(3, 100);
    l.seg[1].ei = 0.3;
    l.seg[1].rho = 0.2;
    l.seg[2].ei = 0.1;
    l.seg[2].rho = 0.12;
    l.npts = 1;
    l.pts[0] = (fm_point){0.3, 0.005, 1e-6, 50.0};
    break;
  default:
    what = "everything: steps, points, hub spring, offset, pre-tension, EA";
    l = table1(3, 100);
    l.seg[1].ei = 0.3;
    l.seg[1].rho = 0.2;
    l.seg[1].ea = 6e6;
    l.seg[0].ea = 4.3e6;
    l.seg[2].ei = 0.1;
    l.seg[2].rho = 0.12;
    l.npts = 2;
    l.pts[0] = (fm_point){0.3, 0.005, 1e-6, 50.0};
    l.pts[1] = (fm_point){0.45, 0.002, 0.0, 0.0};
    l.kt = 50.0;
    l.jm = 1e-4;
    l.ex = 0.01;
    l.ey = 0.005;
    l.t0 = 0.2;
    break;
  }
  fm_link_result *r = run(&l, 5);
  for (int j = 0; j < 5; j++) {
    if (r->ex_hz[j] == 0.0) {
      ck_assert_msg(r->fe_hz[j] == 0.0, "%s: exact rigid mode, FE %.3g Hz", what, r->fe_hz[j]);
      continue;
    }
    ck_assert_msg(fabs(r->rel_diff[j]) < 1e-6, "%s, mode %d: FE %.10g, exact %.10g Hz (%.2e)",
                  what, j + 1, r->fe_hz[j], r->ex_hz[j], r->rel_diff[j]);
  }
  ck_assert_msg(r->sturm_fe == 5 && r->ww_count == 5, "%s: Sturm %ld, W-W %ld", what, r->sturm_fe,
                r->ww_count);
  ck_assert_msg(r->checks_ok, "%s: checks failed (%s)", what, r->nwarn ? r->warn[0] : "");
  fm_link_result_free(r);
}
END_TEST

/* Classical reference: the pinned-free beam whose hinge carries a rotary
 * inertia J (G = J/(rho L^3), x = beta L):
 *   (cos x sinh x - sin x cosh x) - G x^3 (1 + cos x cosh x) = 0,
 * limits tan x = tanh x (G = 0; Blevins, Formulas for Natural Frequency and
 * Mode Shape, Table 8-1) and 1 + cos x cosh x = 0 (G -> infinity).  Solved
 * here by bisection; the FE model (free hub, no payload, no cables, 200
 * elements) has one rigid mode and its elastic modes at these roots (1e-8). */
static double pinned_inertia(double x, double g) {
  return (cos(x) * sinh(x) - sin(x) * cosh(x)) / cosh(x) - g * x * x * x * (1.0 / cosh(x) + cos(x));
}

START_TEST(pinned_free_hub_inertia) {
  const double gs[3] = {0.1, 1.0, 10.0};
  for (int gi = 0; gi < 3; gi++) {
    fm_model m = fm_test_table1(0, 200);
    fm_link l = fm_link_from_model(&m);
    l.mp = l.jp = 0.0;
    l.kt = 0.0;
    l.jm = gs[gi] * m.rho * pow(m.length, 3);
    fm_link_result *r = run(&l, 4);
    ck_assert_msg(r->nrigid_fe == 1 && r->nrigid_ex == 1 && r->fe_hz[0] == 0.0,
                  "G %g: rigid modes FE %d exact %d", gs[gi], r->nrigid_fe, r->nrigid_ex);
    double lo = 0.5;
    for (int k = 1; k < 4; k++) {
      /* next sign change of the scaled equation on a fine grid, then bisection */
      double a = lo, fa = pinned_inertia(a, gs[gi]), b = a;
      for (b = a + 0.01;; b += 0.01) {
        double fb = pinned_inertia(b, gs[gi]);
        if ((fa < 0) != (fb < 0))
          break;
        a = b;
        fa = fb;
      }
      for (int it = 0; it < 200; it++) {
        double c = 0.5 * (a + b), fc = pinned_inertia(c, gs[gi]);
        if ((fa < 0) == (fc < 0)) {
          a = c;
          fa = fc;
        } else
          b = c;
      }
      double x = 0.5 * (a + b), hz = x * x * sqrt(m.ei / m.rho) / (m.length * m.length) / (2 * FM_PI);
      ck_assert_msg(fabs(r->fe_hz[k] / hz - 1) < 1e-8 && fabs(r->ex_hz[k] / hz - 1) < 1e-10,
                    "G %g elastic mode %d: FE %.10g, exact %.10g, classical %.10g Hz (x = %.10f)",
                    gs[gi], k, r->fe_hz[k], r->ex_hz[k], hz, x);
      lo = b + 1e-6;
    }
    fm_link_result_free(r);
  }
}
END_TEST

/* Buckling: a pre-tension above the critical one is refused with a clear
 * message; just below it mode 1 drops toward zero (f1 ~ sqrt(1 - T0/Tc)). */
START_TEST(buckling_check) {
  fm_link l = table1(1, 100);
  double tc = 0;
  fm_error e = {0};
  ck_assert_int_eq(fm_link_t0_critical(&l, &tc, &e), FM_OK);
  /* the compression at Tc is close to the clamped-free Euler load pi^2 EI/(4 L^2)
   * (the cables' string stiffness holds the tip, so it can be higher) */
  double l0 = sqrt(0.37), pcr = FM_PI * FM_PI * 0.1775 / (4 * 0.36);
  ck_assert_msg(tc > 0 && 2 * tc * 0.6 / l0 > 0.9 * pcr, "critical T0 %.6g N, compression %.6g N, "
                "Euler %.6g N", tc, 2 * tc * 0.6 / l0, pcr);
  l.t0 = 1.01 * tc;
  fm_link_result *r = NULL;
  memset(&e, 0, sizeof e);
  ck_assert_int_eq(fm_run_link(&l, 5, &r, &e), FM_EINPUT);
  ck_assert_ptr_nonnull(strstr(e.msg, "buckles the link"));
  ck_assert_ptr_nonnull(strstr(e.msg, "critical pre-tension"));
  double f[3];
  const double frac[3] = {1e-6, 0.99, 0.999};
  for (int i = 0; i < 3; i++) {
    l.t0 = frac[i] * tc;
    r = run(&l, 5);
    f[i] = r->fe_hz[0];
    /* near buckling f1^2 ~ (1 - T0/Tc): the FE's own Tc error is amplified
     * by 1/(1 - T0/Tc), so the agreement is looser there */
    double tol = frac[i] < 0.5 ? 1e-6 : 1e-6 / (1 - frac[i]);
    ck_assert_msg(fabs(r->rel_diff[0]) < tol, "T0 = %g Tc: FE %.8g exact %.8g", frac[i],
                  r->fe_hz[0], r->ex_hz[0]);
    fm_link_result_free(r);
  }
  ck_assert_msg(f[1] < 0.3 * f[0] && f[2] < 0.35 * f[1],
                "f1 = %.6g, %.6g, %.6g Hz at T0 = 0, 0.99, 0.999 Tc: not dropping toward zero",
                f[0], f[1], f[2]);
}
END_TEST

/* With T0 = 0 and the real EA the one-taut-cable kc is softened only
 * slightly (the link shortens under the cable's pull): a small, non-zero
 * difference from the rigid-axial model. */
START_TEST(axial_flexibility_small) {
  fm_link rigid = table1(1, 100), flex = rigid;
  flex.seg[0].ea = 4.3e6;
  fm_link_result *a = run(&rigid, 3), *b = run(&flex, 3);
  for (int j = 0; j < 3; j++) {
    double d = b->fe_hz[j] / a->fe_hz[j] - 1;
    ck_assert_msg(d < 0 && d > -1e-3, "mode %d: EA changes f by %.3e", j + 1, d);
  }
  fm_link_result_free(a);
  fm_link_result_free(b);
}
END_TEST

static Suite *suite(void) {
  Suite *s = suite_create("link");
  TCase *tc = tcase_create("core");
  tcase_set_timeout(tc, 300);
  tcase_add_test(tc, limits_reproduce_paper);
  tcase_add_loop_test(tc, fe_matches_exact, 0, 8);
  tcase_add_test(tc, pinned_free_hub_inertia);
  tcase_add_test(tc, buckling_check);
  tcase_add_test(tc, axial_flexibility_small);
  suite_add_tcase(s, tc);
  return s;
}

FM_RUN_SUITE(suite)

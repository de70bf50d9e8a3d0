/* test_analytic.c -- the frequency determinant and its Wittrick-Williams
 * root count, against classical beam tables and against each other. */
#include "fm_analytic.h"
#include "fm_test.h"

static void roots_match(fm_det_params p, const double *want, int n, double tol, const char *what) {
  double x[16];
  fm_error e = {0};
  ck_assert_int_eq(fm_det_roots(&p, n, x, &e), FM_OK);
  for (int i = 0; i < n; i++)
    ck_assert_msg(fabs(x[i] - want[i]) <= tol * want[i], "%s root %d: bL %.12f vs table %.12f, tol %g",
                  what, i + 1, x[i], want[i], tol);
}

/* Clamped-free beam: 1 + cos x cosh x = 0 (Blevins, Table 8-1). */
START_TEST(cantilever_roots) {
  fm_det_params p = {0, 0, 0};
  const double want[3] = {1.8751040687, 4.6940911330, 7.8547574382};
  roots_match(p, want, 3, 1e-10, "cantilever");
}
END_TEST

/* Clamped-pinned limit (stiff tip spring): tan x = tanh x (Blevins, Table
 * 8-1: 3.9266023, 7.0685827, 10.2101761).  The roots are computed here by
 * Newton on sin x - cos x tanh x from (n + 1/4) pi, in long double, not
 * taken from a table of too few digits.  The tip spring Kc = 1e12 (not
 * infinite) lowers them by 0.12 x^3/Kc relative (measured: 7.3e-12 for root
 * 1); the tolerance is 1e-12 + 0.25 x^3/Kc, so the old literal 7.0685827500
 * (6e-10 off) fails it. */
static double tan_tanh_root(int n) {
  long double x = (n + 0.25L) * 3.14159265358979323846264338327950288L;
  for (int it = 0; it < 50; it++) {
    long double t = tanhl(x), f = sinl(x) - cosl(x) * t;
    long double df = cosl(x) + sinl(x) * t - cosl(x) * (1.0L - t * t);
    long double dx = f / df;
    x -= dx;
    if (fabsl(dx) < 1e-30L)
      break;
  }
  return (double)x;
}

START_TEST(clamped_pinned_limit) {
  fm_det_params p = {0, 0, 1e12};
  double want[3];
  for (int i = 0; i < 3; i++)
    want[i] = tan_tanh_root(i + 1);
  /* the classical digits, as a check on the Newton roots themselves */
  ck_assert_msg(fabs(want[1] - 7.0685827456) < 1e-10 && fabs(want[2] - 10.2101761228) < 1e-10,
                "tan x = tanh x roots %.12f %.12f vs 7.0685827456 10.2101761228", want[1],
                want[2]);
  double x[3];
  fm_error e = {0};
  ck_assert_int_eq(fm_det_roots(&p, 3, x, &e), FM_OK);
  for (int i = 0; i < 3; i++) {
    double shift = 0.25 * want[i] * want[i] * want[i] / 1e12; /* the finite spring's */
    ck_assert_msg(fabs(x[i] - want[i]) <= (1e-12 + shift) * want[i],
                  "clamped-pinned root %d: bL %.15f vs tan x = tanh x (Newton) %.15f, rel %.2e "
                  "> tol 1e-12 + %.1e (Kc = 1e12)",
                  i + 1, x[i], want[i], fabs(x[i] / want[i] - 1), shift);
  }
}
END_TEST

/* Clamped beam with a tip mass equal to the beam mass: bL = 1.24792
 * (Blevins, Table 8-8, M/(mL) = 1). */
/* The same root to full precision, by bisection on the classical frequency
 * equation of a cantilever with a tip mass ratio M = 1 (Blevins, Table 8-8):
 * 1 + cos x cosh x + M x (cos x sinh x - sin x cosh x) = 0. */
static double tip_mass_root(double mr) {
  double a = 1.0, b = 1.6;
  for (int it = 0; it < 200; it++) {
    double x = 0.5 * (a + b);
    double f = 1 + cos(x) * cosh(x) + mr * x * (cos(x) * sinh(x) - sin(x) * cosh(x));
    double fa = 1 + cos(a) * cosh(a) + mr * a * (cos(a) * sinh(a) - sin(a) * cosh(a));
    if ((f > 0) == (fa > 0))
      a = x;
    else
      b = x;
  }
  return 0.5 * (a + b);
}

START_TEST(tip_mass_ratio_one) {
  fm_det_params p = {1.0, 0, 0};
  const double want[1] = {1.24792};
  roots_match(p, want, 1, 2e-5, "tip mass (Blevins' 6 digits)");
  const double exact[1] = {tip_mass_root(1.0)};
  roots_match(p, exact, 1, 1e-12, "tip mass (frequency equation bisected in the test)");
}
END_TEST

/* REFERENCE.md's independently recomputed frequencies (brackets), Hz. */
START_TEST(paper_cases_recomputed) {
  const double want[2][5] = {{1.044648, 3.124261, 13.10975, 32.16572, 60.13369},
                             {2.724224, 6.935316, 14.37799, 32.53828, 60.28499}};
  for (int c = 0; c < 2; c++) {
    fm_model m = fm_test_table1(c, 100);
    fm_det_params p = fm_det_params_of(&m);
    double x[5];
    fm_error e = {0};
    ck_assert_int_eq(fm_det_roots(&p, 5, x, &e), FM_OK);
    for (int i = 0; i < 5; i++) {
      double f = fm_det_hz(&m, x[i]);
      ck_assert_msg(fabs(f - want[c][i]) <= 6e-7 * want[c][i] + 5e-7,
                    "steel %s mode %d: %.7f Hz vs REFERENCE %.7g", c ? "cable" : "no cable",
                    i + 1, f, want[c][i]);
    }
  }
}
END_TEST

/* The count agrees with sign changes of F on a fine grid (which can only
 * miss roots, never invent them), for several parameter sets. */
START_TEST(count_matches_sign_changes) {
  const fm_det_params ps[4] = {{0, 0, 0}, {0.1016, 0.0999, 0}, {0.1016, 0.0999, 121.7}, {2, 3, 5e3}};
  for (int c = 0; c < 4; c++) {
    long sc = 0;
    double prev = fm_det_eval(&ps[c], 1e-3);
    for (double x = 2e-3; x < 300.0; x += 1e-3) {
      double f = fm_det_eval(&ps[c], x);
      sc += (f > 0) != (prev > 0);
      prev = f;
    }
    long ww = fm_det_count(&ps[c], 300.0);
    ck_assert_msg(ww == sc, "case %d: W-W count %ld, sign changes %ld below bL = 300", c, ww, sc);
  }
}
END_TEST

/* 1000 roots of the steel link with cables: each root is where the count
 * steps from i-1 to i, F vanishes there, and the roots are increasing. */
START_TEST(thousand_roots_none_missed) {
  fm_model m = fm_test_table1(1, 100);
  fm_det_params p = fm_det_params_of(&m);
  static double x[1000];
  fm_error e = {0};
  ck_assert_int_eq(fm_det_roots(&p, 1000, x, &e), FM_OK);
  for (int i = 0; i < 1000; i++) {
    double lo = x[i] * (1 - 1e-10), hi = x[i] * (1 + 1e-10);
    ck_assert_msg(fm_det_count(&p, lo) == i && fm_det_count(&p, hi) == i + 1,
                  "root %d at bL %.15g: count below %ld, above %ld, want %d and %d", i + 1, x[i],
                  fm_det_count(&p, lo), fm_det_count(&p, hi), i, i + 1);
    if (i)
      ck_assert_msg(x[i] > x[i - 1], "roots %d, %d not increasing", i, i + 1);
  }
  /* At high frequency the payload's mass and inertia hold the tip still: the
   * link tends to clamped-clamped (cos x cosh x = 1, x -> (j + 1/2) pi), and
   * two modes belong to the payload, so root i tends to (i - 3/2) pi. */
  double asym = (1000 - 1.5) * 3.14159265358979323846;
  ck_assert_msg(fabs(x[999] - asym) < 1e-2, "root 1000 at %.9f, asymptote %.9f", x[999], asym);
}
END_TEST

static Suite *suite(void) {
  Suite *s = suite_create("analytic");
  TCase *t = tcase_create("core");
  tcase_add_test(t, cantilever_roots);
  tcase_add_test(t, clamped_pinned_limit);
  tcase_add_test(t, tip_mass_ratio_one);
  tcase_add_test(t, paper_cases_recomputed);
  tcase_add_test(t, count_matches_sign_changes);
  tcase_add_test(t, thousand_roots_none_missed);
  suite_add_tcase(s, t);
  return s;
}
FM_RUN_SUITE(suite)

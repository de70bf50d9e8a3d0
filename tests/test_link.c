/* test_link.c -- the extended link's FE model (segments, points, hub
 * compliance, payload offset, pre-tension, axial flexibility) against the
 * exact dynamic-stiffness solution, the paper's model in every limit, the
 * classical pinned-free link with hub inertia, and the buckling check. */
#include "fm_analytic.h"
#include "fm_exact.h"
#include "fm_linkmodes.h"
#include "fm_run.h"
#include "fm_test.h"

#include <lapacke.h>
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
  /* README "Verified" (the exact solution's digits; the dynamic-stiffness
   * method shares no code with the FE, and its nodal inputs, the payload's
   * mass and the cables' stiffness, are checked by hand and by a
   * finite-difference Hessian in this file); 0: rigid */
  static const double readme[8][5] = {
      {2.688204, 8.482394, 15.857736, 32.750244, 60.210738},
      {2.688204, 8.482394, 15.857736, 32.750244, 60.210738},
      {2.712322, 5.392933, 14.137516, 31.789882, 60.122202},
      {0, 2.808098, 13.869934, 30.799239, 59.821787},
      {2.722239, 6.925304, 14.389753, 32.551709, 60.297428},
      {2.722267, 6.926513, 14.390504, 32.551910, 60.297506},
      {2.368545, 7.796517, 14.848039, 30.958570, 58.677274},
      {2.335053, 6.912904, 15.041903, 29.501465, 57.189047}};
  for (int j = 0; j < 5; j++)
    ck_assert_msg(fabs(r->ex_hz[j] - readme[_i][j]) <= 5e-7 * (1 + readme[_i][j]),
                  "%s, mode %d: exact %.7f Hz vs README %.6f", what, j + 1, r->ex_hz[j],
                  readme[_i][j]);
  for (int j = 0; j < 5; j++) {
    if (r->ex_hz[j] == 0.0) {
      ck_assert_msg(r->fe_hz[j] == 0.0, "%s: exact rigid mode, FE %.3g Hz", what, r->fe_hz[j]);
      continue;
    }
    ck_assert_msg(fabs(r->rel_diff[j]) < 1e-6, "%s, mode %d: FE %.10g, exact %.10g Hz (%.2e)",
                  what, j + 1, r->fe_hz[j], r->ex_hz[j], r->rel_diff[j]);
  }
  /* the README's "max rel. diff" column: the FE's discretization error */
  const double maxrel[8] = {1.1e-7, 1.1e-7, 1.1e-7, 1.1e-7, 1.1e-7, 1.1e-7, 1.3e-9, 1.1e-9};
  double worst = 0;
  for (int j = 0; j < 5; j++)
    worst = fmax(worst, fabs(r->rel_diff[j]));
  ck_assert_msg(fabs(worst - maxrel[_i]) <= 0.05 * maxrel[_i],
                "%s: max |FE - exact|/exact %.2e vs README %.1e", what, worst, maxrel[_i]);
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

/* ---- references that share no code with fem/link.c ----------------------- */

/* The payload's tip mass matrix derived here from its kinetic energy: its
 * centre at (L + u_L - ey theta_L, w_L + ex theta_L) to first order, so the
 * velocity is J (u', w', theta') with J = [1 0 -ey; 0 1 ex], and
 * T = 1/2 mp |J qdot|^2 + 1/2 Jp theta'^2: M = mp J^T J + diag(0, 0, Jp). */
START_TEST(tip_mass_by_hand) {
  const double off[3][2] = {{0.01, 0.005}, {-0.02, 0.0}, {0.0, -0.03}};
  for (int c = 0; c < 3; c++) {
    fm_link l = table1(1, 10);
    l.ex = off[c][0];
    l.ey = off[c][1];
    double jac[2][3] = {{1, 0, -l.ey}, {0, 1, l.ex}}, mt[9];
    fm_link_tip_mass(&l, mt);
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) {
        double want = l.mp * (jac[0][i] * jac[0][j] + jac[1][i] * jac[1][j]) +
                      (i == 2 && j == 2 ? l.jp : 0.0);
        ck_assert_msg(fabs(mt[3 * i + j] - want) <= 1e-15 * (l.mp + l.jp),
                      "offset (%g, %g): tip mass [%d][%d] %.17g vs mp J^T J + Jp %.17g", l.ex,
                      l.ey, i, j, mt[3 * i + j], want);
      }
  }
}
END_TEST

/* Clamped Euler-Bernoulli beam-column (rigid axial, clamped hub) under the
 * dead compression N, its tip held sideways by the spring kc and carrying
 * the 2x2 mass matrix Mt on (w, w').  With n = N/EI, s = sqrt(n^2 + 4 beta^4),
 * a = sqrt((s + n)/2), b = sqrt((s - n)/2) (a = b = beta when N = 0), the
 * clamped-root solutions are w = A (cosh bx - cos ax) + B (sinh bx - (b/a)
 * sin ax), and the boundary terms of 1/2 int (EI w''^2 - N w'^2) give at L
 *   EI w''          = omega^2 (Mt_tw w + Mt_tt w'),
 *   EI w''' + N w'  = kc w - omega^2 (Mt_ww w + Mt_wt w');
 * the 2x2 determinant (divided by cosh bL) as a function of x = beta L. */
typedef struct {
  double ei, rho, len, kc, mww, mwt, mtt, n;
} offset_beam;

static double offset_det(const offset_beam *b, double x) {
  double be = x / b->len, w2 = be * be * be * be * b->ei / b->rho, nn = b->n / b->ei;
  double sq = sqrt(nn * nn + 4 * be * be * be * be), a = sqrt(0.5 * (sq + nn));
  double c = sqrt(0.5 * (sq - nn)), L = b->len, ich = 1.0 / cosh(c * L), ch = 1.0;
  double sh = tanh(c * L), ca = cos(a * L) * ich, sa = sin(a * L) * ich, r = c / a;
  double w[2] = {ch - ca, sh - r * sa};
  double wp[2] = {c * sh + a * sa, c * ch - c * ca};
  double w2p[2] = {c * c * ch + a * a * ca, c * c * sh + a * c * sa};
  double w3p[2] = {c * c * c * sh - a * a * a * sa, c * c * c * ch + a * a * c * ca};
  double m[2][2];
  for (int j = 0; j < 2; j++) {
    m[0][j] = (b->ei * w2p[j] - w2 * (b->mwt * w[j] + b->mtt * wp[j])) / (b->ei * be * be);
    m[1][j] = (b->ei * w3p[j] + b->n * wp[j] - b->kc * w[j] +
               w2 * (b->mww * w[j] + b->mwt * wp[j])) /
              (b->ei * be * be * be);
  }
  return m[0][0] * m[1][1] - m[0][1] * m[1][0];
}

/* The first n roots in Hz: sign changes on a grid of x, then bisection. */
static void offset_roots(const offset_beam *b, int n, double *hz) {
  double a = 0.05, fa = offset_det(b, a);
  for (int k = 0; k < n;) {
    double x = a + 0.005, fx = offset_det(b, x);
    if ((fa < 0) != (fx < 0)) {
      double lo = a, hi = x, flo = fa;
      for (int it = 0; it < 200; it++) {
        double mid = 0.5 * (lo + hi), fm = offset_det(b, mid);
        if ((fm < 0) == (flo < 0)) {
          lo = mid;
          flo = fm;
        } else
          hi = mid;
      }
      double be = 0.5 * (lo + hi) / b->len;
      hz[k++] = be * be * sqrt(b->ei / b->rho) / (2 * FM_PI);
    }
    a = x;
    fa = fx;
  }
}

/* Acceptance (README "Verified", payload offset (0.01, 0.005) m, rigid
 * axial): FE and exact against the determinant above, which builds the
 * payload's mass from ex, ey itself.  The FE's discretization error is
 * 1.6e-11 (mode 1) .. 1.1e-7 (mode 5) at 100 elements: tolerances 10x per
 * mode; the exact solution agrees to 1.2e-12: tolerance 1e-11.
 * And the README's effect of a 20 mm offset along the link on f1 (-0.16 %). */
START_TEST(payload_offset_determinant) {
  const double readme[5] = {2.722267, 6.926513, 14.390504, 32.551910, 60.297506};
  const double off[3][2] = {{0.01, 0.005}, {0.02, 0.0}, {0.0, 0.0}};
  /* the FE's discretization error per mode (measured 1.6e-11 .. 1.1e-7), x10 */
  const double tfe[5] = {2e-10, 1.3e-8, 5.5e-8, 3e-7, 1.1e-6};
  double f1[3];
  for (int c = 0; c < 3; c++) {
    fm_link l = table1(1, 100);
    l.ex = off[c][0];
    l.ey = off[c][1];
    double l0 = sqrt(0.36 + 0.01);
    offset_beam b = {0.1775, 0.164, 0.6, 3700.0 * 0.01 / (l0 * l0), 0.01, 0.01 * l.ex,
                     0.01 * (l.ex * l.ex + l.ey * l.ey) + 3.537e-3, 0.0};
    double hz[5];
    offset_roots(&b, 5, hz);
    fm_link_result *r = run(&l, 5);
    for (int j = 0; j < 5; j++) {
      double efe = fabs(r->fe_hz[j] / hz[j] - 1), eex = fabs(r->ex_hz[j] / hz[j] - 1);
      printf("offset (%g, %g) mode %d: determinant %.9f Hz, FE rel %.1e, exact rel %.1e\n", l.ex,
             l.ey, j + 1, hz[j], efe, eex);
      ck_assert_msg(efe < tfe[j] && eex < 1e-11,
                    "offset (%g, %g) mode %d: FE %.9f, exact %.9f vs determinant %.9f Hz (rel "
                    "%.1e, %.1e; tol %.1e, 1e-11)",
                    l.ex, l.ey, j + 1, r->fe_hz[j], r->ex_hz[j], hz[j], efe, eex, tfe[j]);
      if (c == 0)
        ck_assert_msg(fabs(hz[j] - readme[j]) < 6e-7 * readme[j], "mode %d: determinant %.7f vs "
                      "README %.6f Hz", j + 1, hz[j], readme[j]);
    }
    f1[c] = hz[0];
    fm_link_result_free(r);
  }
  double shift = f1[1] / f1[2] - 1;
  printf("20 mm offset along the link: f1 %+.4f %%\n", 100 * shift);
  ck_assert_msg(fabs(shift - -0.0016) < 0.00005, "a 20 mm offset along the link moves f1 by "
                "%.4f %% (README: -0.16 %%)", 100 * shift);
}
END_TEST

/* Acceptance (README "Verified", pre-tension 0.3 N, rigid axial and EA =
 * 4.3e6 N): both cables taut, the link compressed by N = 2 T0 L/l0 and its
 * tip held by ks = 2 (k D^2/l0^2 + T0 L^2/l0^3) (the cables' linearisation,
 * checked against the true-length potential below); the beam-column
 * determinant written here against FE (tolerances 10x its measured
 * discretization error), exact (1e-11) and the README's digits.  With EA
 * both cables' axial pulls cancel: the same determinant holds to the same
 * tolerances (measured: identical digits). */
START_TEST(pretension_determinant) {
  const double readme[5] = {2.688204, 8.482394, 15.857736, 32.750244, 60.210738};
  const double tfe[5] = {2e-10, 1.3e-8, 5.5e-8, 3e-7, 1.1e-6};
  double t0 = 0.3, l0 = sqrt(0.37);
  offset_beam b = {0.1775, 0.164, 0.6,
                   2 * (3700.0 * 0.01 / (l0 * l0) + t0 * 0.36 / (l0 * l0 * l0)), 0.01, 0.0,
                   3.537e-3, 2 * t0 * 0.6 / l0};
  double hz[5];
  offset_roots(&b, 5, hz);
  for (int c = 0; c < 2; c++) {
    fm_link l = table1(1, 100);
    l.t0 = t0;
    if (c)
      l.seg[0].ea = 4.3e6;
    fm_link_result *r = run(&l, 5);
    for (int j = 0; j < 5; j++) {
      double efe = fabs(r->fe_hz[j] / hz[j] - 1), eex = fabs(r->ex_hz[j] / hz[j] - 1);
      printf("T0 0.3 N%s mode %d: determinant %.9f Hz, FE rel %.1e, exact rel %.1e\n",
             c ? " EA" : "", j + 1, hz[j], efe, eex);
      ck_assert_msg(efe < tfe[j] && eex < 1e-11,
                    "T0 = 0.3 N%s mode %d: FE %.9f, exact %.9f vs beam-column determinant %.9f "
                    "Hz (rel %.1e, %.1e)",
                    c ? ", EA = 4.3e6 N" : "", j + 1, r->fe_hz[j], r->ex_hz[j], hz[j], efe, eex);
      ck_assert_msg(fabs(r->ex_hz[j] - readme[j]) < 5e-7 * readme[j] + 5e-7,
                    "mode %d: exact %.7f vs README %.6f Hz", j + 1, r->ex_hz[j], readme[j]);
    }
    fm_link_result_free(r);
  }
}
END_TEST

/* The cables' potential with the true lengths, written here: cable j from
 * the anchor (0, y_j) turned with the hub by theta_0, i.e. at
 * (-y_j sin theta_0, y_j cos theta_0), to the tip (L + u_L, w_L);
 * V = sum_j k/2 (l_j - l_n)^2, l_n = l0 - T0/k, both cables when T0 > 0, the
 * +D one (as a two-sided spring) when T0 = 0.  Long double throughout. */
static long double cable_potential(const fm_link *l, const long double q[3]) {
  long double len = 0.6L, l0 = sqrtl(len * len + (long double)l->d * l->d);
  long double ln = l0 - (long double)l->t0 / l->k, v = 0.0L;
  for (int j = 0; j < (l->t0 > 0 ? 2 : 1); j++) {
    long double y = j == 0 ? l->d : -l->d;
    long double dx = len + q[0] + y * sinl(q[2]), dy = q[1] - y * cosl(q[2]);
    long double lj = sqrtl(dx * dx + dy * dy);
    v += 0.5L * l->k * (lj - ln) * (lj - ln);
  }
  return v;
}

/* fm_link_cable_stiffness against the central-difference Hessian of that
 * potential at q = 0 (step 1e-5 m or rad: truncation ~(h/l0)^2, measured
 * 2.3e-10 of the largest entry, the long double round-off below it);
 * tolerance 2e-9 of the largest entry, so the string stiffness T0 Hess(l)
 * (2e-6 of it at T0 = 0.3 N) must be right. */
START_TEST(cable_stiffness_fd_hessian) {
  const double t0s[3] = {0.0, 0.3, 2.0};
  for (int c = 0; c < 3; c++) {
    fm_link l = table1(1, 10);
    l.t0 = t0s[c];
    double kc[9], big = 0.0, worst = 0.0;
    fm_link_cable_stiffness(&l, kc);
    const long double h = 1e-5L;
    long double hs[9];
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) {
        long double s = 0.0L;
        for (int a = -1; a <= 1; a += 2)
          for (int b = -1; b <= 1; b += 2) {
            long double q[3] = {0, 0, 0};
            q[i] += a * h;
            q[j] += b * h;
            s += a * b * cable_potential(&l, q);
          }
        hs[3 * i + j] = s / (4.0L * h * h);
        big = fmax(big, fabs((double)hs[3 * i + j]));
      }
    for (int i = 0; i < 9; i++)
      worst = fmax(worst, fabs(kc[i] - (double)hs[i]));
    printf("cable stiffness T0 = %g N: max |K - FD Hessian| / max|H| = %.2e\n", l.t0,
           worst / big);
    ck_assert_msg(worst < 2e-9 * big,
                  "T0 = %g N: cable stiffness vs FD Hessian of the true-length potential: max "
                  "|diff| %.3e N/m > 2e-9 x %.4g (e.g. [2][2] %.12g vs %.12g, [1][1] %.12g vs "
                  "%.12g)",
                  l.t0, worst, big, kc[8], (double)hs[8], kc[4], (double)hs[4]);
  }
}
END_TEST

/* Tc against the closed form: the link (clamped, rigid axial) under the
 * dead compression N = 2 T0 L/l0 with its tip held sideways by the cables'
 * linearised stiffness k_s = 2 (k D^2/l0^2 + T0 L^2/l0^3) buckles when, with
 * mu^2 = N/EI (Timoshenko & Gere, Theory of Elastic Stability, Sect. 2.4:
 * a column clamped at the base, elastically supported at the top),
 *   EI mu^3 / k_s = mu L - tan(mu L),  mu L in (pi/2, 4.4934).
 * Solved here by bisection on T0; README: Tc = 5.005 N (compression 9.87 N). */
static double tc_closed_form_residual(double t0) {
  double ei = 0.1775, len = 0.6, l0 = sqrt(0.37), k = 3700, d = 0.1;
  double mu = sqrt(2 * t0 * len / l0 / ei), ks = 2 * (k * d * d / (l0 * l0) + t0 * len * len / (l0 * l0 * l0));
  return ei * mu * mu * mu / ks - (mu * len - tan(mu * len));
}

START_TEST(tc_closed_form) {
  double l0 = sqrt(0.37), lo = 0.0, hi = 0.0;
  /* bracket: mu L from just above pi/2 to the clamped-pinned 4.4934 */
  double tlo = (FM_PI / 2 + 1e-6) * (FM_PI / 2 + 1e-6) / 0.36 * 0.1775 * l0 / (2 * 0.6);
  double thi = 4.4934094579 * 4.4934094579 / 0.36 * 0.1775 * l0 / (2 * 0.6);
  lo = tlo;
  hi = thi;
  ck_assert(tc_closed_form_residual(lo) < 0 && tc_closed_form_residual(hi) > 0);
  for (int it = 0; it < 200; it++) {
    double mid = 0.5 * (lo + hi);
    if (tc_closed_form_residual(mid) < 0)
      lo = mid;
    else
      hi = mid;
  }
  double want = 0.5 * (lo + hi), err[2];
  /* measured: +5.6e-9 at 100 elements (discretization), -1.6e-9 at 200,
   * where the inertia count of K(T0) meets its round-off (cond K ~ N^4);
   * tolerances 2x of that */
  const long els[2] = {100, 200};
  const double tol[2] = {1.2e-8, 3.5e-9};
  for (int i = 0; i < 2; i++) {
    double tc = 0;
    fm_link l = table1(1, els[i]);
    fm_error e = {0};
    ck_assert_int_eq(fm_link_t0_critical(&l, &tc, &e), FM_OK);
    err[i] = fabs(tc / want - 1);
    printf("Tc %ld elements: %.12f N, closed form %.12f N, rel %.2e\n", els[i], tc, want, err[i]);
    ck_assert_msg(err[i] < tol[i], "%ld elements: Tc %.12f N vs closed form %.12f N, rel %.2e > "
                  "tol %.1e", els[i], tc, want, err[i], tol[i]);
  }
  ck_assert_msg(fabs(want - 5.005) < 5e-4 && fabs(2 * want * 0.6 / l0 - 9.87) < 5e-3,
                "closed-form Tc %.5f N, compression %.4f N vs README 5.005 N, 9.87 N", want,
                2 * want * 0.6 / l0);
}
END_TEST

/* The FE's axial rod: a clamped-free rod with a tip mass M has the classical
 * frequency equation (gamma L) tan(gamma L) = rho L / M, gamma = omega
 * sqrt(rho/EA) (e.g. Blevins, Formulas for Natural Frequency and Mode Shape,
 * Ch. 8), solved here by bisection.  The axial DOFs are switched on by a
 * vanishing offset ey (no cables, no rotary inertia); linear elements with
 * consistent mass converge as (gamma h)^2/24 (measured 6.9e-6 here, 100
 * elements): the FE mode nearest the root must be within 7e-5, the exact one
 * within 1e-10. */
START_TEST(axial_rod_tip_mass) {
  fm_link l = table1(1, 100);
  l.has_cable = 0;
  l.jp = 0.0;
  l.ey = 1e-9;
  l.seg[0].ea = 4.3e6;
  double ratio = l.seg[0].rho * 0.6 / l.mp, a = 0.1, b = FM_PI / 2 - 1e-12;
  for (int it = 0; it < 200; it++) {
    double c = 0.5 * (a + b);
    if (c * tan(c) < ratio)
      a = c;
    else
      b = c;
  }
  double gl = 0.5 * (a + b), want = gl / 0.6 * sqrt(4.3e6 / l.seg[0].rho) / (2 * FM_PI);
  fm_link_result *r = run(&l, 24);
  double bf = INFINITY, be = INFINITY;
  for (int j = 0; j < 24; j++) {
    bf = fmin(bf, fabs(r->fe_hz[j] / want - 1));
    be = fmin(be, fabs(r->ex_hz[j] / want - 1));
  }
  printf("axial rod with tip mass: %.6f Hz, FE rel %.1e, exact rel %.1e\n", want, bf, be);
  ck_assert_msg(bf < 7e-5 && be < 1e-10, "rod with tip mass: (gamma L) tan(gamma L) = %g gives "
                "%.6f Hz; nearest FE mode rel %.2e (tol 7e-5), exact %.2e (tol 1e-10)",
                ratio, want, bf, be);
  fm_link_result_free(r);
}
END_TEST


/* Acceptance of issue 12 at 4 x 10^4 elements: FE against the exact dynamic
 * stiffness below 1e-10 for modes 1-5, the Sturm count equal to the
 * Wittrick-Williams count, each feature alone and all at once.  (The solver
 * on the assembled K lost 1.8e-5 at 12,000 elements.) */
START_TEST(fine_mesh_every_feature) {
  /* cases 3 and 4: a point 1e-7 m, a segment end 1e-6 m from the tip (the
   * FE start solver's factorization fails on such an element, the exact
   * assembly lost every digit to its 1e21 N/m stiffness) */
  const char *what[] = {"all features", "free hub with cables", "heavy payload Gamma_p = 1e3",
                        "point 1e-7 m from the tip", "segment end 1e-6 m from the tip"};
  for (int c = 0; c < 5; c++) {
    fm_link l = fm_test_all_features(20000);
    if (c == 1) {
      l = table1(1, 40000);
      l.kt = 0.0;
      l.jm = 1e-4;
    } else if (c == 2) {
      l = table1(1, 40000);
      l.jp = 1e3 * 0.164 * 0.6 * 0.6 * 0.6;
    } else if (c == 3) {
      l.pts[0].x = 0.6 - 1e-7;
    } else if (c == 4) {
      l.seg[0].length = 0.6 - 1e-6;
      l.seg[1].length = 1e-6;
    }
    fm_link_result *r = run(&l, 5);
    ck_assert_msg(r->max_rel_diff < 1e-10, "%s: FE vs exact %.3g at %d elements", what[c],
                  r->max_rel_diff, r->nel);
    ck_assert_msg(r->sturm_fe == 5 && r->ww_count == 5, "%s: Sturm %ld, W-W %ld", what[c],
                  r->sturm_fe, r->ww_count);
    ck_assert_msg(r->checks_ok, "%s: checks failed", what[c]);
    fm_link_result_free(r);
  }
}
END_TEST

/* Many modes on the extended link (issue 12): past FM_SLICE_MIN modes the
 * cascade gives the lowest FM_SLICE and spectrum slicing the rest, each
 * window's count exact.  Against the exact dynamic stiffness: every mode
 * within the mesh's discretization error (1e-6 at mode 160 on 3600
 * elements), the Sturm count equal to Wittrick-Williams, every residual
 * check passed; a clamped stepped link with a point spring, and a free hub
 * (its rigid rotation inside the first window's count). */
START_TEST(many_modes_sliced) {
  for (int c = 0; c < 2; c++) {
    fm_link l = table1(3, 1200);
    int k = 160;
    if (c == 0) {
      l.seg[1].ei = 0.3, l.seg[1].rho = 0.2;
      l.seg[2].ei = 0.1, l.seg[2].rho = 0.12;
      l.npts = 1;
      l.pts[0] = (fm_point){0.3, 0.005, 0.0, 50.0};
    } else {
      l.kt = 0.0;
      l.jm = 1e-4;
    }
    fm_link_result *r = run(&l, k);
    ck_assert_msg(strstr(r->method, "slicing") != NULL, "case %d: method %s, no slicing", c,
                  r->method);
    ck_assert_msg(r->max_rel_diff < 1e-6, "case %d: FE vs exact %.3g over %d modes", c,
                  r->max_rel_diff, k);
    double low = 0.0;
    for (int j = r->nrigid_fe; j < 5; j++)
      low = fmax(low, fabs(r->rel_diff[j]));
    ck_assert_msg(low < 1e-13, "case %d: modes 1-5 FE vs exact %.3g", c, low);
    ck_assert_msg(r->sturm_fe == k && r->ww_count == k, "case %d: Sturm %ld, W-W %ld, want %d",
                  c, r->sturm_fe, r->ww_count, k);
    ck_assert_msg(r->nrigid_fe == (c == 1) && r->nrigid_ex == (c == 1), "case %d: rigid %d/%d", c,
                  r->nrigid_fe, r->nrigid_ex);
    for (int j = 0; j < k; j++)
      ck_assert_msg(r->resid[j] < 100.0, "case %d, mode %d: scaled residual %.3g", c, j + 1,
                    r->resid[j]);
    ck_assert_msg(r->checks_ok, "case %d: checks failed", c);
    fm_link_result_free(r);
  }
}
END_TEST

/* The sliced modes against LAPACK's dsygv on the same assembled K and M (an
 * independent solver of the same FE model: the windows' eigenvalues must
 * be the pencil's, not only close to the exact link's): a stepped link
 * with a point spring, a compliant hub, an offset payload and a pre-tension,
 * 3 x 150 elements (900 DOFs), 200 modes.  Modes 101-200 come from the
 * windows; dsygv's relative error there is ~eps ||K|| / lambda (< 1e-11). */
START_TEST(sliced_modes_dense_pencil) {
  fm_link l = table1(3, 150);
  l.seg[1].ei = 0.3, l.seg[1].rho = 0.2;
  l.npts = 1;
  l.pts[0] = (fm_point){0.3, 0.005, 0.0, 50.0};
  l.kt = 50.0, l.jm = 1e-4, l.ey = 0.005, l.t0 = 0.3;
  fm_error e = {0};
  fm_linkfe *fe = fm_linkfe_new(&l, &e);
  ck_assert_msg(fe != NULL, "%s", e.msg);
  const int n = fe->n, k = 200;
  double *lam = malloc((size_t)k * sizeof *lam), *w = malloc((size_t)n * sizeof *w);
  double *a = calloc((size_t)n * (size_t)n, sizeof *a), *b = calloc((size_t)n * (size_t)n, sizeof *b);
  fm_linkfe_info info = {0};
  ck_assert_msg(fm_linkfe_modes(fe, k, lam, NULL, &info, &e) == FM_OK, "%s", e.msg);
  ck_assert_msg(info.windows > 0, "200 modes of %d DOFs were not sliced", n);
  for (long q = 0; q < fe->nz; q++) {
    a[(size_t)fe->ri[q] + (size_t)fe->ci[q] * (size_t)n] += fe->kv[q];
    b[(size_t)fe->ri[q] + (size_t)fe->ci[q] * (size_t)n] += fe->mv[q];
  }
  ck_assert_int_eq(LAPACKE_dsygv(LAPACK_COL_MAJOR, 1, 'N', 'U', n, a, n, b, n, w), 0);
  double worst = 0.0;
  int at = 0;
  for (int j = FM_SLICE; j < k; j++) {
    double d = fabs(lam[j] - w[j]) / w[j];
    if (d > worst)
      worst = d, at = j + 1;
  }
  printf("sliced modes 101-200 against dsygv: %.2e (mode %d)\n", worst, at);
  ck_assert_msg(worst < 1e-10, "sliced eigenvalues vs dsygv: %.3g at mode %d", worst, at);
  free(lam);
  free(w);
  free(a);
  free(b);
  fm_linkfe_free(fe);
}
END_TEST

/* Issue 12: heavy payloads (Gamma_p, Mp up to 1e6, with and without
 * cables) on the extended pipeline: the paper's link written as two
 * segments, 2 x 2000 elements; mode 1 against the paper's determinant
 * (Eq. 35, modal/exact/analytic.c) to 1e-10. */
START_TEST(heavy_payload_mode1) {
  const double g[3] = {1e-6, 1e3, 1e6};
  for (int c = 0; c < 2; c++)
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++) {
        fm_model m = fm_test_table1(c, 2000);
        m.mp = g[a] * m.rho * m.length;
        m.jp = g[b] * m.rho * m.length * m.length * m.length;
        fm_det_params dp = fm_det_params_of(&m);
        double x[1];
        fm_error e = {0};
        ck_assert_msg(fm_det_roots(&dp, 1, x, &e) == FM_OK, "%s", e.msg);
        double want = fm_det_hz(&m, x[0]);
        fm_link l = fm_link_from_model(&m);
        l.nseg = 2;
        l.seg[1] = l.seg[0];
        l.seg[0].length = l.seg[1].length = 0.3;
        fm_link_result *r = run(&l, 3);
        double d = fabs(r->fe_hz[0] - want) / want;
        ck_assert_msg(d < 1e-10 && r->checks_ok,
                      "cable %d Mp %g Gamma_p %g: FE %.12g, Eq. 35 %.12g (%.2g), checks %d "
                      "(Sturm %ld, W-W %ld, residuals %.3g %.3g %.3g)",
                      c, g[a], g[b], r->fe_hz[0], want, d, r->checks_ok, r->sturm_fe,
                      r->ww_count, r->resid[0], r->resid[1], r->resid[2]);
        fm_link_result_free(r);
      }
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
  tcase_add_test(tc, tip_mass_by_hand);
  tcase_add_test(tc, payload_offset_determinant);
  tcase_add_test(tc, pretension_determinant);
  tcase_add_test(tc, cable_stiffness_fd_hessian);
  tcase_add_test(tc, tc_closed_form);
  tcase_add_test(tc, axial_rod_tip_mass);
  tcase_add_test(tc, fine_mesh_every_feature);
  tcase_add_test(tc, heavy_payload_mode1);
  tcase_add_test(tc, many_modes_sliced);
  tcase_add_test(tc, sliced_modes_dense_pencil);
  suite_add_tcase(s, tc);
  return s;
}

FM_RUN_SUITE(suite)

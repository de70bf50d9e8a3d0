/* test_transient.c -- the hub-move simulation against independent references:
 * the paper's kc (Eq. 6), closed-form beam statics and integrals, the modal
 * frequencies of the linearised model, energy conservation and the
 * integrator's order, and the slack/taut logic of the cables. */
#include "fm_io.h"
#include "fm_linkmodes.h"
#include "fm_simio.h"
#include "fm_table.h"
#include "fm_test.h"
#include "fm_transient.h"
#include "transient_internal.h"

#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

/* Paper Eq. 6: kc = k D^2/(D^2 + L^2) = 100.0 N/m for Table 1; the true-length
 * cables' slope at w -> 0+ and 0- must be it (one cable taut each side). */
START_TEST(cable_linearisation) {
  fm_cables c = fm_cables_make(1, 3700.0, 0.1, 0.6, 0.0);
  double kc = 3700.0 * 0.01 / (0.01 + 0.36), h = 1e-7, fp, fm, f0, t[2];
  fm_cables_eval(&c, h, &fp, NULL, NULL, NULL);
  fm_cables_eval(&c, -h, &fm, NULL, NULL, NULL);
  fm_cables_eval(&c, 0.0, &f0, NULL, NULL, t);
  ck_assert_msg(f0 == 0.0 && t[0] == 0.0 && t[1] == 0.0, "w = 0: force %g, tensions %g %g", f0,
                t[0], t[1]);
  ck_assert_msg(fabs(fp / h - kc) < 1e-5 * kc && fabs(fm / -h - kc) < 1e-5 * kc,
                "slopes %.9g, %.9g N/m, kc = %.9g", fp / h, fm / -h, kc);
  ck_assert_double_eq_tol(fm_cables_linear(&c), kc, 1e-12 * kc);
  /* tension-only, one cable taut at a time without pre-tension */
  for (int i = -500; i <= 500; i++) {
    double w = 1e-4 * i;
    fm_cables_eval(&c, w, NULL, NULL, NULL, t);
    ck_assert(t[0] >= 0.0 && t[1] >= 0.0);
    if (i)
      ck_assert_msg((t[0] > 0.0) != (t[1] > 0.0), "w = %g: tensions %g %g", w, t[0], t[1]);
  }
  /* with pre-tension both are taut about w = 0: 2 (k D^2/l0^2 + T0 L^2/l0^3) */
  fm_cables p = fm_cables_make(1, 3700.0, 0.1, 0.6, 2.0);
  double l0 = sqrt(0.37), want = 2.0 * (kc + 2.0 * 0.36 / (l0 * l0 * l0)), kt;
  fm_cables_eval(&p, h, &fp, NULL, NULL, NULL);
  fm_cables_eval(&p, -h, &fm, NULL, NULL, NULL);
  fm_cables_eval(&p, 0.0, &f0, &kt, NULL, t);
  ck_assert_double_eq_tol(t[0], 2.0, 1e-12);
  ck_assert_double_eq_tol(t[1], 2.0, 1e-12);
  ck_assert_msg(fabs((fp - fm) / (2 * h) - want) < 1e-6 * want && fabs(kt - want) < 1e-12 * want,
                "pre-tensioned slope %.9g / tangent %.9g, want %.9g", (fp - fm) / (2 * h), kt,
                want);
}
END_TEST

/* The geometric stiffness against closed-form integrals of w = x^2 (which
 * Hermite elements represent exactly): int w'^2 = 4 L^3/3 and, for the spin
 * tension P = rho (L^2 - x^2)/2 + mp L, int P w'^2 = 4 (rho L^5/15 + mp L^4/3). */
START_TEST(geometric_integrals) {
  fm_model m = fm_test_table1(0, 7);
  fm_error e = {0};
  fm_system *s = fm_system_new(&m, &e);
  ck_assert_ptr_nonnull(s);
  double *ab = calloc((size_t)(FM_KD + 1) * (size_t)s->n, sizeof(double));
  double *q = calloc((size_t)s->n, sizeof(double)), *y = calloc((size_t)s->n, sizeof(double));
  for (int i = 1; i <= s->nel; i++) {
    double x = i * m.length / s->nel;
    q[2 * i - 2] = x * x;
    q[2 * i - 1] = 2 * x;
  }
  double L = m.length, want[2] = {4 * L * L * L / 3,
                                  4 * (m.rho * pow(L, 5) / 15 + m.mp * pow(L, 4) / 3)};
  for (int w = 0; w < 2; w++) {
    fm_geometric_band(s, w ? FM_AXIAL_SPIN : FM_AXIAL_UNIT, ab);
    fm_band b = {s->n, FM_KD, ab};
    fm_band_mv(&b, q, y);
    double got = 0;
    for (int i = 0; i < s->n; i++)
      got += q[i] * y[i];
    ck_assert_msg(fabs(got - want[w]) < 1e-12 * want[w], "%s: %.15g, want %.15g",
                  w ? "spin" : "unit", got, want[w]);
  }
  free(ab);
  free(q);
  free(y);
  fm_system_free(s);
}
END_TEST

/* band_chol.c against the exact solution of a made-up SPD band system and
 * against LAPACK's dpbtrf/dpbtrs, which it replaces in the time loop: the
 * same loops in the same order, so the same bits (the histories of every
 * run stayed bit-identical).  kd = 3 (the FE link's Newton matrix) and
 * kd = n - 1 (a modal basis: a full matrix); a pivot that is not positive is
 * reported by its 1-based column, as dpbtrf's info. */
START_TEST(band_cholesky) {
  const int ns[2] = {40, 12}, kds[2] = {3, 11};
  for (int c = 0; c < 2; c++) {
    const int n = ns[c], kd = kds[c], ld = kd + 1;
    fm_band *a = fm_band_new(n, kd), *f = fm_band_new(n, kd);
    double *x = calloc((size_t)n, sizeof(double)), *b = calloc(2 * (size_t)n, sizeof(double));
    double *bl = calloc(2 * (size_t)n, sizeof(double));
    ck_assert_ptr_nonnull(a);
    for (int j = 0; j < n; j++)
      for (int i = j - kd < 0 ? 0 : j - kd; i <= j; i++)
        *fm_band_at(a, i, j) = i == j ? 4.0 * kd + 1.0 + 0.1 * j : 1.0 / (1.0 + i + 2.0 * j);
    for (int i = 0; i < n; i++)
      x[i] = sin(1.0 + i);
    fm_band_mv(a, x, b);
    for (int i = 0; i < n; i++)
      b[n + i] = (double)i; /* a second column: bitwise against LAPACK only */
    memcpy(bl, b, 2 * (size_t)n * sizeof(double));
    memcpy(f->ab, a->ab, (size_t)ld * (size_t)n * sizeof(double));
    ck_assert_int_eq(fm_sim_band_factor(f), 0);
    fm_sim_band_solve(f, b, 2);
    double err = 0.0;
    for (int i = 0; i < n; i++)
      err = fmax(err, fabs(b[i] - x[i]));
    ck_assert_msg(err < 1e-14, "kd %d: solution off the exact one by %.3g > 1e-14", kd, err);
    fm_band *g = fm_band_new(n, kd);
    memcpy(g->ab, a->ab, (size_t)ld * (size_t)n * sizeof(double));
    ck_assert_int_eq(LAPACKE_dpbtrf(LAPACK_COL_MAJOR, 'U', n, kd, g->ab, ld), 0);
    ck_assert_int_eq(LAPACKE_dpbtrs(LAPACK_COL_MAJOR, 'U', n, kd, 2, g->ab, ld, bl, n), 0);
    double dfac = 0.0, dsol = 0.0;
    for (size_t k = 0; k < (size_t)ld * (size_t)n; k++)
      dfac = fmax(dfac, fabs(f->ab[k] - g->ab[k]));
    for (int i = 0; i < 2 * n; i++)
      dsol = fmax(dsol, fabs(b[i] - bl[i]));
    ck_assert_msg(dfac <= 1e-15 && dsol <= 1e-14,
                  "kd %d: factor %.3g, solution %.3g from LAPACK's (tol 1e-15, 1e-14)", kd, dfac,
                  dsol);
    /* not positive definite at column 5 */
    memcpy(f->ab, a->ab, (size_t)ld * (size_t)n * sizeof(double));
    *fm_band_at(f, 4, 4) = -1.0;
    ck_assert_int_eq(fm_sim_band_factor(f), 5);
    fm_band_free(a);
    fm_band_free(f);
    fm_band_free(g);
    free(x);
    free(b);
    free(bl);
  }
}
END_TEST

/* The inertial load of the hub's angular acceleration: r^T M r is the rigid
 * inertia rho L^3/3 + mp L^2 + Jp, and the quasi-static tip deflection per
 * unit theta-double-dot is the cantilever's under q = rho x, a tip force mp L
 * and a tip couple Jp: 11 rho L^5/(120 EI) + mp L^4/(3 EI) + Jp L^2/(2 EI). */
START_TEST(rigid_inertial_load) {
  fm_model m = fm_test_table1(0, 10);
  fm_sim_opts o = fm_sim_opts_default();
  o.t_end = 1.0;
  fm_sim_result r = {0};
  fm_simsys *ss = NULL;
  fm_error e = {0};
  fm_link lk = fm_link_from_model(&m);
  ck_assert_int_eq(fm_simsys_build(&lk, &o, &ss, &r, &e), FM_OK);
  double L = m.length, irig = m.rho * L * L * L / 3 + m.mp * L * L + m.jp;
  ck_assert_msg(fabs(ss->irig - irig) < 1e-13 * irig, "irig %.15g, want %.15g", ss->irig, irig);
  fm_system *s = fm_system_new(&m, &e);
  double *u = malloc((size_t)s->n * sizeof(double)), *wk = malloc((size_t)s->n * sizeof(double));
  memcpy(u, ss->fth, (size_t)s->n * sizeof(double));
  s->kc = 0;
  fm_flex_solve(s, u, wk);
  double want = (11 * m.rho * pow(L, 5) / 120 + m.mp * pow(L, 4) / 3 + m.jp * L * L / 2) / m.ei;
  ck_assert_msg(fabs(u[s->n - 2] - want) < 1e-12 * want, "tip %.15g, want %.15g", u[s->n - 2],
                want);
  free(u);
  free(wk);
  fm_system_free(s);
  fm_simsys_free(ss);
}
END_TEST

/* Motion profiles: derivatives consistent (central differences), the end
 * conditions, and the clamped spline reproducing 3 s^2 - 2 s^3 exactly (a
 * cubic with zero end slopes). */
START_TEST(motion_profiles) {
  for (int p = 0; p < 2; p++) {
    fm_motion mo = fm_motion_smooth(p ? FM_PROFILE_CYCLOIDAL : FM_PROFILE_QUINTIC, 1.3, 0.5, 2.0);
    double th, thd, thdd, a, b, c, h = 1e-5;
    fm_motion_eval(&mo, 0.5, &th, &thd, &thdd);
    ck_assert(th == 0 && thd == 0 && fabs(thdd) < 1e-15);
    fm_motion_eval(&mo, 2.5, &th, &thd, &thdd);
    ck_assert_double_eq_tol(th, 1.3, 1e-15);
    ck_assert(fabs(thd) < 1e-14 && fabs(thdd) < 1e-12);
    for (double t = 0.6; t < 2.5; t += 0.1) {
      fm_motion_eval(&mo, t - h, &a, &b, &c);
      double th0 = a, thd0 = b;
      fm_motion_eval(&mo, t + h, &a, &b, &c);
      fm_motion_eval(&mo, t, &th, &thd, &thdd);
      ck_assert_msg(fabs((a - th0) / (2 * h) - thd) < 1e-7, "profile %d t %g", p, t);
      ck_assert_msg(fabs((b - thd0) / (2 * h) - thdd) < 1e-6, "profile %d t %g", p, t);
    }
  }
  double t[9], y[9];
  for (int i = 0; i < 9; i++) {
    double s = i / 8.0;
    t[i] = 2.0 * s * s + s; /* uneven spacing, t in [0, 3] */
    y[i] = 0;
  }
  /* y = 3 u^2 - 2 u^3 with u = t/3 */
  for (int i = 0; i < 9; i++) {
    double u = t[i] / 3;
    y[i] = 3 * u * u - 2 * u * u * u;
  }
  fm_motion mo;
  fm_error e = {0};
  ck_assert_int_eq(fm_motion_table(&mo, t, y, 9, &e), FM_OK);
  for (double x = 0.01; x < 3; x += 0.037) {
    double th, thd, thdd, u = x / 3;
    fm_motion_eval(&mo, x, &th, &thd, &thdd);
    ck_assert_msg(fabs(th - (3 * u * u - 2 * u * u * u)) < 1e-13, "spline at %g", x);
    ck_assert_msg(fabs(thd - (2 * u - 2 * u * u)) < 1e-12, "spline slope at %g", x);
    ck_assert_msg(fabs(thdd - (2 - 4 * u) / 3) < 1e-11, "spline curvature at %g", x);
  }
  fm_motion_clear(&mo);
  double bad[3] = {0, 1, 1};
  ck_assert_int_eq(fm_motion_table(&mo, bad, y, 3, &e), FM_EINPUT);
}
END_TEST

static fm_model deck_model(const char *name) {
  char path[512];
  snprintf(path, sizeof path, "%s/%s.ini", FM_MESHES, name);
  fm_deck d;
  fm_error e = {0};
  ck_assert_msg(fm_deck_read(path, &d, &e) == FM_OK, "%s", e.msg);
  return d.model;
}

static fm_sim_result *run(const fm_model *m, const fm_sim_opts *o) {
  fm_sim_result *r = NULL;
  fm_error e = {0};
  ck_assert_msg(fm_simulate(m, o, &r, &e) == FM_OK, "simulate: %s", e.msg);
  return r;
}

/* Acceptance: after the paper's move (quintic, 90 degrees in 1 s, 40
 * elements, 10 s of free vibration), the fundamental identified from d_rtp is
 * within 0.15 % (cables) or 3e-5 (none) of the linearised model's f1 for all
 * six decks (test_trajectory.c checks the figures against a reference); with cables
 * and no pre-tension one cable is slack whenever the other is taut, and they
 * alternate. */
START_TEST(free_vibration_frequency) {
  static const char *const decks[6] = {"steel_cable",     "steel_nocable",
                                       "copper_cable",    "copper_nocable",
                                       "aluminium_cable", "aluminium_nocable"};
  fm_model m = deck_model(decks[_i]);
  m.elements = 40;
  fm_sim_opts o = fm_sim_opts_default();
  o.t_end = 11.0;
  fm_sim_result *r = run(&m, &o);
  /* measured 7.7e-5 .. 1.3e-4 with cables (their hardening, 1.5 |w_L|/D),
   * 2.4e-7 .. 2.9e-6 without (Newmark's period error): tolerances ~10x */
  double tol = m.has_cable ? 1.5e-3 : 3e-5;
  ck_assert_msg(fabs(r->f_rel) < tol, "%s: identified %.6f Hz, modal %.6f Hz (%.2e > tol %.1e)",
                decks[_i], r->f_ident, r->modal_hz[0], r->f_rel, tol);
  ck_assert_msg(r->substeps == 0 && r->newton_max < 10, "%s: Newton %d max, %ld halvings",
                decks[_i], r->newton_max, r->substeps);
  if (m.has_cable) {
    ck_assert_msg(r->both_taut == 0, "%s: both cables taut in %ld steps", decks[_i],
                  r->both_taut);
    ck_assert_msg(r->alternations >= 20, "%s: only %ld alternations", decks[_i], r->alternations);
    ck_assert(r->tmin[0] == 0.0 && r->tmin[1] == 0.0 && r->tmax[0] > 0 && r->tmax[1] > 0);
  }
  fm_sim_result_free(r);
}
END_TEST

/* Pre-tension: both cables stay taut for small motion (hub held, tip released
 * from 0.3 mm, inside the 0.82 mm both-taut range of T0 = 0.5 N), and the
 * identified frequency is the linearised two-cable model's (with the link's
 * compression), and moves from the one-cable one by what the linearised
 * models predict (to 5 %). */
START_TEST(pretension_both_taut) {
  fm_model m = deck_model("steel_cable");
  m.elements = 40;
  fm_sim_opts o = fm_sim_opts_default();
  o.motion = fm_motion_smooth(FM_PROFILE_HOLD, 0, 0, 0);
  o.t_end = 10.0;
  o.w0 = 3e-4;
  fm_sim_result *slack = run(&m, &o);
  o.t0 = 0.5;
  fm_sim_result *taut = run(&m, &o);
  ck_assert_msg(taut->both_taut == taut->nout, "pre-tension: both taut in %ld of %ld steps",
                taut->both_taut, taut->nout);
  ck_assert_msg(slack->both_taut == 0 && slack->alternations > 20,
                "no pre-tension: %ld both-taut steps, %ld alternations", slack->both_taut,
                slack->alternations);
  double l0 = sqrt(0.37), klin = 2 * (100.0 + 0.5 * 0.36 / (l0 * l0 * l0));
  ck_assert_double_eq_tol(taut->k_lin, klin, 1e-9 * klin);
  ck_assert_msg(fabs(taut->f_rel) < 3e-3 && fabs(slack->f_rel) < 3e-3,
                "identified %.6f / %.6f Hz against modal %.6f / %.6f Hz", taut->f_ident,
                slack->f_ident, taut->modal_hz[0], slack->modal_hz[0]);
  /* the shift the pre-tension causes, identified against linearised (-2.9 %: the
   * compression 2 T0 L/l0 softens the link more than the cables stiffen the tip) */
  double shift = taut->f_ident - slack->f_ident, want = taut->modal_hz[0] - slack->modal_hz[0];
  ck_assert_msg(want < -0.025 * slack->modal_hz[0] && fabs(shift - want) < 0.05 * fabs(want),
                "pre-tension moved f1 by %.6f Hz, the linearised model by %.6f Hz", shift, want);
  fm_sim_result_free(slack);
  fm_sim_result_free(taut);
}
END_TEST

/* Acceptance: damping off, hub held, 10 s: without cables the energy stays
 * constant to 1e-9 (average acceleration conserves a linear system's energy);
 * with slack-capable cables the error is below 1e-4 at the default step and
 * falls as dt^2 (observed order 1.8..2.2 over three halvings). */
START_TEST(energy_conservation) {
  fm_sim_opts o = fm_sim_opts_default();
  o.motion = fm_motion_smooth(FM_PROFILE_HOLD, 0, 0, 0);
  o.t_end = 10.0;
  o.w0 = 2e-3;
  fm_model m = deck_model("steel_nocable");
  m.elements = 40;
  fm_sim_result *r = run(&m, &o);
  ck_assert_msg(r->energy_drift < 1e-9, "no cables: energy drift %.3g (README 2.0e-10, tol 1e-9)",
                r->energy_drift);
  fm_sim_result_free(r);
  m = deck_model("steel_cable");
  m.elements = 40;
  r = run(&m, &o);
  /* the README's table (dt, drift): the exact motion conserves energy (the
   * reference is 0), so these are the integrator's error, asserted to their
   * printed three digits */
  const double drift[4] = {1.27e-05, 3.26e-06, 8.14e-07, 2.04e-07};
  double dt = r->dt, prev = r->energy_drift;
  ck_assert_msg(prev < 1e-4, "cables, default dt %.3g s: drift %.3g", dt, prev);
  printf("energy drift default dt: %.4g\n", prev);
  ck_assert_msg(fabs(prev - drift[0]) <= 0.51 * pow(10, floor(log10(drift[0])) - 2),
                "default dt: drift %.4g vs README %.3g", prev, drift[0]);
  fm_sim_result_free(r);
  for (int k = 1; k <= 3; k++) {
    o.dt = dt / pow(2, k);
    r = run(&m, &o);
    printf("energy drift dt/%d: %.4g\n", 1 << k, r->energy_drift);
    ck_assert_msg(fabs(r->energy_drift - drift[k]) <= 0.51 * pow(10, floor(log10(drift[k])) - 2),
                  "dt/%d: drift %.4g vs README %.3g", 1 << k, r->energy_drift, drift[k]);
    double order = log2(prev / r->energy_drift);
    ck_assert_msg(order > 1.8 && order < 2.2, "dt %.3g s: drift %.3g, observed order %.2f", o.dt,
                  r->energy_drift, order);
    prev = r->energy_drift;
    fm_sim_result_free(r);
  }
}
END_TEST

/* Damping: a modal ratio in a modal basis, and Rayleigh mass damping with
 * alpha_m = 2 zeta omega_1 in the full model, are identified back from d_rtp
 * to 5 %; the energy lost equals the dissipation integral. */
START_TEST(damping_identified) {
  fm_model m = deck_model("steel_nocable");
  m.elements = 40;
  fm_sim_opts o = fm_sim_opts_default();
  o.motion = fm_motion_smooth(FM_PROFILE_HOLD, 0, 0, 0);
  o.t_end = 10.0;
  o.w0 = 2e-3;
  o.basis = 8;
  o.zeta = 0.01;
  fm_sim_result *r = run(&m, &o);
  ck_assert_msg(fabs(r->zeta_ident - 0.01) < 5e-4, "modal ratio 0.01 identified as %.5f",
                r->zeta_ident);
  ck_assert_msg(r->energy_drift < 1e-4, "energy + dissipation drifts by %.3g", r->energy_drift);
  double w1 = 2 * FM_PI * r->modal_hz[0];
  fm_sim_result_free(r);
  o.basis = 0;
  o.zeta = 0;
  o.ray_a = 2 * 0.02 * w1;
  r = run(&m, &o);
  ck_assert_msg(fabs(r->zeta_ident - 0.02) < 1e-3, "Rayleigh zeta_1 0.02 identified as %.5f",
                r->zeta_ident);
  fm_sim_result_free(r);
}
END_TEST

/* A modal basis of 10 modes reproduces the full model's response to the
 * move: the same identified frequency (1e-4) and overshoot (1 %). */
START_TEST(modal_basis_matches_full) {
  fm_model m = deck_model("steel_cable");
  m.elements = 40;
  fm_sim_opts o = fm_sim_opts_default();
  o.t_end = 11.0;
  fm_sim_result *full = run(&m, &o);
  o.basis = 10;
  o.resolve_modes = 5;
  fm_sim_result *modal = run(&m, &o);
  ck_assert_msg(fabs(modal->f_ident / full->f_ident - 1) < 1e-4, "f %.8f vs %.8f",
                modal->f_ident, full->f_ident);
  ck_assert_msg(fabs(modal->peak_free / full->peak_free - 1) < 1e-2 &&
                    fabs(modal->peak_move / full->peak_move - 1) < 1e-2,
                "peaks %.6g/%.6g vs %.6g/%.6g mm", 1e3 * modal->peak_move,
                1e3 * modal->peak_free, 1e3 * full->peak_move, 1e3 * full->peak_free);
  fm_sim_result_free(full);
  fm_sim_result_free(modal);
}
END_TEST

/* Acceptance: identify on simulate's own history (rendered as CSV, read back
 * by the table reader, d_rtp from the move's end) finds the frequency
 * simulate reported, to the digits the CSV keeps (1e-7). */
START_TEST(identify_reads_history) {
  fm_model m = deck_model("copper_cable");
  m.elements = 40;
  fm_sim_opts o = fm_sim_opts_default();
  o.t_end = 8.0;
  fm_sim_result *r = run(&m, &o);
  char *csv = fm_render_history(r);
  ck_assert_ptr_nonnull(csv);
  fm_table *t = NULL;
  fm_error e = {0};
  ck_assert_msg(fm_table_read_mem("hist.csv", csv, strlen(csv), &t, &e) == FM_OK, "%s", e.msg);
  ck_assert_int_eq(t->nrows, r->nout);
  int ct = fm_table_column(t, "t"), cd = fm_table_column(t, "d_rtp");
  ck_assert(ct >= 0 && cd >= 0);
  long k0 = 0;
  while (fm_table_at(t, k0, ct) < 1.0 - 1e-9)
    k0++;
  long n = t->nrows - k0;
  double *y = malloc((size_t)n * sizeof(double));
  for (long k = 0; k < n; k++)
    y[k] = fm_table_at(t, k0 + k, cd);
  fm_identify_opts io = fm_identify_opts_default();
  io.max_peaks = 5;
  io.trend = 0; /* as fm_sim_summarize identifies d_rtp */
  fm_identification *id = NULL;
  ck_assert_msg(fm_identify(y, n, r->dt, &io, &id, &e) == FM_OK, "%s", e.msg);
  double best = INFINITY;
  for (int i = 0; i < id->ncomp; i++)
    best = fmin(best, fabs(id->comp[i].freq / r->f_ident - 1));
  ck_assert_msg(best < 1e-7, "identify on the CSV: nearest component %.2e from simulate's %.9f Hz",
                best, r->f_ident);
  fm_identification_free(id);
  free(y);
  fm_table_free(t);
  free(csv);
  fm_sim_result_free(r);
}
END_TEST

/* Options the model cannot take are refused with the key's name. */
START_TEST(bad_options) {
  fm_model m = deck_model("steel_nocable");
  fm_sim_opts o = fm_sim_opts_default();
  fm_sim_result *r = NULL;
  fm_error e = {0};
  ck_assert_int_eq(fm_simulate(&m, &o, &r, &e), FM_EINPUT); /* t_end 0 */
  ck_assert_ptr_null(r);
  ck_assert_ptr_nonnull(strstr(e.msg, "t_end"));
  o.t_end = 1;
  o.t0 = 1;
  memset(&e, 0, sizeof e);
  ck_assert_int_eq(fm_simulate(&m, &o, &r, &e), FM_EINPUT);
  ck_assert_ptr_nonnull(strstr(e.msg, "pretension"));
  o.t0 = 0;
  o.zeta = 0.01;
  memset(&e, 0, sizeof e);
  ck_assert_int_eq(fm_simulate(&m, &o, &r, &e), FM_EINPUT);
  ck_assert_ptr_nonnull(strstr(e.msg, "basis"));
}
END_TEST

/* ---- every deck: the extended link (issue 12) ----------------------------- */

static fm_deck read_deck(const char *name) {
  char path[512];
  snprintf(path, sizeof path, "%s/%s.ini", FM_MESHES, name);
  fm_deck d;
  fm_error e = {0};
  ck_assert_msg(fm_deck_read(path, &d, &e) == FM_OK, "%s", e.msg);
  return d;
}

static fm_sim_result *run_link(const fm_link *l, const fm_sim_opts *o) {
  fm_sim_result *r = NULL;
  fm_error e = {0};
  ck_assert_msg(fm_simulate_link(l, o, &r, &e) == FM_OK, "simulate: %s", e.msg);
  return r;
}

/* The linearised model simulate builds is `modal`'s: its frequencies against
 * the exact dynamic-stiffness solution (fm_run_link's ex_hz, modal/exact/exact.c)
 * and `modal`'s FE (fm_link_frequencies) on the same mesh, for the stepped
 * link (three segments, a point with mass and spring), a pre-tension of
 * 0.5 N (the compression included) and a compliant hub (kt, jm) with a
 * pre-tension and a payload offset along the axis.  The release from 0.3 mm
 * identifies f1 within 0.3 % of it, and the energy balance (the hub spring's
 * energy in the strain) closes. */
START_TEST(linearised_is_modal) {
  fm_deck d = read_deck(_i == 0 ? "stepped_link" : "steel_cable");
  fm_link l = d.link;
  double t0 = 0.0;
  if (_i >= 1) {
    t0 = _i == 1 ? 0.5 : 0.3;
    for (int s = 0; s < l.nseg; s++)
      l.seg[s].elements = 60;
  }
  if (_i == 2) {
    l.kt = 50.0;
    l.jm = 1e-4;
    l.ex = 0.01;
  }
  l.t0 = t0;
  fm_sim_opts o = fm_sim_opts_default();
  o.motion = fm_motion_smooth(FM_PROFILE_HOLD, 0, 0, 0);
  o.t_end = 10.0;
  o.w0 = _i == 1 ? 3e-4 : 1e-4;
  o.t0 = t0;
  o.resolve_modes = 5;
  fm_sim_result *r = run_link(&l, &o);
  fm_link_result *lr = NULL;
  fm_error e = {0};
  ck_assert_msg(fm_run_link(&l, 5, &lr, &e) == FM_OK, "%s", e.msg);
  double fe[5];
  ck_assert_msg(fm_link_frequencies(&l, 5, fe, &e) == FM_OK, "%s", e.msg);
  ck_assert_int_ge(r->nmodal, 5);
  for (int k = 0; k < 5; k++) {
    printf("case %d mode %d: simulate %.10f Hz, modal FE %.10f, exact %.10f\n", _i, k + 1,
           r->modal_hz[k], fe[k], lr->ex_hz[k]);
    ck_assert_msg(fabs(r->modal_hz[k] / fe[k] - 1) < 1e-9,
                  "case %d mode %d: simulate's linearised %.12g Hz vs modal's FE %.12g", _i, k + 1,
                  r->modal_hz[k], fe[k]);
    ck_assert_msg(fabs(r->modal_hz[k] / lr->ex_hz[k] - 1) < (k ? 1e-5 : 1e-6),
                  "case %d mode %d: simulate's linearised %.12g Hz vs exact %.12g", _i, k + 1,
                  r->modal_hz[k], lr->ex_hz[k]);
  }
  if (_i == 2) { /* the anchors turn with the root: the cables' coupling of w_L and
                  * theta_0 in closed form (both taut, derived by hand from the
                  * anchors at (-y sin th0, y cos th0)): d2V/dw dth0 = -2 k D^2 L/l0^2
                  * + 2 T0 L D^2/l0^3, d2V/dth0^2 = 2 k L^2 D^2/l0^2 - 2 T0 L^2 D^2/l0^3 */
    double len = fm_link_length(&l), l02 = len * len + l.d * l.d, l03 = l02 * sqrt(l02);
    double d2 = l.d * l.d, kw = -2 * l.k * d2 * len / l02 + 2 * t0 * len * d2 / l03;
    double kth = 2 * l.k * len * len * d2 / l02 - 2 * t0 * len * len * d2 / l03;
    ck_assert_msg(r->root_turns && fabs(r->k_wth0 / kw - 1) < 1e-12 &&
                      fabs(r->k_th0 / kth - 1) < 1e-12,
                  "cables on the turning root: %.12g N/rad, %.12g N m/rad; want %.12g, %.12g",
                  r->k_wth0, r->k_th0, kw, kth);
  } else
    ck_assert_int_eq(r->root_turns, 0);
  printf("case %d: identified f1 %.8f Hz (rel %.2e), balance %.2e\n", _i, r->f_ident, r->f_rel,
         r->balance_err);
  ck_assert_msg(fabs(r->f_rel) < 3e-3, "case %d: identified %.8f Hz vs linearised %.8f", _i,
                r->f_ident, r->modal_hz[0]);
  ck_assert_msg(r->balance_ok && r->balance_err < 1e-4, "case %d: balance %.3g", _i,
                r->balance_err);
  fm_link_result_free(lr);
  fm_sim_result_free(r);
}
END_TEST

/* A compliant hub driven through its spring: the paper's move on the motor,
 * the energy balance E - E0 = W - D closes with the spring's energy 1/2 kt
 * theta_0^2 in E (without it the balance would miss the energy that the
 * motor's work puts into the spring: compared below), and a stiffer spring
 * approaches the clamped hub's response. */
START_TEST(compliant_hub_move) {
  fm_deck d = read_deck("steel_cable");
  fm_link l = d.link;
  l.seg[0].elements = 40;
  fm_sim_opts o = fm_sim_opts_default();
  o.t_end = 4.0;
  o.resolve_modes = 5;
  fm_sim_result *clamped = run_link(&l, &o);
  l.kt = 50.0;
  l.jm = 1e-4;
  fm_sim_result *r = run_link(&l, &o);
  /* the spring's share of the energy: kt theta_0^2 / 2 from the torque, theta_0 = tau / kt */
  double spring_max = 0.0, emax = 0.0;
  for (long k = 0; k < r->nout; k++) {
    double th0 = r->h[FM_H_TORQUE][k] / l.kt;
    spring_max = fmax(spring_max, 0.5 * l.kt * th0 * th0);
    emax = fmax(emax, r->h[FM_H_TOTAL][k]);
  }
  printf("compliant hub: balance %.2e, spring energy up to %.3g of max E; peak %.6g mm "
         "(clamped %.6g)\n",
         r->balance_err, spring_max / emax, 1e3 * r->peak_move, 1e3 * clamped->peak_move);
  ck_assert_msg(r->balance_ok && r->balance_err < 1e-4 && spring_max > 100.0 * r->balance_err * emax,
                "balance %.3g, spring energy %.3g of max E", r->balance_err, spring_max / emax);
  /* no pre-tension: one cable's coupling of w_L and theta_0, as kc is one
   * cable's (by hand: -k D^2 L/l0^2 and k L^2 D^2/l0^2) */
  double len = fm_link_length(&l), l02 = len * len + l.d * l.d;
  double kw = -l.k * l.d * l.d * len / l02, kth = l.k * len * len * l.d * l.d / l02;
  ck_assert_msg(!clamped->root_turns && r->root_turns && fabs(r->k_wth0 / kw - 1) < 1e-6 &&
                    fabs(r->k_th0 / kth - 1) < 1e-6,
                "one cable on the turning root: %.12g N/rad, %.12g N m/rad; want %.12g, %.12g",
                r->k_wth0, r->k_th0, kw, kth);
  l.kt = 1e6;
  fm_sim_result *stiff = run_link(&l, &o);
  ck_assert_msg(fabs(stiff->peak_move / clamped->peak_move - 1) < 1e-3,
                "kt = 1e6: peak %.9g vs clamped %.9g", stiff->peak_move, clamped->peak_move);
  fm_sim_result_free(stiff);
  fm_sim_result_free(r);
  fm_sim_result_free(clamped);
}
END_TEST

/* What the turning-frame equations cannot hold is refused by name. */
START_TEST(refused_features) {
  fm_deck d = read_deck("steel_cable");
  fm_sim_opts o = fm_sim_opts_default();
  o.t_end = 1.0;
  fm_sim_result *r = NULL;
  fm_error e = {0};
  fm_link l = d.link;
  l.kt = 0.0;
  ck_assert_int_eq(fm_simulate_link(&l, &o, &r, &e), FM_EINPUT);
  ck_assert_msg(!strncmp(e.msg, "hub: a free hub (kt = 0) cannot follow", 38), "%s", e.msg);
  l = d.link;
  memset(&e, 0, sizeof e);
  l.ey = 0.005;
  ck_assert_int_eq(fm_simulate_link(&l, &o, &r, &e), FM_EINPUT);
  ck_assert_msg(!strncmp(e.msg, "payload offset_y", 16), "%s", e.msg);
  l = d.link;
  memset(&e, 0, sizeof e);
  l.seg[0].ea = 4e6;
  ck_assert_int_eq(fm_simulate_link(&l, &o, &r, &e), FM_EINPUT);
  ck_assert_msg(!strncmp(e.msg, "axial:", 6), "%s", e.msg);
  /* a pre-tension past the critical one buckles the link */
  l = d.link;
  memset(&e, 0, sizeof e);
  double tc = 0.0;
  ck_assert_int_eq(fm_link_t0_critical(&l, &tc, &e), FM_OK);
  o.t0 = 1.01 * tc;
  ck_assert_int_eq(fm_simulate_link(&l, &o, &r, &e), FM_EINPUT);
  ck_assert_msg(!strncmp(e.msg, "pre-tension", 11), "%s", e.msg);
  ck_assert_ptr_null(r);
}
END_TEST

static Suite *suite(void) {
  Suite *s = suite_create("transient");
  TCase *tc = tcase_create("core");
  tcase_set_timeout(tc, 300);
  tcase_add_test(tc, cable_linearisation);
  tcase_add_test(tc, geometric_integrals);
  tcase_add_test(tc, band_cholesky);
  tcase_add_test(tc, rigid_inertial_load);
  tcase_add_test(tc, motion_profiles);
  tcase_add_loop_test(tc, free_vibration_frequency, 0, 6);
  tcase_add_test(tc, pretension_both_taut);
  tcase_add_test(tc, energy_conservation);
  tcase_add_test(tc, damping_identified);
  tcase_add_test(tc, modal_basis_matches_full);
  tcase_add_test(tc, identify_reads_history);
  tcase_add_test(tc, bad_options);
  tcase_add_loop_test(tc, linearised_is_modal, 0, 3);
  tcase_add_test(tc, compliant_hub_move);
  tcase_add_test(tc, refused_features);
  suite_add_tcase(s, tc);
  return s;
}

FM_RUN_SUITE(suite)

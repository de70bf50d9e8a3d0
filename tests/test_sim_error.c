/* test_sim_error.c -- the error estimate and the error control of simulate
 * (fm_transient.h: the history R(dt), its estimate |R(2 dt) - R(dt)| / 2)
 * against the true error, measured against the same move at a 16 times
 * finer step, on the default deck (meshes/steel_cable.ini, the paper's move),
 * and the smooth d_rtp and the labelled peak tensions. */
#include "fm_io.h"
#include "fm_test.h"
#include "fm_transient.h"

#include <stdio.h>
#include <string.h>

/* The paper's move and 5 s of free vibration (10 s in the CLI: the phase
 * error grows with time, the shorter record keeps the test under 30 s), 20
 * elements (the step, not the mesh, is what is estimated). */
#define T_END 6.0
#define ELEMENTS 20

static fm_model default_deck(void) {
  fm_deck d = fm_test_deck("steel_cable", ELEMENTS);
  fm_motion_clear(&d.sim.motion);
  return d.model;
}

static fm_sim_result *run(double dt, double rtol, int extrapolate) {
  fm_model m = default_deck();
  fm_sim_opts o = fm_sim_opts_default();
  o.t_end = T_END;
  o.dt = dt;
  o.rtol = rtol;
  o.extrapolate = extrapolate;
  fm_sim_result *r = NULL;
  fm_error e = {0};
  ck_assert_msg(fm_simulate(&m, &o, &r, &e) == FM_OK, "simulate: %s", e.msg);
  return r;
}

/* True error of column c of r against the reference f (whose step divides
 * r's by s), at the rows where the estimate is made (every other one):
 * rms, max and rms relative to the column's rms over the rows from k0. */
static void true_error(const fm_sim_result *r, const fm_sim_result *f, long s, int c, long k0,
                       double *rms, double *max, double *rel) {
  double se = 0.0, sy = 0.0, sef = 0.0, syf = 0.0, mx = 0.0;
  long n = 0;
  ck_assert_int_eq((r->nout - 1) * s, f->nout - 1);
  for (long k = 0; k < r->nout; k += 2) {
    ck_assert_double_eq_tol(r->h[FM_H_T][k], f->h[FM_H_T][s * k], 1e-9);
    double e = r->h[c][k] - f->h[c][s * k], y = r->h[c][k];
    se += e * e;
    sy += y * y;
    mx = fabs(e) > mx ? fabs(e) : mx;
    n++;
    if (k >= k0) {
      sef += e * e;
      syf += y * y;
    }
  }
  *rms = sqrt(se / (double)n);
  *max = mx;
  *rel = sqrt(sef / syf);
}

/* First row at or after the move's end. */
static long after_move(const fm_sim_result *r) {
  long k = 0;
  while (k < r->nout && r->h[FM_H_T][k] < r->t_move_end * (1.0 - 1e-12))
    k++;
  return k;
}

static fm_sim_result *ref16; /* the default step / 16, extrapolated: the converged reference */
static fm_sim_result *dflt;  /* the default step (20 per period of mode 5), extrapolated */
static fm_sim_result *plain; /* the default step, the plain HHT history */

static void setup(void) {
  dflt = run(0.0, 0.0, 1);
  plain = run(0.0, 0.0, 0);
  ref16 = run(dflt->dt / 16.0, 0.0, 1);
}

static void teardown(void) {
  fm_sim_result_free(dflt);
  fm_sim_result_free(plain);
  fm_sim_result_free(ref16);
}

/* The estimate of every reported column of r bounds its true error and is
 * within 10 times it (rms, max, and relative after the move). */
static void check_bounds(const fm_sim_result *r, const char *what) {
  static const int cols[] = {FM_H_W, FM_H_SLOPE, FM_H_DRTP, FM_H_T1, FM_H_T2, FM_H_TORQUE};
  long k0 = after_move(r);
  for (size_t i = 0; i < sizeof cols / sizeof cols[0]; i++) {
    int c = cols[i];
    double rms, max, rel;
    true_error(r, ref16, 16, c, k0, &rms, &max, &rel);
    double q[3] = {r->err_rms[c] / rms, r->err_max[c] / max, r->err_rel_free[c] / rel};
    printf("%s %-9s true rms %.3e max %.3e rel after the move %.3e; estimate / true %.2f "
           "%.2f %.2f\n",
           what, fm_history_names[c], rms, max, rel, q[0], q[1], q[2]);
    for (int j = 0; j < 3; j++)
      ck_assert_msg(q[j] >= 1.0 && q[j] <= 10.0, "%s %s: estimate / true error = %.3g (%s)", what,
                    fm_history_names[c], q[j],
                    j == 0   ? "rms"
                    : j == 1 ? "max"
                             : "rel");
  }
  /* the figure rtol bounds is the largest of w_tip's and d_rtp's */
  ck_assert_double_eq_tol(r->err_rel,
                          fmax(fmax(r->err_rel_rms[FM_H_W], r->err_rel_free[FM_H_W]),
                               fmax(r->err_rel_rms[FM_H_DRTP], r->err_rel_free[FM_H_DRTP])),
                          1e-15);
  ck_assert(r->rtol == 0.0 && r->err_ok && r->tries == 1);
}

/* At the default step: the extrapolated history (measured 2.9 .. 4.5 times
 * the true error) and the plain HHT run (1.9 .. 2.0 times). */
START_TEST(estimate_bounds_error) {
  check_bounds(dflt, "extrapolated");
  check_bounds(plain, "plain");
  /* the extrapolation is worth it: at the same step the plain history is
   * more than 10 times further off */
  double a, b, ra, rb;
  true_error(dflt, ref16, 16, FM_H_W, after_move(dflt), &a, &b, &ra);
  true_error(plain, ref16, 16, FM_H_W, after_move(plain), &a, &b, &rb);
  ck_assert_msg(rb > 10.0 * ra, "plain %.3g, extrapolated %.3g", rb, ra);
}
END_TEST

/* rtol = FM_SIM_RTOL_DEFAULT: the history is within 0.1 % rms of the
 * converged reference (w_tip and d_rtp, whole run and after the move), the
 * estimate met the tolerance and bounds the error; the energy balance holds. */
START_TEST(default_rtol_meets_it) {
  fm_sim_result *r = run(0.0, FM_SIM_RTOL_DEFAULT, 1);
  ck_assert_msg(r->err_ok && r->err_rel <= FM_SIM_RTOL_DEFAULT, "estimate %g", r->err_rel);
  long s = (long)llround(r->dt / ref16->dt);
  ck_assert_double_eq_tol(r->dt, (double)s * ref16->dt, 1e-15);
  long k0 = after_move(r);
  static const int cols[] = {FM_H_W, FM_H_DRTP};
  for (int i = 0; i < 2; i++) {
    double rms, max, rel;
    true_error(r, ref16, s, cols[i], k0, &rms, &max, &rel);
    double sy = 0.0;
    for (long k = 0; k < r->nout; k += 2)
      sy += r->h[cols[i]][k] * r->h[cols[i]][k];
    double relw = rms / sqrt(sy / (double)((r->nout + 1) / 2));
    printf("rtol %g: dt %.4g s (%d histories), %s true rel. rms %.3e whole, %.3e after the "
           "move; estimated %.3e\n",
           r->rtol, r->dt, r->tries, fm_history_names[cols[i]], relw, rel, r->err_rel);
    ck_assert_msg(relw < 1e-3 && rel < 1e-3, "%s: %.3g / %.3g rms of the reference",
                  fm_history_names[cols[i]], relw, rel);
    ck_assert_msg(r->err_rel >= rel && r->err_rel >= relw && r->err_rel <= 10.0 * fmax(rel, relw),
                  "estimate %.3g against true %.3g / %.3g", r->err_rel, relw, rel);
  }
  ck_assert(r->balance_ok);
  fm_sim_result_free(r);
}
END_TEST

/* d_rtp = L atan2(w, L + u) (fm_transient.h): smooth through the zero
 * crossings of w(L) (no jump of 2 |u|): its steps between rows stay within
 * what the rate of w(L) explains; and it is w(L) to first order. */
START_TEST(drtp_smooth) {
  const double *w = dflt->h[FM_H_W], *d = dflt->h[FM_H_DRTP];
  long crossings = 0;
  double worst = 0.0;
  for (long k = 1; k < dflt->nout; k++) {
    double dd = fabs(d[k] - d[k - 1]), dw = fabs(w[k] - w[k - 1]);
    if ((w[k] > 0.0) != (w[k - 1] > 0.0))
      crossings++;
    /* |d(d_rtp)/dw| <= 1 + |u|/L + ...: within 1 % of the step of w, and
     * 1e-9 m for the change of u (the signed distance jumped by 2 |u|, 5e-6 m) */
    worst = fmax(worst, dd - 1.01 * dw - 1e-9);
    ck_assert_msg(fabs(d[k] - w[k]) <= 1e-2 * fabs(w[k]) + 1e-12, "t = %g: d_rtp %.6g, w %.6g",
                  dflt->h[FM_H_T][k], d[k], w[k]);
  }
  ck_assert_msg(crossings > 50, "%ld crossings", crossings);
  ck_assert_msg(worst <= 0.0, "d_rtp steps by %.3g m more than w(L) does", worst);
}
END_TEST

/* Peak tensions: the whole run's at its time, the one after the move at its
 * own, each the maximum of the history's column over its window. */
START_TEST(peak_tensions_labelled) {
  long k0 = after_move(dflt);
  for (int j = 0; j < 2; j++) {
    const double *tt = dflt->h[j ? FM_H_T2 : FM_H_T1];
    double all = 0.0, free = 0.0, t_all = 0.0, t_free = 0.0;
    for (long k = 0; k < dflt->nout; k++) {
      if (tt[k] > all)
        all = tt[k], t_all = dflt->h[FM_H_T][k];
      if (k >= k0 && tt[k] > free)
        free = tt[k], t_free = dflt->h[FM_H_T][k];
    }
    ck_assert_double_eq(dflt->tmax[j], all);
    ck_assert_double_eq(dflt->t_tmax[j], t_all);
    ck_assert_double_eq(dflt->tmax_free[j], free);
    ck_assert_double_eq(dflt->t_tmax_free[j], t_free);
    ck_assert_msg(t_all < dflt->t_move_end && t_free >= dflt->t_move_end && free < 0.25 * all,
                  "cable %d: %g N at %g s, after the move %g N at %g s", j, all, t_all, free,
                  t_free);
  }
}
END_TEST

/* Without cables, the hub held and in a basis of 3 modes the link is three
 * harmonic oscillators (the tip released from 2 mm), and the trapezoidal
 * rule's error expands in even powers of dt: the extrapolated history is
 * fourth order.  (The paper's move is not smooth enough for it: the
 * quintic's jerk jumps at its ends, p = 2.55 measured; nor is the released
 * full FE mesh, whose high modes the step does not resolve.)  Measured
 * against dt/16 at dt = a quarter of the default step and dt/2 (3 s): the
 * error falls by 2^p (measured 4.00), p asserted within 3.85 .. 4.15 (weights off
 * by 1 %: 3.67); the plain history's p is
 * 2 (measured 2.00; 1.8 .. 2.2). */
START_TEST(linear_order_four) {
  fm_deck d = fm_test_deck("steel_nocable", ELEMENTS);
  fm_motion_clear(&d.sim.motion);
  fm_model m = d.model;
  fm_error e = {0};
  fm_sim_result *r[2][3] = {{0}};
  double dt0 = 0.0;
  for (int x = 0; x < 2; x++)
    for (int k = 0; k < 3; k++) {
      fm_sim_opts o = fm_sim_opts_default();
      o.motion = fm_motion_smooth(FM_PROFILE_HOLD, 0, 0, 0);
      o.t_end = 3.0;
      o.w0 = 2e-3;
      o.basis = 3;
      o.extrapolate = x || k == 2; /* the reference: extrapolated at dt/16 */
      o.dt = k == 0 ? dt0 : k == 1 ? dt0 / 2.0 : dt0 / 16.0;
      if (!dt0) { /* a quarter of the default step: where the fourth-order term is
                     small enough that a second-order remainder would show */
        fm_sim_opts od = o;
        od.t_end = 0.1;
        ck_assert_msg(fm_simulate(&m, &od, &r[x][k], &e) == FM_OK, "%s", e.msg);
        double n0 = 2.0 * ceil(o.t_end / (r[x][k]->dt_default / 4.0) / 2.0);
        o.dt = dt0 = o.t_end / n0;
        fm_sim_result_free(r[x][k]);
      }
      ck_assert_msg(fm_simulate(&m, &o, &r[x][k], &e) == FM_OK, "%s", e.msg);
    }
  for (int x = 0; x < 2; x++) {
    double err[2];
    for (int k = 0; k < 2; k++) {
      double a, b, rel;
      long s = (long)llround(r[x][k]->dt / r[x][2]->dt);
      true_error(r[x][k], r[x][2], s, FM_H_W, 0, &a, &b, &rel);
      err[k] = rel;
    }
    double p = log2(err[0] / err[1]);
    fflush(stdout);
    printf("linear, %s: w_tip rel. rms error %.3e at dt, %.3e at dt/2: order %.2f\n",
           x ? "extrapolated" : "plain", err[0], err[1], p);
    fflush(stdout);
    if (x)
      ck_assert_msg(p > 3.85 && p < 4.15, "extrapolated: order %.2f", p);
    else
      ck_assert_msg(p > 1.8 && p < 2.2, "plain: order %.2f", p);
    for (int k = 0; k < 3; k++)
      fm_sim_result_free(r[x][k]);
  }
}
END_TEST

static Suite *suite(void) {
  Suite *s = suite_create("sim_error");
  TCase *tc = tcase_create("core");
  tcase_set_timeout(tc, 300);
  tcase_add_unchecked_fixture(tc, setup, teardown);
  tcase_add_test(tc, estimate_bounds_error);
  tcase_add_test(tc, default_rtol_meets_it);
  tcase_add_test(tc, drtp_smooth);
  tcase_add_test(tc, peak_tensions_labelled);
  tcase_add_test(tc, linear_order_four);
  suite_add_tcase(s, tc);
  return s;
}

FM_RUN_SUITE(suite)

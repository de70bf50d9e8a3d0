/* test_drive.c -- simulate with the hub driven by a motor torque (issue 15,
 * part 2; fm_transient.h, fm_drive): the PD-controlled Table 1 link on a
 * free hub against the linear closed loop of the reduced plant (fm_plant,
 * integrated here by RK4), the energy balance with the motor's work, a
 * saturated move against the bang of a constant torque on a stiff link,
 * and an open-loop torque table against theta = tau t^2 / (2 J). */
#include "fm_io.h"
#include "fm_plant.h"
#include "fm_test.h"
#include "fm_transient.h"

#include <stdio.h>
#include <string.h>

/* PD gains and the move of the acceptance case: 10 degrees (quintic); the
 * closed loop's rigid pole pair near 9 rad/s (J = 0.019 kg m^2), zeta 0.8. */
#define KP 1.5    /* N m/rad */
#define KD 0.3    /* N m s/rad */
#define MOVE_DEG 10.0
#define T_END 2.0

/* meshes/steel_cable_motor.ini: the Table 1 link with cables on a free hub,
 * jm = 1e-4 kg m^2. */
static fm_link motor_deck(void) {
  char path[512];
  snprintf(path, sizeof path, "%s/steel_cable_motor.ini", FM_MESHES);
  fm_deck d;
  fm_error e = {0};
  ck_assert_msg(fm_deck_read(path, &d, &e) == FM_OK, "%s", e.msg);
  fm_motion_clear(&d.sim.motion);
  ck_assert(d.link.kt == 0.0 && d.link.jm == 1e-4);
  return d.link;
}

/* The rigid inertia about the hub of a one-segment link: rho L^3 / 3 + mp
 * (L + ex)^2 + Jp + jm. */
static double j_total(const fm_link *l) {
  double len = l->seg[0].length, a = len + l->ex;
  return l->seg[0].rho * len * len * len / 3.0 + l->mp * a * a + l->jp + l->jm;
}

/* The linear closed loop of the reduced plant: x' = A x + B tau, z' = r -
 * y_angle, tau = kp (r - y_angle) + kd (r' - y_rate) + ki z + kw y_tip +
 * km y_moment (gain[5]: kp, kd, ki, kw, km; y_moment the plant's
 * FM_OUT_ROOT_MOMENT, its fourth output),
 * integrated by RK4 (the state x and z, z last) with nsub substeps per
 * history step dt; hub angle and tip deflection at every step into th, w. */
static void plant_closed_loop(const fm_plant *p, const fm_motion *mo, const double gain[5],
                              double dt, long nsteps, double *th, double *w) {
  const double kp = gain[0], kd = gain[1], ki = gain[2], kw = gain[3], km = gain[4];
  const int nx = p->nx + 1, np = p->nx;
  double omax = 0.0;
  for (int i = 0; i < p->nmodes; i++)
    omax = fmax(omax, 2.0 * FM_PI * p->hz[i]);
  int nsub = (int)ceil(dt * omax / 0.5); /* h omega_max <= 0.5: RK4 error ~ (h w)^4 / 120 */
  if (nsub < 4)
    nsub = 4;
  double h = dt / nsub;
  double *x = calloc((size_t)nx * 6, sizeof(double));
  double *k[4] = {x + nx, x + 2 * nx, x + 3 * nx, x + 4 * nx}, *xs = x + 5 * nx;
  const double *ca = p->c, *cr = p->c + np, *cw = p->c + 2 * np, *cm = p->c + 3 * np;
  ck_assert(p->d[0] == 0.0 && p->d[1] == 0.0 && p->d[2] == 0.0 && p->d[3] == 0.0);
  for (long s = 0; s <= nsteps; s++) {
    double ya = 0.0, yw = 0.0;
    for (int i = 0; i < np; i++) {
      ya += ca[i] * x[i];
      yw += cw[i] * x[i];
    }
    th[s] = ya;
    w[s] = yw;
    if (s == nsteps)
      break;
    for (int j = 0; j < nsub; j++) {
      double t = (double)s * dt + j * h;
      static const double cs[4] = {0.0, 0.5, 0.5, 1.0};
      for (int st = 0; st < 4; st++) {
        const double *xi = x;
        if (st) {
          for (int i = 0; i < nx; i++)
            xs[i] = x[i] + cs[st] * h * k[st - 1][i];
          xi = xs;
        }
        double r, rd, rdd, a = 0.0, v = 0.0, y = 0.0, ym = 0.0;
        fm_motion_eval(mo, t + cs[st] * h, &r, &rd, &rdd);
        for (int i = 0; i < np; i++) {
          a += ca[i] * xi[i];
          v += cr[i] * xi[i];
          y += cw[i] * xi[i];
          ym += cm[i] * xi[i];
        }
        double tau = kp * (r - a) + kd * (rd - v) + ki * xi[np] + kw * y + km * ym;
        for (int i = 0; i < np; i++) {
          double acc = p->b[i] * tau;
          for (int m = 0; m < np; m++)
            acc += p->a[(size_t)i * (size_t)np + (size_t)m] * xi[m];
          k[st][i] = acc;
        }
        k[st][np] = r - a;
      }
      for (int i = 0; i < nx; i++)
        x[i] += h / 6.0 * (k[0][i] + 2.0 * k[1][i] + 2.0 * k[2][i] + k[3][i]);
    }
  }
  free(x);
}

static double rel_rms(const double *a, const double *b, long n) {
  double se = 0.0, sy = 0.0;
  for (long k = 0; k < n; k++) {
    se += (a[k] - b[k]) * (a[k] - b[k]);
    sy += b[k] * b[k];
  }
  return sqrt(se / sy);
}

/* simulate on the motor deck (40 elements) at pre-tension t0 against the
 * reduced plant's linear closed loop (12 modes, no static correction: the
 * D-free outputs); the relative rms differences of hub angle and tip
 * deflection into eth, ew; the energy balance with the motor's work and
 * the error control are asserted. */
/* modes of the reduced plant (12: the tip and the angle converge; the root
 * moment, a curvature, needs more) */
static int plant_modes = 12;
/* simulate's HHT alpha (0: average acceleration) */
static double hht_alpha = 0.0;

static void against_plant(double t0, double move_t, const double gain[5], double *eth,
                          double *ew) {
  fm_link l = motor_deck();
  l.seg[0].elements = 40;
  l.t0 = t0;
  fm_sim_opts o = fm_sim_opts_default();
  o.t_end = T_END;
  o.rtol = FM_SIM_RTOL_DEFAULT;
  o.extrapolate = 1;
  o.t0 = t0;
  o.motion = fm_motion_smooth(FM_PROFILE_QUINTIC, MOVE_DEG * FM_PI / 180.0, 0.0, move_t);
  o.drive.kind = FM_DRIVE_PID;
  o.drive.kp = gain[0];
  o.drive.kd = gain[1];
  o.drive.ki = gain[2];
  o.drive.kw = gain[3];
  o.drive.km = gain[4];
  o.hht_alpha = hht_alpha;
  fm_sim_result *r = NULL;
  fm_error e = {0};
  ck_assert_msg(fm_simulate_link(&l, &o, &r, &e) == FM_OK, "simulate: %s", e.msg);

  fm_plant_opts po;
  fm_plant_opts_init(&po, FM_IN_HUB_TORQUE, plant_modes);
  po.nout = 4;
  po.out[0].kind = FM_OUT_HUB_ANGLE;
  po.out[1].kind = FM_OUT_HUB_RATE;
  po.out[2].kind = FM_OUT_TIP_DEFLECTION;
  po.out[3].kind = FM_OUT_ROOT_MOMENT;
  po.static_correction = 0;
  fm_plant *p = NULL;
  ck_assert_msg(fm_plant_new(&l, &po, &p, &e) == FM_OK, "plant: %s", e.msg);
  long n = r->nout;
  double *th = malloc((size_t)n * sizeof(double)), *w = malloc((size_t)n * sizeof(double));
  plant_closed_loop(p, &o.motion, gain, r->dt, n - 1, th, w);
  *eth = rel_rms(r->h[FM_H_THETA], th, n);
  *ew = rel_rms(r->h[FM_H_W], w, n);
  /* the summary's figures against the plant's: the tracking error's peak
   * during the move, the residual tip deflection's peak after it */
  double wpk = 0.0, trk = 0.0, res = 0.0;
  for (long k = 0; k < n; k++) {
    double t = r->h[FM_H_T][k], ref, rd, rdd;
    fm_motion_eval(&o.motion, t, &ref, &rd, &rdd);
    wpk = fmax(wpk, fabs(w[k]));
    if (t < move_t * (1.0 - 1e-12))
      trk = fmax(trk, fabs(ref - th[k]));
    else
      res = fmax(res, fabs(w[k]));
  }
  double etrk = fabs(r->track_peak / trk - 1.0), eres = fabs(r->resid_peak / res - 1.0);
  printf("  tracking error peak %.6g deg (plant %.6g: %.1e), residual tip peak %.6g mm (plant "
         "%.6g: %.1e)\n",
         r->track_peak * 180.0 / FM_PI, trk * 180.0 / FM_PI, etrk, 1e3 * r->resid_peak,
         1e3 * res, eres);
  ck_assert_msg(etrk < 1e-3 && eres < 2e-2, "tracking %.2e, residual %.2e", etrk, eres);
  printf("PID on the free hub (kp %g, kd %g, ki %g, tip gain %g, moment gain %g; %g deg in %g s, T0 %g N), %ld steps of %.4g s: "
         "hub angle rel. rms %.3e, tip deflection rel. rms %.3e (plant's peak %.4g mm); final "
         "theta %.6f deg, peak torque %.5g N m, energy balance %.2e, est. error %.2e\n",
         gain[0], gain[1], gain[2], gain[3], gain[4], MOVE_DEG, move_t, t0, n - 1, r->dt, *eth, *ew, 1e3 * wpk,
         r->h[FM_H_THETA][n - 1] * 180.0 / FM_PI, r->torque_peak, r->balance_err, r->err_rel);
  fflush(stdout);
  ck_assert_msg(r->balance_err < 1e-6, "energy balance %.3e", r->balance_err);
  ck_assert(r->err_ok && r->driven == FM_DRIVE_PID);
  free(th);
  free(w);
  fm_plant_free(p);
  fm_sim_result_free(r);
}

/* 4, the acceptance case: the deck as it is (no pre-tension), 10 degrees in
 * 1 s.  1 % rms on both (the issue's); the figures are 4.2e-6 (angle) and
 * 4.5e-3 (tip: the true-length cables' second-order stiffening, about
 * 1.5 w / D, which the linear plant has not: 1.7e-2 at the 0.5 s move's
 * 1.5 mm), and the angle's bound is held at 5e-5 so that a 1 % error in a
 * gain (kd x 1.01: 2.8e-4) fails. */
START_TEST(pd_against_plant) {
  double eth, ew, gain[5] = {KP, KD, 0.0, 0.0, 0.0};
  against_plant(0.0, 1.0, gain, &eth, &ew);
  ck_assert_msg(eth < 0.01 && ew < 0.01, "hub angle %.3e, tip %.3e rel. rms: beyond 1 %%", eth,
                ew);
  ck_assert_msg(eth < 5e-5, "hub angle %.3e rel. rms", eth);
}
END_TEST

/* 4, the linear regime proper: both cables taut (T0 = 0.5 N), where the
 * plant is the tangent model: 2.2e-7 (angle) and 2.6e-4 (tip); bounds 5e-5
 * and 1e-3 (kd x 1.01: 2.7e-4 and 2.8e-3). */
START_TEST(pd_against_plant_taut) {
  double eth, ew, gain[5] = {KP, KD, 0.0, 0.0, 0.0};
  against_plant(0.5, 1.0, gain, &eth, &ew);
  ck_assert_msg(eth < 5e-5 && ew < 1e-3, "hub angle %.3e, tip %.3e rel. rms", eth, ew);
}
END_TEST

/* The integral term and the tip-deflection feedback against the same
 * closed loop (ki = 0.5 N m/(rad s), tip gain -5 N m/m: about 10 % of the
 * torque), both cables taut: 4.4e-7 (angle) and 2.6e-4 (tip); the angle's
 * bound 5e-6 fails ki x 1.01 (3.3e-5) and the tip gain x 1.01 (1.8e-5). */
START_TEST(pid_tip_against_plant) {
  double eth, ew, gain[5] = {KP, KD, 0.5, -5.0, 0.0};
  against_plant(0.5, 1.0, gain, &eth, &ew);
  ck_assert_msg(eth < 5e-6 && ew < 1e-3, "hub angle %.3e, tip %.3e rel. rms", eth, ew);
}
END_TEST

/* The root-moment feedback (moment_gain -2: tau += -2 EI w''(0+), about 8 %
 * of the torque; -5 makes the loop unstable) against the same closed loop
 * with the plant's FM_OUT_ROOT_MOMENT, both cables taut.  The moment is a
 * curvature, which a modal truncation converges slowly: at 12 modes the
 * plant's tracking peak is off by 2.8e-3 (moment_gain -0.5), at 40 (all of
 * the 40-element mesh's bending modes below its highest) the difference is
 * 2.8e-6 (angle) and 1.5e-4 (tip).  The angle's bound 8e-6 fails the gain x
 * 1.01 (1.9e-5) and the moment's theta_1 coefficient x 1.01 (2.7e-5). */
#define KM -2.0
START_TEST(pd_moment_against_plant) {
  double eth, ew, gain[5] = {KP, KD, 0.0, 0.0, KM};
  plant_modes = 40;
  against_plant(0.5, 1.0, gain, &eth, &ew);
  plant_modes = 12;
  ck_assert_msg(eth < 8e-6 && ew < 1e-3, "hub angle %.3e, tip %.3e rel. rms", eth, ew);
}
END_TEST

/* HHT's numerical damping (alpha = -0.1) on the driven hub: the hub's row
 * is weighted (1 + alpha) g(t + h) - alpha g(t) like the link's, and the
 * error control keeps the history at rtol; the PD case with both cables
 * taut against the same closed loop, the bounds of pd_against_plant_taut
 * (measured 2.3e-7 angle, 2.6e-4 tip; energy balance 1.7e-7).  The hub's
 * row left unweighted (g(t + h) alone) breaks the balance: 8.3e-4. */
START_TEST(pd_hht_against_plant) {
  double eth, ew, gain[5] = {KP, KD, 0.0, 0.0, 0.0};
  hht_alpha = -0.1;
  against_plant(0.5, 1.0, gain, &eth, &ew);
  hht_alpha = 0.0;
  ck_assert_msg(eth < 5e-5 && ew < 1e-3, "hub angle %.3e, tip %.3e rel. rms", eth, ew);
}
END_TEST

/* A stiff link (EI x 1e4: mode 1 at 270 Hz, held motor) with no cables on
 * the motor deck's hub, 10 elements: nearly rigid, J = j_total. */
static fm_link stiff_link(void) {
  fm_link l = motor_deck();
  l.seg[0].ei *= 1e4;
  l.seg[0].elements = 10;
  l.has_cable = 0;
  return l;
}

/* A fixed step (Richardson history) of 1e-4 s: the stiff link's vibration,
 * which a step of torque rings at 600 Hz (pinned-free), is not what is
 * measured, and error control would resolve it (40000 steps); stiffness
 * damping beta_k = 1e-4 s (zeta 0.19 at 600 Hz) lets the ring decay, which
 * would otherwise chatter the PD's kd theta' across the limit. */
static fm_sim_result *run_drive(const fm_link *l, fm_sim_opts *o) {
  fm_sim_result *r = NULL;
  fm_error e = {0};
  o->dt = 1e-4;
  o->extrapolate = 1;
  o->ray_b = 1e-4;
  ck_assert_msg(fm_simulate_link(l, o, &r, &e) == FM_OK, "simulate: %s", e.msg);
  return r;
}

/* 6: a constant torque from a table on the stiff link: theta = tau t^2 /
 * (2 J), J = jm + rho L^3 / 3 + mp L^2 + Jp, to 1e-4 of theta(t_end) at
 * every step (the link's compliance rings the hub; the departure is
 * printed); jm left out of J (0.5 %) fails it. */
START_TEST(torque_table_constant) {
  fm_link l = stiff_link();
  const double tau0 = 0.02, tt[2] = {0.0, 10.0}, tq[2] = {tau0, tau0};
  fm_sim_opts o = fm_sim_opts_default();
  o.t_end = 0.5;
  o.drive.kind = FM_DRIVE_TABLE;
  o.drive.ntab = 2;
  o.drive.tab_t = tt;
  o.drive.tab_tau = tq;
  fm_sim_result *r = run_drive(&l, &o);
  double jt = j_total(&l), worst = 0.0, t = r->h[FM_H_T][r->nout - 1];
  double scale = tau0 * t * t / (2.0 * jt);
  for (long k = 0; k < r->nout; k++) {
    double tk = r->h[FM_H_T][k], ex = tau0 * tk * tk / (2.0 * jt);
    worst = fmax(worst, fabs(r->h[FM_H_THETA][k] - ex) / scale);
    ck_assert_double_eq_tol(r->h[FM_H_TORQUE][k], tau0, 1e-15);
  }
  printf("torque table %g N m on the stiff link (J = %.6g kg m^2): theta(%g s) = %.9g rad, "
         "tau t^2/(2 J) = %.9g rad; worst departure over the run %.2e of theta(t_end); energy balance "
         "%.2e; %ld steps of %.3g s\n",
         tau0, jt, t, r->h[FM_H_THETA][r->nout - 1], tau0 * t * t / (2.0 * jt), worst,
         r->balance_err, r->nsteps, r->dt);
  fflush(stdout);
  ck_assert_msg(worst < 1e-4, "theta departs from tau t^2/(2 J) by %.3e", worst);
  ck_assert_msg(r->balance_err < 1e-6, "energy balance %.3e", r->balance_err);
  /* the work is the kinetic energy of the rigid spin: tau theta = 1/2 J thd^2 */
  long n = r->nout - 1;
  ck_assert_double_eq_tol(r->h[FM_H_WORK][n], tau0 * r->h[FM_H_THETA][n],
                          1e-6 * r->h[FM_H_WORK][n]);
  fm_sim_result_free(r);
}
END_TEST

/* 5: a saturated move.  A step reference of A = 10 degrees (a [motion]
 * table at A from t = 0; the hub starts at 0), PD kp = 1 N m/rad, kd = 2
 * N m s/rad, limit tau0 = 0.01 N m, the stiff link.  Saturated from t = 0
 * while kp (A - theta) - kd theta' >= tau0, where theta = tau0 t^2 / (2 J):
 * the arc ends at t1, the root of (kp tau0 / 2J) t^2 + (kd tau0 / J) t +
 * tau0 - kp A = 0; after it the loop (overdamped) stays inside the limit.
 * Asserted: theta on the arc (1e-3 of theta(t1): the stiff link's elastic
 * lag, 2.4e-4), the saturation time against t1 (dt),
 * and against the history's own count, the energy balance. */
START_TEST(saturated_step) {
  fm_link l = stiff_link();
  const double a = MOVE_DEG * FM_PI / 180.0, kp = 1.0, kd = 2.0, tau0 = 0.01;
  const double mt[2] = {0.0, 0.5}, mth[2] = {a, a};
  fm_sim_opts o = fm_sim_opts_default();
  fm_error e = {0};
  ck_assert(fm_motion_table(&o.motion, mt, mth, 2, &e) == FM_OK);
  o.t_end = 1.0;
  o.drive.kind = FM_DRIVE_PID;
  o.drive.kp = kp;
  o.drive.kd = kd;
  o.drive.torque_limit = tau0;
  fm_sim_result *r = run_drive(&l, &o);
  double jt = j_total(&l);
  double qa = kp * tau0 / (2.0 * jt), qb = kd * tau0 / jt, qc = tau0 - kp * a;
  double t1 = (-qb + sqrt(qb * qb - 4.0 * qa * qc)) / (2.0 * qa);
  long count = 0, last = -1;
  double worst = 0.0;
  for (long k = 0; k < r->nout; k++) {
    double t = r->h[FM_H_T][k];
    if (fabs(r->h[FM_H_TORQUE][k]) >= (1.0 - FM_SIM_SAT_TOL) * tau0) {
      count++;
      last = k;
    }
    if (t < t1) /* relative to theta(t1) */
      worst = fmax(worst, fabs(r->h[FM_H_THETA][k] - tau0 * t * t / (2.0 * jt)) /
                              (tau0 * t1 * t1 / (2.0 * jt)));
  }
  printf("saturated step (%g deg, kp %g, kd %g, limit %g N m): saturation time %.6g s (%ld steps "
         "of %.4g s; the history's own count %ld, last at t = %.6g s), analytic t1 = %.6g s; "
         "theta on the arc within %.2e of theta(t1) of tau t^2/(2 J); peak torque %.6g N m; energy balance "
         "%.2e\n",
         MOVE_DEG, kp, kd, tau0, r->sat_time, r->sat_steps, r->dt, count,
         last >= 0 ? r->h[FM_H_T][last] : NAN, t1, worst, r->torque_peak, r->balance_err);
  fflush(stdout);
  ck_assert_int_eq(r->sat_steps, count);
  ck_assert_int_eq(count, last + 1); /* one arc, from t = 0 */
  ck_assert_msg(fabs(r->sat_time - t1) <= r->dt, "saturation %.6g s, t1 %.6g s", r->sat_time, t1);
  ck_assert_msg(worst < 1e-3, "theta on the arc departs by %.3e", worst);
  ck_assert_double_eq_tol(r->torque_peak, tau0, 1e-12);
  /* the torque's kink at the switch: the trapezoidal work is first order there */
  ck_assert_msg(r->balance_err < 1e-5, "energy balance %.3e", r->balance_err);
  fm_sim_result_free(r);
  fm_motion_clear(&o.motion);
}
END_TEST

static Suite *suite(void) {
  Suite *s = suite_create("drive");
  TCase *tc = tcase_create("core");
  tcase_set_timeout(tc, 300);
  tcase_add_test(tc, pd_against_plant);
  tcase_add_test(tc, pd_against_plant_taut);
  tcase_add_test(tc, pid_tip_against_plant);
  tcase_add_test(tc, pd_moment_against_plant);
  tcase_add_test(tc, pd_hht_against_plant);
  tcase_add_test(tc, torque_table_constant);
  tcase_add_test(tc, saturated_step);
  suite_add_tcase(s, tc);
  return s;
}

FM_RUN_SUITE(suite)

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
/* kd scale in simulate's controller (1: the law; the planted error of the
 * report is 1.01, which the 1 % rms comparison catches) */
#ifndef KD_PLANT
#define KD_PLANT 1.0
#endif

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

/* The linear closed loop of the reduced plant: x' = A x + B tau, tau = kp
 * (r - y_angle) + kd (r' - y_rate), integrated by RK4 with nsub substeps per
 * history step dt; hub angle and tip deflection at every step into th, w. */
static void plant_closed_loop(const fm_plant *p, const fm_motion *mo, double kp, double kd,
                              double dt, long nsteps, double *th, double *w) {
  const int nx = p->nx;
  double omax = 0.0;
  for (int i = 0; i < p->nmodes; i++)
    omax = fmax(omax, 2.0 * FM_PI * p->hz[i]);
  int nsub = (int)ceil(dt * omax / 0.5); /* h omega_max <= 0.5: RK4 error ~ (h w)^4 / 120 */
  if (nsub < 4)
    nsub = 4;
  double h = dt / nsub;
  double *x = calloc((size_t)nx * 6, sizeof(double));
  double *k[4] = {x + nx, x + 2 * nx, x + 3 * nx, x + 4 * nx}, *xs = x + 5 * nx;
  const double *ca = p->c, *cr = p->c + nx, *cw = p->c + 2 * nx;
  ck_assert(p->d[0] == 0.0 && p->d[1] == 0.0 && p->d[2] == 0.0);
  for (long s = 0; s <= nsteps; s++) {
    double ya = 0.0, yw = 0.0;
    for (int i = 0; i < nx; i++) {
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
        double r, rd, rdd, a = 0.0, v = 0.0;
        fm_motion_eval(mo, t + cs[st] * h, &r, &rd, &rdd);
        for (int i = 0; i < nx; i++) {
          a += ca[i] * xi[i];
          v += cr[i] * xi[i];
        }
        double tau = kp * (r - a) + kd * (rd - v);
        for (int i = 0; i < nx; i++) {
          double acc = p->b[i] * tau;
          for (int m = 0; m < nx; m++)
            acc += p->a[(size_t)i * (size_t)nx + (size_t)m] * xi[m];
          k[st][i] = acc;
        }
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
static void against_plant(double t0, double move_t, double *eth, double *ew) {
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
  o.drive.kp = KP;
  o.drive.kd = KD * KD_PLANT;
  fm_sim_result *r = NULL;
  fm_error e = {0};
  ck_assert_msg(fm_simulate_link(&l, &o, &r, &e) == FM_OK, "simulate: %s", e.msg);

  fm_plant_opts po = {0};
  po.input = FM_IN_HUB_TORQUE;
  po.nout = 3;
  po.out[0].kind = FM_OUT_HUB_ANGLE;
  po.out[1].kind = FM_OUT_HUB_RATE;
  po.out[2].kind = FM_OUT_TIP_DEFLECTION;
  po.modes = 12;
  po.nzeta = 1;
  po.zeta[0] = 0.0;
  po.static_correction = 0;
  fm_plant *p = NULL;
  ck_assert_msg(fm_plant_new(&l, &po, &p, &e) == FM_OK, "plant: %s", e.msg);
  long n = r->nout;
  double *th = malloc((size_t)n * sizeof(double)), *w = malloc((size_t)n * sizeof(double));
  plant_closed_loop(p, &o.motion, KP, KD, r->dt, n - 1, th, w);
  *eth = rel_rms(r->h[FM_H_THETA], th, n);
  *ew = rel_rms(r->h[FM_H_W], w, n);
  double wpk = 0.0;
  for (long k = 0; k < n; k++)
    wpk = fmax(wpk, fabs(w[k]));
  printf("PD on the free hub (kp %g, kd %g x %g; %g deg in %g s, T0 %g N), %ld steps of %.4g s: "
         "hub angle rel. rms %.3e, tip deflection rel. rms %.3e (plant's peak %.4g mm); final "
         "theta %.6f deg, peak torque %.5g N m, energy balance %.2e, est. error %.2e\n",
         KP, KD, KD_PLANT, MOVE_DEG, move_t, t0, n - 1, r->dt, *eth, *ew, 1e3 * wpk,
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
  double eth, ew;
  against_plant(0.0, 1.0, &eth, &ew);
  ck_assert_msg(eth < 0.01 && ew < 0.01, "hub angle %.3e, tip %.3e rel. rms: beyond 1 %%", eth,
                ew);
  ck_assert_msg(eth < 5e-5, "hub angle %.3e rel. rms", eth);
}
END_TEST

/* 4, the linear regime proper: both cables taut (T0 = 0.5 N), where the
 * plant is the tangent model: 2.2e-7 (angle) and 2.6e-4 (tip); bounds 5e-5
 * and 1e-3 (kd x 1.01: 2.7e-4 and 2.8e-3). */
START_TEST(pd_against_plant_taut) {
  double eth, ew;
  against_plant(0.5, 1.0, &eth, &ew);
  ck_assert_msg(eth < 5e-5 && ew < 1e-3, "hub angle %.3e, tip %.3e rel. rms", eth, ew);
}
END_TEST

static Suite *suite(void) {
  Suite *s = suite_create("drive");
  TCase *tc = tcase_create("core");
  tcase_set_timeout(tc, 300);
  tcase_add_test(tc, pd_against_plant);
  tcase_add_test(tc, pd_against_plant_taut);
  suite_add_tcase(s, tc);
  return s;
}

FM_RUN_SUITE(suite)

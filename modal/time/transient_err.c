/*
 * transient_err.c -- the history of a simulation and its error estimate
 * (fm_transient.h, fm_sim_result): Richardson extrapolation of HHT runs at
 * dt/2, dt and 2 dt, or (the plain history) step doubling of runs at dt and
 * 2 dt.
 *
 * The integrator is second order: y_h = y + C h^2 + O(h^4) (for alpha = 0
 * the trapezoidal rule, whose error expands in even powers).  The history is
 * R(dt) = (4 y_dt/2 - y_dt) / 3 = y + O(dt^4), and its error is estimated
 * from R(2 dt) = (4 y_dt - y_2dt) / 3.  Were the motion smooth, R(2 dt) -
 * R(dt) = 15 C4 dt^4 and the error of R(dt) |R(2 dt) - R(dt)| / 15; but the
 * tension-only cables switch (the force's second derivative jumps where w_L
 * crosses 0 without a pre-tension, its first where a pre-tensioned cable
 * goes slack), which leaves error terms of lower order p, and the error is
 * |R(2 dt) - R(dt)| / (2^p - 1).  Measured against runs at dt/16: p = 2.3 ..
 * 3.6 on the paper's move, 1.4 .. 1.6 with the hub held and the tip released
 * from 2 mm (larger swings, stronger cable nonlinearity).  The estimate is
 * FM_SIM_ERR_FACTOR |R(2 dt) - R(dt)| = 3/4 of it: above the error for
 * p >= 1.22, within 10 times it up to p = 3.7.
 * Every column is extrapolated so, the energies included (so the runs'
 * energy balances combine into the history's), but d_rtp and the tensions,
 * which are evaluated at the extrapolated tip state (so that a slack cable
 * carries exactly 0 N), and a driven hub's torque and its terms, the law at
 * the extrapolated state (so that the torque limit holds exactly).
 */
#include "fm_transient.h"

#include "transient_internal.h"

#include <math.h>

/* 1 for a column every run has the same (time, a prescribed motion, the
 * reference), whose error is 0; a torque drive's torque-table columns are
 * the law's terms (0). */
static int prescribed(const fm_simsys *ss, int c) {
  if (c == FM_H_T || c == FM_H_THREF)
    return 1;
  if (c >= FM_H_THREF && !ss->driven)
    return 1;
  return !ss->driven && (c == FM_H_THETA || c == FM_H_THD);
}

/* The cables' slack/taut switches (T1 or T2 changing between 0 and > 0) of
 * run y sampled at every stride-th of its rows 0 .. last. */
static long switches(double *const *y, long last, long stride) {
  long n = 0;
  for (int c = FM_H_T1; c <= FM_H_T2; c++)
    for (long k = stride; k <= last; k += stride)
      n += (y[c][k] > 0.0) != (y[c][k - stride] > 0.0);
  return n;
}

/* Compare the runs' switches on the 2 dt grid (nh: steps of dt): y[0..nrun-1]
 * at dt/2, dt, 2 dt (extrapolated) or dt, 2 dt (plain, y[0] at dt). */
static void count_switches(double *y[3][FM_RUN_NCOL], long nh, int extrapolate,
                           fm_sim_result *r) {
  const long m = nh / 2; /* rows of the 2 dt grid - 1 */
  r->err_switches[0] = r->err_switches[1] = r->err_switches[2] = -1;
  r->err_events_ok = 1;
  int lv0 = extrapolate ? 0 : 1; /* err_switches[1] is the run at dt */
  for (int lv = 0; lv + lv0 < 3; lv++) {
    if (!y[lv][0])
      continue;
    long stride = (extrapolate ? 4 : 2) >> lv;
    r->err_switches[lv + lv0] = switches(y[lv], m * stride, stride);
  }
  /* the history's own runs (dt/2 and dt; plain: dt and 2 dt) must agree: a
   * 2 dt run that alone disagrees only enlarges |R(2 dt) - R(dt)| */
  const long a = r->err_switches[lv0], b = r->err_switches[lv0 + 1];
  r->err_events_ok = a < 0 || b < 0 || a == b;
}

/* No estimate: every figure NAN, err_rel infinite (rtol is not met). */
static void no_estimate(fm_sim_result *r) {
  for (int c = 0; c < FM_H_NCOL; c++)
    r->err_rms[c] = r->err_max[c] = r->err_rel_rms[c] = r->err_rel_free[c] = NAN;
  r->err_rel = INFINITY;
}

/* One extrapolated row from the finer run a (row ia) and the coarser b
 * (row ib, the same time) into out[FM_H_NCOL]. */
static void rich_row(const fm_simsys *ss, double *const *a, long ia, double *const *b, long ib,
                     double *out) {
  double x[FM_RUN_NCOL];
  for (int c = 0; c < FM_RUN_NCOL; c++)
    x[c] = (4.0 * a[c][ia] - b[c][ib]) / 3.0;
  for (int c = 0; c < FM_H_NCOL; c++)
    out[c] = x[c];
  out[FM_H_T] = a[FM_H_T][ia]; /* the prescribed columns are the same in every run */
  out[FM_H_THREF] = a[FM_H_THREF][ia];
  if (!ss->driven) {
    out[FM_H_THETA] = a[FM_H_THETA][ia];
    out[FM_H_THD] = a[FM_H_THD][ia];
  }
  double ten[2];
  fm_cables_eval3(&ss->cables, x[FM_RUN_UC], x[FM_H_W], x[FM_RUN_TH0], NULL, NULL, NULL, ten);
  out[FM_H_DRTP] = fm_sim_drtp(ss->length, x[FM_H_W], x[FM_RUN_UF]);
  if (ss->driven) { /* the law at the extrapolated state: the limit holds exactly */
    double terms[5], ref, dtau[5];
    int sat;
    out[FM_H_TORQUE] = fm_sim_drive_torque(ss, ss->motion, out[FM_H_T], x[FM_H_THETA],
                                           x[FM_H_THD], x[FM_RUN_Z], x[FM_H_W], x[FM_RUN_MR],
                                           terms, &ref, dtau, &sat);
    out[FM_H_THREF] = ref;
    for (int k = 0; k < 5; k++)
      out[FM_H_TAU_P + k] = terms[k];
  }
  out[FM_H_T1] = ten[0];
  out[FM_H_T2] = ten[1];
}

void fm_sim_extrapolate(const fm_simsys *ss, double *y[3][FM_RUN_NCOL], long nh, double t_move,
                        fm_sim_result *r) {
  const double s = FM_SIM_ERR_FACTOR;
  double se[FM_H_NCOL] = {0}, sy[FM_H_NCOL] = {0}, sef[FM_H_NCOL] = {0}, syf[FM_H_NCOL] = {0};
  long nf = 0;
  for (int c = 0; c < FM_H_NCOL; c++)
    r->err_max[c] = 0.0;
  for (long k = 0; k <= nh; k++) {
    double row[FM_H_NCOL];
    rich_row(ss, y[0], 2 * k, y[1], k, row);
    for (int c = 0; c < FM_H_NCOL; c++)
      r->h[c][k] = row[c];
    if ((k & 1) || !y[2][0])
      continue;
    double cr[FM_H_NCOL]; /* R(2 dt) at the coarse run's row k / 2 */
    rich_row(ss, y[1], k, y[2], k / 2, cr);
    int after = row[FM_H_T] >= t_move * (1.0 - 1e-12);
    nf += after;
    for (int c = 0; c < FM_H_NCOL; c++) {
      double e = s * fabs(cr[c] - row[c]), yy = row[c];
      se[c] += e * e;
      sy[c] += yy * yy;
      r->err_max[c] = e > r->err_max[c] ? e : r->err_max[c];
      if (after) {
        sef[c] += e * e;
        syf[c] += yy * yy;
      }
    }
  }
  count_switches(y, nh, 1, r);
  if (!y[2][0]) { /* the run at 2 dt failed (run_levels): no estimate */
    no_estimate(r);
    return;
  }
  long m = nh / 2 + 1;
  r->err_rel = 0.0;
  for (int c = 0; c < FM_H_NCOL; c++) {
    if (prescribed(ss, c)) {
      r->err_rms[c] = r->err_max[c] = r->err_rel_rms[c] = r->err_rel_free[c] = 0.0;
      continue;
    }
    r->err_rms[c] = sqrt(se[c] / (double)m);
    r->err_rel_rms[c] = sy[c] > 0.0 ? sqrt(se[c] / sy[c]) : 0.0;
    r->err_rel_free[c] = nf > 1 && syf[c] > 0.0 ? sqrt(sef[c] / syf[c]) : 0.0;
    if (c == FM_H_W || c == FM_H_DRTP || (ss->driven && c == FM_H_THETA))
      r->err_rel = fmax(r->err_rel, fmax(r->err_rel_rms[c], r->err_rel_free[c]));
  }
}

/* The plain history: y_dt = y + C dt^2 + ..., y_2dt = y + 4 C dt^2 + ...,
 * so the error of y_dt is (y_2dt - y_dt) / 3 to leading order; counted twice
 * (FM_SIM_ERR_PLAIN = 2/3: measured 1.9 .. 3 times the true error on the
 * paper's move against dt/16). */
void fm_sim_step_doubling(const fm_simsys *ss, double *y[3][FM_RUN_NCOL], long nh, double t_move,
                          fm_sim_result *r) {
  double *const *f = y[0], *const *hc = y[1];
  for (int c = 0; c < FM_H_NCOL; c++)
    for (long k = 0; k <= nh; k++)
      r->h[c][k] = f[c][k];
  count_switches(y, nh, 0, r);
  if (!hc[0]) { /* the run at 2 dt failed (run_levels): no estimate */
    no_estimate(r);
    return;
  }
  const long m = nh / 2;
  const double s = FM_SIM_ERR_PLAIN;
  const double *t = r->h[FM_H_T];
  r->err_rel = 0.0;
  for (int c = 0; c < FM_H_NCOL; c++) {
    r->err_rms[c] = r->err_max[c] = r->err_rel_rms[c] = r->err_rel_free[c] = 0.0;
    if (prescribed(ss, c))
      continue;
    const double *yy = r->h[c];
    double se = 0.0, sy = 0.0, sef = 0.0, syf = 0.0, emax = 0.0;
    long nf = 0;
    for (long j = 0; j <= m; j++) {
      double e = s * fabs(hc[c][j] - yy[2 * j]), v = yy[2 * j];
      se += e * e;
      sy += v * v;
      emax = e > emax ? e : emax;
      if (t[2 * j] >= t_move * (1.0 - 1e-12)) {
        sef += e * e;
        syf += v * v;
        nf++;
      }
    }
    r->err_rms[c] = sqrt(se / (double)(m + 1));
    r->err_max[c] = emax;
    r->err_rel_rms[c] = sy > 0.0 ? sqrt(se / sy) : 0.0;
    r->err_rel_free[c] = nf > 1 && syf > 0.0 ? sqrt(sef / syf) : 0.0;
    if (c == FM_H_W || c == FM_H_DRTP || (ss->driven && c == FM_H_THETA))
      r->err_rel = fmax(r->err_rel, fmax(r->err_rel_rms[c], r->err_rel_free[c]));
  }
}

/* transient_post.c -- the summary of a simulated history (fm_transient.h):
 * overshoot, settling, cable tensions and slack, energy checks, and the
 * frequency identified from d_rtp after the move. */
#include "fm_transient.h"

#include "transient_internal.h"

#include <math.h>
#include <stdlib.h>

double fm_sim_move_end(const fm_sim_opts *o) {
  if (o->drive.kind == FM_DRIVE_TABLE && o->drive.ntab > 0)
    return o->drive.tab_t[o->drive.ntab - 1];
  return fm_motion_end(&o->motion);
}

/* A torque drive's figures (fm_sim_result): kf the first step after the move. */
static void drive_summary(const fm_sim_opts *o, fm_sim_result *r, long kf) {
  const long n = r->nout;
  const double *t = r->h[FM_H_T], *tau = r->h[FM_H_TORQUE], *w = r->h[FM_H_W];
  const double *th = r->h[FM_H_THETA], *ref = r->h[FM_H_THREF];
  const double lim = o->drive.torque_limit > 0.0 ? o->drive.torque_limit : INFINITY;
  const int pid = o->drive.kind == FM_DRIVE_PID;
  r->driven = o->drive.kind;
  r->torque_peak = r->t_torque_peak = r->track_peak = r->resid_peak = r->resid_rms = 0.0;
  r->sat_steps = 0;
  r->sat_time = 0.0;
  double ss = 0.0;
  int prev = 0;
  for (long k = 0; k < n; k++) {
    if (fabs(tau[k]) > r->torque_peak) {
      r->torque_peak = fabs(tau[k]);
      r->t_torque_peak = t[k];
    }
    int at = fabs(tau[k]) >= (1.0 - FM_SIM_SAT_TOL) * lim;
    r->sat_steps += at;
    if (k && (at || prev)) /* the interval from the last step, half for each end at it */
      r->sat_time += 0.5 * (t[k] - t[k - 1]) * (at + prev);
    prev = at;
    if (pid && k < kf && fabs(ref[k] - th[k]) > r->track_peak)
      r->track_peak = fabs(ref[k] - th[k]);
    if (k >= kf) {
      r->resid_peak = fmax(r->resid_peak, fabs(w[k]));
      ss += w[k] * w[k];
    }
  }
  r->resid_rms = kf < n ? sqrt(ss / (double)(n - kf)) : 0.0;
  r->track_final = pid ? ref[n - 1] - th[n - 1] : 0.0;
}

fm_status fm_sim_summarize(const fm_link *l, const fm_sim_opts *o, fm_sim_result *r,
                           fm_error *err) {
  const double len = fm_link_length(l);
  const long n = r->nout;
  double *t = r->h[FM_H_T], *d = r->h[FM_H_DRTP], *t1 = r->h[FM_H_T1], *t2 = r->h[FM_H_T2];
  double *e = r->h[FM_H_TOTAL], *w = r->h[FM_H_WORK], *ds = r->h[FM_H_DISS];
  r->t_move_end = fm_sim_move_end(o);
  long kf = 0; /* first kept step at or after the move's end */
  while (kf < n && t[kf] < r->t_move_end * (1.0 - 1e-12))
    kf++;
  r->peak_move = r->peak_free = 0.0;
  double wmax = 0.0, emax = 0.0;
  for (long k = 0; k < n; k++) {
    double a = fabs(d[k]);
    if (k < kf)
      r->peak_move = a > r->peak_move ? a : r->peak_move;
    else
      r->peak_free = a > r->peak_free ? a : r->peak_free;
    double aw = fabs(r->h[FM_H_W][k]);
    wmax = aw > wmax ? aw : wmax;
    emax = e[k] > emax ? e[k] : emax;
  }
  r->overshoot_deg = r->peak_free / len * 180.0 / FM_PI; /* d_rtp = L phi */
  r->settle_tol = o->settle_tol > 0.0 ? o->settle_tol : 0.02 * r->peak_free;
  r->settle_time = NAN;
  if (kf < n) {
    long last = -1;
    for (long k = n - 1; k >= kf; k--)
      if (fabs(d[k]) > r->settle_tol) {
        last = k;
        break;
      }
    if (last < 0)
      r->settle_time = 0.0;
    else if (last < n - 1)
      r->settle_time = t[last + 1] - r->t_move_end;
  }
  /* tensions and slack */
  r->tmax[0] = r->tmax[1] = r->tmax_free[0] = r->tmax_free[1] = 0.0;
  r->t_tmax[0] = r->t_tmax[1] = 0.0;
  r->t_tmax_free[0] = r->t_tmax_free[1] = NAN;
  r->tmin[0] = r->tmin[1] = INFINITY;
  r->both_taut = r->both_slack = r->alternations = 0;
  int single = 0;
  for (long k = 0; k < n; k++) {
    double tt[2] = {t1[k], t2[k]};
    for (int j = 0; j < 2; j++) {
      if (tt[j] > r->tmax[j]) {
        r->tmax[j] = tt[j];
        r->t_tmax[j] = t[k];
      }
      if (k >= kf && (tt[j] > r->tmax_free[j] || isnan(r->t_tmax_free[j]))) {
        r->tmax_free[j] = tt[j];
        r->t_tmax_free[j] = t[k];
      }
      r->tmin[j] = tt[j] < r->tmin[j] ? tt[j] : r->tmin[j];
    }
    if (k < kf || !l->has_cable)
      continue;
    int s = tt[0] > 0.0 && tt[1] == 0.0 ? 1 : tt[1] > 0.0 && tt[0] == 0.0 ? 2 : 0;
    if (tt[0] > 0.0 && tt[1] > 0.0)
      r->both_taut++;
    if (tt[0] == 0.0 && tt[1] == 0.0)
      r->both_slack++;
    if (s && single && s != single)
      r->alternations++;
    if (s)
      single = s;
  }
  if (!l->has_cable)
    r->tmin[0] = r->tmin[1] = 0.0;
  /* energy checks */
  r->energy_drift = NAN;
  if (kf < n && e[kf] > 0.0) {
    /* a driven hub's motor works after the move too: E + D - W */
    const int drv = o->drive.kind != FM_DRIVE_MOTION;
    double ref = e[kf] + ds[kf] - (drv ? w[kf] : 0.0), worst = 0.0;
    for (long k = kf; k < n; k++) {
      double dev = fabs(e[k] + ds[k] - (drv ? w[k] : 0.0) - ref);
      worst = dev > worst ? dev : worst;
    }
    r->energy_drift = worst / e[kf];
  }
  r->balance_err = NAN;
  if (emax > 0.0) {
    double worst = 0.0;
    for (long k = 0; k < n; k++) {
      double dev = fabs(e[k] - e[0] - w[k] + ds[k]);
      worst = dev > worst ? dev : worst;
    }
    r->balance_err = worst / emax;
  }
  /* the balance check: see FM_SIM_BALANCE_TOL */
  r->balance_ok = !(r->balance_err > FM_SIM_BALANCE_TOL);
  if (!r->balance_ok)
    fm_sim_warn(r, "energy balance |E - E0 - W + D| = %.3g of the largest energy > %g: the "
                   "history does not follow its equations of motion (a move or a step too "
                   "short to resolve, or motion beyond the model); refine dt",
                r->balance_err, FM_SIM_BALANCE_TOL);
  if (wmax > 0.05 * len) /* %.3g: a huge deflection must not overflow the buffer */
    fm_sim_warn(r, "the tip deflects %.3g m = %.3g %% of the link length: beyond the small "
                   "deflections this linear beam model assumes",
                wmax, 100.0 * wmax / len);
  if (o->t0 > 0.0 && kf < n && r->both_taut < n - kf)
    fm_sim_warn(r, "with pre-tension %g N a cable went slack after the move: the motion "
                   "exceeds the range where both cables stay taut, and the linearised "
                   "frequency does not apply",
                o->t0);
  if (o->t0 > 0.0 && kf < n && r->both_taut == n - kf) {
    /* both taut throughout, but the free vibration's foreshortening (second
     * order in its amplitude) shortens both cables: their mean tension, and
     * with it the compression and the frequency, follow the amplitude */
    double sum = 0.0;
    for (long k = kf; k < n; k++)
      sum += 0.5 * (t1[k] + t2[k]);
    double tm = sum / (double)(n - kf), dev = (tm - o->t0) / o->t0;
    if (fabs(dev) > FM_SIM_TENSION_TOL)
      fm_sim_warn(r, "the cables' mean tension after the move is %.4g N, %.2g %% %s the "
                     "pre-tension %g N (the vibration's foreshortening): the identified "
                     "frequency moves from the linearised one with the amplitude; a "
                     "smaller move stays in the linear range",
                  tm, 100.0 * fabs(dev), dev < 0.0 ? "below" : "above", o->t0);
  }
  if (l->has_cable && o->t0 == 0.0 && o->compression < 0 && r->tmax[0] + r->tmax[1] > 0.0)
    fm_sim_warn(r, "the taut cable's tension (peak %.3g N) compresses the link by about as "
                   "much, which this run leaves out (the paper's model, T0 = 0); "
                   "--compression on includes it",
                fmax(r->tmax[0], r->tmax[1]));
  if (o->drive.kind != FM_DRIVE_MOTION)
    drive_summary(o, r, kf);
  /* identification of the free vibration */
  r->f_ident = r->zeta_ident = r->f_rel = NAN;
  long nfree = n - kf; /* every step is in the record here (thinned after) */
  double tdt = r->dt;
  double need = r->nmodal ? 2.0 / r->modal_hz[0] : 0.0;
  if (nfree < 64 || (double)(nfree - 1) * tdt < need) {
    fm_sim_warn(r, "the record after the move (%.3g s, %ld samples) is too short to identify "
                   "a frequency: run longer (t_end)",
                nfree > 0 ? (double)(nfree - 1) * tdt : 0.0, nfree > 0 ? nfree : 0);
    return FM_OK;
  }
  if (r->peak_free == 0.0) {
    fm_sim_warn(r, "no vibration after the move: nothing to identify");
    return FM_OK;
  }
  /* the pencil method as `identify` runs it, the five strongest
   * components, with an offset only: d_rtp is measured in the frame that
   * turns with the hub, where a simulation has no sensor drift to model */
  fm_identify_opts io = fm_identify_opts_default();
  io.max_peaks = 5;
  io.trend = 0;
  /* The fit's passes cost O(samples) each, and a step fine enough for a modal
   * basis's highest mode gives 3 times the samples of the default run (73578
   * steps with --basis 10: the identification took 17 of the process's 18 s
   * user time).  Beyond FM_SIM_ID_SAMPLES the record is every dec-th sample,
   * keeping at least 4 per period of mode resolve_modes (20 dt_default), the
   * highest the step resolves: no mode it holds aliases. */
  long dec = (nfree + FM_SIM_ID_SAMPLES - 1) / FM_SIM_ID_SAMPLES;
  const long dmax = (long)floor(5.0 * r->dt_default / tdt * (1.0 + 1e-9));
  dec = dec > dmax ? dmax : dec;
  double *dd = NULL;
  const double *rec = d + kf;
  if (dec > 1) {
    long nd = (nfree - 1) / dec + 1;
    if (!(dd = malloc((size_t)nd * sizeof *dd)))
      return fm_fail(err, FM_ESYS, "out of memory for the identification record");
    for (long i = 0; i < nd; i++)
      dd[i] = rec[i * dec];
    rec = dd, nfree = nd, tdt *= (double)dec;
  }
  fm_error e2 = {0};
  fm_status st = fm_identify(rec, nfree, tdt, &io, &r->id, &e2);
  free(dd);
  if (st == FM_ESYS)
    return fm_fail(err, FM_ESYS, "%s", e2.msg);
  if (st) {
    fm_sim_warn(r, "identification of d_rtp failed: %s", e2.msg);
    return FM_OK;
  }
  /* mode 1 in the signal: the component nearest the linearised f1, within 10 %;
   * a driven hub's: the strongest (the linearised f1 is the held motor's) */
  double best = 0.1, amax = 0.0;
  for (int i = 0; r->driven && i < r->id->ncomp; i++)
    if (fabs(r->id->comp[i].amplitude) > amax && fabs(r->id->comp[i].zeta) < 0.3) {
      amax = fabs(r->id->comp[i].amplitude);
      r->fund = i;
    }
  for (int i = 0; !r->driven && r->nmodal && i < r->id->ncomp; i++) {
    double dev = fabs(r->id->comp[i].freq / r->modal_hz[0] - 1.0);
    if (dev < best) {
      best = dev;
      r->fund = i;
    }
  }
  if (r->fund < 0)
    fm_sim_warn(r, "no component of d_rtp within 10 %% of the linearised f1 = %.6g Hz: mode 1 "
                   "is not visible in this response",
                r->nmodal ? r->modal_hz[0] : NAN);
  if (r->fund >= 0) {
    r->f_ident = r->id->comp[r->fund].freq;
    r->zeta_ident = r->id->comp[r->fund].zeta;
    if (r->nmodal && !r->driven)
      r->f_rel = (r->f_ident - r->modal_hz[0]) / r->modal_hz[0];
  }
  if (!r->id->fit_converged)
    fm_sim_warn(r, "the damped-sinusoid fit of d_rtp did not converge: the identified "
                   "frequency is the spectral peak's only");
  return FM_OK;
}

/* sim_write.c -- summary, history and figure of a transient run (fm_simio.h). */
#include "fm_simio.h"
#include "fm_plot.h"
#include "io_internal.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *profile_name(fm_profile p) {
  static const char *const N[] = {"quintic", "cycloidal", "table", "hold"};
  return N[p];
}

static void describe(FILE *f, const fm_sim_result *r, const fm_deck *d, const fm_model *m,
                     const fm_sim_opts *o) {
  const fm_motion *mo = &o->motion;
  if (d && d->extended) {
    const fm_link *l = &d->link;
    fprintf(f, "link     extended model (`flexmodal modal` lists it): L = %g m, %d segment(s), "
               "%d point(s), hub %s, payload mp = %g kg, Jp = %g kg m^2, offset_x = %g m\n",
            fm_link_length(l), l->nseg, l->npts, isinf(l->kt) ? "clamped" : l->kt == 0.0 ? "free" : "compliant", l->mp,
            l->jp, l->ex);
  } else
    fprintf(f, "link     L = %g m, EI = %g N m^2, rho = %g kg/m; payload mp = %g kg, Jp = %g kg m^2\n",
            m->length, m->ei, m->rho, m->mp, m->jp);
  if (m->has_cable) {
    fprintf(f, "cables   k = %g N/m each from (0, +-%g m), tension-only, true lengths, "
               "pre-tension %g N\n         linearised tip stiffness %.6g N/m (%s%s)\n",
            m->k, m->d, o->t0, r->k_lin,
            o->t0 > 0.0 ? "both taut: 2 (k D^2/l0^2 + T0 L^2/l0^3)" : "one taut: kc = k D^2/l0^2",
            r->root_turns ? ", d2V/dw_L^2 with the root held" : "");
    if (r->root_turns) /* a compliant hub: the anchors turn with the root */
      fprintf(f, "         the anchors turn with the root: d2V/dw_L dtheta_0 = %.6g N/rad, "
                 "d2V/dtheta_0^2 = %.6g N m/rad (%s)\n",
              r->k_wth0, r->k_th0, o->t0 > 0.0 ? "both taut" : "one taut, as kc");
  } else
    fprintf(f, "cables   none\n");
  const fm_drive *dr = &o->drive;
  const double fr = d ? d->link.friction : 0.0, jmv = d ? d->link.jm : 0.0;
  if (dr->kind == FM_DRIVE_TABLE)
    fprintf(f, "motor    torque table of %d points over [%g, %g] s (linear, 0 after), limit %g N "
               "m, friction %g N m s/rad, jm %g kg m^2\n",
            dr->ntab, dr->tab_t[0], dr->tab_t[dr->ntab - 1],
            dr->torque_limit > 0.0 ? dr->torque_limit : INFINITY, fr, jmv);
  if (dr->kind == FM_DRIVE_PID)
    fprintf(f,
            "control  PID: kp %g N m/rad, kd %g N m s/rad, ki %g N m/(rad s), tip gain %g N m/m, "
            "moment gain %g N m/(N m); limit %g N m, friction %g N m s/rad, jm %g kg m^2; the "
            "reference:\n",
            dr->kp, dr->kd, dr->ki, dr->kw, dr->km,
            dr->torque_limit > 0.0 ? dr->torque_limit : INFINITY, fr, jmv);
  if (dr->kind == FM_DRIVE_TABLE)
    ; /* no [motion] */
  else if (mo->profile == FM_PROFILE_HOLD)
    fprintf(f, "motion   hub held (initial tip deflection %g m)\n", o->w0);
  else if (mo->profile == FM_PROFILE_TABLE)
    fprintf(f, "motion   table of %d points, %g -> %g deg over [%g, %g] s (clamped cubic spline)\n",
            mo->npts, mo->th[0] * 180.0 / FM_PI, mo->th[mo->npts - 1] * 180.0 / FM_PI, mo->t[0],
            mo->t[mo->npts - 1]);
  else
    fprintf(f, "motion   %s, 0 -> %g deg in %g s from t = %g s, then held\n",
            profile_name(mo->profile), mo->angle * 180.0 / FM_PI, mo->duration, mo->start);
  if (o->ray_a > 0.0 || o->ray_b > 0.0 || o->zeta > 0.0)
    fprintf(f, "damping  Rayleigh alpha_m = %g 1/s, beta_k = %g s; modal ratio %g\n", o->ray_a,
            o->ray_b, o->zeta);
  else
    fprintf(f, "damping  none\n");
  fprintf(f, "model    %ld Hermite elements; %s (%d unknowns); centrifugal stiffening %s%s\n",
          m->elements, r->basis ? "modal basis" : "full FE", r->ndof,
          o->centrifugal ? "on" : "off",
          !m->has_cable ? "" : r->compression ? "; the cables' compression on" : "; the cables' compression off");
  fprintf(f, "steps    dt = %.4g s, %ld steps to %g s (%s), HHT alpha = %g%s; Newton %.2f mean, "
             "%d max; %ld halvings; %.3g s\n",
          r->dt, r->nsteps, r->dt * (double)r->nsteps,
          o->extrapolate ? "Richardson of runs at dt/2, dt; 2 dt for the error"
                         : "the run at dt; 2 dt for the error",
          o->hht_alpha,
          o->hht_alpha == 0.0 ? " (average acceleration)" : "", r->newton_mean, r->newton_max,
          r->substeps, r->wall);
  if (!isfinite(r->err_rel))
    fprintf(f, "error    no estimate: the run at 2 dt failed (the warning says why)%s\n",
            r->rtol > 0.0 ? "; rtol NOT met" : "");
  else if (r->rtol > 0.0)
    fprintf(f, "error    rtol = %g on the history (relative rms of w_tip, d_rtp): dt chosen in "
               "%d histor%s; estimated %.3g%s\n",
            r->rtol, r->tries, r->tries == 1 ? "y" : "ies", r->err_rel,
            r->err_ok ? "" : " (NOT met)");
  else
    fprintf(f, "error    fixed step: estimated relative rms error of the history %.3g\n",
            r->err_rel);
  fprintf(f, "modal    linearised model%s:", r->driven ? " with the motor held (the link clamped)" : "");
  for (int i = 0; i < r->nmodal && i < 5; i++)
    fprintf(f, " %.6g", r->modal_hz[i]);
  fprintf(f, " Hz\n");
}

/* The columns whose estimated error the summary prints. */
static const int err_cols[] = {FM_H_W, FM_H_SLOPE, FM_H_DRTP, FM_H_T1, FM_H_T2, FM_H_TORQUE};

/* The components identified from d_rtp, in the text and the JSON.  f pole /
 * f_start_hz: the stable pole's frequency the fit started from (identify's
 * "f pole"). */
static const fm_col COMP_COLS[] = {
    {"comp", FM_COL_INT, "%d", FM_COL_TEXT, 0, "%4d", NULL, 4},
    {"f_start_hz", FM_COL_NUM, "%.10g", FM_COL_JSON, 0, "%12.6g", "f pole [Hz]", 12},
    {"f_hz", FM_COL_NUM, "%.10g", FM_COL_JSON, 0, "%14.9g", "f_fit [Hz]", 14},
    {"f_se_hz", FM_COL_NUM, "%.10g", FM_COL_JSON, 0, "%10.2g", "+-", 10},
    {"zeta", FM_COL_NUM, "%.10g", FM_COL_JSON, 0, "%10.3g", NULL, 10},
    {"zeta_se", FM_COL_NUM, "%.10g", FM_COL_JSON, 0, NULL, NULL, 0},
    {"amplitude", FM_COL_NUM, "%.10g", FM_COL_JSON, 0, "%12.4g", NULL, 12},
};
enum { NCOMP_COLS = sizeof COMP_COLS / sizeof COMP_COLS[0] };

static fm_cell *comp_row(fm_cell *row, const fm_component *c, int i) {
  const double v[NCOMP_COLS] = {i + 1, c->freq_fft, c->freq, c->freq_se, c->zeta, c->zeta_se,
                                c->amplitude};
  for (int j = 0; j < NCOMP_COLS; j++)
    row[j] = (fm_cell){v[j], NULL};
  return row;
}

static char *render_text(const fm_sim_result *r, const fm_deck *d, const fm_model *m,
                         const fm_sim_opts *o) {
  char *buf = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&buf, &len);
  if (!f)
    return NULL;
  fprintf(f, "flexmodal %s transient simulation%s%s\n", FM_VERSION, d ? " of " : "",
          d ? d->path : "");
  describe(f, r, d, m, o);
  fprintf(f, "\nafter the move ends at t = %g s:\n", r->t_move_end);
  fprintf(f, "  peak |d_rtp| during the move   %.6g mm\n", 1e3 * r->peak_move);
  fprintf(f, "  overshoot (peak |d_rtp|)       %.6g mm = %.4g deg at the payload\n",
          1e3 * r->peak_free, r->overshoot_deg);
  if (isnan(r->settle_time))
    fprintf(f, "  settling to |d_rtp| < %.3g mm   not settled by t_end\n", 1e3 * r->settle_tol);
  else
    fprintf(f, "  settling to |d_rtp| < %.3g mm   %.4g s\n", 1e3 * r->settle_tol,
            r->settle_time);
  if (m->has_cable) {
    fprintf(f, "  peak tensions after the move   %.6g N at t = %.4g s (+D cable), %.6g N at t = "
               "%.4g s (-D cable)\n",
            r->tmax_free[0], r->t_tmax_free[0], r->tmax_free[1], r->t_tmax_free[1]);
    fprintf(f, "  peak tensions, whole run       %.6g N at t = %.4g s (+D cable), %.6g N at t = "
               "%.4g s (-D cable)\n",
            r->tmax[0], r->t_tmax[0], r->tmax[1], r->t_tmax[1]);
    fprintf(f, "  least tensions                 %.3g N, %.3g N (tension-only)\n", r->tmin[0],
            r->tmin[1]);
    fprintf(f, "  steps with both taut / slack   %ld / %ld; taut cable alternated %ld times\n",
            r->both_taut, r->both_slack, r->alternations);
  }
  if (r->driven) {
    fprintf(f, "\nmotor (%s; the hub free, the motor's work W = int tau theta_dot dt):\n",
            r->driven == FM_DRIVE_PID ? "PID on the [motion] reference" : "torque table");
    fprintf(f, "  peak torque                    %.6g N m at t = %.4g s\n", r->torque_peak,
            r->t_torque_peak);
    if (r->driven == FM_DRIVE_PID) {
      fprintf(f, "  tracking error, peak in move   %.6g deg\n", r->track_peak * 180.0 / FM_PI);
      fprintf(f, "  tracking error at t_end        %.6g deg\n", r->track_final * 180.0 / FM_PI);
    }
    fprintf(f, "  residual tip deflection        peak %.6g mm, rms %.6g mm (after the move)\n",
            1e3 * r->resid_peak, 1e3 * r->resid_rms);
    if (o->drive.torque_limit > 0.0 && isfinite(o->drive.torque_limit))
      fprintf(f, "  saturation time                %.6g s (%ld steps at +-%g N m)\n",
              r->sat_time, r->sat_steps, o->drive.torque_limit);
  }
  fprintf(f, "  energy drift (E + dissipated%s %.3g (relative to E at the move's end)\n",
          r->driven ? " - W)" : ") ", r->energy_drift);
  fprintf(f, "  energy balance E - E0 - W + D  %.3g of max E\n", r->balance_err);
  if (isfinite(r->err_rel))
    fprintf(f, "\nestimated error of the history (%s; relative rms over the whole run / after "
             "the move):\n",
          o->extrapolate ? "Richardson: R(dt) against R(2 dt)" : "step doubling: dt against 2 dt");
  for (size_t i = 0; isfinite(r->err_rel) && i < sizeof err_cols / sizeof err_cols[0]; i++) {
    int c = err_cols[i];
    if ((c == FM_H_T1 || c == FM_H_T2) && !m->has_cable)
      continue;
    fprintf(f, "  %-10s rms %-10.3g max %-10.3g %-4s  rel. %.3g / %.3g\n", fm_history_names[c],
            r->err_rms[c], r->err_max[c], fm_history_units[c], r->err_rel_rms[c],
            r->err_rel_free[c]);
  }
  if (r->id) {
    const fm_identification *id = r->id;
    fprintf(f, "\nidentified from d_rtp after the move (%ld samples at %.5g Hz; matrix pencil, "
               "1/T = %.3g Hz, fit %s):\n",
            id->nsamples, id->fs, id->resolution, id->fit_converged ? "converged" : "NOT converged");
    for (int i = -1; i < id->ncomp; i++) {
      fm_cell row[NCOMP_COLS];
      if (i < 0)
        fm_out_text_head(f, COMP_COLS, NCOMP_COLS, "  ", "  ");
      else
        fm_out_text_row(f, COMP_COLS, NCOMP_COLS, comp_row(row, &id->comp[i], i), "  ", "  ");
    }
  }
  if (!isnan(r->f_ident) && r->driven)
    fprintf(f, "  the strongest lightly damped component (zeta < 0.3) %.9g Hz, zeta %.3g (the closed "
               "loop's; the held motor's f1 is %.9g Hz)\n",
            r->f_ident, r->zeta_ident, r->modal_hz[0]);
  else if (!isnan(r->f_ident))
    fprintf(f, "  mode 1 (component nearest the linearised f1) %.9g Hz, zeta %.3g;\n  linearised modal f1 %.9g Hz: rel. diff %.2e\n",
            r->f_ident, r->zeta_ident, r->modal_hz[0], r->f_rel);
  return fm_memstream_finish(f, &buf);
}

/* The history's columns: the controller's (theta_ref, its terms) with a
 * torque drive only. */
static int history_ncol(const fm_sim_result *r) { return r->driven ? FM_H_NCOL : FM_H_THREF; }

static cJSON *num(double x) { return isfinite(x) ? cJSON_CreateNumber(x) : cJSON_CreateNull(); }

static char *render_json(const fm_sim_result *r, const fm_deck *d, const fm_model *m,
                         const fm_sim_opts *o) {
  cJSON *root = cJSON_CreateObject();
  if (!root)
    return NULL;
  cJSON_AddStringToObject(root, "program", "flexmodal " FM_VERSION);
  cJSON_AddStringToObject(root, "command", "simulate");
  if (d)
    cJSON_AddStringToObject(root, "deck", d->path);
  cJSON *run = cJSON_AddObjectToObject(root, "run");
  if (run) {
    cJSON_AddNumberToObject(run, "elements", (double)m->elements);
    cJSON_AddNumberToObject(run, "basis_modes", r->basis);
    cJSON_AddNumberToObject(run, "unknowns", r->ndof);
    cJSON_AddStringToObject(run, "profile", profile_name(o->motion.profile));
    cJSON_AddNumberToObject(run, "dt_s", r->dt);
    cJSON_AddNumberToObject(run, "dt_default_s", r->dt_default);
    cJSON_AddStringToObject(run, "history", o->extrapolate ? "richardson" : "hht");
    cJSON_AddNumberToObject(run, "steps", (double)r->nsteps);
    cJSON_AddNumberToObject(run, "t_end_s", r->dt * (double)r->nsteps);
    cJSON_AddNumberToObject(run, "hht_alpha", o->hht_alpha);
    cJSON_AddNumberToObject(run, "halvings", (double)r->substeps);
    cJSON_AddNumberToObject(run, "newton_mean", r->newton_mean);
    cJSON_AddNumberToObject(run, "newton_max", r->newton_max);
    cJSON_AddNumberToObject(run, "pretension_N", o->t0);
    cJSON_AddNumberToObject(run, "rayleigh_alpha_m", o->ray_a);
    cJSON_AddNumberToObject(run, "rayleigh_beta_k", o->ray_b);
    cJSON_AddNumberToObject(run, "modal_ratio", o->zeta);
    cJSON_AddBoolToObject(run, "centrifugal", o->centrifugal);
    cJSON_AddBoolToObject(run, "compression", r->compression);
    cJSON_AddNumberToObject(run, "k_lin_N_per_m", r->k_lin);
    if (r->root_turns) {
      cJSON_AddNumberToObject(run, "k_w_theta0_N_per_rad", r->k_wth0);
      cJSON_AddNumberToObject(run, "k_theta0_N_m_per_rad", r->k_th0);
    }
    cJSON_AddNumberToObject(run, "wall_s", r->wall);
    cJSON *mh = cJSON_AddArrayToObject(run, "modal_hz");
    for (int i = 0; mh && i < r->nmodal; i++)
      cJSON_AddItemToArray(mh, num(r->modal_hz[i]));
  }
  cJSON *s = cJSON_AddObjectToObject(root, "summary");
  if (s) {
    cJSON_AddItemToObject(s, "t_move_end_s", num(r->t_move_end));
    cJSON_AddItemToObject(s, "peak_drtp_move_m", num(r->peak_move));
    cJSON_AddItemToObject(s, "overshoot_m", num(r->peak_free));
    cJSON_AddItemToObject(s, "overshoot_deg", num(r->overshoot_deg));
    cJSON_AddItemToObject(s, "settle_tol_m", num(r->settle_tol));
    cJSON_AddItemToObject(s, "settling_time_s", num(r->settle_time));
    cJSON_AddItemToObject(s, "peak_tension_N", cJSON_CreateDoubleArray(r->tmax, 2));
    cJSON_AddItemToObject(s, "peak_tension_time_s", cJSON_CreateDoubleArray(r->t_tmax, 2));
    cJSON *pf = cJSON_AddArrayToObject(s, "peak_tension_after_move_N");
    cJSON *pt = cJSON_AddArrayToObject(s, "peak_tension_after_move_time_s");
    for (int j = 0; pf && pt && j < 2; j++) {
      cJSON_AddItemToArray(pf, num(isnan(r->t_tmax_free[j]) ? NAN : r->tmax_free[j]));
      cJSON_AddItemToArray(pt, num(r->t_tmax_free[j]));
    }
    cJSON_AddItemToObject(s, "least_tension_N", cJSON_CreateDoubleArray(r->tmin, 2));
    cJSON_AddNumberToObject(s, "steps_both_taut", (double)r->both_taut);
    cJSON_AddNumberToObject(s, "steps_both_slack", (double)r->both_slack);
    cJSON_AddNumberToObject(s, "alternations", (double)r->alternations);
    cJSON_AddItemToObject(s, "energy_drift", num(r->energy_drift));
    cJSON_AddItemToObject(s, "energy_balance_error", num(r->balance_err));
    if (r->driven) {
      cJSON *dj = cJSON_AddObjectToObject(s, "drive");
      if (dj) {
        cJSON_AddStringToObject(dj, "kind", r->driven == FM_DRIVE_PID ? "pid" : "torque_table");
        cJSON_AddItemToObject(dj, "torque_peak_N_m", num(r->torque_peak));
        cJSON_AddItemToObject(dj, "torque_peak_time_s", num(r->t_torque_peak));
        cJSON_AddItemToObject(dj, "tracking_error_peak_move_rad", num(r->track_peak));
        cJSON_AddItemToObject(dj, "tracking_error_final_rad", num(r->track_final));
        cJSON_AddItemToObject(dj, "residual_tip_peak_m", num(r->resid_peak));
        cJSON_AddItemToObject(dj, "residual_tip_rms_m", num(r->resid_rms));
        cJSON_AddItemToObject(dj, "saturation_time_s", num(r->sat_time));
        cJSON_AddNumberToObject(dj, "saturation_steps", (double)r->sat_steps);
        cJSON_AddItemToObject(dj, "torque_limit_N_m",
                              num(o->drive.torque_limit > 0.0 ? o->drive.torque_limit : NAN));
      }
    }
    cJSON_AddItemToObject(s, "identified_hz", num(r->f_ident));
    cJSON_AddItemToObject(s, "identified_zeta", num(r->zeta_ident));
    cJSON_AddItemToObject(s, "modal_f1_hz", num(r->nmodal ? r->modal_hz[0] : NAN));
    cJSON_AddItemToObject(s, "identified_rel_diff", num(r->f_rel));
    if (r->id) {
      cJSON_AddBoolToObject(s, "fit_converged", r->id->fit_converged);
      cJSON *cs = cJSON_AddArrayToObject(s, "components");
      for (int i = 0; cs && i < r->id->ncomp; i++) {
        fm_cell row[NCOMP_COLS];
        cJSON *o2 = fm_out_row_json(COMP_COLS, NCOMP_COLS, comp_row(row, &r->id->comp[i], i));
        if (o2)
          cJSON_AddItemToArray(cs, o2);
      }
    }
  }
  cJSON *ee = cJSON_AddObjectToObject(root, "error_estimate");
  if (ee) {
    cJSON_AddStringToObject(ee, "method",
                            o->extrapolate ? "history R(dt) = (4 y(dt/2) - y(dt))/3 from HHT runs "
                                             "at dt/2, dt; error = 3/4 |R(2 dt) - R(dt)|"
                                           : "history y(dt), the HHT run at dt; error = 2/3 "
                                             "|y(2 dt) - y(dt)|");
    cJSON_AddItemToObject(ee, "rtol", r->rtol > 0.0 ? cJSON_CreateNumber(r->rtol) : cJSON_CreateNull());
    cJSON_AddNumberToObject(ee, "histories", r->tries);
    cJSON_AddItemToObject(ee, "rel_error", num(r->err_rel));
    cJSON_AddBoolToObject(ee, "met", r->err_ok);
    cJSON_AddBoolToObject(ee, "switches_agree", r->err_events_ok);
    for (int c = r->driven ? FM_H_THETA : FM_H_W; c < history_ncol(r); c++) {
      if (c == FM_H_THREF)
        continue;
      cJSON *q = cJSON_AddObjectToObject(ee, fm_history_names[c]);
      if (!q)
        continue;
      cJSON_AddStringToObject(q, "unit", fm_history_units[c]);
      cJSON_AddItemToObject(q, "rms", num(r->err_rms[c]));
      cJSON_AddItemToObject(q, "max", num(r->err_max[c]));
      cJSON_AddItemToObject(q, "rel_rms", num(r->err_rel_rms[c]));
      cJSON_AddItemToObject(q, "rel_rms_after_move", num(r->err_rel_free[c]));
    }
  }
  cJSON *w = cJSON_AddArrayToObject(root, "warnings");
  for (int i = 0; w && i < r->nwarn; i++)
    cJSON_AddItemToArray(w, cJSON_CreateString(r->warn[i]));
  return fm_json_finish(root);
}

char *fm_render_history(const fm_sim_result *r) {
  char *buf = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&buf, &len);
  if (!f)
    return NULL;
  const int nc = history_ncol(r);
  fprintf(f, "# units:");
  for (int c = 0; c < nc; c++)
    fprintf(f, " %s [%s]%s", fm_history_names[c], fm_history_units[c], c + 1 < nc ? "," : "\n");
  /* one row's cells at a time: the history can be 10^5+ rows */
  fm_col col[FM_H_NCOL];
  fm_cell row[FM_H_NCOL] = {{0}};
  for (int c = 0; c < nc; c++)
    col[c] = (fm_col){.name = fm_history_names[c], .kind = FM_COL_NUM, .csv = "%.10g"};
  fm_out_csv_head(f, col, nc);
  for (long k = 0; k < r->nout; k++) {
    for (int c = 0; c < nc; c++)
      row[c].x = r->h[c][k];
    fm_out_csv_row(f, col, nc, row);
  }
  return fm_memstream_finish(f, &buf);
}

char *fm_render_sim(const fm_sim_result *r, const fm_deck *deck, const fm_model *m,
                    const fm_sim_opts *o, fm_format fmt) {
  switch (fmt) {
  case FM_FMT_JSON:
    return render_json(r, deck, m, o);
  case FM_FMT_CSV:
    return fm_render_history(r);
  case FM_FMT_TEXT:
    break;
  }
  return render_text(r, deck, m, o);
}

fm_status fm_plot_sim(const fm_sim_result *r, const char *path, fm_error *err) {
  long n = r->nout, stride = n > 4000 ? (n + 3999) / 4000 : 1, np = (n + stride - 1) / stride;
  double *buf = malloc((size_t)np * 5 * sizeof(double));
  if (!buf)
    return fm_fail(err, FM_ESYS, "out of memory for the plot");
  double *t = buf, *d = buf + np, *a = buf + 2 * np, *b = buf + 3 * np, *tq = buf + 4 * np;
  for (long i = 0; i < np; i++) {
    long k = i * stride;
    t[i] = r->h[FM_H_T][k];
    d[i] = 1e3 * r->h[FM_H_DRTP][k];
    a[i] = r->h[FM_H_T1][k];
    b[i] = r->h[FM_H_T2][k];
    tq[i] = r->h[FM_H_TORQUE][k];
  }
  fm_series s1[] = {{"d_rtp", (int)np, t, d, 0}};
  fm_series s2[] = {{"+D cable", (int)np, t, a, 0}, {"-D cable", (int)np, t, b, 0}};
  fm_panel p[4] = {
      {"Payload deviation from its rigid position", "t [s]", "d_rtp [mm]", 0, 0, 0, NULL, 1, s1},
      {"Cable tensions (tension-only)", "t [s]", "tension [N]", 0, 0, 0, NULL, 2, s2},
      {0}};
  int np3 = 2;
  fm_series s3[1];
  if (r->id && r->id->nspec > 1) {
    /* up to twice the highest of the identified and the first five modal frequencies */
    double top = r->nmodal ? r->modal_hz[r->nmodal < 5 ? r->nmodal - 1 : 4] : 0.0;
    for (int i = 0; i < r->id->ncomp; i++)
      top = r->id->comp[i].freq > top ? r->id->comp[i].freq : top;
    int ns = 0;
    while (ns < r->id->nspec && (top <= 0.0 || r->id->spec_f[ns] <= 2.0 * top))
      ns++;
    s3[0] = (fm_series){"|FFT d_rtp|", ns, r->id->spec_f, r->id->spec_mag, 0};
    p[2] = (fm_panel){"Spectrum of d_rtp after the move", "frequency [Hz]", "magnitude [m]", 0, 1,
                      0, NULL, 1, s3};
    np3 = 3;
  }
  fm_series s4[] = {{"tau", (int)np, t, tq, 0}};
  if (r->driven)
    p[np3++] = (fm_panel){"Motor torque", "t [s]", "torque [N m]", 0, 0, 0, NULL, 1, s4};
  fm_status st = fm_plot(path, p, np3, 1, 900, 300 * np3, err);
  free(buf);
  return st;
}

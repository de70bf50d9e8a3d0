/* test_silent.c -- results that used to be silently wrong or misleading
 * (issue 13, items 7-9, 13, 14): the simulation's summary does not depend on
 * how the history is thinned, a failed energy balance and a non-finite state
 * are reported, the residual check raises no false alarm over a wide range
 * of payloads yet fires on a bad eigenpair, and identification does not
 * depend on the signal's scale. */
#include "fm_identify.h"
#include "fm_modal.h"
#include "fm_run.h"
#include "fm_test.h"
#include "fm_transient.h"

#include <float.h>
#include <string.h>

/* The Table 1 link with cables, 20 elements, the paper's move. */
static fm_sim_result *sim(const fm_sim_opts *o, int cable, fm_status want, char *msg) {
  fm_model m = fm_test_table1(cable, 20);
  fm_sim_result *r = NULL;
  fm_error e = {0};
  fm_status st = fm_simulate(&m, o, &r, &e);
  ck_assert_msg(st == want, "fm_simulate status %d, want %d: %s", st, want, e.msg);
  if (msg)
    snprintf(msg, sizeof e.msg, "%s", e.msg);
  return r;
}

/* Item 7: every = 150 and 200 thin the history only; the summary is the one
 * of every = 1, to the last bit (the same arithmetic on the same steps). */
START_TEST(every_thins_history_only) {
  fm_sim_opts o = fm_sim_opts_default();
  o.t_end = 6.0;
  fm_sim_result *r1 = sim(&o, 1, FM_OK, NULL);
  const int ev[] = {150, 200};
  for (int i = 0; i < 2; i++) {
    o.every = ev[i];
    fm_sim_result *rk = sim(&o, 1, FM_OK, NULL);
    long want = r1->nsteps / ev[i] + 1 + (r1->nsteps % ev[i] ? 1 : 0);
    ck_assert_msg(rk->nout == want, "every %d: %ld rows kept, want %ld of %ld steps", ev[i],
                  rk->nout, want, r1->nsteps);
    ck_assert_msg(rk->h[FM_H_T][rk->nout - 1] == r1->h[FM_H_T][r1->nout - 1],
                  "every %d: the last step is kept (t = %g vs %g s)", ev[i],
                  rk->h[FM_H_T][rk->nout - 1], r1->h[FM_H_T][r1->nout - 1]);
    ck_assert_msg(rk->alternations == r1->alternations && rk->peak_free == r1->peak_free &&
                      rk->peak_move == r1->peak_move && rk->both_taut == r1->both_taut,
                  "every %d: alternations %ld vs %ld, overshoot %.9g vs %.9g m, peak %.9g vs "
                  "%.9g m (every 1 is the reference, tol 0)",
                  ev[i], rk->alternations, r1->alternations, rk->peak_free, r1->peak_free,
                  rk->peak_move, r1->peak_move);
    ck_assert_msg(rk->balance_err == r1->balance_err && rk->energy_drift == r1->energy_drift,
                  "every %d: balance %g vs %g, drift %g vs %g (tol 0)", ev[i], rk->balance_err,
                  r1->balance_err, rk->energy_drift, r1->energy_drift);
    ck_assert_msg(!isnan(rk->f_ident) && rk->f_ident == r1->f_ident &&
                      rk->zeta_ident == r1->zeta_ident,
                  "every %d: identified %.9g Hz zeta %g vs every 1: %.9g Hz zeta %g (tol 0)",
                  ev[i], rk->f_ident, rk->zeta_ident, r1->f_ident, r1->zeta_ident);
    fm_sim_result_free(rk);
  }
  fm_sim_result_free(r1);
}
END_TEST

/* Item 8: the energy balance is a check (FM_SIM_BALANCE_TOL); a move shorter
 * than the step is refused. */
START_TEST(energy_balance_and_short_move) {
  fm_sim_opts o = fm_sim_opts_default();
  o.t_end = 6.0;
  fm_sim_result *r = sim(&o, 1, FM_OK, NULL);
  ck_assert_msg(r->balance_ok && r->balance_err < 1e-4,
                "paper's 1 s move: balance error %g, want < 1e-4 (ok %d)", r->balance_err,
                r->balance_ok);
  fm_sim_result_free(r);
  o.motion = fm_motion_smooth(FM_PROFILE_QUINTIC, FM_PI / 2.0, 0.0, 0.002);
  r = sim(&o, 1, FM_OK, NULL);
  ck_assert_msg(!r->balance_ok && r->balance_err > FM_SIM_BALANCE_TOL,
                "0.002 s move: balance error %g must exceed %g and fail (ok %d)", r->balance_err,
                FM_SIM_BALANCE_TOL, r->balance_ok);
  int said = 0;
  for (int i = 0; i < r->nwarn; i++)
    said |= strstr(r->warn[i], "energy balance") != NULL;
  ck_assert_msg(said, "0.002 s move: no energy-balance warning among %d", r->nwarn);
  fm_sim_result_free(r);
  char msg[1024];
  o.motion = fm_motion_smooth(FM_PROFILE_QUINTIC, FM_PI / 2.0, 0.0, 1e-9);
  ck_assert_ptr_null(sim(&o, 1, FM_EINPUT, msg));
  ck_assert_msg(!strncmp(msg, "motion 'duration' = 1e-09 s is shorter than the time step", 57),
                "1e-9 s move: '%s'", msg);
}
END_TEST

/* Item 9: a state that overflows stops the run (no inf or nan returned). */
START_TEST(divergence_stops) {
  fm_sim_opts o = fm_sim_opts_default();
  o.t_end = 3.0;
  char msg[1024];
  o.motion = fm_motion_smooth(FM_PROFILE_QUINTIC, 1e6 * FM_PI / 180.0, 0.0, 1.0);
  ck_assert_ptr_null(sim(&o, 0, FM_ENUM, msg));
  ck_assert_msg(strstr(msg, "diverged at t = ") != NULL, "angle 1e6 deg: '%s'", msg);
  double t[] = {0.0, 1.0, 2.0}, th[] = {0.0, 1e300, 1e300};
  fm_error e = {0};
  ck_assert_int_eq(fm_motion_table(&o.motion, t, th, 3, &e), FM_OK);
  ck_assert_ptr_null(sim(&o, 1, FM_ENUM, msg));
  ck_assert_msg(strstr(msg, "diverged at t = ") != NULL, "table row 1,1e300: '%s'", msg);
  fm_motion_clear(&o.motion);
}
END_TEST

/* Item 13: Gamma_p and Mp over 1e-3..1e3 at 100, 1000 and 10^4 elements:
 * every mode's scaled residual below FM_RESID_MAX (measured: at most 1e-3). */
START_TEST(residual_no_false_alarm) {
  const double g[] = {1e-3, 0.1, 10.0, 1e3}, mp[] = {1e-3, 1.0, 1e3};
  const long nel[] = {100, 1000, 10000};
  double worst = 0.0;
  for (int a = 0; a < 4; a++)
    for (int b = 0; b < 3; b++)
      for (int c = 0; c < 3; c++) {
        fm_model m = fm_test_table1(1, nel[c]);
        m.mp = mp[b] * m.rho * m.length;
        m.jp = g[a] * m.rho * m.length * m.length * m.length;
        m.modes = 5;
        fm_solve_opts so = fm_solve_opts_default(5);
        fm_modal_result *r = NULL;
        fm_error e = {0};
        ck_assert_msg(fm_run_modal(&m, &so, &r, &e) == FM_OK, "%s", e.msg);
        for (int j = 0; j < r->nmodes; j++) {
          double x = r->modes->resid[j];
          ck_assert_msg(x <= FM_RESID_MAX,
                        "Gamma_p %g, Mp %g, %ld elements, mode %d: scaled residual %.3g > %g "
                        "(frequency rel. diff %.2e)",
                        g[a], mp[b], nel[c], j + 1, x, FM_RESID_MAX, r->rel_diff[j]);
          worst = fmax(worst, x);
        }
        fm_modal_result_free(r);
      }
  printf("residual sweep: largest scaled residual %.3g (limit %g)\n", worst, FM_RESID_MAX);
}
END_TEST

/* Item 13: the check still fires on a genuinely bad eigenpair: a vector
 * 1e-8 off its direction, or an eigenvalue off by 1e-8. */
START_TEST(residual_fires_on_bad_pair) {
  fm_model m = fm_test_table1(1, 100);
  m.jp = 10.0 * m.rho * m.length * m.length * m.length;
  fm_solve_opts so = fm_solve_opts_default(5);
  fm_modal_result *r = NULL;
  fm_error e = {0};
  ck_assert_msg(fm_run_modal(&m, &so, &r, &e) == FM_OK, "%s", e.msg);
  fm_modes *md = r->modes;
  size_t n = (size_t)md->n;
  for (int j = 0; j < 5; j++)
    ck_assert_msg(md->resid[j] < 1.0, "mode %d: good pair's residual %.3g, want < 1", j + 1,
                  md->resid[j]);
  /* mode 2 tilted toward mode 3 by 1e-8 */
  for (size_t i = 0; i < n; i++)
    md->x[n + i] += 1e-8 * md->x[2 * n + i];
  /* mode 1's eigenvalue off by 1e-8 */
  md->lambda[0] *= 1.0 + 1e-8;
  ck_assert_int_eq(fm_modes_check(r->sys, md, &e), FM_OK);
  ck_assert_msg(md->resid[1] > FM_RESID_MAX, "tilted vector: residual %.3g, want > %g",
                md->resid[1], FM_RESID_MAX);
  ck_assert_msg(md->resid[0] > FM_RESID_MAX, "lambda_1 off by 1e-8: residual %.3g, want > %g",
                md->resid[0], FM_RESID_MAX);
  fm_modal_result_free(r);
}
END_TEST

/* Item 14: a damped two-mode record scaled by 1e-200 and 1e200 gives the
 * frequencies and damping of the unscaled one (tol 1e-9 relative; the
 * scaled samples differ from the unscaled by one rounding each) and
 * amplitudes in proportion. */
START_TEST(identify_scale_invariant) {
  const long n = 4000;
  const double fs = 200.0, f[2] = {2.7, 6.9}, zeta[2] = {0.01, 0.02}, amp[2] = {1.0, 0.4};
  double *y = malloc((size_t)n * sizeof *y), *ys = malloc((size_t)n * sizeof *ys);
  for (long i = 0; i < n; i++) {
    double t = (double)i / fs;
    y[i] = 0.0;
    for (int k = 0; k < 2; k++) {
      double w = 2.0 * FM_PI * f[k], s = zeta[k] * w / sqrt(1.0 - zeta[k] * zeta[k]);
      y[i] += amp[k] * exp(-s * t) * cos(w * t + 0.3 * k);
    }
  }
  fm_identification *ref = NULL;
  fm_error e = {0};
  ck_assert_msg(fm_identify(y, n, 1.0 / fs, NULL, &ref, &e) == FM_OK, "unscaled: %s", e.msg);
  ck_assert_msg(ref->ncomp >= 2 && ref->fit_converged, "unscaled: %d components, fit %d",
                ref->ncomp, ref->fit_converged);
  const double scale[] = {1e-200, 1e200, 0x1p-665};
  for (int q = 0; q < 3; q++) {
    for (long i = 0; i < n; i++)
      ys[i] = y[i] * scale[q];
    fm_identification *id = NULL;
    fm_error es = {0};
    ck_assert_msg(fm_identify(ys, n, 1.0 / fs, NULL, &id, &es) == FM_OK, "scale %g: %s",
                  scale[q], es.msg);
    ck_assert_msg(id->ncomp == ref->ncomp && id->fit_converged,
                  "scale %g: %d components (fit %d), unscaled %d", scale[q], id->ncomp,
                  id->fit_converged, ref->ncomp);
    for (int k = 0; k < ref->ncomp; k++) {
      const fm_component *a = &id->comp[k], *b = &ref->comp[k];
      ck_assert_msg(fabs(a->freq - b->freq) <= 1e-9 * b->freq &&
                        fabs(a->zeta - b->zeta) <= 1e-9 * fabs(b->zeta) &&
                        fabs(a->amplitude / scale[q] - b->amplitude) <= 1e-9 * b->amplitude,
                    "scale %g, comp %d: %.12g Hz zeta %.9g amp %.9g vs unscaled %.12g Hz zeta "
                    "%.9g amp %.9g (tol 1e-9 rel)",
                    scale[q], k + 1, a->freq, a->zeta, a->amplitude / scale[q], b->freq, b->zeta,
                    b->amplitude);
    }
    ck_assert_msg(fabs(id->rms_signal / scale[q] - ref->rms_signal) <= 1e-9 * ref->rms_signal,
                  "scale %g: rms %g vs %g", scale[q], id->rms_signal / scale[q],
                  ref->rms_signal);
    fm_identification_free(id);
  }
  fm_identification_free(ref);
  free(y);
  free(ys);
}
END_TEST

static Suite *make(void) {
  Suite *s = suite_create("silent");
  TCase *tc = tcase_create("core");
  tcase_set_timeout(tc, 300);
  tcase_add_test(tc, every_thins_history_only);
  tcase_add_test(tc, energy_balance_and_short_move);
  tcase_add_test(tc, divergence_stops);
  tcase_add_test(tc, residual_no_false_alarm);
  tcase_add_test(tc, residual_fires_on_bad_pair);
  tcase_add_test(tc, identify_scale_invariant);
  suite_add_tcase(s, tc);
  return s;
}

FM_RUN_SUITE(make)

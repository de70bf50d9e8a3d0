/* test_sim_decks.c -- issue 15's acceptance on the bundled decks: the
 * default run (rtol = FM_SIM_RTOL_DEFAULT, the Richardson history, the
 * deck's own options: drive, hub, pre-tension, points) is within 0.1 % rms
 * of a converged reference and its estimate err_rel is 1 .. 10 times the
 * true error, for one deck per feature that changes the dynamics: cables
 * (steel_cable), none (steel_nocable: the large-deflection, warned move),
 * the PID drive of a free hub (pd_motor), the compliant pre-tensioned hub
 * (pretensioned_hub), segments and a point with mass and spring
 * (stepped_link).
 *
 * The reference is the same model at the default's dt / 8, extrapolated
 * (dt / 16, dt / 32 when that is not enough); it is accepted as converged
 * when its own estimate is below 1/50 of the default's true error
 * (asserted).  Measured (16 elements, move + 2 s): true error 7.6e-8 ..
 * 4.9e-4, estimate / true 1.58 (pd_motor) .. 7.64 (stepped_link); 41 s CPU
 * in all (pretensioned_hub 16 s: its default takes 4 histories).  bench/sim_accuracy.py makes the
 * same check on the CLI's full runs (100 elements a segment, move + 10 s).  Here the mesh is 16
 * elements a segment and the record move + 2 s (CI runs this under ASan and on the netlib BLAS):
 * the step is chosen the same way (20 per period of mode `modes`, halved until the estimate meets
 * rtol) on the lowest modes of the same model, and the estimate is
 * made over the same window as the true error, so the ratio estimate / true is the same check; the
 * phase error grows with time, so the 0.1 % is met with more margin on 2 s than on 10 s (the bench
 * shows the full-length figures). */
#include "fm_io.h"
#include "fm_test.h"
#include "fm_transient.h"

#include <stdio.h>
#include <string.h>
#include <time.h>

#define ELEMENTS 16 /* per segment */
#define T_AFTER 2.0 /* s of free vibration after the move */
#define REF_DIV 8   /* the reference's step: the default's / REF_DIV, or 2, 4 times finer */

static fm_sim_result *run(const fm_link *l, const fm_sim_opts *base, double dt) {
  fm_sim_opts o = *base;
  o.dt = dt;
  o.rtol = dt > 0.0 ? 0.0 : FM_SIM_RTOL_DEFAULT;
  fm_sim_result *r = NULL;
  fm_error e = {0};
  ck_assert_msg(fm_simulate_link(l, &o, &r, &e) == FM_OK, "simulate: %s", e.msg);
  return r;
}

/* rms(r - f) / rms(f) of column c over r's rows at t >= t0 (f's step divides
 * r's by s). */
static double rel_error(const fm_sim_result *r, const fm_sim_result *f, long s, int c, double t0) {
  double se = 0.0, sy = 0.0;
  ck_assert_int_eq((r->nout - 1) * s, f->nout - 1);
  for (long k = 0; k < r->nout; k++) {
    ck_assert_double_eq_tol(r->h[FM_H_T][k], f->h[FM_H_T][s * k], 1e-9);
    if (r->h[FM_H_T][k] < t0 * (1.0 - 1e-12))
      continue;
    double e = r->h[c][k] - f->h[c][s * k];
    se += e * e;
    sy += f->h[c][s * k] * f->h[c][s * k];
  }
  ck_assert(sy > 0.0);
  return sqrt(se / sy);
}

/* The deck NAME, its link and options as `simulate NAME` runs them
 * (cli/cmd_simulate.c), at ELEMENTS a segment and move + T_AFTER s. */
static void deck_setup(const char *name, fm_deck *d, fm_link *l, fm_sim_opts *o) {
  *d = fm_test_deck(name, 0);
  *l = d->link;
  for (int s = 0; s < l->nseg; s++)
    l->seg[s].elements = ELEMENTS;
  *o = d->sim;
  o->extrapolate = 1;
  o->t_end = fm_motion_end(&o->motion) + T_AFTER;
  if (!o->resolve_modes && !o->basis)
    o->resolve_modes = d->model.modes;
  l->t0 = o->t0;
}

/* The deck NAME as `simulate NAME` runs it (cli/cmd_simulate.c), at
 * ELEMENTS a segment and move + T_AFTER s; asserts the acceptance. */
static void check_deck(const char *name) {
  fm_deck d;
  fm_link l;
  fm_sim_opts o;
  deck_setup(name, &d, &l, &o);

  clock_t c0 = clock();
  fm_sim_result *r = run(&l, &o, 0.0);
  ck_assert(r->err_ok && r->err_rel <= FM_SIM_RTOL_DEFAULT);
  static const int cols[] = {FM_H_W, FM_H_DRTP};
  fm_sim_result *f = NULL;
  double worst = 0.0, tr[2][2];
  long div = REF_DIV;
  for (;; div *= 2) { /* the reference: finer until its estimate is < 1/50 of the error */
    f = run(&l, &o, r->dt / (double)div);
    worst = 0.0;
    for (int i = 0; i < 2; i++) {
      tr[i][0] = rel_error(r, f, div, cols[i], 0.0);
      tr[i][1] = rel_error(r, f, div, cols[i], r->t_move_end);
      worst = fmax(worst, fmax(tr[i][0], tr[i][1]));
    }
    if (f->err_rel < worst / 50.0 || div >= 4 * REF_DIV)
      break;
    fm_sim_result_free(f);
  }
  for (int i = 0; i < 2; i++) {
    printf("%-16s dt %.4g s (%d histories) %-5s true rel. rms %.3e whole, %.3e after the "
           "move; estimate %.3e (%.2f x); reference dt / %ld, its estimate %.1e\n",
           name, r->dt, r->tries, fm_history_names[cols[i]], tr[i][0], tr[i][1], r->err_rel,
           r->err_rel / fmax(tr[i][0], tr[i][1]), div, f->err_rel);
    ck_assert_msg(tr[i][0] < 1e-3 && tr[i][1] < 1e-3, "%s %s: %.3g / %.3g of the reference's rms",
                  name, fm_history_names[cols[i]], tr[i][0], tr[i][1]);
  }
  ck_assert_msg(f->err_rel < worst / 50.0, "%s: the reference's estimate %.3g, true error %.3g",
                name, f->err_rel, worst);
  double q = r->err_rel / worst;
  ck_assert_msg(q >= 1.0 && q <= 10.0, "%s: estimate %.3g / true error %.3g = %.3g", name,
                r->err_rel, worst, q);
  printf("%-16s %.1f s CPU\n", name, (double)(clock() - c0) / CLOCKS_PER_SEC);
  fm_sim_result_free(r);
  fm_sim_result_free(f);
  fm_motion_clear(&d.sim.motion);
}

START_TEST(steel_cable) {
  check_deck("steel_cable");
}
END_TEST

START_TEST(steel_nocable) {
  check_deck("steel_nocable");
}
END_TEST

START_TEST(pd_motor) {
  check_deck("pd_motor");
}
END_TEST

START_TEST(pretensioned_hub) {
  check_deck("pretensioned_hub");
}
END_TEST

/* Never silently wrong at a fixed step: pretensioned_hub (T0 = 0.3 N) at its
 * default step (dt 8.30e-4 s at 16 elements, move + 2 s), whose cables go
 * slack in short episodes the step decides (the runs at dt/2 and dt: 61 and 67
 * switches on the 2 dt grid), has a true error of 1.27e-3 whole / 2.74e-3
 * after the move against the run at dt/32 (its own estimate < 1/50 of that),
 * and an estimate of 2.47e-3, 0.90 of the true error: the run must either
 * bound its error or say it cannot (err_ok 0, the warning). */
START_TEST(pretensioned_hub_default_step) {
  fm_deck d;
  fm_link l;
  fm_sim_opts o;
  deck_setup("pretensioned_hub", &d, &l, &o);
  o.rtol = 0.0; /* the default step, its error estimated only */
  o.dt = 0.0;
  fm_sim_result *r = NULL, *f = NULL;
  fm_error e = {0};
  ck_assert_msg(fm_simulate_link(&l, &o, &r, &e) == FM_OK, "simulate: %s", e.msg);
  ck_assert_double_eq_tol(r->dt, 3.0 / 3614.0, 1e-12); /* the default step */
  const long div = 32;
  f = run(&l, &o, r->dt / (double)div);
  double worst = 0.0;
  static const int cols[] = {FM_H_W, FM_H_DRTP};
  for (int i = 0; i < 2; i++)
    worst = fmax(worst, fmax(rel_error(r, f, div, cols[i], 0.0),
                             rel_error(r, f, div, cols[i], r->t_move_end)));
  printf("pretensioned_hub at the default step %.4g s: true error %.3e, estimate %.3e (%.2f x), "
         "err_ok %d (switches %ld, %ld, %ld); reference dt / %ld, its estimate %.1e\n",
         r->dt, worst, r->err_rel, r->err_rel / worst, r->err_ok, r->err_switches[0],
         r->err_switches[1], r->err_switches[2], div, f->err_rel);
  ck_assert_msg(f->err_rel < worst / 50.0, "the reference's estimate %.3g, true error %.3g",
                f->err_rel, worst);
  ck_assert_msg(!r->err_ok || r->err_rel >= worst,
                "estimate %.3g below the true error %.3g, and the run vouches for it", r->err_rel,
                worst);
  fm_sim_result_free(r);
  fm_sim_result_free(f);
  fm_motion_clear(&d.sim.motion);
}
END_TEST

START_TEST(stepped_link) {
  check_deck("stepped_link");
}
END_TEST

static Suite *suite(void) {
  Suite *s = suite_create("sim_decks");
  TCase *tc = tcase_create("core");
  tcase_set_timeout(tc, 300);
  tcase_add_test(tc, steel_cable);
  tcase_add_test(tc, steel_nocable);
  tcase_add_test(tc, pd_motor);
  tcase_add_test(tc, pretensioned_hub);
  tcase_add_test(tc, pretensioned_hub_default_step);
  tcase_add_test(tc, stepped_link);
  suite_add_tcase(s, tc);
  return s;
}

FM_RUN_SUITE(suite)

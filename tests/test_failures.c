/* test_failures.c -- the numerical failure paths: each ends in a clear
 * message and status FM_ENUM (exit 3 on the command line), never in numbers
 * presented as good. */
#include "fm_io.h"
#include "fm_run.h"
#include "fm_analytic.h"
#include "fm_test.h"

#include <string.h>

/* A massless rotational DOF: the last element carries no mass and the payload
 * has mass but no rotary inertia, so the tip rotation has none. */
START_TEST(massless_rotation) {
  const fm_solver_kind kinds[2] = {FM_SOLVER_DENSE, FM_SOLVER_SPARSE};
  for (int k = 0; k < 2; k++) {
    fm_model m = fm_test_table1(1, 40);
    m.jp = 0.0;
    fm_error e = {0};
    fm_system *s = fm_system_new(&m, &e);
    s->rho[s->nel - 1] = 0.0;
    fm_solve_opts o = fm_solve_opts_default(5);
    o.solver = kinds[k];
    fm_modes *md = NULL;
    fm_status st = fm_modes_solve(s, &o, &md, &e);
    ck_assert_msg(st == FM_ENUM && md == NULL, "solver %d: status %d, want 3", k, st);
    ck_assert_msg(strstr(e.msg, "not positive definite") && strstr(e.msg, "rotation DOF of node 40"),
                  "message: %s", e.msg);
    fm_system_free(s);
  }
}
END_TEST

/* A massless rotation inside the link (two adjacent massless elements) is
 * caught at its node too. */
START_TEST(massless_inner_node) {
  fm_model m = fm_test_table1(0, 20);
  fm_error e = {0};
  fm_system *s = fm_system_new(&m, &e);
  s->rho[6] = s->rho[7] = 0.0;
  fm_solve_opts o = fm_solve_opts_default(3);
  fm_modes *md = NULL;
  ck_assert_int_eq(fm_modes_solve(s, &o, &md, &e), FM_ENUM);
  ck_assert_msg(strstr(e.msg, "node 7") != NULL, "message: %s", e.msg);
  fm_system_free(s);
}
END_TEST

/* The refinement capped at zero sweeps on a cascade start: not converged,
 * reported, checks fail. */
START_TEST(iteration_cap) {
  fm_model m = fm_test_table1(1, 1000);
  fm_solve_opts o = fm_solve_opts_default(5);
  o.maxit = 0;
  fm_modal_result *r = NULL;
  fm_error e = {0};
  ck_assert_int_eq(fm_run_modal(&m, &o, &r, &e), FM_OK);
  ck_assert_msg(!r->modes->converged && !r->checks_ok, "capped solve reported converged");
  int seen = 0;
  for (int i = 0; i < r->nwarn; i++)
    seen |= strstr(r->warn[i], "did not reach its tolerance") != NULL;
  ck_assert_msg(seen, "no non-convergence warning");
  fm_modal_result_free(r);
}
END_TEST

/* A residual threshold nothing can meet fails the residual check. */
START_TEST(residual_check_fails) {
  fm_model m = fm_test_table1(1, 100);
  fm_solve_opts o = fm_solve_opts_default(5);
  o.resid_max = 1e-12;
  fm_modal_result *r = NULL;
  fm_error e = {0};
  ck_assert_int_eq(fm_run_modal(&m, &o, &r, &e), FM_OK);
  ck_assert_msg(!r->checks_ok && r->nwarn >= 1 && strstr(r->warn[0], "scaled residual"),
                "residual check did not fail: %s", r->nwarn ? r->warn[0] : "(no warning)");
  fm_modal_result_free(r);
}
END_TEST

/* Lanczos with one restart and more modes than it can converge: either it
 * converges (fine) or it fails with a clear status; never garbage. */
START_TEST(lanczos_cap) {
  fm_model m = fm_test_table1(1, 60);
  fm_error e = {0};
  fm_system *s = fm_system_new(&m, &e);
  int p = 40;
  double *x = malloc((size_t)s->n * (size_t)p * sizeof *x), l[40];
  fm_status st = fm_sparse_start(s, p, 1, x, l, &e);
  ck_assert_msg(st == FM_OK || (st == FM_ENUM && strstr(e.msg, "did not converge")),
                "status %d: %s", st, e.msg);
  if (st == FM_OK) {
    /* what it returns must be the model's: the lowest five against the
     * frequency determinant (REFERENCE.md Eqs. 28-35; the FE's own
     * discretization error on 60 elements is below 1e-6 for modes 1-5) */
    fm_det_params dp = fm_det_params_of(&m);
    double bl[5];
    ck_assert_int_eq(fm_det_roots(&dp, 5, bl, &e), FM_OK);
    for (int i = 0; i < 5; i++) {
      double f = fm_hz_from_lambda(l[i]), want = fm_det_hz(&m, bl[i]);
      ck_assert_msg(fabs(f / want - 1) < 1e-5, "Lanczos mode %d: %.9f Hz vs determinant %.9f Hz, "
                    "rel %.2e > tol 1e-5", i + 1, f, want, fabs(f / want - 1));
    }
  }
  free(x);
  fm_system_free(s);
}
END_TEST

/* The model check refuses what the physics forbids, naming the field. */
START_TEST(model_check_messages) {
  const char *want[] = {"length", "EI", "rho", "payload mass", "payload inertia", "cable k",
                        "cable D", "elements", "modes", "tolerance"};
  for (int c = 0; c < 10; c++) {
    fm_model m = fm_test_table1(1, 10);
    switch (c) {
    case 0: m.length = -1; break;
    case 1: m.ei = 0; break;
    case 2: m.rho = NAN; break;
    case 3: m.mp = -1; break;
    case 4: m.jp = INFINITY; break;
    case 5: m.k = 0; break;
    case 6: m.d = -2; break;
    case 7: m.elements = 0; break;
    case 8: m.modes = 0; break;
    default: m.tol = 0; break;
    }
    fm_error e = {0};
    ck_assert_int_eq(fm_model_check(&m, &e), FM_EINPUT);
    ck_assert_msg(strstr(e.msg, want[c]) != NULL, "case %d: '%s' lacks '%s'", c, e.msg, want[c]);
  }
}
END_TEST

/* Decks from memory: the same reader, the buffer's name in messages. */
START_TEST(deck_from_memory) {
  const char good[] = "[link]\nlength = 2\nEI = 3\nrho = 4\n";
  fm_deck d;
  fm_error e = {0};
  ck_assert_int_eq(fm_deck_read_mem("mem.ini", good, sizeof good - 1, &d, &e), FM_OK);
  ck_assert(d.model.length == 2 && d.model.ei == 3 && d.model.rho == 4);
  fm_error e2 = {0};
  ck_assert_int_eq(fm_deck_read_mem("mem.ini", "", 0, &d, &e2), FM_EINPUT);
  ck_assert_msg(strstr(e2.msg, "mem.ini:1: empty deck") != NULL, "%s", e2.msg);
  const char nul[] = "[link]\nlength = 1\0\n";
  fm_error e3 = {0};
  ck_assert_int_eq(fm_deck_read_mem("mem.ini", nul, sizeof nul - 1, &d, &e3), FM_EINPUT);
  ck_assert_msg(strstr(e3.msg, "mem.ini:2: binary data") != NULL, "%s", e3.msg);
}
END_TEST

static Suite *suite(void) {
  Suite *s = suite_create("failures");
  TCase *t = tcase_create("core");
  tcase_set_timeout(t, 60);
  tcase_add_test(t, massless_rotation);
  tcase_add_test(t, massless_inner_node);
  tcase_add_test(t, iteration_cap);
  tcase_add_test(t, residual_check_fails);
  tcase_add_test(t, lanczos_cap);
  tcase_add_test(t, model_check_messages);
  tcase_add_test(t, deck_from_memory);
  suite_add_tcase(s, t);
  return s;
}
FM_RUN_SUITE(suite)

/* test_solver.c -- the solver layer: Sturm counts (against a dense solve and
 * the determinant), a forced missed mode, spectrum slicing, the cascade and
 * the error estimates. */
#include "fm_analytic.h"
#include "fm_run.h"
#include "fm_test.h"

#include <float.h>
#include <string.h>

/* Counts between consecutive eigenvalues of a full dense solve. */
START_TEST(sturm_matches_dense) {
  fm_model m = fm_test_table1(1, 30);
  fm_error e = {0};
  fm_system *s = fm_system_new(&m, &e);
  int n = s->n;
  double *x = malloc((size_t)n * (size_t)n * sizeof *x), *l = malloc((size_t)n * sizeof *l);
  ck_assert_int_eq(fm_dense_start(s, n, x, l, &e), FM_OK);
  for (int j = 0; j < n - 1; j++) {
    double mid = 0.5 * (l[j] + l[j + 1]);
    long c = fm_sturm_count(s, mid);
    ck_assert_msg(c == j + 1, "shift between eigenvalues %d and %d: count %ld, want %d", j + 1,
                  j + 2, c, j + 1);
  }
  ck_assert_int_eq(fm_sturm_count(s, 0.5 * l[0]), 0);
  ck_assert_int_eq(fm_sturm_count(s, 2.0 * l[n - 1]), n);
  free(x);
  free(l);
  fm_system_free(s);
}
END_TEST

/* 10^5 elements: the count still resolves 1e-6 relative around each of the
 * first five modes (a double-precision LDL^T loses ~eps N^4 here). */
START_TEST(sturm_fine_mesh) {
  fm_model m = fm_test_table1(1, 100000);
  fm_error e = {0};
  fm_system *s = fm_system_new(&m, &e);
  fm_det_params p = fm_det_params_of(&m);
  double x[5];
  ck_assert_int_eq(fm_det_roots(&p, 5, x, &e), FM_OK);
  for (int j = 0; j < 5; j++) {
    double w = 2.0 * FM_PI * fm_det_hz(&m, x[j]), l = w * w;
    long lo = fm_sturm_count(s, l * (1 - 1e-6)), hi = fm_sturm_count(s, l * (1 + 1e-6));
    ck_assert_msg(lo == j && hi == j + 1, "mode %d at 1e5 elements: counts %ld / %ld, want %d / %d",
                  j + 1, lo, hi, j, j + 1);
  }
  fm_system_free(s);
}
END_TEST

/* A start that lacks mode 2 converges to modes 1, 3, 4, 5, 6; the Sturm check
 * must see six eigenvalues below the top one returned. */
START_TEST(missed_mode_is_caught) {
  fm_model m = fm_test_table1(1, 200);
  fm_error e = {0};
  fm_system *s = fm_system_new(&m, &e);
  const int n = s->n, p = 9, k = 5;
  double *x = malloc((size_t)n * 12 * sizeof *x), l[12], est[12];
  ck_assert_int_eq(fm_dense_start(s, 12, x, l, &e), FM_OK);
  memmove(x + (size_t)n, x + 2 * (size_t)n, (size_t)n * 10 * sizeof *x); /* drop mode 2 */
  memmove(l + 1, l + 2, 10 * sizeof *l);
  fm_solve_opts o = fm_solve_opts_default(k);
  int iters, conv;
  fm_op op = fm_system_op(s);
  ck_assert_int_eq(fm_refine(&op, x, l, p, k, &o, est, NULL, NULL, &iters, &conv, &e), FM_OK);
  fm_modes *md = fm_modes_new(n, k);
  for (int j = 0; j < k; j++)
    md->lambda[j] = l[j];
  md->x = x;
  fm_modes_sturm(s, md, l[k]);
  ck_assert_msg(md->sturm_ok == 0 && md->sturm_count == k + 1,
                "missed mode not caught: sturm_ok %d, count %ld (want 0, %d)", md->sturm_ok,
                md->sturm_count, k + 1);
  fm_modes_free(md);
  fm_system_free(s);
}
END_TEST

/* 300 modes (spectrum slicing above the first 100): each matches its own
 * determinant root, none is missed. */
START_TEST(slicing_300_modes) {
  fm_model m = fm_test_table1(1, 2000);
  m.modes = 300;
  m.tol = 1e-4;
  fm_solve_opts o = fm_solve_opts_default(300);
  fm_modal_result *r = NULL;
  fm_error e = {0};
  ck_assert_msg(fm_run_modal(&m, &o, &r, &e) == FM_OK, "%s", e.msg);
  ck_assert_msg(r->modes->windows >= 1, "no slicing window used");
  ck_assert_msg(r->modes->sturm_ok == 1 && r->modes->sturm_count == 300, "Sturm: %ld below %g",
                r->modes->sturm_count, r->modes->sturm_shift);
  for (int j = 0; j < 300; j++) {
    ck_assert_msg(fabs(r->rel_diff[j]) < 4e-5, "mode %d: FE %.9g vs analytic %.9g Hz, rel %.2e",
                  j + 1, r->fe_hz[j], r->an_hz[j], r->rel_diff[j]);
    /* FE (consistent mass) bounds the exact frequency from above */
    ck_assert_msg(r->rel_diff[j] > -1e-12, "mode %d below the exact value: %.3e", j + 1,
                  r->rel_diff[j]);
  }
  ck_assert_msg(r->checks_ok, "checks failed: %s", r->nwarn ? r->warn[0] : "");
  fm_modal_result_free(r);
}
END_TEST

/* Richardson from the N/2 mesh (times Roache's 1.25) bounds the
 * discretization error of a 100-element mesh by at most 30 % over. */
START_TEST(richardson_estimate) {
  fm_model m = fm_test_table1(1, 100);
  fm_solve_opts o = fm_solve_opts_default(5);
  fm_modal_result *r = NULL;
  fm_error e = {0};
  ck_assert_int_eq(fm_run_modal(&m, &o, &r, &e), FM_OK);
  for (int j = 0; j < 5; j++) {
    double ratio = r->err_disc[j] / fabs(r->rel_diff[j]);
    ck_assert_msg(ratio > 1.0 && ratio < 1.3,
                  "mode %d: Richardson %.3e vs true %.3e (ratio %.3f outside [1, 1.3])", j + 1,
                  r->err_disc[j], r->rel_diff[j], ratio);
    ck_assert_msg(r->err_total[j] >= fabs(r->rel_diff[j]), "mode %d: estimate %.3e < true %.3e",
                  j + 1, r->err_total[j], fabs(r->rel_diff[j]));
  }
  fm_modal_result_free(r);
}
END_TEST

/* On a fine mesh the estimate bounds the true error (against the determinant)
 * and is within a factor of 10 of the largest one; refining is flagged useless. */
START_TEST(estimate_on_fine_mesh) {
  fm_model m = fm_test_table1(1, 40000);
  fm_solve_opts o = fm_solve_opts_default(5);
  fm_modal_result *r = NULL;
  fm_error e = {0};
  ck_assert_int_eq(fm_run_modal(&m, &o, &r, &e), FM_OK);
  double worst_true = 0.0, worst_est = 0.0;
  for (int j = 0; j < 5; j++) {
    ck_assert_msg(r->err_total[j] >= fabs(r->rel_diff[j]), "mode %d: estimate %.3e < true %.3e",
                  j + 1, r->err_total[j], fabs(r->rel_diff[j]));
    worst_true = fmax(worst_true, fabs(r->rel_diff[j]));
    worst_est = fmax(worst_est, r->err_total[j]);
  }
  ck_assert_msg(worst_true < 1e-13, "40000 elements: max rel diff %.3e", worst_true);
  ck_assert_msg(worst_est <= 10.0 * fmax(worst_true, 4 * DBL_EPSILON),
                "estimate %.3e more than 10x the largest true error %.3e", worst_est, worst_true);
  ck_assert_msg(r->modes->levels >= 2, "no cascade at 40000 elements");
  ck_assert_msg(r->refine_useless, "40000 elements not flagged as past the useful mesh");
  fm_modal_result_free(r);
}
END_TEST

/* Coarsening an odd mesh gives a non-uniform one; interpolation is exact for
 * a cubic and the element-wise products still match the band. */
START_TEST(coarsen_and_interpolate) {
  fm_model m = fm_test_table1(1, 9);
  fm_error e = {0};
  fm_system *f = fm_system_new(&m, &e), *c = fm_system_coarsen(f, &e);
  ck_assert_int_eq(c->nel, 5);
  double sum = 0.0;
  for (int i = 0; i < c->nel; i++)
    sum += c->h[i];
  ck_assert_msg(fabs(sum - 0.6) < 1e-15, "coarse length %.17g", sum);
  /* w(s) = s^3 - s^2 (w(0) = 0, w'(0) = 0): exact in Hermite cubics */
  double xc[10], xf[18], pos = 0.0;
  for (int i = 0; i < c->nel; i++) {
    pos += c->h[i];
    xc[2 * i] = pos * pos * pos - pos * pos;
    xc[2 * i + 1] = 3 * pos * pos - 2 * pos;
  }
  fm_interp_coarse(f, c, xc, xf);
  pos = 0.0;
  for (int i = 0; i < f->nel; i++) {
    pos += f->h[i];
    ck_assert_msg(fabs(xf[2 * i] - (pos * pos * pos - pos * pos)) < 1e-15, "w at node %d", i + 1);
    ck_assert_msg(fabs(xf[2 * i + 1] - (3 * pos * pos - 2 * pos)) < 1e-15, "w' at node %d", i + 1);
  }
  fm_system_free(f);
  fm_system_free(c);
}
END_TEST

static Suite *suite(void) {
  Suite *s = suite_create("solver");
  TCase *t = tcase_create("core");
  tcase_set_timeout(t, 120);
  tcase_add_test(t, sturm_matches_dense);
  tcase_add_test(t, sturm_fine_mesh);
  tcase_add_test(t, missed_mode_is_caught);
  tcase_add_test(t, slicing_300_modes);
  tcase_add_test(t, richardson_estimate);
  tcase_add_test(t, estimate_on_fine_mesh);
  tcase_add_test(t, coarsen_and_interpolate);
  suite_add_tcase(s, t);
  return s;
}
FM_RUN_SUITE(suite)

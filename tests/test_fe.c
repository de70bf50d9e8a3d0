/* test_fe.c -- the FE modes against the frequency determinant and the
 * paper's tables: the six paper decks, convergence order, dense vs sparse,
 * fine meshes. */
#include "fm_io.h"
#include "fm_run.h"
#include "fm_test.h"

#include <stdio.h>
#include <string.h>

static const char *const CASES[6] = {"steel_nocable",  "steel_cable",     "copper_nocable",
                                     "copper_cable",   "aluminium_nocable", "aluminium_cable"};

static fm_modal_result *run_deck(const char *name, long elements, fm_solver_kind kind) {
  fm_deck d = fm_test_deck(name, elements);
  fm_error e = {0};
  fm_solve_opts o = fm_solve_opts_default(d.model.modes);
  o.solver = kind;
  fm_modal_result *r = NULL;
  ck_assert_msg(fm_run_modal(&d.model, &o, &r, &e) == FM_OK, "%s: %s", name, e.msg);
  return r;
}

/* Acceptance: FE and determinant within 1e-6 for modes 1-5 at 100 elements. */
START_TEST(six_decks_fe_vs_determinant) {
  fm_modal_result *r = run_deck(CASES[_i], 0, FM_SOLVER_AUTO);
  ck_assert_int_eq(r->model.elements, 100);
  for (int j = 0; j < 5; j++)
    ck_assert_msg(fabs(r->rel_diff[j]) < 1e-6, "%s mode %d: FE %.9f vs analytic %.9f Hz, rel %.2e > 1e-6",
                  CASES[_i], j + 1, r->fe_hz[j], r->an_hz[j], r->rel_diff[j]);
  ck_assert_msg(r->checks_ok && r->tol_ok, "%s: checks failed (%s)", CASES[_i],
                r->nwarn ? r->warn[0] : "");
  fm_modal_result_free(r);
}
END_TEST

/* Tables 2 and 4 to the digits the paper prints (tests/data/paper_reference.csv). */
START_TEST(paper_tables_printed_digits) {
  FILE *f = fopen(FM_TESTDATA "/paper_reference.csv", "r");
  ck_assert_ptr_nonnull(f);
  char line[512];
  int checked = 0, misprints = 0;
  fm_modal_result *r[6] = {0};
  while (fgets(line, sizeof line, f)) {
    if (line[0] == '#' || strncmp(line, "table,", 6))
      continue; /* the comment header, the column names and the other kinds */
    char name[64], val[32], src[32], note[256] = "";
    int mode;
    if (sscanf(line + 6, "%63[^,],%d,%31[^,],%31[^,],%255[^\n]", name, &mode, val, src, note) < 4)
      continue;
    int c = -1;
    for (int i = 0; i < 6; i++)
      if (!strcmp(name, CASES[i]))
        c = i;
    ck_assert_msg(c >= 0, "unknown case %s in paper_reference.csv", name);
    if (!r[c])
      r[c] = run_deck(CASES[c], 0, FM_SOLVER_AUTO);
    const char *dot = strchr(val, '.');
    int decimals = dot ? (int)strlen(dot + 1) : 0;
    double printed = atof(val), half = 0.5 * pow(10.0, -decimals);
    double ours = r[c]->fe_hz[mode - 1];
    if (strstr(note, "misprint")) {
      /* REFERENCE.md: the one printed value the determinant does not reproduce */
      ck_assert_msg(fabs(ours - printed) > half && fabs(ours - 2.0035) < 5e-5,
                    "%s mode %d: ours %.6f; the paper's %s is the known misprint of 2.0035",
                    name, mode, ours, val);
      misprints++;
    } else {
      /* Half a unit of the last printed digit, plus 1 % of a unit: the
       * paper's steel-with-cables mode 5 is printed 60.29 for 60.284988, which
       * sits 1.2e-5 Hz (0.1 % of a unit) past the rounding boundary. */
      ck_assert_msg(fabs(ours - printed) <= half * 1.02,
                    "%s mode %d (%s): ours %.6f Hz does not round to the printed %s", name, mode,
                    src, ours, val);
    }
    checked++;
  }
  fclose(f);
  for (int i = 0; i < 6; i++)
    fm_modal_result_free(r[i]);
  ck_assert_msg(checked == 30 && misprints == 1, "checked %d values (want 30), %d misprints (want 1)",
                checked, misprints);
}
END_TEST

/* Observed order of convergence of the FE frequencies: log2(e_N / e_2N) ~ 4
 * (cubic Hermite, consistent mass: O(h^4) in frequency). */
START_TEST(convergence_order_four) {
  fm_model m = fm_test_table1(1, 8);
  double err[3][5];
  const long meshes[3] = {16, 32, 64};
  for (int k = 0; k < 3; k++) {
    m.elements = meshes[k];
    fm_solve_opts o = fm_solve_opts_default(5);
    fm_modal_result *r = NULL;
    fm_error e = {0};
    ck_assert_int_eq(fm_run_modal(&m, &o, &r, &e), FM_OK);
    for (int j = 0; j < 5; j++)
      err[k][j] = r->rel_diff[j];
    fm_modal_result_free(r);
  }
  for (int k = 0; k < 2; k++)
    for (int j = 0; j < 5; j++) {
      ck_assert_msg(err[k][j] > 0, "mode %d at N=%ld: FE below the exact value (%g)", j + 1,
                    meshes[k], err[k][j]);
      double order = log2(err[k][j] / err[k + 1][j]);
      ck_assert_msg(order > 3.8 && order < 4.2, "mode %d, N %ld -> %ld: observed order %.3f not in [3.8, 4.2]",
                    j + 1, meshes[k], meshes[k + 1], order);
    }
}
END_TEST

/* Both solver paths give the same modes on the same model. */
START_TEST(dense_and_sparse_agree) {
  fm_modal_result *a = run_deck("steel_cable", 150, FM_SOLVER_DENSE);
  fm_modal_result *b = run_deck("steel_cable", 150, FM_SOLVER_SPARSE);
  ck_assert_str_ne(a->modes->method, b->modes->method);
  for (int j = 0; j < 5; j++) {
    double d = fabs(a->fe_hz[j] - b->fe_hz[j]) / a->fe_hz[j];
    ck_assert_msg(d < 1e-13, "mode %d: dense %.15f vs sparse %.15f Hz, rel %.2e > 1e-13", j + 1,
                  a->fe_hz[j], b->fe_hz[j], d);
  }
  fm_modal_result_free(a);
  fm_modal_result_free(b);
}
END_TEST

/* Fine mesh, where a factorization of K would lose ~eps N^4: 20000 elements
 * must match the determinant to 1e-12 (discretization there is ~1e-19). */
START_TEST(fine_mesh_keeps_precision) {
  fm_model m = fm_test_table1(0, 20000);
  fm_solve_opts o = fm_solve_opts_default(5);
  fm_modal_result *r = NULL;
  fm_error e = {0};
  ck_assert_int_eq(fm_run_modal(&m, &o, &r, &e), FM_OK);
  for (int j = 0; j < 5; j++) {
    ck_assert_msg(fabs(r->rel_diff[j]) < 1e-12, "mode %d at 20000 elements: rel %.2e > 1e-12",
                  j + 1, r->rel_diff[j]);
    ck_assert_msg(r->modes->resid[j] < 10.0 && r->modes->orth[j] < 1e-12,
                  "mode %d: scaled residual %g, orthogonality %g", j + 1, r->modes->resid[j],
                  r->modes->orth[j]);
  }
  fm_modal_result_free(r);
}
END_TEST

/* A tolerance the mesh cannot meet is reported, not passed. */
START_TEST(coarse_mesh_fails_tolerance) {
  fm_model m = fm_test_table1(1, 4);
  m.tol = 1e-6;
  fm_solve_opts o = fm_solve_opts_default(5);
  fm_modal_result *r = NULL;
  fm_error e = {0};
  ck_assert_int_eq(fm_run_modal(&m, &o, &r, &e), FM_OK);
  ck_assert_msg(!r->tol_ok && r->nwarn >= 1, "4 elements met tol 1e-6? max rel diff %g",
                r->max_rel_diff);
  fm_modal_result_free(r);
}
END_TEST

static Suite *suite(void) {
  Suite *s = suite_create("fe");
  TCase *t = tcase_create("core");
  tcase_set_timeout(t, 120);
  tcase_add_loop_test(t, six_decks_fe_vs_determinant, 0, 6);
  tcase_add_test(t, paper_tables_printed_digits);
  tcase_add_test(t, convergence_order_four);
  tcase_add_test(t, dense_and_sparse_agree);
  tcase_add_test(t, fine_mesh_keeps_precision);
  tcase_add_test(t, coarse_mesh_fails_tolerance);
  suite_add_tcase(s, t);
  return s;
}
FM_RUN_SUITE(suite)

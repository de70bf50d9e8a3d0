/* test_render.c -- the studies' renderings and figures: every format carries
 * the numbers it was given, the VTK file is well formed, each figure is written
 * (PNG and SVG) and nothing is left behind on a refused name. */
#include "fm_studyio.h"
#include "fm_test.h"

#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static long file_size(const char *p) {
  struct stat sb;
  return stat(p, &sb) == 0 ? (long)sb.st_size : -1;
}

static int count_lines(const char *s) {
  int n = 0;
  for (; *s; s++)
    n += *s == '\n';
  return n;
}

START_TEST(converge_renderings) {
  fm_model m = fm_test_table1(1, 100);
  fm_converge_result *r = NULL;
  fm_error e = {0};
  ck_assert_int_eq(fm_converge(&m, 4, 64, 3, 1e-6, NULL, NULL, &r, &e), FM_OK);
  char *t = fm_render_converge(r, "deck.ini", FM_FMT_TEXT);
  char *j = fm_render_converge(r, "deck.ini", FM_FMT_JSON);
  char *c = fm_render_converge(r, NULL, FM_FMT_CSV);
  ck_assert(t && j && c);
  ck_assert_msg(strstr(t, "smallest mesh here meeting tol") && strstr(t, "O(h^4) prediction"), "%s", t);
  ck_assert(strstr(j, "\"recommended_elements\":") && strstr(j, "\"roundoff\":"));
  ck_assert_int_eq(count_lines(c), 1 + 5 * 3); /* header + meshes 4..64 x 3 modes */
  ck_assert_int_eq(fm_plot_converge(r, "/tmp/fm_test_converge.png", &e), FM_OK);
  ck_assert_int_eq(fm_plot_converge(r, "/tmp/fm_test_converge.svg", &e), FM_OK);
  ck_assert(file_size("/tmp/fm_test_converge.png") > 10000 && file_size("/tmp/fm_test_converge.svg") > 10000);
  fm_error e2 = {0};
  ck_assert_int_eq(fm_plot_converge(r, "/tmp/fm_test_converge.jpg", &e2), FM_EINPUT);
  ck_assert(file_size("/tmp/fm_test_converge.jpg") < 0);
  fm_error e3 = {0};
  ck_assert_int_eq(fm_plot_converge(r, "/nonexistent/dir/x.png", &e3), FM_ESYS);
  unlink("/tmp/fm_test_converge.png");
  unlink("/tmp/fm_test_converge.svg");
  free(t);
  free(j);
  free(c);
  fm_converge_result_free(r);
}
END_TEST

START_TEST(sweep_renderings) {
  fm_model m = fm_test_table1(1, 40);
  const fm_param ps[2] = {FM_P_K, FM_P_L};
  fm_sweep_data sw[2];
  double vals[2][4] = {{0, 1000, 4000, 8000}, {0.5, 0.6, 0.7, 0.8}}, fe[2][12], an[2][12];
  for (int q = 0; q < 2; q++) {
    fm_error e = {0};
    ck_assert_int_eq(fm_sweep(&m, ps[q], vals[q], 4, 3, NULL, NULL, fe[q], an[q], &e), FM_OK);
    sw[q] = (fm_sweep_data){ps[q], 4, 3, vals[q], fe[q], an[q]};
  }
  /* K = 0 removes the cables: the no-cable steel link, Table 2 */
  ck_assert_msg(fabs(fe[0][0] - 1.044648) < 1e-5, "K = 0: %.6f Hz, want 1.044648", fe[0][0]);
  char *t = fm_render_sweep(sw, 2, "d.ini", FM_FMT_TEXT), *j = fm_render_sweep(sw, 2, NULL, FM_FMT_JSON);
  char *c = fm_render_sweep(sw, 2, NULL, FM_FMT_CSV);
  ck_assert(t && j && c);
  ck_assert(strstr(j, "\"param\":\t\"K\"") && strstr(j, "\"param\":\t\"L\""));
  ck_assert_int_eq(count_lines(c), 1 + 2 * 4 * 3);
  fm_error e = {0};
  ck_assert_int_eq(fm_plot_sweep(sw, 2, "/tmp/fm_test_sweep.png", &e), FM_OK);
  ck_assert(file_size("/tmp/fm_test_sweep.png") > 10000);
  unlink("/tmp/fm_test_sweep.png");
  free(t);
  free(j);
  free(c);
}
END_TEST

START_TEST(shapes_renderings) {
  fm_model m = fm_test_table1(1, 20);
  fm_solve_opts o = fm_solve_opts_default(4);
  fm_modal_result *r = NULL;
  fm_error e = {0};
  ck_assert_int_eq(fm_run_modal(&m, &o, &r, &e), FM_OK);
  double pos[21], g[5], me[5];
  fm_node_positions(r->sys, pos);
  fm_shapes sh = {r, pos, g, me, 0};
  fm_hub_participation(r->sys, r->modes, g, me, &sh.total);
  char *t = fm_render_shapes(&sh, "d.ini", FM_FMT_TEXT), *j = fm_render_shapes(&sh, NULL, FM_FMT_JSON);
  char *c = fm_render_shapes(&sh, NULL, FM_FMT_CSV), *v = fm_render_vtk(&sh);
  ck_assert(t && j && c && v);
  ck_assert_int_eq(count_lines(c), 1 + 21);
  ck_assert(strstr(v, "POINTS 21 double") && strstr(v, "POINT_DATA 21") &&
            strstr(v, "VECTORS mode4_") && strstr(v, "SCALARS slope1"));
  ck_assert(strstr(j, "\"effective_inertia\"") && strstr(j, "\"positions\""));
  ck_assert_int_eq(fm_plot_shapes(&sh, "/tmp/fm_test_shapes.svg", &e), FM_OK);
  ck_assert(file_size("/tmp/fm_test_shapes.svg") > 10000);
  unlink("/tmp/fm_test_shapes.svg");
  free(t);
  free(j);
  free(c);
  free(v);
  fm_modal_result_free(r);
}
END_TEST

START_TEST(validation_renderings) {
  fm_validation *v = NULL;
  fm_error e = {0};
  ck_assert_int_eq(fm_validate(FM_MESHES, FM_TESTDATA "/paper_reference.csv", &v, &e), FM_OK);
  char *t = fm_render_validation(v, FM_FMT_TEXT), *c = fm_render_validation(v, FM_FMT_CSV);
  ck_assert(t && c && strstr(t, "0 values outside") && count_lines(c) == 1 + v->n);
  ck_assert_int_eq(fm_plot_chi(v, "/tmp/fm_test_chi.png", &e), FM_OK);
  ck_assert_int_eq(fm_plot_materials(v, "/tmp/fm_test_mat.png", &e), FM_OK);
  ck_assert(file_size("/tmp/fm_test_chi.png") > 10000 && file_size("/tmp/fm_test_mat.png") > 10000);
  unlink("/tmp/fm_test_chi.png");
  unlink("/tmp/fm_test_mat.png");
  free(t);
  free(c);
  fm_validation_free(v);
  /* a malformed reference file names its line */
  FILE *f = fopen("/tmp/fm_test_ref.csv", "w");
  fputs("# comment\ntable,steel_cable,1,2.724,Table 2,\nbogus line\n", f);
  fclose(f);
  fm_error e2 = {0};
  ck_assert_int_eq(fm_validate(FM_MESHES, "/tmp/fm_test_ref.csv", &v, &e2), FM_EINPUT);
  ck_assert_msg(strstr(e2.msg, "fm_test_ref.csv:3:") != NULL, "%s", e2.msg);
  f = fopen("/tmp/fm_test_ref.csv", "w");
  fputs("table,titanium_cable,1,2.7,Table 9,\n", f);
  fclose(f);
  fm_error e3 = {0};
  ck_assert_int_eq(fm_validate(FM_MESHES, "/tmp/fm_test_ref.csv", &v, &e3), FM_EINPUT);
  ck_assert_msg(strstr(e3.msg, "unknown case 'titanium_cable'") != NULL, "%s", e3.msg);
  unlink("/tmp/fm_test_ref.csv");
  /* the reader alone, from memory (what the fuzz harness drives) */
  const struct {
    const char *text, *words;
  } bad[] = {{"table,steel_cable,1,abc,Table 2,\n", "ref.csv:1: 'abc' is not a number"},
             {"\n# c\nspline,steel_cable,1,2.7,Table 2,\n", "ref.csv:3: unknown kind 'spline'"},
             {"table,steel_cable,7,2.7,Table 2,\n", "ref.csv:1: unknown case 'steel_cable' or mode 7"}};
  for (int i = 0; i < 3; i++) {
    fm_error eb = {0};
    int n;
    ck_assert_int_eq(fm_refdata_check_mem("ref.csv", bad[i].text, strlen(bad[i].text), &n, &eb),
                     FM_EINPUT);
    ck_assert_msg(strstr(eb.msg, bad[i].words) != NULL, "'%s' lacks '%s'", eb.msg, bad[i].words);
  }
  char longline[700];
  memset(longline, 'x', sizeof longline - 1);
  longline[sizeof longline - 1] = '\0';
  fm_error el = {0};
  int n = 0;
  ck_assert_int_eq(fm_refdata_check_mem("ref.csv", longline, strlen(longline), &n, &el), FM_EINPUT);
  ck_assert_msg(strstr(el.msg, "ref.csv:1: line longer than") != NULL, "%s", el.msg);
  fm_error eg = {0};
  ck_assert_int_eq(fm_refdata_check_mem("ref.csv", "table,steel_cable,1,2.724,Table 2,\n", 34, &n,
                                        &eg), FM_OK);
  ck_assert_int_eq(n, 1);
}
END_TEST

/* Every sweep parameter reads back what was set; the physics limits hold. */
START_TEST(parameters) {
  fm_model m = fm_test_table1(1, 10);
  for (int p = 0; p < FM_NPARAM; p++) {
    fm_param q;
    fm_error e = {0};
    ck_assert_int_eq(fm_param_parse(fm_param_name((fm_param)p), &q, &e), FM_OK);
    ck_assert_int_eq(q, p);
    ck_assert(fm_param_label(q)[0]);
    double v = 1.5 * fm_param_get(&m, q);
    fm_model out;
    ck_assert_int_eq(fm_param_set(&m, q, v, &out, &e), FM_OK);
    ck_assert_msg(fabs(fm_param_get(&out, q) - v) <= 1e-12 * fabs(v), "%s: set %g, got %g",
                  fm_param_name(q), v, fm_param_get(&out, q));
  }
  fm_param q;
  fm_error e = {0};
  ck_assert_int_eq(fm_param_parse("Kc", &q, &e), FM_EINPUT);
  fm_model out, nocab = fm_test_table1(0, 10);
  fm_error e2 = {0}, e3 = {0};
  ck_assert_int_eq(fm_param_set(&m, FM_P_EI, -1.0, &out, &e2), FM_EINPUT);
  ck_assert_int_eq(fm_param_set(&nocab, FM_P_D, 0.1, &out, &e3), FM_EINPUT);
  ck_assert(strstr(e3.msg, "[cable]") != NULL);
}
END_TEST

static Suite *suite(void) {
  Suite *s = suite_create("render");
  TCase *t = tcase_create("core");
  tcase_set_timeout(t, 120);
  tcase_add_test(t, converge_renderings);
  tcase_add_test(t, sweep_renderings);
  tcase_add_test(t, shapes_renderings);
  tcase_add_test(t, validation_renderings);
  tcase_add_test(t, parameters);
  suite_add_tcase(s, t);
  return s;
}
FM_RUN_SUITE(suite)

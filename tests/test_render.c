/* test_render.c -- the studies' renderings and figures: the CSV of every
 * study is parsed back (by the test's own reader) and its numbers compared with the result
 * they were rendered from and with independent references (REFERENCE.md's
 * recomputed frequencies, the modal mass by quadrature of the parsed shapes),
 * the VTK file is well formed, each figure is written (PNG and SVG) and
 * nothing is left behind on a refused name. */
#include "fm_studyio.h"
#include "fm_test.h"

#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* A scratch path of this process (the suites of other checkouts may run at
 * the same time and write the same names). */
static const char *tmp(const char *name) {
  static char buf[8][128];
  static int next = 0;
  char *b = buf[next++ % 8];
  snprintf(b, sizeof buf[0], "/tmp/fm_test_%ld_%s", (long)getpid(), name);
  return b;
}

static long file_size(const char *p) {
  struct stat sb;
  return stat(p, &sb) == 0 ? (long)sb.st_size : -1;
}

/* A rendered CSV parsed back by the test (header of names, rows of fields;
 * a field that is not a number, e.g. a parameter's name, reads as NAN). */
enum { CSV_MAXC = 16, CSV_MAXR = 64 };
typedef struct {
  int ncols;
  long nrows;
  char names[CSV_MAXC][16];
  double v[CSV_MAXR][CSV_MAXC];
} csv_t;

static csv_t *parse_csv(const char *text) {
  csv_t *t = calloc(1, sizeof *t);
  const char *p = text;
  for (long line = -1; *p; line++) {
    const char *end = strchr(p, '\n');
    ck_assert_msg(end != NULL, "CSV line without newline");
    ck_assert_msg(line < CSV_MAXR, "CSV longer than %d rows", CSV_MAXR);
    int c = 0;
    for (const char *f = p; f <= end; c++) {
      const char *comma = memchr(f, ',', (size_t)(end - f));
      const char *fe = comma ? comma : end;
      ck_assert_msg(c < CSV_MAXC, "CSV wider than %d columns", CSV_MAXC);
      if (line < 0) {
        snprintf(t->names[c], sizeof t->names[c], "%.*s", (int)(fe - f), f);
      } else {
        char buf[64], *ep;
        snprintf(buf, sizeof buf, "%.*s", (int)(fe - f), f);
        double x = strtod(buf, &ep);
        t->v[line][c] = ep != buf && *ep == '\0' ? x : NAN;
      }
      f = fe + 1;
    }
    if (line < 0)
      t->ncols = c;
    else {
      ck_assert_msg(c == t->ncols, "CSV row %ld has %d fields, header %d", line + 1, c, t->ncols);
      t->nrows = line + 1;
    }
    p = end + 1;
  }
  return t;
}

static int column(const csv_t *t, const char *name) {
  for (int c = 0; c < t->ncols; c++)
    if (strcmp(t->names[c], name) == 0)
      return c;
  ck_abort_msg("no column '%s' in the CSV", name);
  return -1;
}

static double csv_at(const csv_t *t, long r, int c) { return t->v[r][c]; }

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
  {
    /* every number of the CSV read back: the result's (%.17g: exact), the
     * determinant's against REFERENCE.md's recomputed frequencies (6 digits) */
    const double ref[3] = {2.724224, 6.935316, 14.37799};
    csv_t *tb = parse_csv(c);
    int ce = column(tb, "elements"), cm = column(tb, "mode"), cf = column(tb, "fe_hz");
    int cx = column(tb, "exact_hz"), cr = column(tb, "rel_err");
    ck_assert_int_eq(tb->nrows, 15);
    for (long i = 0; i < tb->nrows; i++) {
      int mesh = (int)(i / 3), mode = (int)csv_at(tb, i, cm) - 1;
      double fe = csv_at(tb, i, cf), ex = csv_at(tb, i, cx);
      ck_assert_msg(mode == (int)(i % 3) && csv_at(tb, i, ce) == (double)r->elements[mesh],
                    "row %ld: mesh %g mode %d", i, csv_at(tb, i, ce), mode + 1);
      ck_assert_msg(fe == r->hz[mesh * 3 + mode] && ex == r->exact_hz[mode],
                    "row %ld: CSV %.17g / %.17g vs result %.17g / %.17g", i, fe, ex,
                    r->hz[mesh * 3 + mode], r->exact_hz[mode]);
      ck_assert_msg(fabs(ex / ref[mode] - 1) < 6e-7, "exact mode %d %.9f vs REFERENCE.md %.7g",
                    mode + 1, ex, ref[mode]);
      double rel = fabs(fe - ex) / ex;
      ck_assert_msg(fabs(csv_at(tb, i, cr) - rel) <= 1e-4 * rel,
                    "row %ld: rel_err %.5g vs |fe - exact|/exact %.5g from the parsed numbers", i,
                    csv_at(tb, i, cr), rel);
    }
    free(tb);
  }
  ck_assert_int_eq(fm_plot_converge(r, tmp("converge.png"), &e), FM_OK);
  ck_assert_int_eq(fm_plot_converge(r, tmp("converge.svg"), &e), FM_OK);
  ck_assert(file_size(tmp("converge.png")) > 10000 && file_size(tmp("converge.svg")) > 10000);
  fm_error e2 = {0};
  ck_assert_int_eq(fm_plot_converge(r, tmp("converge.jpg"), &e2), FM_EINPUT);
  ck_assert(file_size(tmp("converge.jpg")) < 0);
  fm_error e3 = {0};
  ck_assert_int_eq(fm_plot_converge(r, "/nonexistent/dir/x.png", &e3), FM_ESYS);
  unlink(tmp("converge.png"));
  unlink(tmp("converge.svg"));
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
    sw[q] = (fm_sweep_data){.param = ps[q], .nv = 4, .nmodes = 3, .values = vals[q], .fe_hz = fe[q], .an_hz = an[q]};
  }
  /* K = 0 removes the cables: the no-cable steel link, Table 2 */
  ck_assert_msg(fabs(fe[0][0] - 1.044648) < 1e-5, "K = 0: %.6f Hz, want 1.044648", fe[0][0]);
  char *t = fm_render_sweep(sw, 2, "d.ini", FM_FMT_TEXT), *j = fm_render_sweep(sw, 2, NULL, FM_FMT_JSON);
  char *c = fm_render_sweep(sw, 2, NULL, FM_FMT_CSV);
  ck_assert(t && j && c);
  ck_assert(strstr(j, "\"param\":\t\"K\"") && strstr(j, "\"param\":\t\"L\""));
  ck_assert_int_eq(count_lines(c), 1 + 2 * 4 * 3);
  {
    /* read back (%.12g): the sweep's numbers; K = 0 is Table 2's no-cable
     * link (REFERENCE.md 1.044648, 3.124261, 13.10975 Hz); FE and
     * determinant within the 40-element discretization error (3e-7) */
    const double nocab[3] = {1.044648, 3.124261, 13.10975};
    csv_t *tb = parse_csv(c);
    int cv = column(tb, "value"), cm = column(tb, "mode"), cf = column(tb, "fe_hz");
    int ca = column(tb, "analytic_hz");
    ck_assert_int_eq(tb->nrows, 24);
    for (long i = 0; i < tb->nrows; i++) {
      int q = (int)(i / 12), v = (int)(i % 12) / 3, md = (int)(i % 3);
      double f_fe = csv_at(tb, i, cf), f_an = csv_at(tb, i, ca);
      ck_assert_msg(csv_at(tb, i, cv) == vals[q][v] && csv_at(tb, i, cm) == md + 1,
                    "row %ld: value %g mode %g", i, csv_at(tb, i, cv), csv_at(tb, i, cm));
      ck_assert_msg(fabs(f_fe / fe[q][v * 3 + md] - 1) < 1e-11 &&
                        fabs(f_an / an[q][v * 3 + md] - 1) < 1e-11,
                    "row %ld: CSV %.12g / %.12g vs sweep %.12g / %.12g", i, f_fe, f_an,
                    fe[q][v * 3 + md], an[q][v * 3 + md]);
      ck_assert_msg(fabs(f_fe / f_an - 1) < 3e-7, "row %ld: FE %.12g vs determinant %.12g", i,
                    f_fe, f_an);
      if (q == 0 && v == 0)
        ck_assert_msg(fabs(f_an / nocab[md] - 1) < 6e-7,
                      "K = 0 mode %d: %.9f vs REFERENCE.md %.7g", md + 1, f_an, nocab[md]);
    }
    free(tb);
  }
  fm_error e = {0};
  ck_assert_int_eq(fm_plot_sweep(sw, 2, tmp("sweep.png"), &e), FM_OK);
  ck_assert(file_size(tmp("sweep.png")) > 10000);
  unlink(tmp("sweep.png"));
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
  fm_shapes *sh = fm_shapes_of_modal(r);
  ck_assert(sh && sh->nnodes == 21 && sh->nmodes == 4);
  char *t = fm_render_shapes(sh, "d.ini", FM_FMT_TEXT), *j = fm_render_shapes(sh, NULL, FM_FMT_JSON);
  char *c = fm_render_shapes(sh, NULL, FM_FMT_CSV), *v = fm_render_vtk(sh);
  ck_assert(t && j && c && v);
  ck_assert_int_eq(count_lines(c), 1 + 21);
  {
    /* read back (%.10g): the shapes are M-normalised, which the parsed
     * numbers must show by themselves: int rho w^2 over the Hermite
     * interpolant of (w, w') (5-point Gauss) + mp w_L^2 + Jp w'_L^2 = 1 */
    static const double gx[5] = {0.046910077030668, 0.230765344947158, 0.5, 0.769234655052842,
                                 0.953089922969332};
    static const double gw[5] = {0.118463442528095, 0.239314335249683, 0.284444444444444,
                                 0.239314335249683, 0.118463442528095};
    csv_t *tb = parse_csv(c);
    ck_assert_int_eq(tb->nrows, 21);
    for (int md = 0; md < 4; md++) {
      char nw[8], ns[12];
      snprintf(nw, sizeof nw, "w%d", md + 1);
      snprintf(ns, sizeof ns, "slope%d", md + 1);
      int cw = column(tb, nw), cs = column(tb, ns), cx = column(tb, "s");
      double mass = 0;
      for (long i = 0; i + 1 < tb->nrows; i++) {
        double x0 = csv_at(tb, i, cx), hh = csv_at(tb, i + 1, cx) - x0;
        double a[4] = {csv_at(tb, i, cw), csv_at(tb, i, cs), csv_at(tb, i + 1, cw),
                       csv_at(tb, i + 1, cs)};
        for (int gq = 0; gq < 5; gq++) {
          double u = gx[gq], u2 = u * u, u3 = u2 * u;
          double w = a[0] * (1 - 3 * u2 + 2 * u3) + a[1] * hh * (u - 2 * u2 + u3) +
                     a[2] * (3 * u2 - 2 * u3) + a[3] * hh * (u3 - u2);
          mass += gw[gq] * hh * m.rho * w * w;
        }
      }
      long last = tb->nrows - 1;
      mass += m.mp * pow(csv_at(tb, last, cw), 2) + m.jp * pow(csv_at(tb, last, cs), 2);
      ck_assert_msg(fabs(mass - 1) < 1e-8, "mode %d: modal mass of the parsed shape %.12f, want 1 "
                    "(tol 1e-8, the CSV's 10 digits)", md + 1, mass);
      const double *x = r->modes->x + (size_t)md * (size_t)r->sys->n;
      ck_assert_msg(fabs(csv_at(tb, last, cw) - x[r->sys->n - 2]) <= 1e-9 * fabs(x[r->sys->n - 2]),
                    "mode %d: tip w %.10g in the CSV, %.10g in the result", md + 1,
                    csv_at(tb, last, cw), x[r->sys->n - 2]);
    }
    free(tb);
  }
  ck_assert(strstr(v, "POINTS 21 double") && strstr(v, "POINT_DATA 21") &&
            strstr(v, "VECTORS mode4_") && strstr(v, "SCALARS slope1"));
  ck_assert(strstr(j, "\"effective_inertia\"") && strstr(j, "\"positions\""));
  ck_assert_int_eq(fm_plot_shapes(sh, tmp("shapes.svg"), &e), FM_OK);
  ck_assert(file_size(tmp("shapes.svg")) > 10000);
  unlink(tmp("shapes.svg"));
  free(t);
  free(j);
  free(c);
  free(v);
  fm_shapes_free(sh);
  fm_modal_result_free(r);
}
END_TEST

START_TEST(validation_renderings) {
  fm_validation *v = NULL;
  fm_error e = {0};
  ck_assert_int_eq(fm_validate(FM_MESHES, FM_TESTDATA "/paper_reference.csv", &v, &e), FM_OK);
  char *t = fm_render_validation(v, FM_FMT_TEXT), *c = fm_render_validation(v, FM_FMT_CSV);
  ck_assert(t && c && strstr(t, "0 values outside") && count_lines(c) == 1 + v->n);
  ck_assert_int_eq(fm_plot_chi(v, tmp("chi.png"), &e), FM_OK);
  ck_assert_int_eq(fm_plot_materials(v, tmp("mat.png"), &e), FM_OK);
  ck_assert(file_size(tmp("chi.png")) > 10000 && file_size(tmp("mat.png")) > 10000);
  unlink(tmp("chi.png"));
  unlink(tmp("mat.png"));
  free(t);
  free(c);
  fm_validation_free(v);
  /* a malformed reference file names its line */
  FILE *f = fopen(tmp("ref.csv"), "w");
  fputs("# comment\ntable,steel_cable,1,2.724,Table 2,\nbogus line\n", f);
  fclose(f);
  fm_error e2 = {0};
  ck_assert_int_eq(fm_validate(FM_MESHES, tmp("ref.csv"), &v, &e2), FM_EINPUT);
  ck_assert_msg(strstr(e2.msg, "_ref.csv:3:") != NULL, "%s", e2.msg);
  f = fopen(tmp("ref.csv"), "w");
  fputs("table,titanium_cable,1,2.7,Table 9,\n", f);
  fclose(f);
  fm_error e3 = {0};
  ck_assert_int_eq(fm_validate(FM_MESHES, tmp("ref.csv"), &v, &e3), FM_EINPUT);
  ck_assert_msg(strstr(e3.msg, "unknown case 'titanium_cable'") != NULL, "%s", e3.msg);
  unlink(tmp("ref.csv"));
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

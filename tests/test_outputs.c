/* test_outputs.c -- the new commands' results and renderings against
 * independent values: the gap study against the determinant and the paper's
 * data file, the simulate and link renderings against the numbers they
 * render (parsed back from JSON), and the extended model's sparse path
 * against the exact solution. */
#include "fm_exact.h"
#include "fm_gapio.h"
#include "fm_io.h"
#include "fm_linkio.h"
#include "fm_run.h"
#include "fm_simio.h"
#include "fm_test.h"

#include <cjson/cJSON.h>
#include <dirent.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static double jnum(const cJSON *o, const char *path) {
  /* "a.b.c" or "a.2.b": objects by key, arrays by index */
  char buf[128];
  snprintf(buf, sizeof buf, "%s", path);
  const cJSON *cur = o;
  for (char *tok = strtok(buf, "."); tok && cur; tok = strtok(NULL, "."))
    cur = cJSON_IsArray(cur) ? cJSON_GetArrayItem(cur, atoi(tok))
                             : cJSON_GetObjectItemCaseSensitive(cur, tok);
  ck_assert_msg(cur && cJSON_IsNumber(cur), "JSON has no number at %s", path);
  return cur->valuedouble;
}

/* The gap study: the paper's rows equal the determinant (REFERENCE.md's
 * recomputed values), the measured values are Sect. 6's, every row's FE
 * agrees with the exact solution, and a pre-tension up to 0.3 of the critical one
 * moves f1 down and f2 up (both cables taut double the tip spring; the
 * compression softens mode 1). */
START_TEST(gap_study) {
  fm_link links[FM_GAP_CASES];
  double meas[FM_GAP_CASES][2];
  fm_error e = {0};
  ck_assert_msg(fm_gap_inputs(FM_MESHES, FM_TESTDATA "/paper_reference.csv", links, meas, &e) ==
                    FM_OK,
                "%s", e.msg);
  fm_gap_result *g = NULL;
  ck_assert_msg(fm_gap_study(links, (const double(*)[2])meas, &g, &e) == FM_OK, "%s", e.msg);
  ck_assert_int_eq(g->nflag, 0);
  /* steel_nocable, steel_cable, copper_nocable, copper_cable: REFERENCE.md */
  const double f1[4] = {1.044648, 2.724224, 0.761520, 2.003453};
  const double m1[4] = {1.28, 2.42, 0.87, 1.71};
  for (int c = 0; c < FM_GAP_CASES; c++) {
    const fm_gap_case *k = &g->c[c];
    ck_assert_msg(fabs(k->rows[0].fe[0] / f1[c] - 1) < 1e-6, "%s: paper row f1 %.7f, want %.6f",
                  k->name, k->rows[0].fe[0], f1[c]);
    ck_assert_double_eq_tol(k->measured[0], m1[c], 1e-12);
    for (int r = 0; r < k->nrows; r++) {
      ck_assert_msg(k->rows[r].exact_ok, "%s row %s: FE and exact differ", k->name,
                    k->rows[r].label);
      if (k->rows[r].effect == FM_GAP_T0 && k->rows[r].value <= 0.31 * k->t0_crit)
        ck_assert_msg(k->rows[r].change[0] < 0 && k->rows[r].change[1] > 0,
                      "%s %s: pre-tension moved f1 %+.2f %%, f2 %+.2f %%", k->name,
                      k->rows[r].label, k->rows[r].change[0], k->rows[r].change[1]);
    }
  }
  /* copper with cables: the fitted T0, kt reproduce both measurements */
  const fm_gap_case *cu = &g->c[3];
  const fm_gap_row *fit = &cu->rows[cu->nrows - 1];
  ck_assert_int_eq(fit->effect, FM_GAP_FIT);
  ck_assert_msg(fabs(fit->fe[0] / 1.71 - 1) < 1e-5 && fabs(fit->fe[1] / 6.06 - 1) < 1e-5,
                "copper fit gives %.6f / %.6f Hz", fit->fe[0], fit->fe[1]);
  char *js = fm_render_gap(g, FM_FMT_JSON), *txt = fm_render_gap(g, FM_FMT_TEXT);
  ck_assert_ptr_nonnull(js);
  ck_assert_ptr_nonnull(strstr(txt, "measured (Sect. 6)"));
  cJSON *root = cJSON_Parse(js);
  ck_assert_ptr_nonnull(root);
  cJSON_Delete(root);
  free(js);
  free(txt);
  fm_gap_result_free(g);
}
END_TEST

/* simulate's JSON summary carries exactly the numbers of the result, and the
 * history CSV one row per kept step. */
START_TEST(simulate_renderings) {
  fm_model m = fm_test_table1(1, 20);
  fm_sim_opts o = fm_sim_opts_default();
  o.t_end = 4.0;
  fm_sim_result *r = NULL;
  fm_error e = {0};
  ck_assert_msg(fm_simulate(&m, &o, &r, &e) == FM_OK, "%s", e.msg);
  char *js = fm_render_sim(r, NULL, &m, &o, FM_FMT_JSON);
  cJSON *root = cJSON_Parse(js);
  ck_assert_ptr_nonnull(root);
  ck_assert_double_eq_tol(jnum(root, "summary.identified_hz"), r->f_ident, 1e-12 * r->f_ident);
  ck_assert_double_eq_tol(jnum(root, "summary.overshoot_m"), r->peak_free, 1e-15);
  ck_assert_double_eq_tol(jnum(root, "summary.peak_tension_N.0"), r->tmax[0], 1e-12);
  ck_assert_double_eq_tol(jnum(root, "run.steps"), (double)r->nsteps, 0.5);
  ck_assert_double_eq_tol(jnum(root, "run.modal_hz.0"), r->modal_hz[0], 1e-12);
  /* every number of the summary, by key */
  const struct {
    const char *key;
    double v;
  } sum[] = {{"summary.t_move_end_s", r->t_move_end},
             {"summary.peak_drtp_move_m", r->peak_move},
             {"summary.overshoot_deg", r->overshoot_deg},
             {"summary.settle_tol_m", r->settle_tol},
             {"summary.peak_tension_N.1", r->tmax[1]},
             {"summary.least_tension_N.0", r->tmin[0]},
             {"summary.least_tension_N.1", r->tmin[1]},
             {"summary.steps_both_taut", (double)r->both_taut},
             {"summary.steps_both_slack", (double)r->both_slack},
             {"summary.alternations", (double)r->alternations},
             {"summary.energy_drift", r->energy_drift},
             {"summary.identified_zeta", r->zeta_ident},
             {"summary.modal_f1_hz", r->modal_hz[0]},
             {"summary.identified_rel_diff", r->f_rel}};
  for (size_t i = 0; i < sizeof sum / sizeof sum[0]; i++)
    ck_assert_msg(fabs(jnum(root, sum[i].key) - sum[i].v) <= 1e-12 * fabs(sum[i].v),
                  "JSON %s = %.17g, the result %.17g", sum[i].key, jnum(root, sum[i].key),
                  sum[i].v);
  cJSON_Delete(root);
  char *csv = fm_render_history(r), *txt = fm_render_sim(r, NULL, &m, &o, FM_FMT_TEXT);
  long lines = 0;
  for (const char *c = csv; *c; c++)
    lines += *c == '\n';
  ck_assert_int_eq(lines, r->nout + 2);
  ck_assert_ptr_nonnull(strstr(txt, "mode 1 (component nearest the linearised f1)"));
  /* the text's peak and overshoot, parsed back (6 digits) */
  double pk = NAN, ov = NAN;
  const char *at = strstr(txt, "peak |d_rtp| during the move");
  ck_assert_ptr_nonnull(at);
  ck_assert_int_eq(sscanf(at, "peak |d_rtp| during the move %lf mm", &pk), 1);
  at = strstr(txt, "overshoot (peak |d_rtp|)");
  ck_assert_ptr_nonnull(at);
  ck_assert_int_eq(sscanf(at, "overshoot (peak |d_rtp|) %lf mm", &ov), 1);
  ck_assert_msg(fabs(pk / (1e3 * r->peak_move) - 1) < 1e-5 && fabs(ov / (1e3 * r->peak_free) - 1) < 1e-5,
                "text: peak %.6g mm, overshoot %.6g mm; the result %.9g, %.9g mm", pk, ov,
                1e3 * r->peak_move, 1e3 * r->peak_free);
  free(js);
  free(csv);
  free(txt);
  fm_sim_result_free(r);
}
END_TEST

/* The extended model on 3 x 1000 elements takes the sparse path (ARPACK on
 * CHOLMOD) and still agrees with the exact solution to 1e-8; its JSON carries
 * the numbers of the result. */
START_TEST(link_sparse_and_rendering) {
  fm_model m = fm_test_table1(1, 1000);
  fm_link l = fm_link_from_model(&m);
  l.nseg = 3;
  for (int s = 0; s < 3; s++) {
    l.seg[s] = l.seg[0];
    l.seg[s].length = 0.2;
    l.seg[s].elements = 1000;
  }
  l.seg[1].ei = 0.3;
  l.seg[1].rho = 0.2;
  l.npts = 1;
  l.pts[0] = (fm_point){0.3, 0.005, 0.0, 50.0};
  l.kt = 80.0;
  l.jm = 1e-4;
  fm_link_result *r = NULL;
  fm_error e = {0};
  ck_assert_msg(fm_run_link(&l, 5, &r, &e) == FM_OK, "%s", e.msg);
  /* 3000 elements start on a coarse mesh and refine on the statics operator */
  ck_assert_str_eq(r->method, "dense-dsygvx+subspace");
  ck_assert_msg(r->max_rel_diff < 1e-12 && r->checks_ok, "fine mesh: %.2e from exact, checks %d",
                r->max_rel_diff, r->checks_ok);
  char *js = fm_render_link(r, &l, "x.ini", NULL, 1e-6, FM_FMT_JSON);
  cJSON *root = cJSON_Parse(js);
  ck_assert_ptr_nonnull(root);
  for (int j = 0; j < 5; j++) {
    char p[32];
    snprintf(p, sizeof p, "modes.%d.exact_hz", j);
    ck_assert_double_eq_tol(jnum(root, p), r->ex_hz[j], 1e-12 * r->ex_hz[j]);
  }
  ck_assert_double_eq_tol(jnum(root, "sturm.wittrick_williams_count"), 5, 0.5);
  cJSON_Delete(root);
  char *txt = fm_render_link(r, &l, "x.ini", NULL, 1e-6, FM_FMT_TEXT);
  ck_assert_ptr_nonnull(strstr(txt, "none missed"));
  free(js);
  free(txt);
  fm_link_result_free(r);
}
END_TEST

/* Names in directory d besides . and .., joined by spaces into buf. */
static int listing(const char *d, char *buf, size_t len) {
  DIR *dp = opendir(d);
  int n = 0;
  buf[0] = '\0';
  for (struct dirent *e; dp && (e = readdir(dp));)
    if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) {
      n++;
      strncat(buf, e->d_name, len - strlen(buf) - 2);
      strcat(buf, " ");
    }
  if (dp)
    closedir(dp);
  return n;
}

static void put(const char *path, const char *text) {
  FILE *f = fopen(path, "w");
  ck_assert_ptr_nonnull(f);
  fputs(text, f);
  fclose(f);
}

static void get(const char *path, char *buf, size_t len) {
  FILE *f = fopen(path, "r");
  ck_assert_msg(f != NULL, "%s cannot be read back", path);
  size_t k = fread(buf, 1, len - 1, f);
  buf[k] = '\0';
  fclose(f);
}

/* An output set lands together or not at all (io/outset.c, fm_outset_commit):
 * when the last rename fails (its target became a non-empty directory after
 * the check), the target already replaced gets its old content back and the
 * new one is removed, with no temporary left; a set freed without commit
 * leaves nothing either. */
START_TEST(outset_all_or_nothing) {
  char dir[] = "/tmp/fm-outset-XXXXXX", a[64], b[64], c[64], cx[80], buf[256];
  ck_assert_ptr_nonnull(mkdtemp(dir));
  snprintf(a, sizeof a, "%s/a.txt", dir);
  snprintf(b, sizeof b, "%s/b.txt", dir);
  snprintf(c, sizeof c, "%s/c.txt", dir);
  snprintf(cx, sizeof cx, "%s/x", c);
  put(a, "old a\n");
  fm_error e = {0};
  fm_outset *s = fm_outset_new();
  int ia = fm_outset_output(s, a, "a"), ib = fm_outset_output(s, b, "b"),
      ic = fm_outset_output(s, c, "c");
  ck_assert_msg(fm_outset_check(s, &e) == FM_OK, "%s", e.msg);
  ck_assert_int_eq(fm_outset_text(s, ia, "new a\n", &e), FM_OK);
  ck_assert_int_eq(fm_outset_text(s, ib, "new b\n", &e), FM_OK);
  ck_assert_int_eq(fm_outset_text(s, ic, "new c\n", &e), FM_OK);
  ck_assert_int_eq(listing(dir, buf, sizeof buf), 4); /* a.txt and three temporaries */
  ck_assert_int_eq(mkdir(c, 0755), 0);
  put(cx, "x");
  ck_assert_int_eq(fm_outset_commit(s, &e), FM_ESYS);
  ck_assert_msg(strstr(e.msg, "c.txt: cannot write output") &&
                    strstr(e.msg, "no output was changed"),
                "commit error: %s", e.msg);
  fm_outset_free(s);
  get(a, buf, sizeof buf);
  ck_assert_msg(!strcmp(buf, "old a\n"), "a.txt after the failed commit: '%s', want 'old a'", buf);
  ck_assert_msg(access(b, F_OK) != 0, "b.txt landed although c.txt failed");
  ck_assert_msg(listing(dir, buf, sizeof buf) == 2, "left in the directory: %s (want a.txt c.txt)",
                buf);
  /* staged, never committed: freeing the set removes the temporaries */
  s = fm_outset_new();
  ib = fm_outset_output(s, b, "b");
  ck_assert_int_eq(fm_outset_check(s, &e), FM_OK);
  ck_assert_int_eq(fm_outset_text(s, ib, "new b\n", &e), FM_OK);
  fm_outset_free(s);
  ck_assert_msg(listing(dir, buf, sizeof buf) == 2, "left after free: %s (want a.txt c.txt)", buf);
  /* and a successful commit replaces a, creates b */
  s = fm_outset_new();
  ia = fm_outset_output(s, a, "a");
  ib = fm_outset_output(s, b, "b");
  ck_assert_int_eq(fm_outset_check(s, &e), FM_OK);
  ck_assert_int_eq(fm_outset_text(s, ia, "new a\n", &e), FM_OK);
  ck_assert_int_eq(fm_outset_text(s, ib, "new b\n", &e), FM_OK);
  ck_assert_msg(fm_outset_commit(s, &e) == FM_OK, "%s", e.msg);
  fm_outset_free(s);
  get(a, buf, sizeof buf);
  ck_assert_str_eq(buf, "new a\n");
  get(b, buf, sizeof buf);
  ck_assert_str_eq(buf, "new b\n");
  ck_assert_msg(listing(dir, buf, sizeof buf) == 3, "left after commit: %s", buf);
  unlink(cx);
  rmdir(c);
  unlink(a);
  unlink(b);
  rmdir(dir);
}
END_TEST

/* The modal command's JSON, parsed back: every mode's FE and analytic
 * frequency is REFERENCE.md's recomputed value for Table 1 with cables (6-7
 * digits), and analytic_bL is the root that gives it (f = (bL)^2
 * sqrt(EI/rho)/(2 pi L^2)). */
START_TEST(modal_rendering) {
  const double ref[5] = {2.724224, 6.935316, 14.37799, 32.53828, 60.28499};
  fm_deck d;
  fm_error e = {0};
  ck_assert_msg(fm_deck_read(FM_MESHES "/steel_cable.ini", &d, &e) == FM_OK, "%s", e.msg);
  fm_solve_opts o = fm_solve_opts_default(5);
  fm_modal_result *r = NULL;
  ck_assert_int_eq(fm_run_modal(&d.model, &o, &r, &e), FM_OK);
  char *js = fm_render_modal(r, &d, FM_FMT_JSON);
  cJSON *root = cJSON_Parse(js);
  ck_assert_ptr_nonnull(root);
  for (int j = 0; j < 5; j++) {
    char p[3][32];
    snprintf(p[0], sizeof p[0], "modes.%d.fe_hz", j);
    snprintf(p[1], sizeof p[1], "modes.%d.analytic_hz", j);
    snprintf(p[2], sizeof p[2], "modes.%d.analytic_bL", j);
    double fe = jnum(root, p[0]), an = jnum(root, p[1]), bl = jnum(root, p[2]);
    double fb = bl * bl * sqrt(0.1775 / 0.164) / (2 * FM_PI * 0.36);
    ck_assert_msg(fabs(fe / ref[j] - 1) < 6e-7 && fabs(an / ref[j] - 1) < 6e-7 &&
                      fabs(fb / an - 1) < 1e-12,
                  "mode %d: JSON fe_hz %.9f, analytic_hz %.9f, from analytic_bL %.9f vs "
                  "REFERENCE.md %.7g", j + 1, fe, an, fb, ref[j]);
  }
  cJSON_Delete(root);
  free(js);
  fm_modal_result_free(r);
}
END_TEST

static Suite *suite(void) {
  Suite *s = suite_create("outputs");
  TCase *tc = tcase_create("core");
  tcase_set_timeout(tc, 300);
  tcase_add_test(tc, gap_study);
  tcase_add_test(tc, simulate_renderings);
  tcase_add_test(tc, link_sparse_and_rendering);
  tcase_add_test(tc, outset_all_or_nothing);
  tcase_add_test(tc, modal_rendering);
  suite_add_tcase(s, tc);
  return s;
}

FM_RUN_SUITE(suite)

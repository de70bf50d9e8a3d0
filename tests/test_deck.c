/* test_deck.c -- the deck reader at the library level: values as read, the
 * material form, and FILE:LINE in every kind of message (the full bad-input
 * suite runs through the command line: tests/cli/bad_input.sh). */
#include "fm_io.h"
#include "fm_test.h"

#include <stdio.h>
#include <string.h>
#include <unistd.h>

static char path[64];

static fm_status read_text(const char *text, fm_deck *d, fm_error *e) {
  strcpy(path, "/tmp/fm_deck_XXXXXX");
  int fd = mkstemp(path);
  ck_assert_int_ge(fd, 0);
  ck_assert_int_eq(write(fd, text, strlen(text)), (ssize_t)strlen(text));
  close(fd);
  fm_status st = fm_deck_read(path, d, e);
  unlink(path);
  return st;
}

START_TEST(default_deck_values) {
  fm_deck d;
  fm_error e = {0};
  ck_assert_msg(fm_deck_read(FM_MESHES "/steel_cable.ini", &d, &e) == FM_OK, "%s", e.msg);
  const fm_model *m = &d.model;
  ck_assert(m->length == 0.6 && m->ei == 0.1775 && m->rho == 0.164);
  ck_assert(m->mp == 0.01 && m->jp == 3.537e-3);
  ck_assert(m->has_cable && m->k == 3700 && m->d == 0.1);
  ck_assert(m->elements == 100 && m->modes == 5);
  double kc = fm_model_kc(m), mp, gp, kk;
  fm_model_nondim(m, &mp, &gp, &kk);
  /* Table 1 / Eq. 39: kc = 100 N/m, Mp = 0.1016, Gamma_p = 0.0999, K = 4503 */
  ck_assert_msg(fabs(kc - 100.0) < 1e-9, "kc %.17g, want 100", kc);
  ck_assert_msg(fabs(mp - 0.1016) < 5e-5, "Mp %.6f, want 0.1016 (Table 1)", mp);
  ck_assert_msg(fabs(gp - 0.0999) < 5e-4, "Gamma_p %.6f, want 0.0999 (Table 1)", gp);
  ck_assert_msg(fabs(kk - 4503) < 0.5, "K %.3f, want 4503 (Table 1)", kk);
}
END_TEST

START_TEST(material_form) {
  fm_deck d;
  fm_error e = {0};
  const char *deck = "[link]\nlength = 0.6\nE = 207e9 ; Pa\ndensity = 7850\n"
                     "width = 0.02\nthickness = 1e-3\n[mesh]\nelements = 10\n";
  ck_assert_msg(read_text(deck, &d, &e) == FM_OK, "%s", e.msg);
  double ei = 207e9 * 0.02 * 1e-9 / 12.0, rho = 7850 * 0.02 * 1e-3;
  ck_assert_msg(fabs(d.model.ei - ei) < 1e-15 * ei, "EI %.17g, want E w t^3/12 = %.17g",
                d.model.ei, ei);
  ck_assert_msg(fabs(d.model.rho - rho) < 1e-15 * rho, "rho %.17g, want density w t = %.17g",
                d.model.rho, rho);
  ck_assert(d.from_material && !d.model.has_cable && d.model.mp == 0.0);
}
END_TEST

/* Each bad deck: status 2 and "PATH:LINE: <expected words>". */
static const struct {
  const char *text;
  int line;
  const char *words;
} BAD[] = {
    {"", 1, "empty deck"},
    {"[link]\nlength = 0.6\nEI = 0.1775\nrho = 0.164\n[cabel]\n", 5, "did you mean [cable]"},
    {"[link]\nlenght = 0.6\n", 2, "did you mean 'length'"},
    {"[link]\nlength = 0.6\nEI = abc\n", 3, "expects a number"},
    {"[link]\nlength = nan\n", 2, "finite"},
    {"[link]\nlength = -1\n", 2, "must be > 0"},
    {"[link]\nlength = 0.6\nEI = 1\nrho = 1\nE = 1\n", 5, "not both"},
    {"[link]\nlength = 0.6\n", 1, "needs EI and rho"},
    {"[link]\nlength = 0.6\nEI = 1\nrho = 1\nEI = 2\n", 5, "duplicate key"},
    {"[link]\nlength = 0.6\nEI = 1\nrho = 1\n[mesh]\nelements = 0\n", 6, ">= 1"},
    {"[link]\nlength = 0.6\nEI = 1\nrho = 1\n[mesh]\nelements = 1e12\n", 6, "GB"},
    {"[link]\nlength = 0.6\nEI = 1\nrho = 1\n[cable]\nk = 5\n", 5, "needs 'D'"},
    {"[mesh]\nelements = 3\n", 2, "missing required section [link]"},
    {"[link]\nlength = 0.6\nEI = 1\nrho = 1\n[link]\n", 5, "duplicate section"},
    {"[link]\nlength 0.6\n", 2, "expected 'key = value'"},
};

START_TEST(bad_deck_line_numbers) {
  fm_deck d;
  fm_error e = {0};
  fm_status st = read_text(BAD[_i].text, &d, &e);
  char want[128];
  snprintf(want, sizeof want, "%s:%d: ", path, BAD[_i].line);
  ck_assert_msg(st == FM_EINPUT, "case %d: status %d, want 2 (%s)", _i, st, e.msg);
  ck_assert_msg(strncmp(e.msg, want, strlen(want)) == 0, "case %d: message '%s' lacks '%s'", _i,
                e.msg, want);
  ck_assert_msg(strstr(e.msg, BAD[_i].words) != NULL, "case %d: message '%s' lacks '%s'", _i,
                e.msg, BAD[_i].words);
}
END_TEST

START_TEST(missing_file_and_directory) {
  fm_deck d;
  fm_error e = {0};
  ck_assert_int_eq(fm_deck_read("/nonexistent/deck.ini", &d, &e), FM_EINPUT);
  ck_assert_msg(strstr(e.msg, "/nonexistent/deck.ini: ") == e.msg, "%s", e.msg);
  fm_error e2 = {0};
  ck_assert_int_eq(fm_deck_read("/tmp", &d, &e2), FM_EINPUT);
  ck_assert_msg(strstr(e2.msg, "directory") != NULL, "%s", e2.msg);
}
END_TEST

/* The three renderings carry the model as read and one row per mode. */
START_TEST(render_formats) {
  fm_deck d;
  fm_error e = {0};
  const char *deck = "[link]\nlength = 0.6\nE = 207e9\ndensity = 7850\nwidth = 0.02\n"
                     "thickness = 1e-3\n[mesh]\nelements = 30\n[analysis]\nmodes = 3\ntolerance = 1e-4\n";
  ck_assert_msg(read_text(deck, &d, &e) == FM_OK, "%s", e.msg);
  fm_solve_opts o = fm_solve_opts_default(3);
  fm_modal_result *r = NULL;
  ck_assert_int_eq(fm_run_modal(&d.model, &o, &r, &e), FM_OK);
  char *json = fm_render_modal(r, &d, FM_FMT_JSON), *csv = fm_render_modal(r, &d, FM_FMT_CSV);
  char *text = fm_render_modal(r, &d, FM_FMT_TEXT), *bare = fm_render_modal(r, NULL, FM_FMT_JSON);
  ck_assert(json && csv && text && bare);
  const char *in_json[] = {"\"material\"", "\"E\":", "\"cable\":\tnull", "\"modes\":",
                           "\"sturm\":", "\"err_disc\":", "\"fe_hz_half\":", "\"status\":\t\"ok\""};
  for (size_t i = 0; i < sizeof in_json / sizeof *in_json; i++)
    ck_assert_msg(strstr(json, in_json[i]) != NULL, "JSON lacks %s", in_json[i]);
  ck_assert_msg(strstr(bare, "\"deck\"") == NULL, "JSON without a deck names one");
  int rows = 0;
  for (const char *c = csv; *c; c++)
    rows += *c == '\n';
  ck_assert_msg(rows == 4, "CSV has %d lines, want header + 3", rows);
  ck_assert_msg(strstr(text, "(from E, density, width, thickness)") && strstr(text, "cables   none"),
                "text lacks the material note or the cable line");
  free(json);
  free(csv);
  free(text);
  free(bare);
  fm_modal_result_free(r);
}
END_TEST

static Suite *suite(void) {
  Suite *s = suite_create("deck");
  TCase *t = tcase_create("core");
  tcase_add_test(t, default_deck_values);
  tcase_add_test(t, material_form);
  tcase_add_loop_test(t, bad_deck_line_numbers, 0, (int)(sizeof BAD / sizeof BAD[0]));
  tcase_add_test(t, missing_file_and_directory);
  tcase_add_test(t, render_formats);
  suite_add_tcase(s, t);
  return s;
}
FM_RUN_SUITE(suite)

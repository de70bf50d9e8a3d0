/* test_deck.c -- the deck reader at the library level: values as read, the
 * material form, and FILE:LINE in every kind of message (the full bad-input
 * suite runs through the command line: tests/cli/bad_input.sh). */
#include "fm_io.h"
#include "fm_test.h"

#include <stdio.h>
#include <stdlib.h>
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
    /* the extended link ([segment], [point], [hub], axial) */
    {"[link]\naxial = flexible\nEI = 1\nrho = 1\nlength = 1\n", 2,
     "axial = flexible needs [link] 'EA'"},
    {"[link]\naxial = rigid\nEA = 5\nEI = 1\nrho = 1\nlength = 1\n", 3, "axial = rigid (line 2)"},
    {"[link]\naxial = stiff\n", 2, "'axial' must be rigid or flexible, got 'stiff'"},
    {"[link]\nEA = 5\n[segment]\nlength = 1\nEI = 1\nrho = 1\n[segment]\nlength = 1\nEI = 1\n"
     "rho = 1\n",
     2, "with 2 [segment]s give 'EA' in each"},
    {"[link]\naxial = flexible\n[segment]\nlength = 1\nEI = 1\nrho = 1\n", 3,
     "[segment] at line 3 needs 'EA' (N) or the material form"},
    {"[segment]\nlength = 1\nEI = 1\nrho = 1\n[link]\nrho = 2\n", 6,
     "describe the link either in [link] or in [segment]s"},
    {"[segment]\nlength = 1\nEI = 1\nrho = 1\n[segment]\nEI = 1\nrho = 1\n", 5,
     "[segment] at line 5 needs 'length' (m)"},
    {"[segment]\nlength = 1\nrho = 1\n", 1, "[segment] at line 1 has 'rho' but not 'EI'"},
    {"[segment]\nlength = 1\nEI = 1\nrho = 1\nlength = 2\n", 5,
     "duplicate key 'length' in [segment]"},
    {"[segment]\nlength = 1\nEI = 1\nrho = 1\n[point]\nmass = 1\n", 5,
     "[point] at line 5 needs 'x' (m, from the root)"},
    {"[segment]\nlength = 1\nEI = 1\nrho = 1\n[point]\nx = 1.5\nmass = 1\n", 6,
     "'x' = 1.5 m lies beyond the tip: the link is 1 m long"},
    {"[segment]\nlength = 1\nEI = 1\nrho = 1\n[point]\nx = 0.5\nk = 0\n", 5,
     "needs 'mass' (kg), 'inertia' (kg m^2) or 'k' (N/m) > 0"},
    {"[link]\nlength = 1\nEI = 1\nrho = 1\n[hub]\ntype = free\nkt = 3\n", 7,
     "'kt' does not apply to type = free"},
    {"[link]\nlength = 1\nEI = 1\nrho = 1\n[hub]\ntype = clamped\njm = 3\n", 7,
     "'jm' does not apply to type = clamped"},
    {"[link]\nlength = 1\nEI = 1\nrho = 1\n[hub]\ntype = compliant\n", 5,
     "[hub] type = compliant needs 'kt'"},
    {"[link]\nlength = 1\nEI = 1\nrho = 1\n[hub]\njm = 1\n", 6, "'jm' needs a hub that turns"},
    {"[link]\nlength = 1\nEI = 1\nrho = 1\n[hub]\nkt = 0\n", 6, "'kt' must be > 0"},
    {"[link]\nlength = 1\nEI = 1\nrho = 1\n[hub]\ntype = clamped\nfriction = 1\n", 7,
     "'friction' does not apply to type = clamped"},
    {"[link]\nlength = 1\nEI = 1\nrho = 1\n[hub]\nfriction = 1\n", 6,
     "'friction' needs a hub that turns"},
    {"[link]\nlength = 1\nEI = 1\nrho = 1\n[hub]\ntype = free\nfriction = -1\n", 7,
     "'friction' must be >= 0"},
    {"[link]\nlength = 1\nEI = 1\nrho = 1\n[hub]\n[hub]\n", 6, "duplicate section [hub]"},
    {"[link]\nlength = 1\nEI = 1\nrho = 1\n[payload]\noffset_y = inf\n", 6, "finite"},
    {"[link]\nlength = 1\nEI = 1\nrho = 1\n[payload]\nx = 1\n", 6,
     "'x' belongs in [point], not [payload]"},
    {"[segment]\nlength = 1\nEI = 1\nrho = 1\n[segment]\nlength = 1\nE = 1e-90\ndensity = 1\n"
     "width = 1e-90\nthickness = 1e-90\n",
     5, "segment 2: length, EI and rho must be finite"},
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

static fm_status read_mem(const char *text, fm_deck *d, fm_error *e) {
  return fm_deck_read_mem("mem.ini", text, strlen(text), d, e);
}

/* Field by field (the padding of the two need not agree). */
static int links_equal(const fm_link *a, const fm_link *b) {
  if (a->nseg != b->nseg || a->npts != b->npts)
    return 0;
  for (int i = 0; i < a->nseg; i++) {
    const fm_segment *s = &a->seg[i], *t = &b->seg[i];
    if (s->length != t->length || s->ei != t->ei || s->rho != t->rho || s->ea != t->ea ||
        s->elements != t->elements)
      return 0;
  }
  for (int i = 0; i < a->npts; i++) {
    const fm_point *s = &a->pts[i], *t = &b->pts[i];
    if (s->x != t->x || s->mass != t->mass || s->inertia != t->inertia || s->k != t->k)
      return 0;
  }
  return a->kt == b->kt && a->jm == b->jm && a->mp == b->mp && a->jp == b->jp && a->ex == b->ex &&
         a->ey == b->ey && a->has_cable == b->has_cable && a->k == b->k && a->d == b->d &&
         a->t0 == b->t0;
}

/* The paper's decks are not extended, and their link is the model's. */
START_TEST(paper_deck_link) {
  static const char *const names[] = {"steel_cable", "steel_nocable", "copper_cable",
                                      "aluminium_nocable"};
  for (int i = 0; i < 4; i++) {
    fm_deck d;
    fm_error e = {0};
    char p[256];
    snprintf(p, sizeof p, "%s/%s.ini", FM_MESHES, names[i]);
    ck_assert_msg(fm_deck_read(p, &d, &e) == FM_OK, "%s", e.msg);
    fm_link want = fm_link_from_model(&d.model);
    ck_assert_msg(!d.extended, "%s: extended = %d, want 0", names[i], d.extended);
    ck_assert_msg(links_equal(&d.link, &want), "%s: link differs from fm_link_from_model",
                  names[i]);
  }
  fm_deck d;
  fm_error e = {0};
  ck_assert_msg(read_mem("[link]\nlength = 0.6\nEI = 0.1775\nrho = 0.164\naxial = rigid\n[mesh]\n"
                         "elements = 37\n[cable]\nk = 3700\nD = 0.1\npretension = 0\n",
                         &d, &e) == FM_OK,
                "%s", e.msg);
  fm_link want = fm_link_from_model(&d.model);
  ck_assert_msg(!d.extended && links_equal(&d.link, &want) && d.link.seg[0].elements == 37,
                "axial = rigid, pretension = 0: extended %d, elements %ld (want 0, 37)", d.extended,
                d.link.seg[0].elements);
  ck_assert_msg(read_mem("[link]\nlength = 0.6\nEI = 0.1775\nrho = 0.164\n[cable]\nk = 3700\n"
                         "D = 0.1\npretension = 0.5\n",
                         &d, &e) == FM_OK,
                "%s", e.msg);
  ck_assert_msg(d.extended && d.link.t0 == 0.5 && d.sim.t0 == 0.5,
                "pretension 0.5 N: extended %d, link.t0 %g (want 1, 0.5)", d.extended, d.link.t0);
}
END_TEST

/* Three segments, a point, a compliant hub, an offset payload: exact values. */
START_TEST(extended_deck_values) {
  const char *text = "[link]\n"                                                           /* 1 */
                     "axial = rigid\n"                                                    /* 2 */
                     "[segment]\nlength = 0.2\nEI = 0.1775\nrho = 0.164\nelements = 10\n" /* 3 */
                     "[segment]\nlength = 0.25\nEI = 0.3\nrho = 0.2\n"                    /* 8 */
                     "[segment]\nlength = 0.15\nEI = 0.1\nrho = 0.12\nelements = 7\n"     /* 12 */
                     "[point]\nx = 0.3\nmass = 0.005\nk = 50\n"                           /* 17 */
                     "[hub]\nkt = 50\njm = 1e-4\n"                                        /* 21 */
                     "[payload]\nmass = 0.01\ninertia = 3.537e-3\noffset_x = -0.002\n"    /* 24 */
                     "offset_y = 0.005\n"
                     "[cable]\nk = 3700\nD = 0.1\npretension = 0.3\n" /* 29 */
                     "[mesh]\nelements = 30\n[analysis]\nmodes = 4\n";
  fm_deck d;
  fm_error e = {0};
  ck_assert_msg(read_mem(text, &d, &e) == FM_OK, "%s", e.msg);
  const fm_link *l = &d.link;
  ck_assert_int_eq(l->nseg, 3);
  const fm_segment want[3] = {{0.2, 0.1775, 0.164, INFINITY, 10},
                              {0.25, 0.3, 0.2, INFINITY, 30},
                              {0.15, 0.1, 0.12, INFINITY, 7}};
  const int seg_lines[3] = {3, 8, 12};
  for (int i = 0; i < 3; i++) {
    const fm_segment *s = &l->seg[i];
    ck_assert_msg(s->length == want[i].length && s->ei == want[i].ei && s->rho == want[i].rho &&
                      s->ea == INFINITY && s->elements == want[i].elements,
                  "segment %d: %g m, %g N m^2, %g kg/m, EA %g, %ld elements (deck values)", i + 1,
                  s->length, s->ei, s->rho, s->ea, s->elements);
    ck_assert_msg(d.line_segment[i] == seg_lines[i], "segment %d at line %d, want %d", i + 1,
                  d.line_segment[i], seg_lines[i]);
  }
  ck_assert(l->npts == 1 && l->pts[0].x == 0.3 && l->pts[0].mass == 0.005 &&
            l->pts[0].inertia == 0.0 && l->pts[0].k == 50.0 && d.line_point[0] == 17);
  ck_assert(l->kt == 50.0 && l->jm == 1e-4 && d.line_hub == 21);
  ck_assert(l->mp == 0.01 && l->jp == 3.537e-3 && l->ex == -0.002 && l->ey == 0.005 &&
            d.line_offset == 27);
  ck_assert(l->has_cable && l->k == 3700 && l->d == 0.1 && l->t0 == 0.3 && d.sim.t0 == 0.3);
  ck_assert_msg(d.extended == 1, "extended = %d, want 1", d.extended);
  /* the model, for old paths: total length and elements, the first segment's beam */
  ck_assert_msg(d.model.length == fm_link_length(l) && fabs(d.model.length - 0.6) < 1e-15 &&
                    d.model.elements == 47 && d.model.ei == 0.1775 && d.model.rho == 0.164 &&
                    d.model.modes == 4 && d.model.mp == 0.01 && d.model.has_cable,
                "model: %.17g m, %ld elements (want 0.6, 47)", d.model.length, d.model.elements);
  ck_assert_msg(fm_link_check(l, &e) == FM_OK, "%s", e.msg);
}
END_TEST

/* axial = flexible: EA = E w t of a material-form segment, a given EA kept,
 * points sorted by x; a free hub. */
START_TEST(extended_axial) {
  const char *text = "[link]\naxial = flexible\n"
                     "[segment]\nlength = 0.3\nE = 207e9\ndensity = 7850\nwidth = 0.02\n"
                     "thickness = 1e-3\n"
                     "[segment]\nlength = 0.3\nEI = 0.3\nrho = 0.2\nEA = 4e6\nelements = 5\n"
                     "[point]\nx = 0.6\ninertia = 1e-6\n[point]\nx = 0.1\nmass = 0.002\n"
                     "[hub]\ntype = free\njm = 2e-4\nfriction = 3e-3\n";
  fm_deck d;
  fm_error e = {0};
  ck_assert_msg(read_mem(text, &d, &e) == FM_OK, "%s", e.msg);
  const fm_link *l = &d.link;
  double ea = 207e9 * 0.02 * 1e-3, ei = 207e9 * 0.02 * 1e-9 / 12.0;
  ck_assert_msg(fabs(l->seg[0].ea - ea) <= 1e-15 * ea && fabs(l->seg[0].ei - ei) <= 1e-15 * ei,
                "segment 1: EA %.17g, want E w t = %.17g; EI %.17g, want %.17g", l->seg[0].ea, ea,
                l->seg[0].ei, ei);
  ck_assert_msg(l->seg[1].ea == 4e6 && l->seg[1].elements == 5 && l->seg[0].elements == 100,
                "segment 2: EA %g (want 4e6), elements %ld, %ld (want 100, 5)", l->seg[1].ea,
                l->seg[0].elements, l->seg[1].elements);
  ck_assert_msg(l->npts == 2 && l->pts[0].x == 0.1 && l->pts[1].x == 0.6 && d.line_point[0] == 18 &&
                    d.line_point[1] == 15,
                "points sorted by x: %g (line %d), %g (line %d)", l->pts[0].x, d.line_point[0],
                l->pts[1].x, d.line_point[1]);
  ck_assert(l->kt == 0.0 && l->jm == 2e-4 && d.extended && d.line_axial == 2);
  ck_assert_msg(l->friction == 3e-3, "[hub] friction %.17g, want 3e-3 N m s/rad", l->friction);
  /* the [link] forms: EA alone makes the link flexible; axial = flexible takes E w t */
  ck_assert_msg(read_mem("[link]\nlength = 0.6\nEI = 0.1775\nrho = 0.164\nEA = 4.3e6\n", &d, &e) ==
                    FM_OK,
                "%s", e.msg);
  ck_assert(d.link.seg[0].ea == 4.3e6 && d.extended && d.line_axial == 5);
  ck_assert_msg(read_mem("[link]\nlength = 0.6\nE = 207e9\ndensity = 7850\nwidth = 0.02\n"
                         "thickness = 1e-3\naxial = flexible\n",
                         &d, &e) == FM_OK,
                "%s", e.msg);
  ck_assert_msg(fabs(d.link.seg[0].ea - ea) <= 1e-15 * ea && d.extended,
                "[link] axial = flexible: EA %.17g, want E w t = %.17g", d.link.seg[0].ea, ea);
  /* a single segment takes the [link]'s EA */
  ck_assert_msg(read_mem("[link]\nEA = 2e6\n[segment]\nlength = 0.6\nEI = 1\nrho = 1\n", &d, &e) ==
                    FM_OK,
                "%s", e.msg);
  ck_assert(d.link.nseg == 1 && d.link.seg[0].ea == 2e6);
  /* a compliant hub from kt alone; a [hub] with nothing is clamped */
  ck_assert_msg(read_mem("[link]\nlength = 0.6\nEI = 1\nrho = 1\n[hub]\n", &d, &e) == FM_OK, "%s",
                e.msg);
  ck_assert(d.link.kt == INFINITY && d.line_hub == 5 && d.extended);
}
END_TEST


/* Issue 13, items 15, 17, 18, 19, 21: the shared number grammar, quoting and
 * digits, and the deck reader stopping at its first error. */
START_TEST(number_grammar) {
  static const struct {
    const char *s;
    fm_numstatus want;
    double x;
  } C[] = {{"0.6", FM_NUM_OK, 0.6},        {"-2.5", FM_NUM_OK, -2.5},
           {".5", FM_NUM_OK, 0.5},         {"3.", FM_NUM_OK, 3.0},
           {"+1e-3", FM_NUM_OK, 1e-3},     {"2E+6", FM_NUM_OK, 2e6},
           {"1e-400", FM_NUM_OK, 0.0},     {"0x10", FM_NUM_SYNTAX, 0},
           {"0x1p-2", FM_NUM_SYNTAX, 0},   {"1e", FM_NUM_SYNTAX, 0},
           {".", FM_NUM_SYNTAX, 0},        {"", FM_NUM_SYNTAX, 0},
           {" 1", FM_NUM_SYNTAX, 0},       {"1 ", FM_NUM_SYNTAX, 0},
           {"1,000", FM_NUM_SYNTAX, 0},    {"1.0 mm", FM_NUM_SYNTAX, 0},
           {"inf", FM_NUM_RANGE, 0},       {"-Infinity", FM_NUM_RANGE, 0},
           {"NaN", FM_NUM_RANGE, 0},       {"1e999", FM_NUM_RANGE, 0},
           {"nan(1)", FM_NUM_SYNTAX, 0},   {"e5", FM_NUM_SYNTAX, 0}};
  for (size_t i = 0; i < sizeof C / sizeof *C; i++) {
    double x = -99.0;
    fm_numstatus got = fm_parse_number(C[i].s, &x);
    ck_assert_msg(got == C[i].want && (got || x == C[i].x),
                  "'%s': status %d (want %d), value %.17g (want %.17g)", C[i].s, got, C[i].want, x,
                  C[i].x);
  }
}
END_TEST

START_TEST(quoting) {
  char q[FM_QUOTE_SIZE];
  ck_assert_str_eq(fm_quote(q, sizeof q, "plain text"), "plain text");
  ck_assert_str_eq(fm_quote(q, sizeof q, "\x1b[31mred\x07"), "\\x1b[31mred\\x07");
  ck_assert_str_eq(fm_quote(q, sizeof q, "\xb4\xdc" "F("), "\\xb4\\xdcF("); /* lone bytes */
  ck_assert_str_eq(fm_quote(q, sizeof q, "\xc2\x9b" "2J"), "\\xc2\\x9b2J"); /* C1 CSI */
  ck_assert_str_eq(fm_quote(q, sizeof q, "caf\xc3\xa9 \xe2\x84\x83"), "caf\xc3\xa9 \xe2\x84\x83");
  ck_assert_str_eq(fm_quote(q, sizeof q, "\xed\xa0\x80"), "\\xed\\xa0\\x80"); /* surrogate */
  char longer[300];
  memset(longer, 'y', sizeof longer - 1);
  longer[sizeof longer - 1] = '\0';
  fm_quote(q, sizeof q, longer);
  ck_assert_msg(strlen(q) == FM_QUOTE_MAX + 3 && !strcmp(q + FM_QUOTE_MAX, "..."),
                "a 299-byte quote cut to %d + '...': got %zu bytes", FM_QUOTE_MAX, strlen(q));
  memset(longer, 0x1b, sizeof longer - 1);
  fm_quote(q, sizeof q, longer);
  ck_assert_msg(strlen(q) < FM_QUOTE_SIZE && strstr(q, "..."), "ESCs cut: '%s'", q);
  char small[8];
  ck_assert_str_eq(fm_quote(small, sizeof small, "abcdefgh"), "abcd...");
  ck_assert(fm_printable("t, theta") && !fm_printable("a\x1b") && !fm_printable("\xff"));
}
END_TEST

START_TEST(shortest_digits) {
  char b[32];
  ck_assert_str_eq(fm_shortest(b, sizeof b, 0.6), "0.6");
  ck_assert_str_eq(fm_shortest(b, sizeof b, 3000.0), "3000");
  ck_assert_str_eq(fm_shortest(b, sizeof b, 0.6000000001), "0.6000000001");
  ck_assert_str_eq(fm_shortest(b, sizeof b, 0.1 + 0.2), "0.30000000000000004");
}
END_TEST

START_TEST(reader_first_error) {
  fm_deck d;
  static const struct {
    const char *text;
    size_t len;
    const char *want;
  } C[] = {
      /* a NUL byte: an error at its line, nothing after it read */
      {"[link]\nlength = 0.6\nEI = 1\0\n[oops\n", 32, ":3: binary data (NUL byte)"},
      /* the first error wins, later lines are not read */
      {"[link]\n[oops\nlength = abc\n", 26, ":2: section header without closing ']'"},
      /* trimmed section names are the sections */
      {"[ link ]\nlength = 0x1p-2\n", 25, ":2: 'length' expects a number in m, got '0x1p-2'"},
      {"[link ]\nlength = \x1b[2J\n", 22, ":2: 'length' expects a number in m, got '\\x1b[2J'"},
      {"[link]\nlength = 0.6\nEI = 0.1775\nrho = 0.164\n[point]\nx = 0.6000000001\nmass = 1\n", 78,
       ":6: 'x' = 0.6000000001 m lies beyond the tip: the link is 0.6 m long"},
  };
  for (size_t i = 0; i < sizeof C / sizeof *C; i++) {
    fm_error e = {0};
    fm_status st = fm_deck_read_mem("t.ini", C[i].text, C[i].len, &d, &e);
    ck_assert_msg(st == FM_EINPUT && strstr(e.msg, C[i].want), "case %zu: '%s' lacks '%s'", i,
                  e.msg, C[i].want);
  }
  /* over 1 MiB of comments: refused, at the line where the limit falls */
  size_t n = FM_DECK_MAX_BYTES + 100;
  char *big = malloc(n);
  ck_assert(big);
  for (size_t i = 0; i < n; i++)
    big[i] = i % 10 == 9 ? '\n' : '#';
  fm_error e = {0};
  ck_assert_int_eq(fm_deck_read_mem("big.ini", big, n, &d, &e), FM_EINPUT);
  ck_assert_msg(strstr(e.msg, "big.ini:104858: the deck is larger than 1048576 bytes"), "%s", e.msg);
  free(big);
  /* the buckling refusal of the library, located at the pretension key */
  fm_error b = {0};
  const char *deck = "[link]\nlength = 0.6\nEI = 0.1775\nrho = 0.164\n[cable]\nk = 3700\nD = 0.1\n"
                     "pretension = 300\n";
  ck_assert_int_eq(fm_deck_read_mem("p.ini", deck, strlen(deck), &d, &b), FM_OK);
  fm_fail(&b, FM_EINPUT, "pre-tension T0 = 300 N buckles the link");
  fm_deck_locate(&d, &b);
  ck_assert_str_eq(b.msg, "p.ini:8: pre-tension T0 = 300 N buckles the link");
}
END_TEST

/* [motion] angles are degrees (README deck reference): 45 degrees is pi/4
 * rad, and a table's theta column in degrees passes through its points in
 * rad (the clamped spline interpolates: 30 degrees at t = 1 s is pi/6). */
START_TEST(motion_units) {
  char dir[64] = "/tmp/fm_motion_XXXXXX", deck[96], csv[96];
  ck_assert_ptr_nonnull(mkdtemp(dir));
  snprintf(deck, sizeof deck, "%s/deck.ini", dir);
  snprintf(csv, sizeof csv, "%s/hub.csv", dir);
  const char *base = "[link]\nlength = 0.6\nEI = 0.1775\nrho = 0.164\n";
  FILE *f = fopen(deck, "w");
  fprintf(f, "%s[motion]\nprofile = quintic\nangle = 45\nduration = 2\n", base);
  fclose(f);
  fm_deck d;
  fm_error e = {0};
  ck_assert_msg(fm_deck_read(deck, &d, &e) == FM_OK, "%s", e.msg);
  double th, thd, thdd;
  fm_motion_eval(&d.sim.motion, 5.0, &th, &thd, &thdd);
  ck_assert_msg(fabs(d.sim.motion.angle - FM_PI / 4) < 1e-15 && fabs(th - FM_PI / 4) < 1e-15,
                "angle = 45 degrees: %.17g rad, final %.17g, want pi/4", d.sim.motion.angle, th);
  f = fopen(csv, "w");
  fputs("t,theta\n0,0\n1,30\n2,90\n", f);
  fclose(f);
  f = fopen(deck, "w");
  fprintf(f, "%s[motion]\nprofile = table\ntable = hub.csv\n", base);
  fclose(f);
  ck_assert_msg(fm_deck_read(deck, &d, &e) == FM_OK, "%s", e.msg);
  ck_assert_msg(fm_deck_motion(&d, &e) == FM_OK, "%s", e.msg);
  fm_motion_eval(&d.sim.motion, 1.0, &th, &thd, &thdd);
  ck_assert_msg(fabs(th - FM_PI / 6) < 1e-14 && fabs(fm_motion_final(&d.sim.motion) - FM_PI / 2) < 1e-15,
                "table in degrees: theta(1 s) %.17g rad (want pi/6), final %.17g (want pi/2)", th,
                fm_motion_final(&d.sim.motion));
  fm_motion_clear(&d.sim.motion);
  unlink(csv);
  unlink(deck);
  rmdir(dir);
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
  tcase_add_test(t, paper_deck_link);
  tcase_add_test(t, extended_deck_values);
  tcase_add_test(t, extended_axial);
  tcase_add_test(t, number_grammar);
  tcase_add_test(t, quoting);
  tcase_add_test(t, shortest_digits);
  tcase_add_test(t, reader_first_error);
  tcase_add_test(t, motion_units);
  suite_add_tcase(s, t);
  return s;
}
FM_RUN_SUITE(suite)

/* test_writers.c -- the renderings of fit, gap, link and simulate results
 * (text, JSON, CSV, figure) read back and held against independent values:
 * the truth a fit was measured from, REFERENCE.md's recomputed frequencies,
 * Sect. 6's measurements, the pinned-free beam's classical roots; and the
 * one-output writer (fm_write_atomic) and the output set (fm_outset) with
 * what they promise, used in order or not. */
#include "fm_exact.h"
#include "fm_fit.h"
#include "fm_gapio.h"
#include "fm_identio.h"
#include "fm_io.h"
#include "fm_linkio.h"
#include "fm_linkmodes.h"
#include "fm_plant.h"
#include "fm_plantio.h"
#include "fm_plot.h"
#include "fm_run.h"
#include "fm_simio.h"
#include "fm_study.h"
#include "fm_studyio.h"
#include "fm_test.h"

#include <cjson/cJSON.h>
#include <signal.h>
#include <stdint.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

/* "a.b.c" or "a.2.b" in a JSON document: objects by key, arrays by index. */
static const cJSON *jget(const cJSON *o, const char *path) {
  char buf[128];
  snprintf(buf, sizeof buf, "%s", path);
  const cJSON *cur = o;
  for (char *tok = strtok(buf, "."); tok && cur; tok = strtok(NULL, "."))
    cur = cJSON_IsArray(cur) ? cJSON_GetArrayItem(cur, atoi(tok))
                             : cJSON_GetObjectItemCaseSensitive(cur, tok);
  ck_assert_msg(cur != NULL, "JSON has nothing at %s", path);
  return cur;
}

/* The line of text that starts with prefix (NULL: none); copied into buf. */
static const char *line_of(const char *text, const char *prefix, char *buf, size_t len) {
  size_t n = strlen(prefix);
  for (const char *p = text; p && *p; p = strchr(p, '\n') ? strchr(p, '\n') + 1 : NULL)
    if (!strncmp(p, prefix, n)) {
      size_t k = strcspn(p, "\n");
      snprintf(buf, len, "%.*s", (int)(k < len ? k : len - 1), p);
      return buf;
    }
  return NULL;
}

static long count_lines(const char *s) {
  long n = 0;
  for (; *s; s++)
    n += *s == '\n';
  return n;
}

/* Table 1 steel with cables, t0 = 0.3 N, kt = 40 N m/rad, jm = 1e-4 kg m^2:
 * the truth the fits below are measured from. */
static fm_link truth(long elements) {
  fm_model m = fm_test_table1(1, elements);
  fm_link l = fm_link_from_model(&m);
  l.t0 = 0.3;
  l.kt = 40.0;
  l.jm = 1e-4;
  return l;
}

static fm_fit_problem measured(const fm_link *l, int nmodes) {
  fm_fit_problem p = fm_fit_problem_default();
  fm_error err = {0};
  ck_assert_msg(fm_link_frequencies(l, nmodes, p.meas_hz, &err) == FM_OK, "%s", err.msg);
  p.nmeas = nmodes;
  for (int i = 0; i < nmodes; i++)
    p.mode[i] = i + 1;
  return p;
}

/* The fit of t0 and kt to three frequencies of the truth, as CSV and text:
 * the CSV's estimates are the truth (1e-6), its modes the measured input
 * with the FE at the estimates equal to them (1e-6); the text's correlation
 * matrix has a unit diagonal and is symmetric, and the text says
 * "identifiable: yes". */
START_TEST(fit_csv_and_text) {
  fm_link t = truth(40), start = t;
  fm_fit_problem p = measured(&t, 3);
  p.npar = 2;
  p.par[0] = FM_FIT_T0;
  p.par[1] = FM_FIT_KT;
  p.restarts = 2;
  start.t0 = 0.05;
  start.kt = 500.0;
  fm_fit_result r;
  fm_error err = {0};
  ck_assert_msg(fm_fit_link(&start, &p, &r, &err) == FM_OK, "%s", err.msg);
  char *csv = fm_render_fit(&r, "truth.ini", FM_FMT_CSV);
  ck_assert_ptr_nonnull(csv);
  ck_assert_msg(!strncmp(csv,
                         "kind,name,unit,estimate,se,se_prior,lo,hi,at_bound,mode,"
                         "measured_hz,fe_hz,exact_hz,residual_sigma\n",
                         95),
                "CSV header: %.120s", csv);
  ck_assert_int_eq(count_lines(csv), 1 + 2 + 3);
  const double want[2] = {0.3, 40.0};
  const char *unit[2] = {"N", "N m/rad"};
  int params = 0, modes = 0;
  for (char *save = NULL, *ln = strtok_r(csv, "\n", &save); ln; ln = strtok_r(NULL, "\n", &save)) {
    char name[16], un[16];
    double est, se, sep, lo, hi, meas, fe, ex, res;
    int mode;
    if (sscanf(ln, "param,%15[^,],%15[^,],%lf,%lf,%lf,%lf,%lf,", name, un, &est, &se, &sep, &lo,
               &hi) == 7) {
      int j = strcmp(name, "t0") ? 1 : 0;
      ck_assert_str_eq(name, j ? "kt" : "t0");
      ck_assert_str_eq(un, unit[j]);
      ck_assert_msg(fabs(est / want[j] - 1) < 1e-6, "CSV %s = %.10g, truth %g (tol 1e-6)", name,
                    est, want[j]);
      ck_assert_msg(lo < want[j] && want[j] < hi && se > 0 && sep > 0,
                    "CSV %s: bounds [%g, %g], se %g, se_prior %g", name, lo, hi, se, sep);
      /* inside its bounds: the at_bound field is empty */
      ck_assert_msg(strstr(ln, ",,,,,,") != NULL, "CSV %s row: '%s'", name, ln);
      params++;
    } else if (sscanf(ln, "mode,,,,,,,,,%d,%lf,%lf,%lf,%lf", &mode, &meas, &fe, &ex, &res) == 5) {
      ck_assert_int_eq(mode, modes + 1);
      ck_assert_msg(fabs(meas / p.meas_hz[mode - 1] - 1) < 1e-9,
                    "CSV mode %d measured %.10g, the input %.10g", mode, meas, p.meas_hz[mode - 1]);
      ck_assert_msg(fabs(fe / meas - 1) < 1e-6 && fabs(ex / meas - 1) < 1e-3,
                    "CSV mode %d: FE %.10g, exact %.10g vs the truth's %.10g", mode, fe, ex, meas);
      modes++;
    }
  }
  ck_assert_int_eq(params, 2);
  ck_assert_int_eq(modes, 3);
  free(csv);

  char *txt = fm_render_fit(&r, "truth.ini", FM_FMT_TEXT), b[256];
  ck_assert_ptr_nonnull(txt);
  ck_assert_ptr_nonnull(line_of(txt, "flexmodal ", b, sizeof b));
  ck_assert_msg(strstr(b, " fit of truth.ini"), "header: '%s'", b);
  ck_assert_ptr_nonnull(strstr(txt, "\ncorrelation\n"));
  double c00, c01, c10, c11;
  ck_assert_ptr_nonnull(line_of(txt, "t0 ", b, sizeof b));
  char *row = strstr(strstr(txt, "\ncorrelation\n") + 1, "\nt0 ");
  ck_assert_ptr_nonnull(row);
  ck_assert_int_eq(sscanf(row, "\nt0 %lf %lf\nkt %lf %lf", &c00, &c01, &c10, &c11), 4);
  ck_assert_msg(c00 == 1.0 && c11 == 1.0 && c01 == c10 && fabs(c01) <= 1.0,
                "correlation [[%g %g] [%g %g]]: unit diagonal, symmetric", c00, c01, c10, c11);
  ck_assert_msg(fabs(c01 - r.corr[1]) < 5e-5, "text correlation %g, the result's %g", c01,
                r.corr[1]);
  ck_assert_ptr_nonnull(strstr(txt, "identifiable: yes\n"));
  free(txt);
}
END_TEST

/* One measurement, two unknowns: not identifiable, and every rendering says
 * so -- the JSON's identifiable false with the reason, standard errors null
 * (never a number), the text "NOT IDENTIFIABLE" and no correlation matrix. */
START_TEST(fit_not_identifiable_rendered) {
  fm_link t = truth(24);
  fm_fit_problem p = measured(&t, 1);
  p.npar = 2;
  p.par[0] = FM_FIT_T0;
  p.par[1] = FM_FIT_KT;
  p.restarts = 1;
  fm_fit_result r;
  fm_error err = {0};
  ck_assert_msg(fm_fit_link(&t, &p, &r, &err) == FM_OK, "%s", err.msg);
  char *js = fm_render_fit(&r, NULL, FM_FMT_JSON);
  cJSON *root = cJSON_Parse(js);
  ck_assert_ptr_nonnull(root);
  ck_assert(cJSON_IsFalse(jget(root, "identifiable")));
  ck_assert_msg(
      strstr(cJSON_GetStringValue(jget(root, "not_identifiable_because")), "fewer measurements"),
      "reason: %s", cJSON_GetStringValue(jget(root, "not_identifiable_because")));
  ck_assert_ptr_null(cJSON_GetObjectItemCaseSensitive(root, "deck"));
  for (int j = 0; j < 2; j++) {
    char k[64];
    snprintf(k, sizeof k, "parameters.%d.se", j);
    ck_assert_msg(cJSON_IsNull(jget(root, k)), "%s is not null", k);
    snprintf(k, sizeof k, "parameters.%d.se_prior", j);
    ck_assert_msg(cJSON_IsNull(jget(root, k)), "%s is not null", k);
    snprintf(k, sizeof k, "parameters.%d.correlation.%d", j, 1 - j);
    ck_assert_msg(cJSON_IsNull(jget(root, k)), "%s is not null", k);
  }
  cJSON_Delete(root);
  free(js);
  char *txt = fm_render_fit(&r, NULL, FM_FMT_TEXT);
  ck_assert_ptr_nonnull(strstr(txt, "NOT IDENTIFIABLE: "));
  ck_assert_ptr_null(strstr(txt, "\ncorrelation\n"));
  ck_assert_ptr_nonnull(strstr(txt, "identifiable: NO\n"));
  free(txt);
}
END_TEST

/* The classical pinned-free beam: a link on a free hub (kt = 0, jm = 0), no
 * payload, no cables, has one rigid mode and its elastic modes at
 * tan(bL) = tanh(bL), bL = 3.9266023120, 7.0685827500 (Blevins, Table 8-1),
 * f = (bL)^2 sqrt(EI/rho) / (2 pi L^2).  The CSV marks mode 1 rigid and
 * gives the roots' frequencies (1e-6); the text describes the hub as free and
 * the link without cables. */
/* Table 1's no-cable link without payload and with a free hub (kt = 0,
 * jm = 0): the pinned-free beam, its 3 lowest modes on 200 elements into *l
 * and the result (fm_link_result_free). */
static fm_link_result *pinned_free(fm_link *l) {
  fm_model m = fm_test_table1(0, 200);
  m.mp = 0.0;
  m.jp = 0.0;
  *l = fm_link_from_model(&m);
  l->kt = 0.0;
  l->jm = 0.0;
  fm_link_result *r = NULL;
  fm_error e = {0};
  ck_assert_msg(fm_run_link(l, 3, &r, &e) == FM_OK, "%s", e.msg);
  return r;
}

START_TEST(link_pinned_free_csv) {
  fm_link l;
  fm_link_result *r = pinned_free(&l);
  const double bl[2] = {3.9266023120, 7.0685827500};
  char *csv = fm_render_link(r, &l, "pinned.ini", NULL, 1e-6, FM_FMT_CSV);
  ck_assert_ptr_nonnull(csv);
  ck_assert_int_eq(count_lines(csv), 4);
  ck_assert_msg(!strncmp(csv, "mode,rigid,fe_hz,exact_hz,rel_diff,scaled_residual\n", 51), "%.80s",
                csv);
  const char *ln = strchr(csv, '\n') + 1;
  for (int j = 0; j < 3; j++, ln = strchr(ln, '\n') + 1) {
    int mode, rigid;
    double fe, ex;
    ck_assert_int_eq(sscanf(ln, "%d,%d,%lf,%lf,", &mode, &rigid, &fe, &ex), 4);
    ck_assert_int_eq(mode, j + 1);
    ck_assert_int_eq(rigid, j == 0);
    if (j == 0) {
      ck_assert_msg(fe == 0.0 && ex == 0.0, "rigid mode: FE %g, exact %g Hz", fe, ex);
      continue;
    }
    double f = bl[j - 1] * bl[j - 1] * sqrt(0.1775 / 0.164) / (2 * FM_PI * 0.36);
    ck_assert_msg(fabs(fe / f - 1) < 1e-6 && fabs(ex / f - 1) < 1e-8,
                  "mode %d: CSV FE %.10g, exact %.10g vs pinned-free %.10g Hz (tol 1e-6, 1e-8)",
                  mode, fe, ex, f);
  }
  free(csv);
  char *txt = fm_render_link(r, &l, NULL, NULL, 1e-6, FM_FMT_TEXT), b[256];
  ck_assert_ptr_nonnull(line_of(txt, "hub ", b, sizeof b));
  ck_assert_str_eq(b, "hub      free (pinned), inertia jm = 0 kg m^2");
  ck_assert_ptr_nonnull(line_of(txt, "cables ", b, sizeof b));
  ck_assert_str_eq(b, "cables   none");
  ck_assert_ptr_nonnull(line_of(txt, "   1  ", b, sizeof b));
  ck_assert_msg(strstr(b, "rigid (0)"), "mode 1 row: '%s'", b);
  free(txt);
  char *js = fm_render_link(r, &l, NULL, NULL, 1e-6, FM_FMT_JSON);
  cJSON *root = cJSON_Parse(js);
  ck_assert_ptr_nonnull(root);
  ck_assert_msg(cJSON_IsNull(jget(root, "model.cable")), "no cables, but model.cable is not null");
  ck_assert_msg(cJSON_IsNumber(jget(root, "modes.0.fe_hz")) &&
                    jget(root, "modes.0.fe_hz")->valuedouble == 0.0,
                "rigid mode 1 in JSON");
  cJSON_Delete(root);
  free(js);
  fm_link_result_free(r);
}
END_TEST

/* The link's modes reach the CSV and the JSON through one table
 * (out_table.c): on the pinned-free beam of link_pinned_free_csv every CSV
 * cell is the JSON row's value to the CSV's digits (frequencies %.12g: 1e-11;
 * rel_diff %.6e: 1e-6; the rigid mode's undefined rel_diff "nan" in the CSV,
 * null in the JSON), and the JSON's elastic frequencies are the pinned-free
 * roots (Blevins, Table 8-1: FE 1e-6, exact 1e-8). */
START_TEST(link_csv_json_agree) {
  fm_link l;
  fm_link_result *r = pinned_free(&l);
  const double bl[2] = {3.9266023120, 7.0685827500};
  char *csv = fm_render_link(r, &l, NULL, NULL, 1e-6, FM_FMT_CSV);
  char *js = fm_render_link(r, &l, NULL, NULL, 1e-6, FM_FMT_JSON);
  ck_assert_ptr_nonnull(csv);
  cJSON *root = cJSON_Parse(js);
  ck_assert_ptr_nonnull(root);
  const cJSON *modes = jget(root, "modes");
  ck_assert_int_eq(cJSON_GetArraySize(modes), 3);
  const char *ln = strchr(csv, '\n') + 1;
  for (int j = 0; j < 3; j++, ln = strchr(ln, '\n') + 1) {
    int mode, rigid;
    char rd[32];
    double fe, ex, res;
    ck_assert_int_eq(sscanf(ln, "%d,%d,%lf,%lf,%31[^,],%lf", &mode, &rigid, &fe, &ex, rd, &res), 6);
    const cJSON *o = cJSON_GetArrayItem(modes, j);
    double jfe = jget(o, "fe_hz")->valuedouble, jex = jget(o, "exact_hz")->valuedouble;
    ck_assert_int_eq(mode, jget(o, "mode")->valueint);
    ck_assert_int_eq(rigid, cJSON_IsTrue(jget(o, "rigid")));
    ck_assert_msg(fabs(fe - jfe) <= 1e-11 * fabs(jfe) && fabs(ex - jex) <= 1e-11 * fabs(jex),
                  "mode %d: CSV FE %.12g, exact %.12g vs JSON %.17g, %.17g (rel 1e-11)", mode, fe,
                  ex, jfe, jex);
    const cJSON *jrd = jget(o, "rel_diff");
    if (j == 0)
      ck_assert_msg(!strcmp(rd, "nan") && cJSON_IsNull(jrd),
                    "rigid mode: CSV rel_diff '%s', JSON %s", rd,
                    cJSON_IsNull(jrd) ? "null" : "a number");
    else {
      double f = bl[j - 1] * bl[j - 1] * sqrt(0.1775 / 0.164) / (2 * FM_PI * 0.36);
      ck_assert_msg(fabs(atof(rd) - jrd->valuedouble) <= 1e-6 * fabs(jrd->valuedouble),
                    "mode %d: CSV rel_diff %s vs JSON %.17g (rel 1e-6)", mode, rd,
                    jrd->valuedouble);
      ck_assert_msg(fabs(jfe / f - 1) < 1e-6 && fabs(jex / f - 1) < 1e-8,
                    "mode %d: JSON FE %.10g, exact %.10g vs pinned-free %.10g Hz (tol 1e-6, 1e-8)",
                    mode, jfe, jex, f);
    }
    double jres = jget(o, "scaled_residual")->valuedouble;
    ck_assert_msg(fabs(res - jres) <= 5e-3 * fabs(jres), "mode %d: CSV residual %g vs JSON %g",
                  mode, res, jres);
  }
  cJSON_Delete(root);
  free(js);
  free(csv);
  fm_link_result_free(r);
}
END_TEST

/* ------------------------------------------- one table, three formats */

/* A column's agreement between a rendered number and its JSON value:
 * |text - json| <= rel |json| + abs (the rendering's digits). */
typedef struct {
  const char *name;
  double rel, abs;
} col_tol;

static const col_tol *tol_of(const col_tol *tol, const char *name) {
  for (; tol && tol->name; tol++)
    if (!strcmp(tol->name, name))
      return tol;
  return NULL;
}

/* Line i of text (0: the first). */
static const char *nth_line(const char *t, int i) {
  for (; i > 0; i--) {
    t = strchr(t, '\n');
    ck_assert_ptr_nonnull(t);
    t++;
  }
  return t;
}

/* Field k of the CSV line ln into buf; NULL past the line's last field. */
static const char *csv_field(const char *ln, int k, char *buf, size_t len) {
  for (; k > 0; k--) {
    ln += strcspn(ln, ",\n");
    if (*ln != ',')
      return NULL;
    ln++;
  }
  snprintf(buf, len, "%.*s", (int)strcspn(ln, ",\n"), ln);
  return buf;
}

/* The rendered cell v equals the JSON value j: null as an empty cell or
 * "nan", a bool as 0/1, a string as itself, a number within tol (NULL:
 * exactly). */
static void cell_agrees(const char *what, const char *v, const cJSON *j, const col_tol *tol) {
  if (cJSON_IsNull(j))
    ck_assert_msg(!*v || !strcmp(v, "nan") || !strcmp(v, "-nan"), "%s: '%s', JSON null", what, v);
  else if (cJSON_IsBool(j))
    ck_assert_msg(atoi(v) == cJSON_IsTrue(j) && strlen(v) == 1, "%s: '%s', JSON %s", what, v,
                  cJSON_IsTrue(j) ? "true" : "false");
  else if (cJSON_IsString(j))
    ck_assert_msg(!strcmp(v, j->valuestring), "%s: '%s', JSON '%s'", what, v, j->valuestring);
  else {
    char *end;
    double x = strtod(v, &end), y = j->valuedouble;
    double lim = tol ? tol->rel * fabs(y) + tol->abs : 0.0;
    ck_assert_msg(*v && !*end && fabs(x - y) <= lim, "%s: '%s', JSON %.17g (tol %g rel + %g)",
                  what, v, y, tol ? tol->rel : 0.0, tol ? tol->abs : 0.0);
  }
}

/* Every field of the CSV line ln (under the header line hd) whose column is a
 * key of the JSON object o holds that key's value (cell_agrees, tol by
 * column); the count compared. */
static int csv_row_agrees(const char *hd, const char *ln, const cJSON *o, const col_tol *tol) {
  char name[64], v[64], what[96];
  int n = 0;
  for (int k = 0; csv_field(hd, k, name, sizeof name); k++) {
    const cJSON *j = cJSON_GetObjectItemCaseSensitive(o, name);
    if (!j)
      continue;
    ck_assert_msg(csv_field(ln, k, v, sizeof v), "CSV line '%.60s' has no field %d", ln, k);
    snprintf(what, sizeof what, "CSV %s", name);
    cell_agrees(what, v, j, tol_of(tol, name));
    n++;
  }
  return n;
}

/* Converge's rows reach the CSV and the JSON's meshes[].modes[] through one
 * table (study_write.c): every CSV cell with a JSON key holds its value to
 * the CSV's digits (fe_hz %.17g: 1e-15; rel_err, err_est %.4e: 6e-5; order
 * %.4f: 6e-5 absolute; the first mesh's missing order an empty cell, null
 * in the JSON), the CSV-only elements and exact_hz the JSON's
 * meshes[].elements and exact_hz[]; and the finest mesh's fe_hz is
 * REFERENCE.md's frequency of Table 1's steel link with cables (the
 * determinant's, 7 digits: 4e-7). */
START_TEST(converge_csv_json_agree) {
  fm_model m = fm_test_table1(1, 100);
  fm_converge_result *r = NULL;
  fm_error e = {0};
  ck_assert_int_eq(fm_converge(&m, 4, 64, 3, 1e-6, NULL, NULL, &r, &e), FM_OK);
  char *csv = fm_render_converge(r, NULL, FM_FMT_CSV), *js = fm_render_converge(r, NULL, FM_FMT_JSON);
  cJSON *root = cJSON_Parse(js);
  ck_assert(csv && root);
  static const col_tol tol[] = {{"fe_hz", 1e-15, 0},   {"exact_hz", 1e-15, 0},
                                {"rel_err", 6e-5, 0},  {"err_est", 6e-5, 0},
                                {"order", 0, 6e-5},    {NULL, 0, 0}};
  const double ref[3] = {2.724224, 6.935316, 14.37799};
  const int nm = r->nmeshes, k = r->nmodes;
  int n = 0;
  char v[64], key[64];
  for (int i = 0; i < nm; i++)
    for (int j = 0; j < k; j++) {
      const char *ln = nth_line(csv, 1 + i * k + j);
      snprintf(key, sizeof key, "meshes.%d.modes.%d", i, j);
      n += csv_row_agrees(csv, ln, jget(root, key), tol);
      snprintf(key, sizeof key, "meshes.%d.elements", i);
      cell_agrees("CSV elements", csv_field(ln, 0, v, sizeof v), jget(root, key), NULL);
      snprintf(key, sizeof key, "exact_hz.%d", j);
      cell_agrees("CSV exact_hz", csv_field(ln, 3, v, sizeof v), jget(root, key), tol + 1);
      if (i == 0)
        ck_assert_msg(!strcmp(csv_field(ln, 6, v, sizeof v), ""), "first mesh's order '%s'", v);
      if (i == nm - 1) {
        double f = atof(csv_field(ln, 2, v, sizeof v));
        ck_assert_msg(fabs(f / ref[j] - 1) < 4e-7, "%d elements, mode %d: CSV fe_hz %.10g vs "
                      "REFERENCE.md %.7g Hz (tol 4e-7)", (int)r->elements[i], j + 1, f, ref[j]);
      }
    }
  ck_assert_int_eq(n, nm * k * 6); /* mode, fe_hz, rel_err, err_est, order, roundoff */
  cJSON_Delete(root);
  free(js);
  free(csv);
  fm_converge_result_free(r);
}
END_TEST

/* modal's modes reach the text table, the CSV and the JSON's modes[] through
 * one table (write.c): every CSV cell with a JSON key holds its value
 * (frequencies %.17g: 1e-15; rel_diff %.6e: 6e-7; the %.3e errors, %.4g
 * residual: 6e-4), the CSV's err_total is the JSON's err_est, each text row
 * (mode, FE, analytic %16.10g: 1e-9; rel. diff %10.2e: 6e-3; est. error
 * %10.1e, residual %8.2g: 6e-2) the JSON's; and the CSV's analytic_hz is
 * REFERENCE.md's Table 1 steel link with cables (4e-7). */
START_TEST(modal_csv_json_text_agree) {
  fm_model m = fm_test_table1(1, 40);
  fm_solve_opts so = fm_solve_opts_default(4);
  fm_modal_result *r = NULL;
  fm_error e = {0};
  ck_assert_msg(fm_run_modal(&m, &so, &r, &e) == FM_OK, "%s", e.msg);
  char *csv = fm_render_modal(r, NULL, FM_FMT_CSV), *js = fm_render_modal(r, NULL, FM_FMT_JSON);
  char *txt = fm_render_modal(r, NULL, FM_FMT_TEXT), v[64], key[64];
  cJSON *root = cJSON_Parse(js);
  ck_assert(csv && txt && root);
  static const col_tol tol[] = {{"fe_hz", 1e-15, 0},       {"analytic_hz", 1e-15, 0},
                                {"analytic_bL", 1e-15, 0}, {"rel_diff", 6e-7, 0},
                                {"err_est", 6e-4, 0},      {"err_disc", 6e-4, 0},
                                {"err_solver", 6e-4, 0},   {"vec_err_est", 6e-4, 0},
                                {"scaled_residual", 6e-4, 0}, {"m_orth_err", 6e-4, 0},
                                {NULL, 0, 0}};
  static const col_tol ttol[] = {{"fe_hz", 1e-9, 0},    {"analytic_hz", 1e-9, 0},
                                 {"rel_diff", 6e-3, 0}, {"err_est", 6e-2, 0},
                                 {"scaled_residual", 6e-2, 0}, {NULL, 0, 0}};
  static const char *const tkey[6] = {"mode", "fe_hz", "analytic_hz", "rel_diff", "err_est",
                                      "scaled_residual"};
  const double ref[2] = {2.724224, 6.935316};
  const char *hd = strstr(txt, "\nmode ");
  ck_assert_ptr_nonnull(hd);
  int n = 0;
  for (int j = 0; j < 4; j++) {
    const char *ln = nth_line(csv, 1 + j);
    snprintf(key, sizeof key, "modes.%d", j);
    const cJSON *o = jget(root, key);
    n += csv_row_agrees(csv, ln, o, tol);
    cell_agrees("CSV err_total", csv_field(ln, 5, v, sizeof v), jget(o, "err_est"),
                tol_of(tol, "err_est"));
    if (j < 2) {
      double f = atof(csv_field(ln, 2, v, sizeof v));
      ck_assert_msg(fabs(f / ref[j] - 1) < 4e-7, "mode %d: CSV analytic_hz %.10g vs REFERENCE.md "
                    "%.7g Hz (tol 4e-7)", j + 1, f, ref[j]);
    }
    const char *tl = nth_line(hd + 1, 1 + j);
    for (int c = 0; c < 6; c++, tl += strspn(tl, " "), tl += strcspn(tl, " \n")) {
      tl += strspn(tl, " ");
      snprintf(v, sizeof v, "%.*s", (int)strcspn(tl, " \n"), tl);
      cell_agrees(tkey[c], v, jget(o, tkey[c]), tol_of(ttol, tkey[c]));
      n++;
    }
  }
  ck_assert_int_eq(n, 4 * (10 + 6));
  cJSON_Delete(root);
  free(js);
  free(csv);
  free(txt);
  fm_modal_result_free(r);
}
END_TEST

/* shapes' text table is rendered from the JSON's modes[] cells (study_write.c,
 * fm_out_text_row): each row's mode, FE (%14.8g: 1e-7), tip w (the JSON's
 * last w, %14.6g: 1e-5), gamma (%16.6g: 1e-5), eff. and cum. (100 times the
 * JSON's fractions, %10.4f: 6e-5 absolute); every CSV cell is the JSON's
 * position, w or slope at that node (%.10g: 1e-9); and the text's FE modes
 * 1, 2 are REFERENCE.md's Table 1 steel link with cables (20 elements: 1e-6). */
START_TEST(shapes_text_json_agree) {
  fm_model m = fm_test_table1(1, 20);
  fm_solve_opts so = fm_solve_opts_default(4);
  fm_modal_result *r = NULL;
  fm_error e = {0};
  ck_assert_msg(fm_run_modal(&m, &so, &r, &e) == FM_OK, "%s", e.msg);
  fm_shapes *sh = fm_shapes_of_modal(r);
  ck_assert_ptr_nonnull(sh);
  char *txt = fm_render_shapes(sh, NULL, FM_FMT_TEXT), *js = fm_render_shapes(sh, NULL, FM_FMT_JSON);
  char *csv = fm_render_shapes(sh, NULL, FM_FMT_CSV), v[64], key[64];
  cJSON *root = cJSON_Parse(js);
  ck_assert(txt && csv && root);
  const double ref[2] = {2.724224, 6.935316};
  const char *hd = strstr(txt, "\nmode ");
  ck_assert_ptr_nonnull(hd);
  const int nn = sh->nnodes;
  for (int j = 0; j < 4; j++) {
    int mode;
    double fe, tipw, gam, eff, cum;
    ck_assert_int_eq(sscanf(nth_line(hd + 1, 1 + j), "%d %lf %lf %lf %lf %lf", &mode, &fe, &tipw,
                            &gam, &eff, &cum), 6);
    snprintf(key, sizeof key, "modes.%d", j);
    const cJSON *o = jget(root, key);
    double jw = cJSON_GetArrayItem(jget(o, "w"), nn - 1)->valuedouble;
    double jeff = 100.0 * jget(o, "effective_fraction")->valuedouble;
    double jcum = 100.0 * jget(o, "cumulative_fraction")->valuedouble;
    ck_assert_int_eq(mode, jget(o, "mode")->valueint);
    ck_assert_msg(fabs(fe - jget(o, "fe_hz")->valuedouble) <= 1e-7 * fe &&
                      fabs(tipw - jw) <= 1e-5 * fabs(jw) &&
                      fabs(gam - jget(o, "participation")->valuedouble) <= 1e-5 * fabs(gam) &&
                      fabs(eff - jeff) <= 6e-5 && fabs(cum - jcum) <= 6e-5,
                  "mode %d text: FE %.10g, tip w %g, gamma %g, eff %g %%, cum %g %% vs JSON %.10g, "
                  "%g, %g, %g, %g", mode, fe, tipw, gam, eff, cum,
                  jget(o, "fe_hz")->valuedouble, jw, jget(o, "participation")->valuedouble, jeff,
                  jcum);
    if (j < 2)
      ck_assert_msg(fabs(fe / ref[j] - 1) < 1e-6, "mode %d: text FE %.10g vs REFERENCE.md %.7g Hz "
                    "(tol 1e-6)", j + 1, fe, ref[j]);
  }
  static const col_tol t10 = {"", 1e-9, 1e-300};
  for (int i = 0; i < nn; i++) {
    const char *ln = nth_line(csv, 1 + i);
    snprintf(key, sizeof key, "positions.%d", i);
    cell_agrees("CSV s", csv_field(ln, 0, v, sizeof v), jget(root, key), &t10);
    for (int j = 0; j < 4; j++)
      for (int q = 0; q < 2; q++) {
        snprintf(key, sizeof key, "modes.%d.%s.%d", j, q ? "slope" : "w", i);
        cell_agrees(key, csv_field(ln, 1 + 2 * j + q, v, sizeof v), jget(root, key), &t10);
      }
  }
  cJSON_Delete(root);
  free(js);
  free(csv);
  free(txt);
  fm_shapes_free(sh);
  fm_modal_result_free(r);
}
END_TEST

/* identify's components reach the CSV and the JSON's components[] through
 * one table (identify_write.c): every CSV cell with a JSON key holds its
 * value (%.17g, %.10g: 1e-9; %.3e standard errors, %.4g SNR: 6e-4), the
 * CSV's freq_fft_hz is the JSON's freq_start_hz and amp_1, phase_rad_1 the
 * residue's, the text table's f fit (%16.10g: 1e-9), zeta (%12.6g: 1e-5)
 * and stable orders the JSON's; and on a noise-free sum of two damped cosines (2.5 Hz, zeta
 * 0.01; 7.1 Hz, zeta 0.02) the CSV's frequencies and damping are the
 * signal's (1e-6 relative, 1e-5 absolute). */
START_TEST(identify_csv_json_agree) {
  enum { N = 3000 };
  static double y[N], t[N];
  const double dt = 0.01, f[2] = {2.5, 7.1}, z[2] = {0.01, 0.02}, a[2] = {1e-3, 4e-4};
  for (int i = 0; i < N; i++) {
    t[i] = i * dt;
    y[i] = 0.0;
    for (int c = 0; c < 2; c++) {
      double w = 2 * FM_PI * f[c];
      y[i] += a[c] * exp(-z[c] * w * t[i]) * cos(w * sqrt(1 - z[c] * z[c]) * t[i] + 0.3 * c);
    }
  }
  fm_identify_opts op = fm_identify_opts_default();
  op.max_peaks = 2;
  fm_identification *id = NULL;
  fm_error e = {0};
  ck_assert_msg(fm_identify(y, N, dt, &op, &id, &e) == FM_OK, "%s", e.msg);
  ck_assert_int_eq(id->ncomp, 2);
  const char *cols[1] = {"y"};
  const double *ys[1] = {y};
  fm_ident_report rep = {"sig.csv", "y", "t", 0.0, t[N - 1], t, y, id, 1, cols, ys};
  char *csv = fm_render_identify(&rep, FM_FMT_CSV), *js = fm_render_identify(&rep, FM_FMT_JSON);
  cJSON *root = cJSON_Parse(js);
  ck_assert(csv && root);
  static const col_tol tol[] = {{"freq_hz", 1e-15, 0}, {"freq_se_hz", 6e-4, 0},
                                {"zeta", 1e-9, 0},     {"zeta_se", 6e-4, 0},
                                {"sigma", 1e-9, 0},    {"amplitude", 1e-9, 0},
                                {"snr", 6e-4, 0},      {NULL, 0, 0}};
  static const col_tol t17 = {"", 1e-15, 0}, t10 = {"", 1e-9, 0};
  char v[64], key[64];
  int n = 0;
  for (int k = 0; k < 2; k++) {
    const char *ln = nth_line(csv, 1 + k);
    snprintf(key, sizeof key, "components.%d", k);
    const cJSON *o = jget(root, key);
    n += csv_row_agrees(csv, ln, o, tol);
    cell_agrees("CSV freq_fft_hz", csv_field(ln, 1, v, sizeof v), jget(o, "freq_start_hz"), &t17);
    cell_agrees("CSV amp_1", csv_field(ln, 12, v, sizeof v), jget(o, "residues.0.amplitude"), &t10);
    cell_agrees("CSV phase_rad_1", csv_field(ln, 14, v, sizeof v), jget(o, "residues.0.phase_rad"),
                &t10);
    double fk = atof(csv_field(ln, 3, v, sizeof v)), zk = atof(csv_field(ln, 5, v, sizeof v));
    int c = fabs(fk - f[0]) < fabs(fk - f[1]) ? 0 : 1;
    double fd = f[c] * sqrt(1 - z[c] * z[c]);
    ck_assert_msg(fabs(fk / fd - 1) < 1e-6 && fabs(zk - z[c]) < 1e-5,
                  "component %d: CSV %.10g Hz, zeta %.6g vs the signal's %.10g Hz, %.6g (tol 1e-6, "
                  "1e-5)", k + 1, fk, zk, fd, z[c]);
  }
  ck_assert_int_eq(n, 2 * 9); /* component, freq_hz .. amplitude, snr, stable_orders */
  char *txt = fm_render_identify(&rep, FM_FMT_TEXT);
  const char *th = txt ? strstr(txt, "\ncomp ") : NULL;
  ck_assert_ptr_nonnull(th);
  for (int k = 0; k < 2; k++) {
    int comp, stab;
    double fp, ff, fse, zt, zse, amp, snr;
    ck_assert_int_eq(sscanf(nth_line(th + 1, 1 + k), "%d %lf %lf %lf %lf %lf %lf %lf %d", &comp,
                            &fp, &ff, &fse, &zt, &zse, &amp, &snr, &stab), 9);
    snprintf(key, sizeof key, "components.%d", k);
    const cJSON *o = jget(root, key);
    double jf = jget(o, "freq_hz")->valuedouble, jz = jget(o, "zeta")->valuedouble;
    ck_assert_msg(comp == k + 1 && fabs(ff - jf) <= 1e-9 * jf && fabs(zt - jz) <= 1e-5 * jz &&
                      stab == jget(o, "stable_orders")->valueint,
                  "text row %d: f fit %.10g, zeta %g, stable %d vs JSON %.12g, %g", k + 1, ff, zt,
                  stab, jf, jz);
  }
  free(txt);
  cJSON_Delete(root);
  free(js);
  free(csv);
  fm_identification_free(id);
}
END_TEST

/* simulate's history CSV, streamed a row at a time (sim_write.c): its header
 * is fm_history_names, every cell the history's value to %.10g (1e-9), the
 * first row's w_tip the initial deflection (2 mm); the text's identified
 * components are the JSON's components[] (f_fit %14.9g: 1e-8; zeta %10.3g:
 * 6e-3) and the lowest one the paper's no-cable link, REFERENCE.md's
 * 1.044648 Hz (0.3 %). */
START_TEST(simulate_history_csv) {
  fm_model m = fm_test_table1(0, 12);
  fm_sim_opts o = fm_sim_opts_default();
  o.motion = fm_motion_smooth(FM_PROFILE_HOLD, 0, 0, 0);
  o.w0 = 2e-3;
  o.ray_a = 0.05;
  o.t_end = 8.0;
  fm_sim_result *r = NULL;
  fm_error e = {0};
  ck_assert_msg(fm_simulate(&m, &o, &r, &e) == FM_OK, "%s", e.msg);
  char *csv = fm_render_sim(r, NULL, &m, &o, FM_FMT_CSV), *js = fm_render_sim(r, NULL, &m, &o, FM_FMT_JSON);
  char *txt = fm_render_sim(r, NULL, &m, &o, FM_FMT_TEXT), v[64], hd[512] = "";
  cJSON *root = cJSON_Parse(js);
  ck_assert(csv && txt && root);
  const char *h = nth_line(csv, 1);
  int nc = 0;
  while (csv_field(h, nc, v, sizeof v) && *v) {
    snprintf(hd + strlen(hd), sizeof hd - strlen(hd), "%s%s", nc ? "," : "", fm_history_names[nc]);
    nc++;
  }
  ck_assert_msg(!strncmp(h, hd, strlen(hd)) && h[strlen(hd)] == '\n', "header '%.80s'", h);
  const char *ln = h;
  for (long k = 0; k < r->nout; k++) {
    ln = nth_line(ln, 1);
    for (int c = 0; c < nc; c++) {
      char *end;
      double x = strtod(csv_field(ln, c, v, sizeof v), &end);
      ck_assert_msg(*v && !*end && fabs(x - r->h[c][k]) <= 1e-9 * fabs(r->h[c][k]),
                    "row %ld, %s: '%s' vs %.17g (tol 1e-9)", k, fm_history_names[c], v, r->h[c][k]);
    }
  }
  ck_assert(!csv_field(ln, nc, v, sizeof v) && !*nth_line(ln, 1)); /* nc fields, nout rows */
  ck_assert_msg(atof(csv_field(nth_line(h, 1), 3, v, sizeof v)) == 2e-3, "w_tip(0) '%s'", v);
  const char *th = strstr(txt, "\n  comp ");
  ck_assert_ptr_nonnull(th);
  const cJSON *cs = jget(root, "summary.components");
  ck_assert_int_ge(cJSON_GetArraySize(cs), 1);
  for (int i = 0; i < cJSON_GetArraySize(cs); i++) {
    int comp;
    double fp, ff, se, zt;
    const cJSON *c = cJSON_GetArrayItem(cs, i);
    ck_assert_int_eq(sscanf(nth_line(th + 1, 1 + i), "%d %lf %lf %lf %lf", &comp, &fp, &ff, &se, &zt),
                     5);
    double jf = jget(c, "f_hz")->valuedouble, jz = jget(c, "zeta")->valuedouble;
    ck_assert_msg(comp == i + 1 && fabs(ff - jf) <= 1e-8 * jf && fabs(zt - jz) <= 6e-3 * fabs(jz),
                  "component %d text: f_fit %.10g, zeta %g vs JSON %.10g, %g", i + 1, ff, zt, jf, jz);
  }
  double f1 = jget(cJSON_GetArrayItem(cs, 0), "f_hz")->valuedouble;
  ck_assert_msg(fabs(f1 / 1.044648 - 1) < 3e-3, "component 1 %.7g Hz vs 1.044648 (0.3 %%)", f1);
  cJSON_Delete(root);
  free(js);
  free(csv);
  free(txt);
  fm_sim_result_free(r);
}
END_TEST

/* statespace's long-form CSV, a row at a time from one column list
 * (plant_write.c): its header; every A, B, C, D entry the JSON's matrix
 * entry and every hz, zeta row the JSON's modes[] (%.17g: 1e-15), 3 x 3 +
 * 3 + 3 + 1 + 2 x 3 + 3 rows; and the pinned-free beam's first elastic
 * frequency is Blevins' (Table 8-1, beta L = 3.9266023120: 1e-6). */
START_TEST(plant_csv_json_agree) {
  fm_link l;
  fm_link_result *lr = pinned_free(&l);
  fm_link_result_free(lr);
  fm_plant_opts o;
  fm_plant_opts_init(&o, FM_IN_HUB_TORQUE, 3);
  o.nout = 1;
  o.out[0].kind = FM_OUT_TIP_POSITION;
  fm_plant *p = NULL;
  fm_error e = {0};
  ck_assert_msg(fm_plant_new(&l, &o, &p, &e) == FM_OK, "%s", e.msg);
  char *csv = fm_render_plant(p, NULL, FM_FMT_CSV), *js = fm_render_plant(p, NULL, FM_FMT_JSON);
  cJSON *root = cJSON_Parse(js);
  ck_assert(csv && root);
  ck_assert(!strncmp(csv, "matrix,row,column,row_name,column_name,value\n", 45));
  static const col_tol t17 = {"", 1e-15, 0};
  const char *ln = csv;
  int nmat = 0, nmode = 0, nrow = 0;
  char m[32], v[64], key[64];
  while (*(ln = nth_line(ln, 1))) {
    nrow++;
    csv_field(ln, 0, m, sizeof m);
    int r = atoi(csv_field(ln, 1, v, sizeof v)), c = atoi(csv_field(ln, 2, v, sizeof v));
    csv_field(ln, 5, v, sizeof v);
    if (strlen(m) == 1) {
      snprintf(key, sizeof key, "%s.%d.%d", m, r - 1, c - 1);
      cell_agrees(key, v, jget(root, key), &t17);
      nmat++;
    } else if (!strcmp(m, "hz") || !strcmp(m, "zeta")) {
      snprintf(key, sizeof key, "modes.%d.%s", r - 1, m);
      cell_agrees(key, v, jget(root, key), &t17);
      nmode++;
      if (!strcmp(m, "hz") && r == 2) {
        double f = 3.9266023120 * 3.9266023120 * sqrt(0.1775 / 0.164) / (2 * FM_PI * 0.36);
        ck_assert_msg(fabs(atof(v) / f - 1) < 1e-6, "CSV hz of mode 2 %s vs pinned-free %.10g "
                      "Hz (tol 1e-6)", v, f);
      }
    }
  }
  const int nx = 2 * p->nmodes;
  ck_assert_int_eq(nmat, nx * nx + nx + nx + 1);
  ck_assert_int_eq(nmode, 2 * p->nmodes);
  ck_assert_int_eq(nrow, nmat + nmode + 3);
  cJSON_Delete(root);
  free(js);
  free(csv);
  fm_plant_free(p);
}
END_TEST

/* The gap study as CSV: one row per study row, each case's paper row the
 * determinant's f1 (REFERENCE.md, 1e-6) with no change, its measured f1 Sect.
 * 6's, FE and exact agreeing on every row (1e-6), and a softer hub
 * (kt = 1000 -> 10 N m/rad) lowering f1 step by step. */
START_TEST(gap_csv) {
  fm_link links[FM_GAP_CASES];
  double meas[FM_GAP_CASES][2];
  fm_error e = {0};
  ck_assert_msg(fm_gap_inputs(FM_MESHES, FM_TESTDATA "/paper_reference.csv", links, meas, &e) ==
                    FM_OK,
                "%s", e.msg);
  fm_gap_result *g = NULL;
  ck_assert_msg(fm_gap_study(links, (const double(*)[2])meas, &g, &e) == FM_OK, "%s", e.msg);
  char *csv = fm_render_gap(g, FM_FMT_CSV);
  ck_assert_ptr_nonnull(csv);
  long rows = 0;
  for (int k = 0; k < FM_GAP_CASES; k++)
    rows += g->c[k].nrows;
  ck_assert_int_eq(count_lines(csv), rows + 1);
  const char *names[4] = {"steel_nocable", "steel_cable", "copper_nocable", "copper_cable"};
  const double f1[4] = {1.044648, 2.724224, 0.761520, 2.003453}; /* REFERENCE.md */
  const double m1[4] = {1.28, 2.42, 0.87, 1.71};                 /* Sect. 6 */
  int paper = 0, kts = 0;
  double last_kt_f1 = 0;
  for (char *save = NULL, *ln = strtok_r(csv, "\n", &save); ln; ln = strtok_r(NULL, "\n", &save)) {
    char cas[32], eff[16], rest[256];
    if (sscanf(ln, "%31[^,],%15[^,],%255[^\n]", cas, eff, rest) != 3 || !strcmp(cas, "case"))
      continue;
    int k = 0;
    while (k < 4 && strcmp(cas, names[k]))
      k++;
    ck_assert_msg(k < 4, "unknown case '%s'", cas);
    /* value,"label",fe_f1,exact_f1,change_f1,fe_f2,exact_f2,change_f2,ok,meas1,meas2 */
    const char *q = strrchr(rest, '"');
    ck_assert_ptr_nonnull(q);
    double v[10];
    int ok;
    ck_assert_int_eq(sscanf(q + 1, ",%lf,%lf,%lf,%lf,%lf,%lf,%d,%lf,%lf", &v[0], &v[1], &v[2],
                            &v[3], &v[4], &v[5], &ok, &v[6], &v[7]),
                     9);
    ck_assert_msg(ok == 1 && fabs(v[0] / v[1] - 1) <= 1e-6 && fabs(v[3] / v[4] - 1) <= 1e-6,
                  "%s %s: FE %.10g / %.10g vs exact %.10g / %.10g", cas, eff, v[0], v[3], v[1],
                  v[4]);
    ck_assert_msg(fabs(v[6] - m1[k]) < 1e-12, "%s: measured f1 %g, Sect. 6 %g", cas, v[6], m1[k]);
    if (!strcmp(eff, "paper")) {
      ck_assert_msg(fabs(v[0] / f1[k] - 1) < 1e-6 && v[2] == 0.0,
                    "%s paper row: f1 %.9g (change %g %%) vs REFERENCE.md %.6f", cas, v[0], v[2],
                    f1[k]);
      paper++;
      last_kt_f1 = v[0];
    } else if (!strcmp(eff, "kt")) {
      ck_assert_msg(v[0] < last_kt_f1 && v[2] < 0,
                    "%s: a softer hub raised f1 to %.9g (before %.9g, change %g %%)", cas, v[0],
                    last_kt_f1, v[2]);
      last_kt_f1 = v[0];
      kts++;
    }
  }
  ck_assert_int_eq(paper, 4);
  ck_assert_int_eq(kts, 16);
  free(csv);

  /* the figure: a PNG of the 2 x 2 panels, 1400 x 1000 pixels */
  char dir[] = "/tmp/fm-gapplot-XXXXXX", png[64];
  ck_assert_ptr_nonnull(mkdtemp(dir));
  snprintf(png, sizeof png, "%s/gap.png", dir);
  ck_assert_msg(fm_plot_gap(g, png, &e) == FM_OK, "%s", e.msg);
  unsigned char h[24];
  FILE *f = fopen(png, "rb");
  ck_assert_ptr_nonnull(f);
  ck_assert_int_eq((long)fread(h, 1, sizeof h, f), (long)sizeof h);
  fseek(f, 0, SEEK_END);
  long size = ftell(f);
  fclose(f);
  uint32_t w = (uint32_t)h[16] << 24 | (uint32_t)h[17] << 16 | (uint32_t)h[18] << 8 | h[19];
  uint32_t ht = (uint32_t)h[20] << 24 | (uint32_t)h[21] << 16 | (uint32_t)h[22] << 8 | h[23];
  ck_assert_msg(!memcmp(h, "\x89PNG\r\n\x1a\n", 8) && !memcmp(h + 12, "IHDR", 4), "%s is not a PNG",
                png);
  ck_assert_msg(w == 1400 && ht == 1000 && size > 10000, "gap.png %ux%u, %ld bytes", w, ht, size);
  unlink(png);
  rmdir(dir);
  fm_gap_result_free(g);
}
END_TEST

/* An axially flexible link (EA = 1e9 N, cables): the CSV carries the
 * axially rigid link's exact frequencies beside the FE (the column given),
 * and at this EA they agree with the flexible ones to 1e-6 (the rigid limit;
 * the axial modes of a 0.6 m link of EA/rho = 6e9 m^2/s^2 are above 30 kHz). */
START_TEST(link_flexible_rigid_column) {
  fm_model m = fm_test_table1(1, 100);
  fm_link l = fm_link_from_model(&m), rigid;
  l.seg[0].ea = 1e9;
  rigid = l;
  rigid.seg[0].ea = INFINITY;
  ck_assert(fm_link_axial(&l));
  double om[3], rhz[3];
  int nr = 0;
  fm_error e = {0};
  ck_assert_msg(fm_exact_modes(&rigid, 3, om, &nr, &e) == FM_OK, "%s", e.msg);
  for (int j = 0; j < 3; j++)
    rhz[j] = om[j] / (2 * FM_PI);
  fm_link_result *r = NULL;
  ck_assert_msg(fm_run_link(&l, 3, &r, &e) == FM_OK, "%s", e.msg);
  char *csv = fm_render_link(r, &l, "ea.ini", rhz, 1e-6, FM_FMT_CSV);
  ck_assert_ptr_nonnull(csv);
  ck_assert_msg(!strncmp(csv, "mode,rigid,fe_hz,exact_hz,rel_diff,scaled_residual,", 51), "%.90s",
                csv);
  const char *ln = strchr(csv, '\n') + 1;
  for (int j = 0; j < 3; j++, ln = strchr(ln, '\n') + 1) {
    int mode, rigidf;
    double fe, ex, rd, res, rg;
    ck_assert_int_eq(
        sscanf(ln, "%d,%d,%lf,%lf,%lf,%lf,%lf", &mode, &rigidf, &fe, &ex, &rd, &res, &rg), 7);
    ck_assert_msg(fabs(rg / rhz[j] - 1) < 1e-11, "mode %d: rigid column %.12g, given %.12g", mode,
                  rg, rhz[j]);
    ck_assert_msg(fabs(fe / rg - 1) < 1e-6 && fabs(ex / rg - 1) < 1e-6,
                  "mode %d: EA = 1e9 N gives FE %.10g, exact %.10g; rigid %.10g (tol 1e-6)", mode,
                  fe, ex, rg);
  }
  free(csv);
  fm_link_result_free(r);
}
END_TEST

/* The gap study's own refusals and limits: links in the wrong slots (a link
 * with cables where the no-cable case goes) are refused; without
 * measurements there is no fit row; and the paper's link given as two
 * segments of the same section has the same f1 (REFERENCE.md, 1e-6). */
START_TEST(gap_study_inputs) {
  fm_link links[FM_GAP_CASES], swapped[FM_GAP_CASES];
  double meas[FM_GAP_CASES][2], none[FM_GAP_CASES][2];
  fm_error e = {0};
  ck_assert_msg(fm_gap_inputs(FM_MESHES, FM_TESTDATA "/paper_reference.csv", links, meas, &e) ==
                    FM_OK,
                "%s", e.msg);
  memcpy(swapped, links, sizeof links);
  swapped[0] = links[1];
  fm_gap_result *g = NULL;
  ck_assert_int_eq(fm_gap_study(swapped, (const double(*)[2])meas, &g, &e), FM_EINPUT);
  ck_assert_str_eq(e.msg, "the steel_nocable link has cables");
  ck_assert_ptr_null(g);
  for (int k = 0; k < FM_GAP_CASES; k++)
    none[k][0] = none[k][1] = NAN;
  /* steel without cables in two segments of 0.25 and 0.35 m */
  fm_link two = links[0];
  two.nseg = 2;
  two.seg[1] = two.seg[0];
  two.seg[0].length = 0.25;
  two.seg[1].length = 0.35;
  links[0] = two;
  memset(&e, 0, sizeof e);
  ck_assert_msg(fm_gap_study(links, (const double(*)[2])none, &g, &e) == FM_OK, "%s", e.msg);
  for (int k = 0; k < FM_GAP_CASES; k++) {
    const fm_gap_case *c = &g->c[k];
    ck_assert_msg(c->rows[c->nrows - 1].effect != FM_GAP_FIT, "%s: a fit row without measurements",
                  c->name);
    ck_assert_msg(isnan(c->measured[0]), "%s: measured %g", c->name, c->measured[0]);
  }
  ck_assert_msg(fabs(g->c[0].rows[0].fe[0] / 1.044648 - 1) < 1e-6,
                "two segments: f1 %.9g vs REFERENCE.md 1.044648 Hz", g->c[0].rows[0].fe[0]);
  char *txt = fm_render_gap(g, FM_FMT_TEXT);
  ck_assert_ptr_nonnull(txt);
  free(txt);
  fm_gap_result_free(g);
}
END_TEST

/* The gap study's reference data: a row that is not kind,case,mode,value and
 * a measurement that is no frequency, and a NUL byte, are refused with
 * FILE:LINE; CRLF line ends are read. */
START_TEST(gap_reference_refused) {
  char dir[] = "/tmp/fm-gapref-XXXXXX", path[64];
  ck_assert_ptr_nonnull(mkdtemp(dir));
  snprintf(path, sizeof path, "%s/ref.csv", dir);
  const struct {
    const char *text, *msg;
  } c[] = {{"kind,case,mode,value\n# a comment\n\nexperiment,steel_cable\n",
            ":2: binary data (NUL byte), expected text"},
           {"kind,case,mode,value\n# a comment\n\nexperiment,steel_cable\n",
            ":4: expected kind,case,mode,value,..."},
           {"kind,case,mode,value\nexperiment,steel_cable,1,2.42\nexperiment,copper_cable,1,-1.7\n",
            ":3: '-1.7' is not a frequency > 0"},
           {"experiment,steel_cable,1,abc,Sect. 6\n", ":1: 'abc' is not a frequency > 0"}};
  for (size_t i = 0; i < sizeof c / sizeof c[0]; i++) {
    FILE *f = fopen(path, "w");
    ck_assert_ptr_nonnull(f);
    fputs(c[i].text, f);
    if (i == 0) /* and a NUL byte on line 2 is the first error */
      fseek(f, 21, SEEK_SET), fputc('\0', f);
    fclose(f);
    fm_link links[FM_GAP_CASES];
    double meas[FM_GAP_CASES][2];
    fm_error e = {0};
    char want[128];
    snprintf(want, sizeof want, "%s%s", path, c[i].msg);
    ck_assert_int_eq(fm_gap_inputs(FM_MESHES, path, links, meas, &e), FM_EINPUT);
    ck_assert_msg(!strcmp(e.msg, want), "case %zu: '%s', want '%s'", i, e.msg, want);
  }
  /* CRLF line ends (a spreadsheet's export) read as LF: Sect. 6's values */
  FILE *f = fopen(path, "w");
  ck_assert_ptr_nonnull(f);
  fputs("kind,case,mode,value,source\r\nexperiment,steel_cable,1,2.42,Sect. 6\r\n"
        "experiment,copper_cable,2,6.06,Sect. 6\r\n",
        f);
  fclose(f);
  fm_link links[FM_GAP_CASES];
  double meas[FM_GAP_CASES][2];
  fm_error e = {0};
  ck_assert_msg(fm_gap_inputs(FM_MESHES, path, links, meas, &e) == FM_OK, "%s", e.msg);
  ck_assert_msg(meas[1][0] == 2.42 && meas[3][1] == 6.06 && isnan(meas[0][0]) && isnan(meas[3][0]),
                "CRLF reference: steel_cable f1 %g, copper_cable f2 %g", meas[1][0], meas[3][1]);
  unlink(path);
  rmdir(dir);
}
END_TEST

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

/* fm_write_atomic (fm_io.h): a new file gets the text; an existing one is
 * replaced with its mode kept (0600 stays 0600); a symlink is written
 * through; a path that names one of the inputs (here through a symlink) is
 * refused with FM_EINPUT and left as it was. */
START_TEST(write_atomic) {
  char dir[] = "/tmp/fm-atomic-XXXXXX", a[64], in[64], ln[64], buf[128];
  ck_assert_ptr_nonnull(mkdtemp(dir));
  snprintf(a, sizeof a, "%s/a.txt", dir);
  snprintf(in, sizeof in, "%s/deck.ini", dir);
  snprintf(ln, sizeof ln, "%s/link.ini", dir);
  fm_error e = {0};
  const char *inputs[] = {in, NULL};
  ck_assert_msg(fm_write_atomic(a, "first\n", inputs, &e) == FM_OK, "%s", e.msg);
  get(a, buf, sizeof buf);
  ck_assert_str_eq(buf, "first\n");
  ck_assert_int_eq(chmod(a, 0600), 0);
  ck_assert_msg(fm_write_atomic(a, "second\n", NULL, &e) == FM_OK, "%s", e.msg);
  get(a, buf, sizeof buf);
  ck_assert_str_eq(buf, "second\n");
  struct stat st;
  ck_assert_int_eq(stat(a, &st), 0);
  ck_assert_msg((st.st_mode & 07777) == 0600, "mode %o after the rewrite, want 600",
                st.st_mode & 07777);
  put(in, "[link]\n");
  ck_assert_int_eq(symlink("deck.ini", ln), 0);
  ck_assert_int_eq(fm_write_atomic(ln, "overwritten\n", inputs, &e), FM_EINPUT);
  char want[256];
  snprintf(want, sizeof want,
           "%s (output): refusing to overwrite an input file with output (input %s)", ln, in);
  ck_assert_str_eq(e.msg, want);
  get(in, buf, sizeof buf);
  ck_assert_str_eq(buf, "[link]\n");
  /* without the input listed, the link is written through, not replaced */
  ck_assert_msg(fm_write_atomic(ln, "through\n", NULL, &e) == FM_OK, "%s", e.msg);
  get(in, buf, sizeof buf);
  ck_assert_str_eq(buf, "through\n");
  struct stat ls;
  ck_assert_int_eq(lstat(ln, &ls), 0);
  ck_assert_msg(S_ISLNK(ls.st_mode), "link.ini was replaced by a file");
  unlink(ln);
  unlink(in);
  unlink(a);
  ck_assert_int_eq(rmdir(dir), 0); /* nothing else was left */
}
END_TEST

/* simulate with the hub held and an initial tip deflection, Rayleigh mass
 * damping: the text names the motion and the damping as given, the CSV
 * rendering is the history (one row per kept step), and the free vibration
 * has the frequency of the paper's no-cable link (REFERENCE.md, 1.044648 Hz,
 * 0.3 %). */
START_TEST(simulate_held_damped) {
  fm_model m = fm_test_table1(0, 12);
  fm_sim_opts o = fm_sim_opts_default();
  o.motion = fm_motion_smooth(FM_PROFILE_HOLD, 0, 0, 0);
  o.w0 = 2e-3;
  o.ray_a = 0.05;
  o.t_end = 12.0;
  fm_sim_result *r = NULL;
  fm_error e = {0};
  ck_assert_msg(fm_simulate(&m, &o, &r, &e) == FM_OK, "%s", e.msg);
  char *txt = fm_render_sim(r, NULL, &m, &o, FM_FMT_TEXT), b[256];
  ck_assert_ptr_nonnull(line_of(txt, "motion ", b, sizeof b));
  ck_assert_str_eq(b, "motion   hub held (initial tip deflection 0.002 m)");
  ck_assert_ptr_nonnull(line_of(txt, "damping ", b, sizeof b));
  ck_assert_str_eq(b, "damping  Rayleigh alpha_m = 0.05 1/s, beta_k = 0 s; modal ratio 0");
  char *csv = fm_render_sim(r, NULL, &m, &o, FM_FMT_CSV);
  ck_assert_ptr_nonnull(csv);
  ck_assert_int_eq(count_lines(csv), r->nout + 2);
  ck_assert_msg(isfinite(r->f_ident) && fabs(r->f_ident / 1.044648 - 1) < 3e-3,
                "free vibration at %.7g Hz, the paper's link 1.044648 Hz (tol 0.3 %%)", r->f_ident);
  free(txt);
  free(csv);
  fm_sim_result_free(r);
}
END_TEST

/* Output sets used out of order are refused, not half done (fm_io.h):
 * staging or committing before fm_outset_check, committing with an output
 * not staged, a figure for standard output; and what cannot be an output
 * name is refused at the check -- a loop of symlinks, "missing-dir/". */
START_TEST(outset_misuse) {
  char dir[] = "/tmp/fm-outmis-XXXXXX", a[64], l1[64], l2[64], d2[64], want[256];
  ck_assert_ptr_nonnull(mkdtemp(dir));
  snprintf(a, sizeof a, "%s/a.txt", dir);
  snprintf(l1, sizeof l1, "%s/l1", dir);
  snprintf(l2, sizeof l2, "%s/l2", dir);
  snprintf(d2, sizeof d2, "%s/missing/", dir);
  fm_error e = {0};
  fm_outset *s = fm_outset_new();
  int ia = fm_outset_output(s, a, "-o");
  ck_assert_int_eq(fm_outset_text(s, ia, "x", &e), FM_ESYS);
  ck_assert_str_eq(e.msg, "output set: output 0 staged before fm_outset_check");
  memset(&e, 0, sizeof e);
  ck_assert_int_eq(fm_outset_commit(s, &e), FM_ESYS);
  ck_assert_str_eq(e.msg, "output set: commit before fm_outset_check");
  memset(&e, 0, sizeof e);
  ck_assert_int_eq(fm_outset_check(s, &e), FM_OK);
  ck_assert_int_eq(fm_outset_commit(s, &e), FM_ESYS); /* e is clear: the check passed */
  snprintf(want, sizeof want, "%s (-o): no result was staged", a);
  ck_assert_str_eq(e.msg, want);
  ck_assert_msg(access(a, F_OK) != 0, "a.txt was created");
  fm_outset_free(s);

  memset(&e, 0, sizeof e);
  s = fm_outset_new();
  int io = fm_outset_output(s, "-", "--plot");
  ck_assert_int_eq(fm_outset_check(s, &e), FM_OK);
  ck_assert_ptr_null(fm_outset_file(s, io, &e));
  ck_assert_str_eq(e.msg, "--plot: a figure cannot go to standard output");
  fm_outset_free(s);

  ck_assert_int_eq(symlink("l2", l1), 0);
  ck_assert_int_eq(symlink("l1", l2), 0);
  const struct {
    const char *path, *why;
  } bad[] = {{l1, "Too many levels of symbolic links"}, {d2, "Is a directory"}};
  for (int i = 0; i < 2; i++) {
    memset(&e, 0, sizeof e);
    s = fm_outset_new();
    fm_outset_output(s, bad[i].path, "-o");
    ck_assert_int_eq(fm_outset_check(s, &e), FM_ESYS);
    snprintf(want, sizeof want, "%s: cannot create output: %s", bad[i].path, bad[i].why);
    ck_assert_str_eq(e.msg, want);
    fm_outset_free(s);
  }
  unlink(l1);
  unlink(l2);
  ck_assert_int_eq(rmdir(dir), 0);
}
END_TEST

/* At most 64 temporaries live at once (the registry a signal empties): the
 * 65th staged output of one set is refused with that limit, and freeing the
 * set removes the 64 made. */
START_TEST(outset_temporaries_limited) {
  char dir[] = "/tmp/fm-outlim-XXXXXX", p[64];
  ck_assert_ptr_nonnull(mkdtemp(dir));
  fm_error e = {0};
  fm_outset *s = fm_outset_new();
  int id[65];
  for (int i = 0; i < 65; i++) {
    snprintf(p, sizeof p, "%s/o%02d.txt", dir, i);
    id[i] = fm_outset_output(s, p, "-o");
  }
  ck_assert_int_eq(fm_outset_check(s, &e), FM_OK);
  for (int i = 0; i < 64; i++)
    ck_assert_msg(fm_outset_text(s, id[i], "x\n", &e) == FM_OK, "output %d: %s", i, e.msg);
  ck_assert_int_eq(fm_outset_text(s, id[64], "x\n", &e), FM_ESYS);
  ck_assert_str_eq(e.msg, "too many temporaries (at most 64)");
  fm_outset_free(s);
  ck_assert_msg(rmdir(dir) == 0, "temporaries left in %s", dir);
}
END_TEST

/* A FIFO output that became a regular file between the check and the commit
 * is not written into: the commit says so and the file keeps its content. */
START_TEST(outset_fifo_replaced) {
  char dir[] = "/tmp/fm-outfifo-XXXXXX", p[64], buf[64], want[128];
  ck_assert_ptr_nonnull(mkdtemp(dir));
  snprintf(p, sizeof p, "%s/f", dir);
  ck_assert_int_eq(mkfifo(p, 0600), 0);
  fm_error e = {0};
  fm_outset *s = fm_outset_new();
  int id = fm_outset_output(s, p, "-o");
  ck_assert_msg(fm_outset_check(s, &e) == FM_OK, "%s", e.msg);
  ck_assert_int_eq(fm_outset_text(s, id, "result\n", &e), FM_OK);
  unlink(p);
  put(p, "kept\n");
  ck_assert_int_eq(fm_outset_commit(s, &e), FM_ESYS);
  snprintf(want, sizeof want, "%s: cannot write output: no longer a device or FIFO", p);
  ck_assert_str_eq(e.msg, want);
  fm_outset_free(s);
  get(p, buf, sizeof buf);
  ck_assert_str_eq(buf, "kept\n");
  unlink(p);
  ck_assert_int_eq(rmdir(dir), 0);
}
END_TEST

/* Standard output redirected to a regular file is that file: an output
 * naming it too is refused at the check. */
START_TEST(outset_stdout_file_collides) {
  char dir[] = "/tmp/fm-outstd-XXXXXX", p[64], want[256];
  ck_assert_ptr_nonnull(mkdtemp(dir));
  snprintf(p, sizeof p, "%s/out.txt", dir);
  fflush(stdout);
  int saved = dup(STDOUT_FILENO);
  FILE *f = fopen(p, "w");
  ck_assert_ptr_nonnull(f);
  ck_assert_int_ge(dup2(fileno(f), STDOUT_FILENO), 0);
  fm_error e = {0};
  fm_outset *s = fm_outset_new();
  fm_outset_output(s, NULL, "-o");
  fm_outset_output(s, p, "--plot");
  fm_status st = fm_outset_check(s, &e);
  fm_outset_free(s);
  dup2(saved, STDOUT_FILENO);
  close(saved);
  fclose(f);
  ck_assert_int_eq(st, FM_EINPUT);
  snprintf(want, sizeof want, "standard output (-o) and %s (--plot) name the same file", p);
  ck_assert_str_eq(e.msg, want);
  unlink(p);
  ck_assert_int_eq(rmdir(dir), 0);
}
END_TEST

/* fm_outset_signals leaves a signal the caller ignores ignored (nohup) and
 * one the caller handles handled (Check's own SIGTERM handler), and is
 * idempotent; a signal it handles (SIGPIPE) removes the live temporaries and
 * still terminates the process with that signal. */
START_TEST(outset_signals) {
  struct sigaction ign, cur, term;
  memset(&ign, 0, sizeof ign);
  ign.sa_handler = SIG_IGN;
  sigemptyset(&ign.sa_mask);
  ck_assert_int_eq(sigaction(SIGHUP, &ign, NULL), 0);
  ck_assert_int_eq(sigaction(SIGTERM, NULL, &term), 0);
  fm_outset_signals();
  fm_outset_signals();
  ck_assert_int_eq(sigaction(SIGHUP, NULL, &cur), 0);
  ck_assert_msg(cur.sa_handler == SIG_IGN, "an ignored SIGHUP was taken over");
  ck_assert_int_eq(sigaction(SIGTERM, NULL, &cur), 0);
  ck_assert_msg(cur.sa_handler == term.sa_handler, "the caller's SIGTERM disposition was replaced");
  ck_assert_int_eq(sigaction(SIGPIPE, NULL, &cur), 0);
  ck_assert_msg(cur.sa_handler != SIG_DFL && cur.sa_handler != SIG_IGN,
                "SIGPIPE has no handler after fm_outset_signals");
  char dir[] = "/tmp/fm-outsig-XXXXXX", p[64];
  ck_assert_ptr_nonnull(mkdtemp(dir));
  snprintf(p, sizeof p, "%s/h.csv", dir);
  fflush(NULL);
  pid_t kid = fork();
  ck_assert_int_ge(kid, 0);
  if (kid == 0) {
    fm_error e = {0};
    fm_outset *s = fm_outset_new();
    int id = fm_outset_output(s, p, "--out");
    if (fm_outset_check(s, &e) || fm_outset_text(s, id, "t,w\n0,0\n", &e))
      _exit(3);
    raise(SIGPIPE);
    _exit(4);
  }
  int ws = 0;
  ck_assert_int_eq(waitpid(kid, &ws, 0), kid);
  ck_assert_msg(WIFSIGNALED(ws) && WTERMSIG(ws) == SIGPIPE, "child status %#x, want SIGPIPE", ws);
  ck_assert_msg(rmdir(dir) == 0, "a temporary survived SIGPIPE in %s", dir);
}
END_TEST

/* PNG signature, width and height of path (0 when it is no PNG). */
static int png_size(const char *path, uint32_t *w, uint32_t *h) {
  unsigned char b[24];
  FILE *f = fopen(path, "rb");
  if (!f)
    return 0;
  size_t k = fread(b, 1, sizeof b, f);
  fclose(f);
  if (k != sizeof b || memcmp(b, "\x89PNG\r\n\x1a\n", 8) || memcmp(b + 12, "IHDR", 4))
    return 0;
  *w = (uint32_t)b[16] << 24 | (uint32_t)b[17] << 16 | (uint32_t)b[18] << 8 | b[19];
  *h = (uint32_t)b[20] << 24 | (uint32_t)b[21] << 16 | (uint32_t)b[22] << 8 | b[23];
  return 1;
}

/* fm_plot (fm_plot.h): an extension other than .png or .svg and a missing
 * directory are refused by message; a plotting module named by
 * FLEXMODAL_PLOT_MODULE that is no plotting module is passed over for the
 * build's own; and a panel with points that cannot be drawn (NaN, x <= 0 on
 * a log axis), a flat series and a single point is still drawn as a PNG of
 * the size asked. */
START_TEST(plot_edges) {
  char dir[] = "/tmp/fm-plot-XXXXXX", png[64], bad[64], none[80], mod[64], want[160];
  ck_assert_ptr_nonnull(mkdtemp(dir));
  snprintf(png, sizeof png, "%s/p.png", dir);
  snprintf(bad, sizeof bad, "%s/p.pdf", dir);
  snprintf(none, sizeof none, "%s/missing/p.png", dir);
  snprintf(mod, sizeof mod, "%s/not-a-module.so", dir);
  put(mod, "not an ELF file\n");
  setenv("FLEXMODAL_PLOT_MODULE", mod, 1);
  const double x[4] = {1, 2, NAN, 4}, y[4] = {3, NAN, 1, 2}, fx[3] = {-1, 1, 10}, fy[3] = {2, 2, 2},
               px[1] = {5}, py[1] = {7};
  const fm_series s1[2] = {{"with gaps", 4, x, y, 0}, {"flat", 3, fx, fy, 1}};
  const fm_series s2[1] = {{"one point", 1, px, py, 0}};
  const fm_panel pan[2] = {{"log x, gaps and a flat line", "x", "y", 1, 0, 0, NULL, 2, s1},
                           {"a single point", "x", "y", 0, 0, 0, NULL, 1, s2}};
  fm_error e = {0};
  ck_assert_int_eq(fm_plot(bad, pan, 2, 2, 640, 320, &e), FM_EINPUT);
  snprintf(want, sizeof want, "%s: plots are .png or .svg", bad);
  ck_assert_str_eq(e.msg, want);
  memset(&e, 0, sizeof e);
  ck_assert_int_eq(fm_plot(none, pan, 2, 2, 640, 320, &e), FM_ESYS);
  snprintf(want, sizeof want, "%s: cannot write the plot: No such file or directory", none);
  ck_assert_str_eq(e.msg, want);
  memset(&e, 0, sizeof e);
  ck_assert_msg(fm_plot(png, pan, 2, 2, 640, 320, &e) == FM_OK, "%s", e.msg);
  uint32_t w = 0, h = 0;
  ck_assert_msg(png_size(png, &w, &h) && w == 640 && h == 320, "p.png: %ux%u", w, h);
  unsetenv("FLEXMODAL_PLOT_MODULE");
  unlink(png);
  unlink(mod);
  ck_assert_msg(rmdir(dir) == 0, "a temporary was left in %s", dir);
}
END_TEST

/* What cannot be an output at all: a name under a regular file (ENOTDIR) is
 * FM_ESYS, a socket FM_EINPUT, both before anything is created. */
START_TEST(outset_not_outputs) {
  char dir[] = "/tmp/fm-outnot-XXXXXX", f[64], under[80], sock[64], want[200];
  ck_assert_ptr_nonnull(mkdtemp(dir));
  snprintf(f, sizeof f, "%s/file", dir);
  snprintf(under, sizeof under, "%s/file/x.txt", dir);
  snprintf(sock, sizeof sock, "%s/sock", dir);
  put(f, "x");
  fm_error e = {0};
  fm_outset *s = fm_outset_new();
  fm_outset_output(s, under, "-o");
  ck_assert_int_eq(fm_outset_check(s, &e), FM_ESYS);
  snprintf(want, sizeof want, "%s: cannot create output: Not a directory", under);
  ck_assert_str_eq(e.msg, want);
  fm_outset_free(s);
  int fd = socket(AF_UNIX, SOCK_STREAM, 0);
  ck_assert_int_ge(fd, 0);
  struct sockaddr_un sa = {.sun_family = AF_UNIX};
  snprintf(sa.sun_path, sizeof sa.sun_path, "%s", sock);
  ck_assert_int_eq(bind(fd, (struct sockaddr *)&sa, sizeof sa), 0);
  memset(&e, 0, sizeof e);
  s = fm_outset_new();
  fm_outset_output(s, sock, "--out");
  ck_assert_int_eq(fm_outset_check(s, &e), FM_EINPUT);
  snprintf(want, sizeof want, "%s (--out): refusing to write into a socket", sock);
  ck_assert_str_eq(e.msg, want);
  fm_outset_free(s);
  close(fd);
  unlink(sock);
  unlink(f);
  ck_assert_int_eq(rmdir(dir), 0);
}
END_TEST

static Suite *make(void) {
  Suite *s = suite_create("writers");
  TCase *tc = tcase_create("writers");
  tcase_set_timeout(tc, 120);
  tcase_add_test(tc, fit_csv_and_text);
  tcase_add_test(tc, fit_not_identifiable_rendered);
  tcase_add_test(tc, link_pinned_free_csv);
  tcase_add_test(tc, link_csv_json_agree);
  tcase_add_test(tc, converge_csv_json_agree);
  tcase_add_test(tc, modal_csv_json_text_agree);
  tcase_add_test(tc, shapes_text_json_agree);
  tcase_add_test(tc, identify_csv_json_agree);
  tcase_add_test(tc, simulate_history_csv);
  tcase_add_test(tc, plant_csv_json_agree);
  tcase_add_test(tc, gap_csv);
  tcase_add_test(tc, link_flexible_rigid_column);
  tcase_add_test(tc, gap_study_inputs);
  tcase_add_test(tc, gap_reference_refused);
  tcase_add_test(tc, write_atomic);
  tcase_add_test(tc, simulate_held_damped);
  tcase_add_test(tc, outset_misuse);
  tcase_add_test(tc, outset_temporaries_limited);
  tcase_add_test(tc, outset_fifo_replaced);
  tcase_add_test(tc, outset_stdout_file_collides);
  tcase_add_test(tc, outset_signals);
  tcase_add_test(tc, plot_edges);
  tcase_add_test(tc, outset_not_outputs);
  suite_add_tcase(s, tc);
  return s;
}

FM_RUN_SUITE(make)

/* gap_write.c -- the gap study's inputs (the paper's decks and Sect. 6
 * measurements), its report and its figure (fm_gapio.h). */
#include "fm_gapio.h"
#include "fm_plot.h"
#include "io_internal.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The "experiment" rows of the reference data (kind,case,mode,value,...). */
static fm_status read_measured(const char *path, double m[FM_GAP_CASES][2], fm_error *err) {
  FILE *f = fopen(path, "r");
  if (!f)
    return fm_fail(err, FM_EINPUT, "%s: cannot open the reference data", path);
  char line[512];
  int lineno = 0;
  fm_status st = FM_OK;
  int got;
  while (!st && (got = fm_text_line(f, line, sizeof line, path, &lineno, err)) != 0) {
    if (got < 0) {
      st = err->status;
      break;
    }
    char kind[32], cas[64], val[32];
    int mode;
    if (line[0] == '#' || !line[0] || !strncmp(line, "kind,", 5))
      continue;
    if (sscanf(line, "%31[^,],%63[^,],%d,%31[^,]", kind, cas, &mode, val) != 4) {
      st = fm_fail(err, FM_EINPUT, "%s:%d: expected kind,case,mode,value,...", path, lineno);
      break;
    }
    if (strcmp(kind, "experiment"))
      continue;
    double x = 0.0;
    if (fm_parse_number(val, &x) || !(x > 0.0)) {
      char q[FM_QUOTE_SIZE];
      st = fm_fail(err, FM_EINPUT, "%s:%d: '%s' is not a frequency > 0", path, lineno,
                   fm_quote(q, sizeof q, val));
      break;
    }
    for (int k = 0; k < FM_GAP_CASES; k++)
      if (!strcmp(cas, FM_GAP_CASE[k]) && mode >= 1 && mode <= 2)
        m[k][mode - 1] = x;
  }
  if (!st && ferror(f))
    st = fm_fail(err, FM_EINPUT, "%s: read error", path);
  fclose(f);
  return st;
}

fm_status fm_gap_inputs(const char *meshes_dir, const char *ref_csv, fm_link links[FM_GAP_CASES],
                        double measured[FM_GAP_CASES][2], fm_error *err) {
  fm_deck *d = malloc(sizeof *d);
  if (!d)
    return fm_fail(err, FM_ESYS, "out of memory");
  fm_status st = FM_OK;
  for (int k = 0; k < FM_GAP_CASES && !st; k++) {
    char path[4200];
    snprintf(path, sizeof path, "%s/%s.ini", meshes_dir, FM_GAP_CASE[k]);
    if (!(st = fm_deck_read(path, d, err)))
      links[k] = d->link;
    measured[k][0] = measured[k][1] = NAN;
  }
  free(d);
  return st ? st : read_measured(ref_csv, measured, err);
}

/* ---- report ---------------------------------------------------------- */

static const char *const EFFECT[] = {"paper", "t0", "kt", "ey", "ex", "fit"};

static void num_or_null(cJSON *o, const char *k, double v) {
  if (isfinite(v))
    cJSON_AddNumberToObject(o, k, v);
  else
    cJSON_AddNullToObject(o, k);
}

/* Every case's rows (the effects one at a time), for the JSON "rows" of
 * each case and the CSV; the case and its measurements are the CSV's. */
static const fm_col ROW_COLS[] = {
    {"case", FM_COL_STR, "%s", FM_COL_CSV, 0, NULL, NULL, 0},
    {"effect", FM_COL_STR, "%s", FM_COL_BOTH, 0, NULL, NULL, 0},
    {"value", FM_COL_NUM, "%.10g", FM_COL_BOTH, 0, NULL, NULL, 0},
    {"label", FM_COL_STR, "\"%s\"", FM_COL_BOTH, 0, NULL, NULL, 0},
    {"fe_f1", FM_COL_NUM, "%.10g", FM_COL_BOTH, 0, NULL, NULL, 0},
    {"exact_f1", FM_COL_NUM, "%.10g", FM_COL_BOTH, 0, NULL, NULL, 0},
    {"change_f1_pct", FM_COL_NUM, "%.6g", FM_COL_BOTH, 0, NULL, NULL, 0},
    {"fe_f2", FM_COL_NUM, "%.10g", FM_COL_BOTH, 0, NULL, NULL, 0},
    {"exact_f2", FM_COL_NUM, "%.10g", FM_COL_BOTH, 0, NULL, NULL, 0},
    {"change_f2_pct", FM_COL_NUM, "%.6g", FM_COL_BOTH, 0, NULL, NULL, 0},
    {"exact_ok", FM_COL_BOOL, "%d", FM_COL_BOTH, 0, NULL, NULL, 0},
    {"measured_f1", FM_COL_NUM, "%.6g", FM_COL_CSV, 0, NULL, NULL, 0},
    {"measured_f2", FM_COL_NUM, "%.6g", FM_COL_CSV, 0, NULL, NULL, 0},
};

static fm_out_table *rows_table(const fm_gap_result *r) {
  int n = 0;
  for (int k = 0; k < FM_GAP_CASES; k++)
    n += r->c[k].nrows;
  fm_out_table *t = fm_out_table_new(ROW_COLS, (int)(sizeof ROW_COLS / sizeof ROW_COLS[0]), n);
  for (int k = 0, i0 = 0; t && k < FM_GAP_CASES; i0 += r->c[k++].nrows)
    for (int i = 0; i < r->c[k].nrows; i++) {
      const fm_gap_row *w = &r->c[k].rows[i];
      fm_cell *c = fm_out_row(t, i0 + i);
      c[0].s = r->c[k].name;
      c[1].s = EFFECT[w->effect];
      c[2].x = w->value;
      c[3].s = w->label;
      for (int j = 0; j < 2; j++) {
        c[4 + 3 * j].x = w->fe[j];
        c[5 + 3 * j].x = w->ex[j];
        c[6 + 3 * j].x = w->change[j];
        c[11 + j].x = r->c[k].measured[j];
      }
      c[10].x = w->exact_ok;
    }
  return t;
}

static char *gap_json(const fm_gap_result *r) {
  fm_out_table *rt = rows_table(r);
  if (!rt)
    return NULL;
  cJSON *root = cJSON_CreateObject();
  int r0 = 0; /* the case's first row in rt */
  cJSON_AddStringToObject(root, "flexmodal", FM_VERSION);
  cJSON_AddStringToObject(root, "command", "gap");
  cJSON_AddNumberToObject(root, "elements", FM_GAP_ELEMENTS);
  cJSON_AddNumberToObject(root, "fe_exact_tol", FM_GAP_TOL);
  cJSON_AddNumberToObject(root, "fe_exact_flags", r->nflag);
  cJSON *cs = cJSON_AddArrayToObject(root, "cases");
  for (int k = 0; k < FM_GAP_CASES; k++) {
    const fm_gap_case *c = &r->c[k];
    cJSON *o = cJSON_CreateObject(), *rows = NULL;
    cJSON_AddStringToObject(o, "case", c->name);
    cJSON_AddNumberToObject(o, "ei", c->ei);
    num_or_null(o, "t0_crit", c->t0_crit);
    num_or_null(o, "measured_f1", c->measured[0]);
    num_or_null(o, "measured_f2", c->measured[1]);
    rows = fm_out_table_json(rt, r0, r0 + c->nrows);
    r0 += c->nrows;
    if (!rows || !cJSON_AddItemToObject(o, "rows", rows)) {
      cJSON_Delete(rows);
      cJSON_Delete(o);
      fm_out_table_free(rt);
      cJSON_Delete(root);
      return NULL;
    }
    if (c->fit.npar) {
      cJSON *fo = cJSON_AddObjectToObject(o, "fit");
      cJSON_AddBoolToObject(fo, "identifiable", c->fit.identifiable);
      for (int j = 0; j < c->fit.npar; j++) {
        cJSON *p = cJSON_AddObjectToObject(fo, fm_fit_param_name(c->fit.par[j]));
        cJSON_AddNumberToObject(p, "estimate", c->fit.est[j]);
        num_or_null(p, "se", c->fit.se[j]);
        num_or_null(p, "se_prior", c->fit.se_prior[j]);
        cJSON_AddBoolToObject(p, "at_bound", c->fit.at_bound[j] != 0);
      }
      cJSON_AddNumberToObject(fo, "sum_r2", c->fit.cost);
    }
    cJSON_AddItemToArray(cs, o);
  }
  fm_out_table_free(rt);
  return fm_json_finish(root);
}

static void gap_text(FILE *f, const fm_gap_result *r) {
  fprintf(f,
          "flexmodal %s experimental-gap study: modes 1-2 of the paper's links under each "
          "effect alone\n",
          FM_VERSION);
  fprintf(f,
          "FE on %d elements beside the exact (dynamic stiffness) values; change against "
          "the paper's model; measured: Sect. 6\n",
          FM_GAP_ELEMENTS);
  for (int k = 0; k < FM_GAP_CASES; k++) {
    const fm_gap_case *c = &r->c[k];
    fprintf(f, "\n%s (EI = %.6g N m^2", c->name, c->ei);
    if (isfinite(c->t0_crit))
      fprintf(f, ", critical pre-tension Tcr = %.6g N", c->t0_crit);
    fprintf(f, ")\n%-40s %10s %10s %8s %10s %10s %8s %s\n", "model", "f1 FE", "f1 exact", "df1 %",
            "f2 FE", "f2 exact", "df2 %", "");
    for (int i = 0; i < c->nrows; i++) {
      const fm_gap_row *w = &c->rows[i];
      fprintf(f, "%-40s %10.5f %10.5f %+8.2f %10.5f %10.5f %+8.2f %s\n", w->label, w->fe[0],
              w->ex[0], w->change[0], w->fe[1], w->ex[1], w->change[1],
              w->exact_ok ? "" : "FE/EXACT DISAGREE");
    }
    fprintf(f, "%-40s", "measured (Sect. 6)");
    for (int j = 0; j < 2; j++) {
      if (isfinite(c->measured[j]))
        fprintf(f, " %10.3f %10s %+8.2f", c->measured[j], "",
                100.0 * (c->measured[j] - c->rows[0].fe[j]) / c->rows[0].fe[j]);
      else
        fprintf(f, " %10s %10s %8s", "-", "", "");
    }
    fprintf(f, "\n");
    const fm_fit_result *q = &c->fit;
    if (q->npar) {
      fprintf(f, "fit to the measured modes:");
      for (int j = 0; j < q->npar; j++)
        fprintf(f, " %s = %.4g +- %.2g (a priori, sigma = %g) %s%s", fm_fit_param_name(q->par[j]),
                q->est[j], q->se_prior[j], q->sigma, fm_fit_param_unit(q->par[j]),
                q->at_bound[j] ? " AT BOUND" : "");
      fprintf(f, "; sum r^2 = %.3g%s\n", q->cost, q->identifiable ? "" : "; NOT IDENTIFIABLE");
    }
  }
  if (r->nflag)
    fprintf(f, "\n%d row(s): FE and exact disagree beyond %.0e\n", r->nflag, FM_GAP_TOL);
  else
    fprintf(f, "\nall rows: FE and exact agree to %.0e\n", FM_GAP_TOL);
}

char *fm_render_gap(const fm_gap_result *r, fm_format fmt) {
  if (fmt == FM_FMT_JSON)
    return gap_json(r);
  char *buf = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&buf, &len);
  if (!f)
    return NULL;
  if (fmt == FM_FMT_CSV) {
    fm_out_table *rt = rows_table(r);
    if (!rt) {
      fclose(f);
      free(buf);
      return NULL;
    }
    fm_out_table_csv(f, rt);
    fm_out_table_free(rt);
  } else {
    gap_text(f, r);
  }
  return fm_memstream_finish(f, &buf);
}

/* ---- figure ---------------------------------------------------------- */

#define NSER 6 /* kt, ey, ex, measured, fit, T0 */

/* f1 of the paper's model (step 0) and of effect e's steps into x, y. */
static int effect_points(const fm_gap_case *c, fm_gap_effect e, double *x, double *y) {
  int n = 0;
  x[n] = 0.0, y[n++] = c->rows[0].fe[0];
  for (int i = 0; i < c->nrows; i++)
    if (c->rows[i].effect == e)
      x[n] = c->rows[i].level, y[n++] = c->rows[i].fe[0];
  return n;
}

fm_status fm_plot_gap(const fm_gap_result *r, const char *path, fm_error *err) {
  /* the same colour for each in every panel: T0 (cables only) comes last */
  static const char *const LAB[NSER] = {"kt 1e3..10", "ey 5-20 mm", "ex 10, 20 mm",
                                        "measured",   "fit",        "T0 .1-.9 Tcr"};
  static const fm_gap_effect EFF[3] = {FM_GAP_KT, FM_GAP_EY, FM_GAP_EX};
  static const char *const TITLE[FM_GAP_CASES] = {
      "steel, no cable: f#d1#u [Hz]", "steel, cables: f#d1#u [Hz]", "copper, no cable: f#d1#u [Hz]",
      "copper, cables: f#d1#u [Hz]"};
  double x[FM_GAP_CASES][NSER][FM_GAP_MAX_ROWS], y[FM_GAP_CASES][NSER][FM_GAP_MAX_ROWS];
  fm_series s[FM_GAP_CASES][NSER];
  fm_panel pan[FM_GAP_CASES];
  for (int k = 0; k < FM_GAP_CASES; k++) {
    const fm_gap_case *c = &r->c[k];
    int ns = 0;
    for (int e = 0; e < 3; e++, ns++)
      s[k][ns] =
          (fm_series){LAB[ns], effect_points(c, EFF[e], x[k][ns], y[k][ns]), x[k][ns], y[k][ns], 0};
    x[k][ns][0] = -0.3, x[k][ns][1] = 5.3;
    y[k][ns][0] = y[k][ns][1] = c->measured[0];
    s[k][ns] = (fm_series){LAB[ns], isfinite(c->measured[0]) ? 2 : 0, x[k][ns], y[k][ns], 1};
    ns++;
    const fm_gap_row *last = &c->rows[c->nrows - 1];
    x[k][ns][0] = 5.0, y[k][ns][0] = last->fe[0];
    s[k][ns] = (fm_series){LAB[ns], last->effect == FM_GAP_FIT, x[k][ns], y[k][ns], 0};
    ns++;
    if (c->cable) {
      s[k][ns] = (fm_series){LAB[ns], effect_points(c, FM_GAP_T0, x[k][ns], y[k][ns]), x[k][ns],
                             y[k][ns], 0};
      ns++;
    }
    pan[k] = (fm_panel){
        TITLE[k], "effect step (0: the paper's model; the fit at 5)", "", 0, 0, 0, NULL, ns, s[k]};
  }
  return fm_plot(path, pan, FM_GAP_CASES, 2, 1400, 1000, err);
}

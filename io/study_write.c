/* study_write.c -- studies as text, JSON, CSV, VTK and figures (fm_studyio.h). */
#include "fm_plot.h"
#include "fm_studyio.h"
#include "io_internal.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void num_or_null(cJSON *o, const char *k, double v) {
  if (isfinite(v))
    cJSON_AddNumberToObject(o, k, v);
  else
    cJSON_AddNullToObject(o, k);
}

/* ------------------------------------------------------------ converge */

/* A converge row: one mesh's one mode (JSON: meshes[].modes[]). */
static const fm_col CONV_COLS[] = {
    {"elements", FM_COL_INT, "%d", FM_COL_CSV, 0, NULL, NULL, 0},
    {"mode", FM_COL_INT, "%d", FM_COL_BOTH, 0, NULL, NULL, 0},
    {"fe_hz", FM_COL_NUM, "%.17g", FM_COL_BOTH, 0, NULL, NULL, 0},
    {"exact_hz", FM_COL_NUM, "%.17g", FM_COL_CSV, 0, NULL, NULL, 0},
    {"rel_err", FM_COL_NUM, "%.4e", FM_COL_BOTH, 0, NULL, NULL, 0},
    {"err_est", FM_COL_NUM, "%.4e", FM_COL_BOTH, 1, NULL, NULL, 0},
    {"order", FM_COL_NUM, "%.4f", FM_COL_BOTH, 1, NULL, NULL, 0},
    {"roundoff", FM_COL_BOOL, "%d", FM_COL_BOTH, 0, NULL, NULL, 0},
};

static fm_out_table *converge_table(const fm_converge_result *r) {
  const int k = r->nmodes;
  fm_out_table *t = fm_out_table_new(CONV_COLS, sizeof CONV_COLS / sizeof CONV_COLS[0],
                                     r->nmeshes * k);
  for (int q = 0; t && q < t->nrow; q++) {
    const double v[] = {(double)r->elements[q / k], q % k + 1, r->hz[q], r->exact_hz[q % k],
                        r->err[q], r->est[q], r->order[q], r->roundoff[q]};
    fm_cell *c = fm_out_row(t, q);
    for (int j = 0; j < t->ncol; j++)
      c[j].x = v[j];
  }
  return t;
}

char *fm_render_converge(const fm_converge_result *r, const char *deck, fm_format fmt) {
  const int nm = r->nmeshes, k = r->nmodes;
  if (fmt == FM_FMT_JSON) {
    fm_out_table *t = converge_table(r);
    if (!t)
      return NULL;
    cJSON *root = cJSON_CreateObject();
    cJSON_AddStringToObject(root, "flexmodal", FM_VERSION);
    cJSON_AddStringToObject(root, "command", "converge");
    if (deck)
      cJSON_AddStringToObject(root, "deck", deck);
    cJSON_AddStringToObject(root, "reference", r->reference);
    if (r->seg0) {
      cJSON *sg = cJSON_AddArrayToObject(root, "first_mesh_segment_elements");
      for (int s = 0; s < r->nseg; s++)
        cJSON_AddItemToArray(sg, cJSON_CreateNumber((double)r->seg0[s]));
    }
    cJSON *ex = cJSON_AddArrayToObject(root, "exact_hz");
    for (int j = 0; j < k; j++)
      cJSON_AddItemToArray(ex, cJSON_CreateNumber(r->exact_hz[j]));
    cJSON *meshes = cJSON_AddArrayToObject(root, "meshes");
    for (int i = 0; i < nm; i++) {
      cJSON *o = cJSON_CreateObject();
      cJSON_AddItemToObject(o, "modes", fm_out_table_json(t, i * k, (i + 1) * k));
      cJSON_AddNumberToObject(o, "elements", (double)r->elements[i]);
      cJSON_AddItemToArray(meshes, o);
    }
    fm_out_table_free(t);
    cJSON_AddNumberToObject(root, "tolerance", r->tol);
    cJSON_AddNumberToObject(root, "recommended_elements", (double)r->recommended);
    cJSON_AddNumberToObject(root, "predicted_elements", (double)r->predicted);
    return fm_json_finish(root);
  }
  char *buf = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&buf, &len);
  if (!f)
    return NULL;
  if (fmt == FM_FMT_CSV) {
    fm_out_table *t = converge_table(r);
    if (t)
      fm_out_table_csv(f, t);
    fm_out_table_free(t);
    return t ? fm_memstream_finish(f, &buf) : (fclose(f), free(buf), NULL);
  }
  fprintf(f, "flexmodal %s mesh convergence%s%s\n", FM_VERSION, deck ? " of " : "",
          deck ? deck : "");
  fprintf(f, "relative error |FE - exact| / exact per mode (exact: %s), "
             "observed order log2(e_N/2 / e_N)\n",
          r->reference);
  if (r->seg0 && r->nseg > 1) {
    fprintf(f, "elements: all %d segments together; the first mesh has ", r->nseg);
    for (int s = 0; s < r->nseg; s++)
      fprintf(f, "%s%ld", s ? " + " : "", r->seg0[s]);
    fprintf(f, ", each further one doubles every segment\n");
  }
  fprintf(f, "\n%10s", "elements");
  for (int j = 0; j < k; j++)
    fprintf(f, "   mode %d error  order", j + 1);
  fprintf(f, "\n");
  int any_round = 0;
  for (int i = 0; i < nm; i++) {
    fprintf(f, "%10ld", r->elements[i]);
    for (int j = 0; j < k; j++) {
      size_t q = (size_t)i * (size_t)k + (size_t)j;
      if (!(r->exact_hz[j] > 0.0))
        fprintf(f, "   %10s  %6s", "rigid", "-");
      else if ((any_round |= r->roundoff[q], isfinite(r->order[q])))
        fprintf(f, "   %10.2e%c %6.2f", r->err[q], r->roundoff[q] ? '*' : ' ', r->order[q]);
      else
        fprintf(f, "   %10.2e%c %6s", r->err[q], r->roundoff[q] ? '*' : ' ', "-");
    }
    fprintf(f, "\n");
  }
  if (any_round)
    fprintf(f, "\n* round-off level: the error is within 2x of the solver's round-off floor; "
               "refining further does not help and the order is not meaningful there\n");
  if (r->recommended)
    fprintf(f, "\nsmallest mesh here meeting tol %.1e for all %d modes: %ld elements\n", r->tol,
            k, r->recommended);
  else
    fprintf(f, "\nno mesh here meets tol %.1e for all %d modes\n", r->tol, k);
  if (r->predicted)
    fprintf(f, "O(h^4) prediction for tol %.1e: %ld elements\n", r->tol, r->predicted);
  return fm_memstream_finish(f, &buf);
}

fm_status fm_plot_converge(const fm_converge_result *r, const char *path, fm_error *err) {
  const int nm = r->nmeshes, k = r->nmodes;
  fm_series *s = calloc((size_t)k + 2, sizeof *s);
  double *x = malloc((size_t)nm * sizeof *x), *y = malloc((size_t)(k + 2) * (size_t)nm * sizeof *y);
  char(*lab)[32] = malloc((size_t)(k + 2) * sizeof *lab);
  fm_status st = FM_OK;
  if (!s || !x || !y || !lab) {
    st = fm_fail(err, FM_ESYS, "out of memory");
    goto done;
  }
  for (int i = 0; i < nm; i++)
    x[i] = (double)r->elements[i];
  for (int j = 0; j < k; j++) {
    for (int i = 0; i < nm; i++)
      y[(size_t)j * (size_t)nm + (size_t)i] = r->err[(size_t)i * (size_t)k + (size_t)j];
    snprintf(lab[j], sizeof lab[j], "mode %d", j + 1);
    s[j] = (fm_series){lab[j], nm, x, y + (size_t)j * (size_t)nm, 0};
  }
  /* O(h^4) guide a decade under mode 1, and the solver's round-off floor */
  double *g = y + (size_t)k * (size_t)nm, *fl = g + nm;
  int j0 = 0; /* the first elastic mode (a free hub's mode 1 is rigid) */
  while (j0 + 1 < k && !(r->exact_hz[j0] > 0.0))
    j0++;
  for (int i = 0; i < nm; i++) {
    g[i] = 0.1 * r->err[j0] * pow(x[0] / x[i], 4.0);
    fl[i] = r->floor[(size_t)i * (size_t)k + (size_t)j0];
  }
  snprintf(lab[k], sizeof lab[k], "O(h#u4#d) guide");
  s[k] = (fm_series){lab[k], nm, x, g, 1};
  snprintf(lab[k + 1], sizeof lab[k + 1], "round-off floor");
  s[k + 1] = (fm_series){lab[k + 1], nm, x, fl, 1};
  char title[96];
  snprintf(title, sizeof title, "Mesh convergence against the %s", r->reference);
  fm_panel p = {title, "elements N",
                "relative error of the frequency", 1, 1, 0, NULL, k + 2, s};
  st = fm_plot(path, &p, 1, 1, 900, 650, err);
done:
  free(s);
  free(x);
  free(y);
  free(lab);
  return st;
}

/* --------------------------------------------------------------- sweep */

static const char *sweep_name(const fm_sweep_data *s) {
  return s->lp ? s->lp->name : fm_param_name(s->param);
}

static const char *sweep_status(const fm_sweep_data *s, int i) {
  static const char *const NAME[3] = {"ok", "buckled", "check_failed"};
  return s->status ? NAME[s->status[i]] : "ok";
}

/* A sweep's CSV row: one value's one mode; a buckled value's frequencies
 * are empty.  The physical sweeps (lp) name the reference exact_hz and add
 * the status. */
static const fm_col SWEEP_COLS[2][6] = {
    {{"param", FM_COL_STR, "%s", FM_COL_CSV, 0, NULL, NULL, 0},
     {"value", FM_COL_NUM, "%.10g", FM_COL_CSV, 0, NULL, NULL, 0},
     {"mode", FM_COL_INT, "%d", FM_COL_CSV, 0, NULL, NULL, 0},
     {"fe_hz", FM_COL_NUM, "%.12g", FM_COL_CSV, 0, NULL, NULL, 0},
     {"analytic_hz", FM_COL_NUM, "%.12g", FM_COL_CSV, 0, NULL, NULL, 0}},
    {{"param", FM_COL_STR, "%s", FM_COL_CSV, 0, NULL, NULL, 0},
     {"value", FM_COL_NUM, "%.10g", FM_COL_CSV, 0, NULL, NULL, 0},
     {"mode", FM_COL_INT, "%d", FM_COL_CSV, 0, NULL, NULL, 0},
     {"fe_hz", FM_COL_NUM, "%.12g", FM_COL_CSV, 1, NULL, NULL, 0},
     {"exact_hz", FM_COL_NUM, "%.12g", FM_COL_CSV, 1, NULL, NULL, 0},
     {"status", FM_COL_STR, "%s", FM_COL_CSV, 0, NULL, NULL, 0}},
};

static char *sweep_csv(FILE *f, char **buf, const fm_sweep_data *sw, int ns) {
  const int ext = ns > 0 && sw[0].lp, nc = ext ? 6 : 5;
  const fm_col *col = SWEEP_COLS[ext];
  fm_out_csv_head(f, col, nc);
  for (int q = 0; q < ns; q++) {
    const fm_sweep_data *s = &sw[q];
    for (int i = 0; i < s->nv; i++) {
      int buckled = s->status && s->status[i] == FM_SWEEP_BUCKLED;
      for (int j = 0; j < s->nmodes; j++) {
        size_t o = (size_t)i * (size_t)s->nmodes + (size_t)j;
        fm_cell row[6] = {{0, sweep_name(s)},
                          {s->values[i], NULL},
                          {j + 1, NULL},
                          {buckled ? NAN : s->fe_hz[o], NULL},
                          {buckled ? NAN : s->an_hz[o], NULL},
                          {0, sweep_status(s, i)}};
        fm_out_csv_row(f, col, nc, row);
      }
    }
  }
  return fm_memstream_finish(f, buf);
}

char *fm_render_sweep(const fm_sweep_data *sw, int ns, const char *deck, fm_format fmt) {
  if (fmt == FM_FMT_JSON) {
    cJSON *root = cJSON_CreateObject(), *arr = cJSON_AddArrayToObject(root, "sweeps");
    cJSON_AddStringToObject(root, "flexmodal", FM_VERSION);
    cJSON_AddStringToObject(root, "command", "sweep");
    if (deck)
      cJSON_AddStringToObject(root, "deck", deck);
    for (int q = 0; q < ns; q++) {
      const fm_sweep_data *s = &sw[q];
      cJSON *o = cJSON_CreateObject(), *pts = cJSON_AddArrayToObject(o, "points");
      cJSON_AddStringToObject(o, "param", sweep_name(s));
      for (int i = 0; i < s->nv; i++) {
        cJSON *pt = cJSON_CreateObject(), *fe = cJSON_AddArrayToObject(pt, "fe_hz");
        cJSON *an = cJSON_AddArrayToObject(pt, s->lp ? "exact_hz" : "analytic_hz");
        cJSON_AddNumberToObject(pt, "value", s->values[i]);
        if (s->lp) {
          cJSON_AddStringToObject(pt, "status", sweep_status(s, i));
          num_or_null(pt, "critical_pretension", s->t0_crit[i]);
        }
        for (int j = 0; j < s->nmodes; j++) {
          double vf = s->fe_hz[(size_t)i * (size_t)s->nmodes + (size_t)j];
          double va = s->an_hz[(size_t)i * (size_t)s->nmodes + (size_t)j];
          cJSON_AddItemToArray(fe, isfinite(vf) ? cJSON_CreateNumber(vf) : cJSON_CreateNull());
          cJSON_AddItemToArray(an, isfinite(va) ? cJSON_CreateNumber(va) : cJSON_CreateNull());
        }
        cJSON_AddItemToArray(pts, pt);
      }
      cJSON_AddItemToArray(arr, o);
    }
    return fm_json_finish(root);
  }
  char *buf = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&buf, &len);
  if (!f)
    return NULL;
  if (fmt == FM_FMT_CSV)
    return sweep_csv(f, &buf, sw, ns);
  if (ns > 0 && sw[0].lp)
    fprintf(f, "flexmodal %s sweep%s%s (FE frequencies, Hz, beside the exact dynamic stiffness "
               "in JSON and CSV; the others at the deck's values)\n",
            FM_VERSION, deck ? " of " : "", deck ? deck : "");
  else
    fprintf(f, "flexmodal %s sweep%s%s (FE frequencies, Hz; the others at the deck's values)\n",
            FM_VERSION, deck ? " of " : "", deck ? deck : "");
  for (int q = 0; q < ns; q++) {
    const fm_sweep_data *s = &sw[q];
    int wn = (int)strlen(sweep_name(s)) > 14 ? (int)strlen(sweep_name(s)) : 14;
    fprintf(f, "\n%*s", wn, sweep_name(s));
    for (int j = 0; j < s->nmodes; j++)
      fprintf(f, "  %12s%d", "mode ", j + 1);
    fprintf(f, "\n");
    for (int i = 0; i < s->nv; i++) {
      fprintf(f, "%*.6g", wn, s->values[i]);
      if (s->status && s->status[i] == FM_SWEEP_BUCKLED) {
        fprintf(f, "  buckled: the pre-tension is above the critical %.6g N\n", s->t0_crit[i]);
        continue;
      }
      for (int j = 0; j < s->nmodes; j++)
        fprintf(f, "  %13.6g", s->fe_hz[(size_t)i * (size_t)s->nmodes + (size_t)j]);
      fprintf(f, "%s\n", s->status && s->status[i] == FM_SWEEP_CHECK_FAILED
                              ? "  (check failed)" : "");
    }
  }
  return fm_memstream_finish(f, &buf);
}

fm_status fm_plot_sweep(const fm_sweep_data *sw, int ns, const char *path, fm_error *err) {
  fm_panel *p = calloc((size_t)ns, sizeof *p);
  fm_series *s = calloc((size_t)ns * 3, sizeof *s);
  char titles[FM_NPARAM][64];
  double *y = NULL;
  size_t tot = 0;
  for (int q = 0; q < ns; q++)
    tot += (size_t)sw[q].nv * 3;
  y = malloc(tot * sizeof *y);
  static const char *const LAB[3] = {"mode 1", "mode 2", "mode 3"};
  fm_status st = FM_OK;
  if (!p || !s || !y) {
    st = fm_fail(err, FM_ESYS, "out of memory");
    goto done;
  }
  size_t off = 0;
  for (int q = 0; q < ns; q++) {
    const fm_sweep_data *d = &sw[q];
    int km = d->nmodes < 3 ? d->nmodes : 3;
    for (int j = 0; j < km; j++) {
      for (int i = 0; i < d->nv; i++)
        y[off + (size_t)i] = d->fe_hz[(size_t)i * (size_t)d->nmodes + (size_t)j];
      s[3 * q + j] = (fm_series){LAB[j], d->nv, d->values, y + off, 0};
      off += (size_t)d->nv;
    }
    snprintf(titles[q], sizeof titles[q], "sweep of %s", sweep_name(d));
    p[q] = (fm_panel){titles[q], d->lp ? d->lp->label : fm_param_label(d->param),
                      "natural frequency [Hz]", d->logx, 0, 0, NULL, km, s + 3 * q};
  }
  st = fm_plot(path, p, ns, ns < 3 ? ns : 3, ns > 1 ? 1600 : 800, 600, err);
done:
  free(p);
  free(s);
  free(y);
  return st;
}

/* -------------------------------------------------------------- shapes */

#define W(s, j, i) ((s)->w[(size_t)(j) * (size_t)(s)->nnodes + (size_t)(i)])
#define T(s, j, i) ((s)->slope[(size_t)(j) * (size_t)(s)->nnodes + (size_t)(i)])
#define U(s, j, i) ((s)->u[(size_t)(j) * (size_t)(s)->nnodes + (size_t)(i)])

/* A mode's row of shapes: the JSON's modes[] (after its w, slope, u arrays)
 * and the text table.  exact_hz for an extended deck, hub_rotation for a
 * turning hub only (shapes_cols). */
enum { SH_MODE, SH_FE, SH_EXACT, SH_TIPW, SH_HUB, SH_MASS, SH_K, SH_GAMMA, SH_MEFF, SH_FRAC,
       SH_CUM, SH_FRAC_PCT, SH_CUM_PCT, SH_NCOL };
static const fm_col SHAPE_COLS[SH_NCOL] = {
    {"mode", FM_COL_INT, "%d", FM_COL_JSON, 0, "%4d", NULL, 4},
    {"fe_hz", FM_COL_NUM, "%.17g", FM_COL_JSON, 0, "%14.8g", "FE [Hz]", 14},
    {"exact_hz", FM_COL_NUM, "%.17g", FM_COL_JSON, 0, "%14.8g", "exact [Hz]", 14},
    {"tip_w", FM_COL_NUM, "%.17g", FM_COL_TEXT, 0, "%14.6g", "tip w", 14},
    {"hub_rotation", FM_COL_NUM, "%.17g", FM_COL_JSON, 0, "%14.6g", "hub theta_0", 14},
    {"modal_mass", FM_COL_NUM, "%.17g", FM_COL_JSON, 0, NULL, NULL, 0},
    {"modal_stiffness", FM_COL_NUM, "%.17g", FM_COL_JSON, 0, NULL, NULL, 0},
    {"participation", FM_COL_NUM, "%.17g", FM_COL_JSON, 0, "%16.6g", "gamma [kg^1/2 m]", 16},
    {"effective_inertia", FM_COL_NUM, "%.17g", FM_COL_JSON, 0, NULL, NULL, 0},
    {"effective_fraction", FM_COL_NUM, "%.17g", FM_COL_JSON, 0, NULL, NULL, 0},
    {"cumulative_fraction", FM_COL_NUM, "%.17g", FM_COL_JSON, 0, NULL, NULL, 0},
    {"effective_pct", FM_COL_NUM, "%.17g", FM_COL_TEXT, 0, "%10.4f", "eff. [%]", 10},
    {"cumulative_pct", FM_COL_NUM, "%.17g", FM_COL_TEXT, 0, "%10.4f", "cum. [%]", 10},
};

static int shapes_has(const fm_shapes *sh, int c) {
  return (c != SH_EXACT || sh->extended) && (c != SH_HUB || (sh->extended && sh->hub));
}

/* The columns of sh into col (SH_NCOL at most): their count. */
static int shapes_cols(const fm_shapes *sh, fm_col *col) {
  int n = 0;
  for (int j = 0; j < SH_NCOL; j++)
    if (shapes_has(sh, j))
      col[n++] = SHAPE_COLS[j];
  return n;
}

/* Mode j's cells under shapes_cols' columns; *cum: the cumulative fraction
 * of the modes before, advanced. */
static fm_cell *shapes_row(const fm_shapes *sh, int j, double *cum, fm_cell *row) {
  *cum += sh->meff[j] / sh->total;
  const double v[SH_NCOL] = {j + 1,         sh->fe_hz[j],
                             sh->extended ? sh->exact_hz[j] : 0.0,
                             W(sh, j, sh->nnodes - 1), T(sh, j, 0),
                             1.0,           sh->lambda[j],
                             sh->gamma[j],  sh->meff[j],
                             sh->meff[j] / sh->total, *cum,
                             100.0 * sh->meff[j] / sh->total, 100.0 * *cum};
  int n = 0;
  for (int c = 0; c < SH_NCOL; c++)
    if (shapes_has(sh, c))
      row[n++] = (fm_cell){v[c], NULL};
  return row;
}

/* The shapes CSV: s, then w, slope (and u) of each mode, one row a node;
 * -1 when out of memory. */
static int shapes_csv(FILE *f, const fm_shapes *sh) {
  const int k = sh->nmodes, per = sh->u ? 3 : 2, nc = 1 + per * k;
  fm_col *col = calloc((size_t)nc, sizeof *col);
  fm_cell *row = calloc((size_t)nc, sizeof *row);
  char(*name)[16] = calloc((size_t)nc, sizeof *name);
  int st = -1;
  if (!col || !row || !name)
    goto done;
  static const char *const Q[3] = {"w", "slope", "u"};
  for (int c = 0; c < nc; c++) {
    if (c)
      snprintf(name[c], sizeof name[c], "%s%d", Q[(c - 1) % per], (c - 1) / per + 1);
    col[c] = (fm_col){c ? name[c] : "s", FM_COL_NUM, "%.10g", FM_COL_CSV, 0, NULL, NULL, 0};
  }
  fm_out_csv_head(f, col, nc);
  for (int i = 0; i < sh->nnodes; i++) {
    row[0].x = sh->pos[i];
    for (int j = 0; j < k; j++) {
      row[1 + per * j].x = W(sh, j, i);
      row[2 + per * j].x = T(sh, j, i);
      if (sh->u)
        row[3 + per * j].x = U(sh, j, i);
    }
    fm_out_csv_row(f, col, nc, row);
  }
  st = 0;
done:
  free(col);
  free(row);
  free(name);
  return st;
}

char *fm_render_shapes(const fm_shapes *sh, const char *deck, fm_format fmt) {
  const int k = sh->nmodes, nn = sh->nnodes;
  fm_col col[SH_NCOL];
  fm_cell row[SH_NCOL];
  const int nc = shapes_cols(sh, col);
  double cum = 0.0;
  if (fmt == FM_FMT_JSON) {
    cJSON *root = cJSON_CreateObject();
    cJSON_AddStringToObject(root, "flexmodal", FM_VERSION);
    cJSON_AddStringToObject(root, "command", "shapes");
    if (deck)
      cJSON_AddStringToObject(root, "deck", deck);
    if (sh->extended) {
      cJSON_AddStringToObject(root, "model_kind", "extended");
      cJSON_AddBoolToObject(root, "hub_turns", sh->hub);
    }
    cJSON_AddStringToObject(root, "normalisation", "x^T M x = 1 (kg^-1/2 units)");
    cJSON_AddNumberToObject(root, "hub_rigid_inertia", sh->total);
    cJSON *pos = cJSON_AddArrayToObject(root, "positions");
    for (int i = 0; i < nn; i++)
      cJSON_AddItemToArray(pos, cJSON_CreateNumber(sh->pos[i]));
    cJSON *modes = cJSON_AddArrayToObject(root, "modes");
    for (int j = 0; j < k; j++) {
      cJSON *o = cJSON_CreateObject(), *w = cJSON_AddArrayToObject(o, "w");
      cJSON *t = cJSON_AddArrayToObject(o, "slope");
      cJSON *u = sh->u ? cJSON_AddArrayToObject(o, "u") : NULL;
      for (int i = 0; i < nn; i++) {
        cJSON_AddItemToArray(w, cJSON_CreateNumber(W(sh, j, i)));
        cJSON_AddItemToArray(t, cJSON_CreateNumber(T(sh, j, i)));
        if (u)
          cJSON_AddItemToArray(u, cJSON_CreateNumber(U(sh, j, i)));
      }
      if (fm_out_row_json_into(o, col, nc, shapes_row(sh, j, &cum, row))) {
        cJSON_Delete(o);
        cJSON_Delete(root);
        return NULL;
      }
      cJSON_AddItemToArray(modes, o);
    }
    return fm_json_finish(root);
  }
  char *buf = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&buf, &len);
  if (!f)
    return NULL;
  if (fmt == FM_FMT_CSV && shapes_csv(f, sh)) {
    fclose(f);
    free(buf);
    return NULL;
  }
  if (fmt == FM_FMT_CSV)
    return fm_memstream_finish(f, &buf);
  fprintf(f, "flexmodal %s mode shapes%s%s%s\n", FM_VERSION, deck ? " of " : "", deck ? deck : "",
          sh->extended ? " (extended model)" : "");
  fprintf(f, "M-normalised (modal mass 1); participation in a hub rotation gamma = x^T M r, "
             "r: w = s, w' = 1%s\nrigid rotary inertia about the hub r^T M r = %.6g kg m^2\n\n",
          sh->hub ? ", theta_0 = 1" : "", sh->total);
  fm_out_text_head(f, col, nc, "", "  ");
  for (int j = 0; j < k; j++)
    fm_out_text_row(f, col, nc, shapes_row(sh, j, &cum, row), "", "  ");
  return fm_memstream_finish(f, &buf);
}

char *fm_render_vtk(const fm_shapes *sh) {
  const int k = sh->nmodes, nn = sh->nnodes;
  char *buf = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&buf, &len);
  if (!f)
    return NULL;
  fprintf(f, "# vtk DataFile Version 3.0\nflexmodal %s mode shapes (M-normalised)\nASCII\n"
             "DATASET POLYDATA\nPOINTS %d double\n",
          FM_VERSION, nn);
  for (int i = 0; i < nn; i++)
    fprintf(f, "%.10g 0 0\n", sh->pos[i]);
  fprintf(f, "LINES 1 %d\n%d", nn + 1, nn);
  for (int i = 0; i < nn; i++)
    fprintf(f, " %d", i);
  fprintf(f, "\nPOINT_DATA %d\n", nn);
  for (int j = 0; j < k; j++) {
    fprintf(f, "VECTORS mode%d_%.4gHz double\n", j + 1, sh->fe_hz[j]);
    for (int i = 0; i < nn; i++)
      if (sh->u)
        fprintf(f, "%.10g %.10g 0\n", U(sh, j, i), W(sh, j, i));
      else
        fprintf(f, "0 %.10g 0\n", W(sh, j, i));
  }
  for (int j = 0; j < k; j++) {
    fprintf(f, "SCALARS slope%d double 1\nLOOKUP_TABLE default\n", j + 1);
    for (int i = 0; i < nn; i++)
      fprintf(f, "%.10g\n", T(sh, j, i));
  }
  return fm_memstream_finish(f, &buf);
}

fm_status fm_plot_shapes(const fm_shapes *sh, const char *path, fm_error *err) {
  const int k = sh->nmodes < 8 ? sh->nmodes : 8, nn = sh->nnodes;
  double *y = malloc((size_t)k * (size_t)nn * sizeof *y);
  fm_series *s = calloc((size_t)k, sizeof *s);
  char(*lab)[40] = malloc((size_t)k * sizeof *lab);
  fm_status st = FM_OK;
  if (!y || !s || !lab) {
    st = fm_fail(err, FM_ESYS, "out of memory");
    goto done;
  }
  for (int j = 0; j < k; j++) {
    double *yj = y + (size_t)j * (size_t)nn, peak = 0.0;
    for (int i = 0; i < nn; i++) {
      yj[i] = W(sh, j, i);
      peak = fabs(yj[i]) > fabs(peak) ? yj[i] : peak;
    }
    for (int i = 0; i < nn; i++) /* unit peak, positive: shapes read better */
      yj[i] = peak != 0.0 ? yj[i] / peak : 0.0;
    snprintf(lab[j], sizeof lab[j], "mode %d, %.4g Hz", j + 1, sh->fe_hz[j]);
    s[j] = (fm_series){lab[j], nn, sh->pos, yj, 0};
  }
  fm_panel p = {"Mode shapes (deflection, scaled to unit peak)", "position along the link s [m]",
                "deflection w / max|w|", 0, 0, 0, NULL, k, s};
  st = fm_plot(path, &p, 1, 1, 900, 650, err);
done:
  free(y);
  free(s);
  free(lab);
  return st;
}

#undef W
#undef T
#undef U

/* ---------------------------------------------------- validation plots */

fm_status fm_plot_chi(const fm_validation *v, const char *path, fm_error *err) {
  static const char *const CAT[5] = {"mode 1", "mode 2", "mode 3", "mode 4", "mode 5"};
  double y[3][5], x[5] = {1, 2, 3, 4, 5};
  fm_series s[3];
  for (int m = 0; m < 3; m++) {
    for (int j = 0; j < 5; j++)
      y[m][j] = 100.0 * v->chi[m][j];
    s[m] = (fm_series){FM_MATERIALS[m], 5, x, y[m], 0};
  }
  fm_panel p = {"Cable effect index (Eq. 37, Fig. 5)", "",
                "#gx = (#gw#dcable#u - #gw#dno cable#u) / #gw#dno cable#u  [%]", 0, 0, 1, CAT, 3,
                s};
  return fm_plot(path, &p, 1, 1, 900, 600, err);
}

fm_status fm_plot_materials(const fm_validation *v, const char *path, fm_error *err) {
  static const char *const LAB[6] = {"steel, no cable",     "steel, cables",
                                     "copper, no cable",    "copper, cables",
                                     "aluminium, no cable", "aluminium, cables"};
  static const char *const CAT[5] = {"mode 1", "mode 2", "mode 3", "mode 4", "mode 5"};
  double x[5] = {1, 2, 3, 4, 5};
  fm_series s[6];
  for (int c = 0; c < 6; c++)
    s[c] = (fm_series){LAB[c], 5, x, v->fe[c], 0};
  fm_panel p = {"Natural frequencies by material, with and without cables (Fig. 4)", "",
                "natural frequency [Hz]", 0, 1, 1, CAT, 6, s};
  return fm_plot(path, &p, 1, 1, 1000, 620, err);
}

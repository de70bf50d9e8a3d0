/* write.c -- render a modal result as a text table, JSON or CSV (fm_io.h). */
#include "fm_io.h"
#include "io_internal.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *status_word(const fm_modal_result *r) {
  return r->checks_ok && r->tol_ok ? "ok" : "check_failed";
}

/* A mode's row: the text table, the CSV and the JSON's modes[].  The
 * estimated error is err_total in the CSV, err_est in the JSON. */
static const fm_col MODE_COLS[] = {
    {"mode", FM_COL_INT, "%d", FM_COL_BOTH, 0, "%4d", NULL, 4},
    {"fe_hz", FM_COL_NUM, "%.17g", FM_COL_BOTH, 0, "%16.10g", "FE [Hz]", 16},
    {"analytic_hz", FM_COL_NUM, "%.17g", FM_COL_BOTH, 0, "%16.10g", "analytic [Hz]", 16},
    {"rel_diff", FM_COL_NUM, "%.6e", FM_COL_BOTH, 0, "%10.2e", "rel. diff", 10},
    {"analytic_bL", FM_COL_NUM, "%.17g", FM_COL_BOTH, 0, NULL, NULL, 0},
    {"lambda", FM_COL_NUM, "%.17g", FM_COL_JSON, 0, NULL, NULL, 0},
    {"err_est", FM_COL_NUM, "%.3e", FM_COL_JSON, 0, NULL, NULL, 0},
    {"err_total", FM_COL_NUM, "%.3e", FM_COL_CSV, 0, "%10.1e", "est. error", 10},
    {"err_disc", FM_COL_NUM, "%.3e", FM_COL_BOTH, 0, NULL, NULL, 0},
    {"err_solver", FM_COL_NUM, "%.3e", FM_COL_BOTH, 0, NULL, NULL, 0},
    {"fe_hz_half", FM_COL_NUM, "%.17g", FM_COL_JSON, 0, NULL, NULL, 0},
    {"vec_err_est", FM_COL_NUM, "%.3e", FM_COL_BOTH, 0, NULL, NULL, 0},
    {"scaled_residual", FM_COL_NUM, "%.4g", FM_COL_BOTH, 0, "%8.2g", "residual", 8},
    {"m_orth_err", FM_COL_NUM, "%.3e", FM_COL_BOTH, 0, NULL, NULL, 0},
};

static fm_out_table *modes_table(const fm_modal_result *r) {
  fm_out_table *t = fm_out_table_new(MODE_COLS, sizeof MODE_COLS / sizeof MODE_COLS[0], r->nmodes);
  for (int j = 0; t && j < r->nmodes; j++) {
    const double v[] = {j + 1,          r->fe_hz[j],          r->an_hz[j],
                        r->rel_diff[j], r->an_bl[j],          r->modes->lambda[j],
                        r->err_total[j], r->err_total[j],     r->err_disc[j],
                        r->err_solver[j], r->fe_hz_half[j],   r->modes->vec_est[j],
                        r->modes->resid[j], r->modes->orth[j]};
    fm_cell *c = fm_out_row(t, j);
    for (int k = 0; k < t->ncol; k++)
      c[k].x = v[k];
  }
  return t;
}

static char *render_text(const fm_modal_result *r, const fm_deck *d) {
  char *buf = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&buf, &len);
  if (!f)
    return NULL;
  const fm_model *m = &r->model;
  fprintf(f, "flexmodal %s modal analysis%s%s\n", FM_VERSION, d ? " of " : "", d ? d->path : "");
  fprintf(f, "link     L = %g m, EI = %g N m^2, rho = %g kg/m%s\n", m->length, m->ei, m->rho,
          d && d->from_material ? " (from E, density, width, thickness)" : "");
  fprintf(f, "payload  mp = %g kg, Jp = %g kg m^2\n", m->mp, m->jp);
  if (m->has_cable)
    fprintf(f, "cables   k = %g N/m, D = %g m -> kc = k D^2/(D^2+L^2) = %.6g N/m\n", m->k, m->d,
            r->kc);
  else
    fprintf(f, "cables   none\n");
  fprintf(f, "Eq. 39   Mp = %.4g, Gamma_p = %.4g, K = %.4g\n", r->mp_nd, r->gamma_p, r->k_nd);
  const fm_modes *md = r->modes;
  fprintf(f, "mesh     %ld Hermite elements, %d DOFs; solver %s (%d mesh level%s", m->elements,
          r->sys->n, md->method, md->levels, md->levels == 1 ? "" : "s");
  if (md->windows)
    fprintf(f, ", %d slicing window%s", md->windows, md->windows == 1 ? "" : "s");
  fprintf(f, ")\n\n");
  fm_out_table *t = modes_table(r);
  if (!t) {
    fclose(f);
    free(buf);
    return NULL;
  }
  fm_out_table_text(f, t, "", "  ");
  fm_out_table_free(t);
  fprintf(f, "\nFE and analytic agree to %.2e (tolerance %.2e): %s\n", r->max_rel_diff, m->tol,
          r->tol_ok ? "OK" : "FAILED");
  fprintf(f, "Sturm check: %ld eigenvalues below %.6g rad^2/s^2 (just above mode %d): %s\n",
          md->sturm_count, md->sturm_shift, md->nmodes,
          md->sturm_ok == 1 ? "none missed" : md->sturm_ok == 0 ? "MODES MISSED" : "inconclusive");
  return fm_memstream_finish(f, &buf);
}

static char *render_csv(const fm_modal_result *r) {
  char *buf = NULL;
  size_t len = 0;
  fm_out_table *t = modes_table(r);
  FILE *f = t ? open_memstream(&buf, &len) : NULL;
  if (f)
    fm_out_table_csv(f, t);
  fm_out_table_free(t);
  return f ? fm_memstream_finish(f, &buf) : NULL;
}

static cJSON *model_json(const fm_modal_result *r, const fm_deck *d) {
  const fm_model *m = &r->model;
  cJSON *o = cJSON_CreateObject();
  cJSON_AddNumberToObject(o, "length", m->length);
  cJSON_AddNumberToObject(o, "EI", m->ei);
  cJSON_AddNumberToObject(o, "rho", m->rho);
  if (d && d->from_material) {
    cJSON *mat = cJSON_AddObjectToObject(o, "material");
    cJSON_AddNumberToObject(mat, "E", d->e);
    cJSON_AddNumberToObject(mat, "density", d->density);
    cJSON_AddNumberToObject(mat, "width", d->width);
    cJSON_AddNumberToObject(mat, "thickness", d->thickness);
  }
  cJSON *pl = cJSON_AddObjectToObject(o, "payload");
  cJSON_AddNumberToObject(pl, "mass", m->mp);
  cJSON_AddNumberToObject(pl, "inertia", m->jp);
  if (m->has_cable) {
    cJSON *c = cJSON_AddObjectToObject(o, "cable");
    cJSON_AddNumberToObject(c, "k", m->k);
    cJSON_AddNumberToObject(c, "D", m->d);
    cJSON_AddNumberToObject(c, "kc", r->kc);
  } else {
    cJSON_AddNullToObject(o, "cable");
  }
  cJSON_AddNumberToObject(o, "elements", (double)m->elements);
  cJSON_AddNumberToObject(o, "dofs", r->sys->n);
  cJSON *nd = cJSON_AddObjectToObject(o, "nondimensional");
  cJSON_AddNumberToObject(nd, "Mp", r->mp_nd);
  cJSON_AddNumberToObject(nd, "Gamma_p", r->gamma_p);
  cJSON_AddNumberToObject(nd, "K", r->k_nd);
  cJSON_AddNumberToObject(nd, "Kc", r->kc * m->length * m->length * m->length / m->ei);
  return o;
}

static char *render_json(const fm_modal_result *r, const fm_deck *d) {
  cJSON *root = cJSON_CreateObject();
  if (!root)
    return NULL;
  cJSON_AddStringToObject(root, "flexmodal", FM_VERSION);
  cJSON_AddStringToObject(root, "command", "modal");
  if (d)
    cJSON_AddStringToObject(root, "deck", d->path);
  cJSON_AddStringToObject(root, "status", status_word(r));
  cJSON_AddItemToObject(root, "model", model_json(r, d));
  cJSON *sv = cJSON_AddObjectToObject(root, "solver");
  cJSON_AddStringToObject(sv, "method", r->modes->method);
  cJSON_AddNumberToObject(sv, "iterations", r->modes->iterations);
  cJSON_AddBoolToObject(sv, "converged", r->modes->converged);
  cJSON_AddNumberToObject(sv, "mesh_levels", r->modes->levels);
  cJSON_AddNumberToObject(sv, "slicing_windows", r->modes->windows);
  cJSON_AddNumberToObject(sv, "coarse_elements", r->modes->nel_coarse);
  cJSON *sturm = cJSON_AddObjectToObject(root, "sturm");
  cJSON_AddNumberToObject(sturm, "shift", r->modes->sturm_shift);
  cJSON_AddNumberToObject(sturm, "count", (double)r->modes->sturm_count);
  cJSON_AddNumberToObject(sturm, "expected", r->nmodes);
  cJSON_AddStringToObject(sturm, "result", r->modes->sturm_ok == 1   ? "ok"
                                           : r->modes->sturm_ok == 0 ? "modes_missed"
                                                                     : "inconclusive");
  fm_out_table *t = modes_table(r);
  if (!t || !cJSON_AddItemToObject(root, "modes", fm_out_table_json(t, 0, t->nrow))) {
    fm_out_table_free(t);
    cJSON_Delete(root);
    return NULL;
  }
  fm_out_table_free(t);
  cJSON *ck = cJSON_AddObjectToObject(root, "checks");
  cJSON_AddNumberToObject(ck, "max_rel_diff", r->max_rel_diff);
  cJSON_AddNumberToObject(ck, "tolerance", r->model.tol);
  cJSON_AddBoolToObject(ck, "tolerance_ok", r->tol_ok);
  cJSON_AddBoolToObject(ck, "solver_ok", r->checks_ok);
  cJSON_AddBoolToObject(ck, "refinement_useless", r->refine_useless);
  cJSON *tm = cJSON_AddObjectToObject(root, "timing_s");
  cJSON_AddNumberToObject(tm, "assemble", r->t_assemble);
  cJSON_AddNumberToObject(tm, "solve", r->t_solve);
  cJSON_AddNumberToObject(tm, "analytic", r->t_analytic);
  cJSON_AddNumberToObject(root, "peak_rss_mb", r->peak_rss_mb);
  cJSON *w = cJSON_AddArrayToObject(root, "warnings");
  for (int i = 0; i < r->nwarn; i++)
    cJSON_AddItemToArray(w, cJSON_CreateString(r->warn[i]));
  return fm_json_finish(root);
}

char *fm_json_finish(cJSON *root) {
  char *s = root ? cJSON_Print(root) : NULL;
  cJSON_Delete(root);
  if (!s)
    return NULL;
  size_t n = strlen(s);
  char *out = malloc(n + 2); /* end with a newline; free with free() */
  if (out) {
    memcpy(out, s, n);
    memcpy(out + n, "\n", 2);
  }
  cJSON_free(s);
  return out;
}

char *fm_memstream_finish(FILE *f, char **buf) {
  if (fclose(f) != 0) {
    free(*buf);
    return NULL;
  }
  return *buf;
}

char *fm_render_modal(const fm_modal_result *r, const fm_deck *deck, fm_format fmt) {
  switch (fmt) {
  case FM_FMT_JSON:
    return render_json(r, deck);
  case FM_FMT_CSV:
    return render_csv(r);
  case FM_FMT_TEXT:
  default:
    return render_text(r, deck);
  }
}

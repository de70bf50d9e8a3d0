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
  fprintf(f, "%4s  %16s  %16s  %10s  %10s  %8s\n", "mode", "FE [Hz]", "analytic [Hz]",
          "rel. diff", "est. error", "residual");
  for (int j = 0; j < r->nmodes; j++)
    fprintf(f, "%4d  %16.10g  %16.10g  %10.2e  %10.1e  %8.2g\n", j + 1, r->fe_hz[j],
            r->an_hz[j], r->rel_diff[j], r->err_total[j], md->resid[j]);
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
  FILE *f = open_memstream(&buf, &len);
  if (!f)
    return NULL;
  fprintf(f, "mode,fe_hz,analytic_hz,rel_diff,analytic_bL,err_total,err_disc,err_solver,"
             "vec_err_est,scaled_residual,m_orth_err\n");
  for (int j = 0; j < r->nmodes; j++)
    fprintf(f, "%d,%.17g,%.17g,%.6e,%.17g,%.3e,%.3e,%.3e,%.3e,%.4g,%.3e\n", j + 1, r->fe_hz[j],
            r->an_hz[j], r->rel_diff[j], r->an_bl[j], r->err_total[j], r->err_disc[j],
            r->err_solver[j], r->modes->vec_est[j], r->modes->resid[j], r->modes->orth[j]);
  return fm_memstream_finish(f, &buf);
}

static void add_num_or_null(cJSON *o, const char *key, double v) {
  if (isfinite(v))
    cJSON_AddNumberToObject(o, key, v);
  else
    cJSON_AddNullToObject(o, key);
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
  cJSON *modes = cJSON_AddArrayToObject(root, "modes");
  for (int j = 0; j < r->nmodes; j++) {
    cJSON *o = cJSON_CreateObject();
    cJSON_AddNumberToObject(o, "mode", j + 1);
    cJSON_AddNumberToObject(o, "fe_hz", r->fe_hz[j]);
    cJSON_AddNumberToObject(o, "analytic_hz", r->an_hz[j]);
    cJSON_AddNumberToObject(o, "rel_diff", r->rel_diff[j]);
    cJSON_AddNumberToObject(o, "analytic_bL", r->an_bl[j]);
    cJSON_AddNumberToObject(o, "lambda", r->modes->lambda[j]);
    add_num_or_null(o, "err_est", r->err_total[j]);
    add_num_or_null(o, "err_disc", r->err_disc[j]);
    cJSON_AddNumberToObject(o, "err_solver", r->err_solver[j]);
    add_num_or_null(o, "fe_hz_half", r->fe_hz_half[j]);
    cJSON_AddNumberToObject(o, "vec_err_est", r->modes->vec_est[j]);
    cJSON_AddNumberToObject(o, "scaled_residual", r->modes->resid[j]);
    cJSON_AddNumberToObject(o, "m_orth_err", r->modes->orth[j]);
    cJSON_AddItemToArray(modes, o);
  }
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

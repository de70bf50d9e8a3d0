/* fit_write.c -- the report of a frequency fit (fm_gapio.h) as text, JSON, CSV. */
#include "fm_gapio.h"
#include "io_internal.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

static void num_or_null(cJSON *o, const char *k, double v) {
  if (isfinite(v))
    cJSON_AddNumberToObject(o, k, v);
  else
    cJSON_AddNullToObject(o, k);
}

static const char *bound_word(int b) {
  return b < 0 ? "lower" : b > 0 ? "upper" : "";
}

static char *fit_json(const fm_fit_result *r, const char *deck) {
  const int n = r->npar;
  cJSON *root = cJSON_CreateObject();
  cJSON_AddStringToObject(root, "flexmodal", FM_VERSION);
  cJSON_AddStringToObject(root, "command", "fit");
  if (deck)
    cJSON_AddStringToObject(root, "deck", deck);
  cJSON_AddBoolToObject(root, "identifiable", r->identifiable);
  if (!r->identifiable)
    cJSON_AddStringToObject(root, "not_identifiable_because", r->why);
  cJSON_AddNumberToObject(root, "sigma", r->sigma);
  cJSON_AddNumberToObject(root, "search_elements", (double)r->search_elements);
  cJSON_AddNumberToObject(root, "final_elements", (double)r->final_elements);
  cJSON *ps = cJSON_AddArrayToObject(root, "parameters");
  for (int j = 0; j < n; j++) {
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "name", fm_fit_param_name(r->par[j]));
    cJSON_AddStringToObject(o, "unit", fm_fit_param_unit(r->par[j]));
    cJSON_AddNumberToObject(o, "estimate", r->est[j]);
    num_or_null(o, "se", r->se[j]);
    num_or_null(o, "se_prior", r->se_prior[j]);
    cJSON_AddNumberToObject(o, "lo", r->lo[j]);
    cJSON_AddNumberToObject(o, "hi", r->hi[j]);
    cJSON_AddNumberToObject(o, "start", r->start[j]);
    cJSON_AddBoolToObject(o, "log_scale", fm_fit_param_log(r->par[j]));
    if (r->at_bound[j])
      cJSON_AddStringToObject(o, "at_bound", bound_word(r->at_bound[j]));
    else
      cJSON_AddNullToObject(o, "at_bound");
    cJSON *cr = cJSON_AddArrayToObject(o, "correlation");
    for (int k = 0; k < n; k++)
      cJSON_AddItemToArray(cr, isfinite(r->corr[j * n + k]) ? cJSON_CreateNumber(r->corr[j * n + k])
                                                            : cJSON_CreateNull());
    cJSON_AddItemToArray(ps, o);
  }
  cJSON *ms = cJSON_AddArrayToObject(root, "modes");
  for (int i = 0; i < r->nmeas; i++) {
    cJSON *o = cJSON_CreateObject();
    cJSON_AddNumberToObject(o, "mode", r->mode[i]);
    cJSON_AddNumberToObject(o, "measured_hz", r->meas_hz[i]);
    cJSON_AddNumberToObject(o, "fe_hz", r->model_hz[i]);
    num_or_null(o, "exact_hz", r->exact_hz[i]);
    cJSON_AddNumberToObject(o, "residual_sigma", r->resid[i]);
    cJSON_AddItemToArray(ms, o);
  }
  cJSON_AddNumberToObject(root, "sum_r2", r->cost);
  num_or_null(root, "start_sum_r2", r->start_cost);
  num_or_null(root, "cond_jtj", r->cond);
  num_or_null(root, "t0_crit", r->t0_crit);
  num_or_null(root, "max_fe_exact_rel", r->max_exact_diff);
  cJSON_AddBoolToObject(root, "converged", r->converged);
  cJSON_AddNumberToObject(root, "evaluations", (double)r->evaluations);
  cJSON_AddNumberToObject(root, "starts", r->nstarts);
  cJSON *mn = cJSON_AddArrayToObject(root, "search_minima");
  for (int k = 0; k < r->nminima; k++) {
    cJSON *o = cJSON_CreateObject(), *v = cJSON_AddArrayToObject(o, "values");
    for (int j = 0; j < n; j++)
      cJSON_AddItemToArray(v, cJSON_CreateNumber(r->minima[k].v[j]));
    cJSON_AddNumberToObject(o, "sum_r2", r->minima[k].cost);
    cJSON_AddItemToArray(mn, o);
  }
  cJSON *w = cJSON_AddArrayToObject(root, "warnings");
  for (int i = 0; i < r->nwarn; i++)
    cJSON_AddItemToArray(w, cJSON_CreateString(r->warn[i]));
  return fm_json_finish(root);
}

static void fit_csv(FILE *f, const fm_fit_result *r) {
  fprintf(f, "kind,name,unit,estimate,se,se_prior,lo,hi,at_bound,mode,measured_hz,fe_hz,"
             "exact_hz,residual_sigma\n");
  for (int j = 0; j < r->npar; j++)
    fprintf(f, "param,%s,%s,%.10g,%.6g,%.6g,%.10g,%.10g,%s,,,,,\n", fm_fit_param_name(r->par[j]),
            fm_fit_param_unit(r->par[j]), r->est[j], r->se[j], r->se_prior[j], r->lo[j], r->hi[j],
            bound_word(r->at_bound[j]));
  for (int i = 0; i < r->nmeas; i++)
    fprintf(f, "mode,,,,,,,,,%d,%.10g,%.10g,%.10g,%.6g\n", r->mode[i], r->meas_hz[i],
            r->model_hz[i], r->exact_hz[i], r->resid[i]);
}

static void fit_text(FILE *f, const fm_fit_result *r, const char *deck) {
  const int n = r->npar;
  fprintf(f, "flexmodal %s fit%s%s\n", FM_VERSION, deck ? " of " : "", deck ? deck : "");
  fprintf(f,
          "bounded Levenberg-Marquardt, residuals (f_model - f_meas) / (sigma f_meas), "
          "sigma = %g\n",
          r->sigma);
  fprintf(f,
          "search: %d starts on %ld elements (%d distinct minima); final values on the "
          "deck's %ld elements%s\n\n",
          r->nstarts, r->search_elements, r->nminima, r->final_elements,
          r->converged ? "" : " (NOT converged)");
  if (!r->identifiable)
    fprintf(f,
            "NOT IDENTIFIABLE: %s\nthe estimates below are one point of a set that fits "
            "equally well; no standard errors\n\n",
            r->why);
  fprintf(f, "%-10s %-8s %14s %12s %12s %12s  %-27s %s\n", "parameter", "unit", "estimate", "se",
          "se(prior)", "start", "bounds", "");
  for (int j = 0; j < n; j++) {
    char b[64];
    snprintf(b, sizeof b, "[%.4g, %.4g]%s", r->lo[j], r->hi[j],
             fm_fit_param_log(r->par[j]) ? " log" : "");
    fprintf(f, "%-10s %-8s %14.7g %12.4g %12.4g %12.4g  %-27s %s\n", fm_fit_param_name(r->par[j]),
            fm_fit_param_unit(r->par[j]), r->est[j], r->se[j], r->se_prior[j], r->start[j], b,
            r->at_bound[j] < 0   ? "AT LOWER BOUND"
            : r->at_bound[j] > 0 ? "AT UPPER BOUND"
                                 : "");
  }
  if (r->identifiable && r->nmeas <= n)
    fprintf(f,
            "(se: no residual degrees of freedom with %d measurements and %d unknowns; "
            "se(prior) is from sigma)\n",
            r->nmeas, n);
  if (n > 1 && r->identifiable) {
    fprintf(f, "\ncorrelation\n%-10s", "");
    for (int k = 0; k < n; k++)
      fprintf(f, " %9s", fm_fit_param_name(r->par[k]));
    fprintf(f, "\n");
    for (int j = 0; j < n; j++) {
      fprintf(f, "%-10s", fm_fit_param_name(r->par[j]));
      for (int k = 0; k < n; k++)
        fprintf(f, " %9.4f", r->corr[j * n + k]);
      fprintf(f, "\n");
    }
  }
  fprintf(f, "\n%5s %12s %12s %12s %14s\n", "mode", "measured Hz", "FE Hz", "exact Hz",
          "residual/sigma");
  for (int i = 0; i < r->nmeas; i++)
    fprintf(f, "%5d %12.6g %12.6f %12.6f %14.4g\n", r->mode[i], r->meas_hz[i], r->model_hz[i],
            r->exact_hz[i], r->resid[i]);
  fprintf(f, "\nsum r^2 = %.4g (at the deck's values %.4g); cond(J^T J), columns scaled = %.3g\n",
          r->cost, r->start_cost, r->cond);
  fprintf(f, "FE vs exact at the estimates: max rel %.2e\n", r->max_exact_diff);
  if (isfinite(r->t0_crit))
    fprintf(f, "critical pre-tension at the estimates: %.6g N\n", r->t0_crit);
  if (r->nminima > 1) {
    fprintf(f, "\nlocal minima of the search (coarse mesh):\n");
    for (int k = 0; k < r->nminima; k++) {
      fprintf(f, "  sum r^2 %10.4g:", r->minima[k].cost);
      for (int j = 0; j < n; j++)
        fprintf(f, "  %s = %.5g", fm_fit_param_name(r->par[j]), r->minima[k].v[j]);
      fprintf(f, "\n");
    }
  }
  fprintf(f, "identifiable: %s\n", r->identifiable ? "yes" : "NO");
}

char *fm_render_fit(const fm_fit_result *r, const char *deck, fm_format fmt) {
  if (fmt == FM_FMT_JSON)
    return fit_json(r, deck);
  char *buf = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&buf, &len);
  if (!f)
    return NULL;
  if (fmt == FM_FMT_CSV)
    fit_csv(f, r);
  else
    fit_text(f, r, deck);
  return fm_memstream_finish(f, &buf);
}

/* identify_write.c -- `identify` results as text, JSON, CSV and a figure
 * (fm_identio.h). */
#include "fm_identio.h"
#include "fm_plot.h"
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

static char *render_json(const fm_ident_report *r) {
  const fm_identification *id = r->id;
  cJSON *root = cJSON_CreateObject();
  cJSON_AddStringToObject(root, "flexmodal", FM_VERSION);
  cJSON_AddStringToObject(root, "command", "identify");
  cJSON_AddStringToObject(root, "file", r->file);
  cJSON_AddStringToObject(root, "column", r->column);
  cJSON_AddStringToObject(root, "time_column", r->time_column);
  cJSON_AddStringToObject(root, "status", id->fit_converged ? "ok" : "check_failed");
  cJSON *s = cJSON_AddObjectToObject(root, "signal");
  cJSON_AddNumberToObject(s, "samples", (double)id->nsamples);
  cJSON_AddNumberToObject(s, "fs_hz", id->fs);
  cJSON_AddNumberToObject(s, "dt_s", 1.0 / id->fs);
  cJSON_AddNumberToObject(s, "t_start", r->t0);
  cJSON_AddNumberToObject(s, "t_end", r->t1);
  cJSON_AddNumberToObject(s, "record_s", (double)id->nsamples / id->fs);
  cJSON_AddNumberToObject(s, "rms", id->rms_signal);
  cJSON *sp = cJSON_AddObjectToObject(root, "spectrum");
  cJSON_AddStringToObject(sp, "window", "hann");
  cJSON_AddNumberToObject(sp, "fft_points", 2.0 * (id->nspec - 1));
  cJSON_AddNumberToObject(sp, "bin_hz", id->bin);
  cJSON_AddNumberToObject(sp, "resolution_hz", id->resolution);
  cJSON *f = cJSON_AddObjectToObject(root, "fit");
  cJSON_AddBoolToObject(f, "converged", id->fit_converged);
  cJSON_AddNumberToObject(f, "iterations", id->iterations);
  num_or_null(f, "rms_resid", id->rms_resid);
  num_or_null(f, "offset", id->offset);
  cJSON *arr = cJSON_AddArrayToObject(root, "components");
  for (int k = 0; k < id->ncomp; k++) {
    const fm_component *c = &id->comp[k];
    cJSON *o = cJSON_CreateObject();
    cJSON_AddNumberToObject(o, "component", k + 1);
    cJSON_AddNumberToObject(o, "freq_fft_hz", c->freq_fft);
    cJSON_AddNumberToObject(o, "amp_fft", c->amp_fft);
    num_or_null(o, "freq_hz", c->freq);
    num_or_null(o, "freq_se_hz", c->freq_se);
    num_or_null(o, "zeta", c->zeta);
    num_or_null(o, "zeta_se", c->zeta_se);
    num_or_null(o, "sigma", id->fit_converged ? c->sigma : NAN);
    num_or_null(o, "amplitude", c->amplitude);
    cJSON_AddItemToArray(arr, o);
  }
  cJSON *w = cJSON_AddArrayToObject(root, "warnings");
  if (!id->fit_converged)
    cJSON_AddItemToArray(w, cJSON_CreateString("the fit did not converge: frequencies are the "
                                               "spectral peaks, no damping"));
  return fm_json_finish(root);
}

static void render_text(FILE *f, const fm_ident_report *r) {
  const fm_identification *id = r->id;
  double T = (double)id->nsamples / id->fs;
  fprintf(f, "flexmodal %s identify %s: column %s against %s\n", FM_VERSION, r->file, r->column,
          r->time_column);
  fprintf(f, "samples   %ld at %.6g Hz (dt = %.6g s), t = %.6g .. %.6g s (record %.6g s)\n",
          id->nsamples, id->fs, 1.0 / id->fs, r->t0, r->t1, T);
  fprintf(f, "spectrum  Hann window, %d-point FFT: bin %.4g Hz, resolution 1/T = %.4g Hz\n",
          2 * (id->nspec - 1), id->bin, id->resolution);
  if (id->fit_converged)
    fprintf(f,
            "fit       converged in %d iterations: residual rms %.4g (signal rms %.4g: %.2g %%)\n",
            id->iterations, id->rms_resid, id->rms_signal, 100.0 * id->rms_resid / id->rms_signal);
  else
    fprintf(f, "fit       DID NOT CONVERGE: frequencies are the spectral peaks, no damping\n");
  fprintf(f, "\n%4s  %12s  %16s  %10s  %12s  %10s  %12s\n", "comp", "f_fft [Hz]", "f fit [Hz]",
          "+- se", "zeta", "+- se", "amplitude");
  for (int k = 0; k < id->ncomp; k++) {
    const fm_component *c = &id->comp[k];
    if (id->fit_converged)
      fprintf(f, "%4d  %12.6g  %16.10g  %10.2e  %12.6g  %10.2e  %12.6g\n", k + 1, c->freq_fft,
              c->freq, c->freq_se, c->zeta, c->zeta_se, c->amplitude);
    else
      fprintf(f, "%4d  %12.6g  %16s  %10s  %12s  %10s  %12.6g\n", k + 1, c->freq_fft, "-", "-", "-",
              "-", c->amp_fft);
  }
  fprintf(f, "\nstatus: %s\n", id->fit_converged ? "ok" : "fit did not converge");
}

char *fm_render_identify(const fm_ident_report *r, fm_format fmt) {
  if (fmt == FM_FMT_JSON)
    return render_json(r);
  char *buf = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&buf, &len);
  if (!f)
    return NULL;
  if (fmt == FM_FMT_CSV) {
    const fm_identification *id = r->id;
    fprintf(f, "component,freq_fft_hz,amp_fft,freq_hz,freq_se_hz,zeta,zeta_se,sigma,amplitude,"
               "converged\n");
    for (int k = 0; k < id->ncomp; k++) {
      const fm_component *c = &id->comp[k];
      fprintf(f, "%d,%.17g,%.6g,%.17g,%.3e,%.10g,%.3e,%.10g,%.10g,%d\n", k + 1, c->freq_fft,
              c->amp_fft, c->freq, c->freq_se, c->zeta, c->zeta_se,
              id->fit_converged ? c->sigma : NAN, c->amplitude, id->fit_converged);
    }
  } else
    render_text(f, r);
  return fm_memstream_finish(f, &buf);
}

/* Up to 2 * buckets points of (x, y) keeping each bucket's min and max, in
 * order, so peaks survive the decimation; returns the count. */
static int envelope(const double *x, const double *y, long n, int buckets, double *xo, double *yo) {
  if (n <= 2L * buckets) {
    memcpy(xo, x, (size_t)n * sizeof *xo);
    memcpy(yo, y, (size_t)n * sizeof *yo);
    return (int)n;
  }
  int m = 0;
  for (int b = 0; b < buckets; b++) {
    long i0 = n * b / buckets, i1 = n * (b + 1) / buckets, lo = i0, hi = i0;
    for (long i = i0; i < i1; i++) {
      if (y[i] < y[lo])
        lo = i;
      if (y[i] > y[hi])
        hi = i;
    }
    long first = lo < hi ? lo : hi, second = lo < hi ? hi : lo;
    xo[m] = x[first], yo[m++] = y[first];
    if (second != first)
      xo[m] = x[second], yo[m++] = y[second];
  }
  return m;
}

fm_status fm_plot_identify(const fm_ident_report *r, const char *path, fm_error *err) {
  enum { BUCKETS = 1500 };
  const fm_identification *id = r->id;
  const int K = id->ncomp;
  long n = id->nsamples;
  /* spectrum shown up to 2.5 x the highest component (whole decades of log y) */
  double ftop = 0.0, mtop = 0.0;
  for (int k = 0; k < K; k++)
    ftop = fmax(ftop, id->comp[k].freq_fft);
  ftop = fmin(0.5 * id->fs, 2.5 * ftop);
  long ns = 1;
  while (ns < id->nspec && id->spec_f[ns] <= ftop)
    ns++;
  for (long i = 0; i < ns; i++)
    mtop = fmax(mtop, id->spec_mag[i]);
  size_t cap = 2 * BUCKETS + 2;
  double *buf = malloc((size_t)(6 * cap + 4 * (size_t)K) * sizeof *buf);
  double *model = malloc((size_t)n * sizeof *model), *mag = malloc((size_t)ns * sizeof *mag);
  fm_series *s = calloc((size_t)K + 3, sizeof *s);
  char(*lab)[48] = malloc(((size_t)K + 3) * sizeof *lab);
  fm_status st = FM_OK;
  if (!buf || !model || !mag || !s || !lab) {
    st = fm_fail(err, FM_ESYS, "out of memory");
    goto done;
  }
  double *tx = buf, *ty = tx + cap, *mx = ty + cap, *my = mx + cap, *fx = my + cap, *fy = fx + cap,
         *vl = fy + cap;
  for (long i = 0; i < n; i++)
    model[i] = fm_identify_model(id, r->t[i] - r->t0);
  double mlow = mtop;
  for (long i = 0; i < ns; i++) {
    mag[i] = fmax(id->spec_mag[i], 1e-6 * mtop);
    mlow = fmin(mlow, mag[i]);
  }
  int nt = envelope(r->t, r->y, n, BUCKETS, tx, ty);
  int nm = envelope(r->t, model, n, BUCKETS, mx, my);
  int nf = envelope(id->spec_f, mag, ns, BUCKETS, fx, fy);
  snprintf(lab[0], sizeof lab[0], "%s", r->column);
  s[0] = (fm_series){lab[0], nt, tx, ty, 0};
  snprintf(lab[1], sizeof lab[1], "%s",
           id->fit_converged ? "fitted model" : "no fit (linear start)");
  s[1] = (fm_series){lab[1], nm, mx, my, 1};
  snprintf(lab[2], sizeof lab[2], "|FFT| (Hann)");
  s[2] = (fm_series){lab[2], nf, fx, fy, 0};
  for (int k = 0; k < K; k++) {
    const fm_component *c = &id->comp[k];
    double fk = id->fit_converged ? c->freq : c->freq_fft;
    double *x = vl + 4 * k, *y = x + 2;
    x[0] = x[1] = fk;
    y[0] = mlow;
    y[1] = mtop;
    snprintf(lab[3 + k], sizeof lab[3 + k], "f%d = %.5g Hz", k + 1, fk);
    s[3 + k] = (fm_series){lab[3 + k], 2, x, y, 1};
  }
  char ylab[96];
  snprintf(ylab, sizeof ylab, "%s", r->column);
  fm_panel p[2] = {{"Signal and fitted model", "time t [s]", ylab, 0, 0, 0, NULL, 2, s},
                   {"Spectrum and identified frequencies", "frequency f [Hz]",
                    "|FFT| (amplitude units)", 0, 1, 0, NULL, K + 1, s + 2}};
  st = fm_plot(path, p, 2, 1, 1000, 900, err);
done:
  free(buf);
  free(model);
  free(mag);
  free(s);
  free(lab);
  return st;
}

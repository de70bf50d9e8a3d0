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

static const char *trend_name(int d) {
  return d == 0 ? "offset" : d == 1 ? "linear" : "quadratic";
}

/* Trend coefficient j of channel c in physical units: offset, per s, per s^2. */
static double trend_si(const fm_identification *id, int c, int j) {
  double T = (double)id->nsamples / id->fs;
  return id->trend_coef[c][j] / pow(T, j);
}

static int nstable(const fm_identification *id) {
  int n = 0;
  for (int i = 0; i < id->npoles; i++)
    n += id->poles[i].stable == 2;
  return n;
}

/* Hz: the pencil's pass band, 0.2 of the decimated rate (identify_pencil.c),
 * or the Nyquist frequency when the record is not decimated */
static double pass_band(const fm_identification *id) {
  return id->decimation > 1 ? 0.2 * id->fs / id->decimation : 0.5 * id->fs;
}

static const char *col_name(const fm_ident_report *r, int c) {
  return r->columns && c < r->ncol ? r->columns[c] : r->column;
}

/* A component's row: the text table, CSV (its residues flattened, 4 columns
 * a channel) and JSON (components[], before its residues[]).  The pencil's
 * starting frequency is freq_start_hz in the JSON, which has no amp_fft
 * then; the fft method's JSON and text have no snr, stable_orders.  A fit
 * that did not converge shows "-" for its numbers in the text and the fft
 * method's peak amplitude. */
enum { IC_COMP, IC_FFT, IC_START, IC_AMPFFT, IC_F, IC_FSE, IC_Z, IC_ZSE, IC_SIGMA, IC_AMP,
       IC_TAMP, IC_CONV, IC_SNR, IC_STAB, IC_N };
static const fm_col COMP_COLS[IC_N + 4] = {
    {"component", FM_COL_INT, "%d", FM_COL_BOTH, 0, "%4d", "comp", 4},
    {"freq_fft_hz", FM_COL_NUM, "%.17g", FM_COL_BOTH, 0, "%12.6g", "f_fft [Hz]", 12},
    {"freq_start_hz", FM_COL_NUM, "%.17g", FM_COL_JSON, 0, NULL, NULL, 0},
    {"amp_fft", FM_COL_NUM, "%.6g", FM_COL_BOTH, 0, NULL, NULL, 0},
    {"freq_hz", FM_COL_NUM, "%.17g", FM_COL_BOTH, 0, "%16.10g", "f fit [Hz]", 16},
    {"freq_se_hz", FM_COL_NUM, "%.3e", FM_COL_BOTH, 0, "%10.2e", "+- se", 10},
    {"zeta", FM_COL_NUM, "%.10g", FM_COL_BOTH, 0, "%12.6g", NULL, 12},
    {"zeta_se", FM_COL_NUM, "%.3e", FM_COL_BOTH, 0, "%10.2e", "+- se", 10},
    {"sigma", FM_COL_NUM, "%.10g", FM_COL_BOTH, 0, NULL, NULL, 0},
    {"amplitude", FM_COL_NUM, "%.10g", FM_COL_BOTH, 0, NULL, NULL, 0},
    {"amplitude", FM_COL_NUM, "%.10g", FM_COL_TEXT, 0, "%12.6g", NULL, 12}, /* or amp_fft */
    {"converged", FM_COL_INT, "%d", FM_COL_CSV, 0, NULL, NULL, 0},
    {"snr", FM_COL_NUM, "%.4g", FM_COL_BOTH, 0, "%8.3g", "SNR", 8},
    {"stable_orders", FM_COL_INT, "%d", FM_COL_BOTH, 0, "%6d", "stable", 6},
    /* a channel's residue (CSV only, named amp_CH ...) */
    {"amp_", FM_COL_NUM, "%.10g", FM_COL_CSV, 0, NULL, NULL, 0},
    {"amp_se_", FM_COL_NUM, "%.3e", FM_COL_CSV, 0, NULL, NULL, 0},
    {"phase_rad_", FM_COL_NUM, "%.10g", FM_COL_CSV, 0, NULL, NULL, 0},
    {"phase_se_rad_", FM_COL_NUM, "%.3e", FM_COL_CSV, 0, NULL, NULL, 0},
};
enum { NAME_LEN = 24 };

/* id's component columns (*nc of them) in one malloc'd block with their
 * names; NULL when out of memory. */
static fm_col *comp_cols(const fm_identification *id, int *nc) {
  const int pencil = id->method == FM_ID_PENCIL, n = IC_N + 4 * id->nch;
  fm_col *col = malloc((size_t)n * (sizeof *col + NAME_LEN));
  if (!col)
    return NULL;
  char(*name)[NAME_LEN] = (char(*)[NAME_LEN])(col + n);
  memcpy(col, COMP_COLS, IC_N * sizeof *col);
  if (pencil) {
    col[IC_FFT].where = col[IC_AMPFFT].where = FM_COL_CSV;
    col[IC_FFT].head = "f pole [Hz]";
  } else {
    col[IC_START].where = FM_COL_TEXT; /* with no txt format: in no output */
    col[IC_SNR].where = col[IC_STAB].where = FM_COL_CSV;
    col[IC_SNR].txt = col[IC_STAB].txt = NULL;
  }
  for (int j = IC_N; j < n; j++) {
    col[j] = COMP_COLS[IC_N + (j - IC_N) % 4];
    snprintf(name[j - IC_N], NAME_LEN, "%s%d", col[j].name, (j - IC_N) / 4 + 1);
    col[j].name = name[j - IC_N];
  }
  *nc = n;
  return col;
}

/* Component k's cells under comp_cols' columns, into row. */
static fm_cell *comp_row(const fm_identification *id, int k, fm_cell *row) {
  const fm_component *c = &id->comp[k];
  const int fit = id->fit_converged, pencil = id->method == FM_ID_PENCIL;
  const double v[IC_N] = {k + 1,   c->freq_fft, c->freq_fft, c->amp_fft,
                          c->freq, c->freq_se,  c->zeta,     c->zeta_se,
                          fit ? c->sigma : NAN, c->amplitude,
                          fit || pencil ? c->amplitude : c->amp_fft,
                          fit, c->snr, c->stable_orders};
  for (int j = 0; j < IC_N; j++)
    row[j] = (fm_cell){v[j], !fit && j >= IC_F && j <= IC_ZSE ? "-" : NULL};
  for (int ch = 0; ch < id->nch; ch++) {
    row[IC_N + 4 * ch].x = c->res_amp[ch];
    row[IC_N + 4 * ch + 1].x = c->res_amp_se[ch];
    row[IC_N + 4 * ch + 2].x = c->res_phase[ch];
    row[IC_N + 4 * ch + 3].x = c->res_phase_se[ch];
  }
  return row;
}

static char *render_json(const fm_ident_report *r) {
  const fm_identification *id = r->id;
  const int pencil = id->method == FM_ID_PENCIL;
  int nc = 0;
  cJSON *root = cJSON_CreateObject();
  cJSON_AddStringToObject(root, "flexmodal", FM_VERSION);
  cJSON_AddStringToObject(root, "command", "identify");
  cJSON_AddStringToObject(root, "file", r->file);
  cJSON_AddStringToObject(root, "column", r->column);
  cJSON *cols = cJSON_AddArrayToObject(root, "columns");
  for (int c = 0; c < id->nch; c++)
    cJSON_AddItemToArray(cols, cJSON_CreateString(col_name(r, c)));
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
  cJSON *m = cJSON_AddObjectToObject(root, "method");
  cJSON_AddStringToObject(m, "name", pencil ? "pencil" : "fft");
  if (pencil) {
    cJSON_AddNumberToObject(m, "lags", id->lags);
    cJSON_AddNumberToObject(m, "decimation", id->decimation);
    cJSON_AddNumberToObject(m, "decimation2", id->decimation2);
    cJSON_AddNumberToObject(m, "max_order", id->max_order);
    cJSON_AddNumberToObject(m, "stab_freq", id->opts.stab_freq);
    cJSON_AddNumberToObject(m, "stab_damp", id->opts.stab_damp);
    cJSON_AddNumberToObject(m, "stab_orders", id->opts.stab_orders);
    cJSON_AddNumberToObject(m, "snr_min", id->opts.snr_min);
    cJSON_AddNumberToObject(m, "stable_poles", nstable(id));
    cJSON_AddNumberToObject(m, "below_noise_floor", id->nbelow);
    cJSON_AddNumberToObject(m, "content_to_hz", id->band_hi);
    cJSON_AddNumberToObject(m, "pass_band_hz", pass_band(id));
    cJSON *nz = cJSON_AddArrayToObject(m, "noise_rms");
    for (int c = 0; c < id->nch; c++)
      cJSON_AddItemToArray(nz, cJSON_CreateNumber(id->noise_ch[c]));
    cJSON *b = cJSON_AddObjectToObject(m, "band");
    cJSON_AddNumberToObject(b, "fmin_hz", id->opts.fmin);
    num_or_null(b, "fmax_hz", id->opts.fmax);
    cJSON_AddNumberToObject(b, "modes_fitted_not_reported", id->nout);
  }
  cJSON *tr = cJSON_AddObjectToObject(root, "trend");
  cJSON_AddStringToObject(tr, "model", trend_name(id->trend));
  cJSON *tc = cJSON_AddArrayToObject(tr, "channels");
  for (int c = 0; c < id->nch; c++) {
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "column", col_name(r, c));
    num_or_null(o, "offset", trend_si(id, c, 0));
    num_or_null(o, "drift_per_s", id->trend >= 1 ? trend_si(id, c, 1) : 0.0);
    num_or_null(o, "quadratic_per_s2", id->trend >= 2 ? trend_si(id, c, 2) : 0.0);
    num_or_null(o, "rms_resid", id->rms_resid_ch[c]);
    cJSON_AddItemToArray(tc, o);
  }
  cJSON *tp = cJSON_AddArrayToObject(tr, "poles");
  for (int k = id->ncomp + id->nout; k < id->ncomp + id->nout + id->ntrend; k++) {
    const fm_component *c = &id->comp[k];
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "kind", c->freq == 0.0 ? "real" : "oscillating");
    num_or_null(o, "sigma", c->sigma);
    num_or_null(o, "freq_hz", c->freq);
    cJSON *a = cJSON_AddArrayToObject(o, "amplitudes");
    for (int ch = 0; ch < id->nch; ch++)
      cJSON_AddItemToArray(a, cJSON_CreateNumber(c->res_amp[ch] * cos(c->res_phase[ch])));
    cJSON_AddItemToArray(tp, o);
  }
  cJSON_AddBoolToObject(tr, "poles_dropped", id->trend_dropped);
  cJSON *f = cJSON_AddObjectToObject(root, "fit");
  cJSON_AddBoolToObject(f, "converged", id->fit_converged);
  cJSON_AddNumberToObject(f, "iterations", id->iterations);
  num_or_null(f, "rms_resid", id->rms_resid);
  num_or_null(f, "offset", id->offset);
  cJSON *arr = cJSON_AddArrayToObject(root, "components");
  fm_col *col = comp_cols(id, &nc);
  fm_cell *row = calloc((size_t)nc, sizeof *row);
  for (int k = 0; col && row && k < id->ncomp; k++) {
    const fm_component *c = &id->comp[k];
    cJSON *o = fm_out_row_json(col, nc, comp_row(id, k, row));
    cJSON *res = cJSON_AddArrayToObject(o, "residues");
    for (int ch = 0; ch < id->nch; ch++) {
      cJSON *q = cJSON_CreateObject();
      cJSON_AddStringToObject(q, "column", col_name(r, ch));
      num_or_null(q, "amplitude", c->res_amp[ch]);
      num_or_null(q, "amplitude_se", c->res_amp_se[ch]);
      num_or_null(q, "phase_rad", c->res_phase[ch]);
      num_or_null(q, "phase_se_rad", c->res_phase_se[ch]);
      cJSON_AddItemToArray(res, q);
    }
    cJSON_AddItemToArray(arr, o);
  }
  free(col);
  free(row);
  if (!col || !row) {
    cJSON_Delete(root);
    return NULL;
  }
  cJSON *stab = cJSON_AddArrayToObject(root, "stabilization");
  for (int i = 0; i < id->npoles; i++) {
    const fm_pole *p = &id->poles[i];
    cJSON *o = cJSON_CreateObject();
    cJSON_AddNumberToObject(o, "order", p->order);
    num_or_null(o, "freq_hz", p->freq);
    num_or_null(o, "zeta", p->zeta);
    cJSON_AddStringToObject(o, "status",
                            p->slow && p->stable == 2 ? "trend"
                            : p->real                 ? "real"
                            : p->stable == 2          ? "stable"
                            : p->stable == 1 ? "freq"
                                             : "new");
    cJSON_AddItemToArray(stab, o);
  }
  cJSON *w = cJSON_AddArrayToObject(root, "warnings");
  if (!id->fit_converged)
    cJSON_AddItemToArray(w, cJSON_CreateString("the fit did not converge: frequencies are the "
                                               "starting values, no damping"));
  if (id->high_dropped)
    cJSON_AddItemToArray(w, cJSON_CreateString("the fit with the second pencil's modes (above the "
                                               "first one's pass band) did not converge: they "
                                               "were left out"));
  if (id->trend_dropped)
    cJSON_AddItemToArray(w, cJSON_CreateString("the fit with the diagram's slow (trend) poles did "
                                               "not converge: they were left out"));
  return fm_json_finish(root);
}

/* 0; -1 when out of memory. */
static int render_text(FILE *f, const fm_ident_report *r) {
  const fm_identification *id = r->id;
  const int pencil = id->method == FM_ID_PENCIL;
  double T = (double)id->nsamples / id->fs;
  fprintf(f, "flexmodal %s identify %s: column%s ", FM_VERSION, r->file, id->nch > 1 ? "s" : "");
  for (int c = 0; c < id->nch; c++)
    fprintf(f, "%s%s", c ? ", " : "", col_name(r, c));
  fprintf(f, " against %s\n", r->time_column);
  fprintf(f, "samples   %ld at %.6g Hz (dt = %.6g s), t = %.6g .. %.6g s (record %.6g s)\n",
          id->nsamples, id->fs, 1.0 / id->fs, r->t0, r->t1, T);
  fprintf(f, "spectrum  Hann window, %d-point FFT: bin %.4g Hz, resolution 1/T = %.4g Hz\n",
          2 * (id->nspec - 1), id->bin, id->resolution);
  if (pencil) {
    fprintf(f, "method    matrix pencil, %d channel%s stacked, L = %d lags", id->nch,
            id->nch > 1 ? "s" : "", id->lags);
    if (id->decimation > 1)
      fprintf(f, " (record low-passed and decimated by %d)", id->decimation);
    if (id->decimation2)
      fprintf(f, " and a second pencil decimated by %d for the modes above %.4g Hz%s",
              id->decimation2, pass_band(id),
              id->high_dropped ? " (its modes left out: the fit with them did not converge)" : "");
    fprintf(f, ", orders 2..%d\n", id->max_order);
    fprintf(f, "band      content above the noise floor up to %.4g Hz; pencil's pass band to %.4g Hz",
            id->band_hi, pass_band(id));
    if (id->opts.fmin > 0.0 || isfinite(id->opts.fmax))
      fprintf(f, "; reported %.6g .. %.6g Hz, %d mode%s fitted outside it and not reported",
              id->opts.fmin, fmin(id->opts.fmax, 0.5 * id->fs), id->nout, id->nout == 1 ? "" : "s");
    fputc('\n', f);
    if (id->nch > 1) {
      fprintf(f, "weights   each channel by its noise rms (spectrum floor):");
      for (int c = 0; c < id->nch; c++)
        fprintf(f, "%s %s %.3g", c ? ";" : "", col_name(r, c), id->noise_ch[c]);
      fputc('\n', f);
    }
    fprintf(f,
            "stable    f within %.3g %%, zeta within %.3g %% + %.3g, over %d orders: %d stable "
            "poles\n",
            100.0 * id->opts.stab_freq, 100.0 * id->opts.stab_damp, id->opts.stab_freq,
            id->opts.stab_orders, nstable(id));
    fprintf(f,
            "noise     floor: matched-filter SNR >= %.3g; %d stable pole%s below it not "
            "reported\n",
            id->opts.snr_min, id->nbelow, id->nbelow == 1 ? "" : "s");
  } else
    fprintf(f, "method    spectral peaks, then the fit\n");
  fprintf(f, "trend     %s fitted jointly with the modes (a real pole at 0 Hz is no mode):",
          id->trend == 0   ? "offset"
          : id->trend == 1 ? "offset + linear drift"
                           : "offset + linear + quadratic drift");
  for (int c = 0; c < id->nch; c++) {
    fprintf(f, "%s %s %.6g", c ? ";" : "", col_name(r, c), trend_si(id, c, 0));
    if (id->trend >= 1)
      fprintf(f, " %+.4g/s", trend_si(id, c, 1));
    if (id->trend >= 2)
      fprintf(f, " %+.4g/s^2", trend_si(id, c, 2));
  }
  fputc('\n', f);
  if (id->ntrend > 0 || id->trend_dropped) {
    fprintf(f, "trend     poles (slow: |s| < 2 pi / T; fitted with the modes, no modes):%s",
            id->ntrend ? "" : " none");
    for (int k = id->ncomp + id->nout; k < id->ncomp + id->nout + id->ntrend; k++) {
      const fm_component *c = &id->comp[k];
      if (c->freq == 0.0)
        fprintf(f, " %.4g exp(-%.4g t)", c->res_amp[0] * cos(c->res_phase[0]), c->sigma);
      else
        fprintf(f, " %.4g Hz (sigma %.4g /s, amplitude %.4g)", c->freq, c->sigma, c->res_amp[0]);
      fprintf(f, "%s", k + 1 < id->ncomp + id->nout + id->ntrend ? ";" : "");
    }
    if (id->trend_dropped)
      fprintf(f, " (the fit with the diagram's slow poles did not converge: they were left out)");
    fputc('\n', f);
  }
  if (id->fit_converged)
    fprintf(f,
            "fit       converged in %d iterations: residual rms %.4g (signal rms %.4g: %.2g %%)\n",
            id->iterations, id->rms_resid, id->rms_signal, 100.0 * id->rms_resid / id->rms_signal);
  else
    fprintf(f, "fit       DID NOT CONVERGE: frequencies are the starting values, no damping\n");
  int nc = 0;
  fm_col *col = comp_cols(id, &nc);
  fm_cell *row = col ? calloc((size_t)nc, sizeof *row) : NULL;
  if (!row) {
    free(col);
    return -1;
  }
  fputc('\n', f);
  fm_out_text_head(f, col, nc, "", "  ");
  for (int k = 0; k < id->ncomp; k++)
    fm_out_text_row(f, col, nc, comp_row(id, k, row), "", "  ");
  free(row);
  free(col);
  if (id->nch > 1 && id->ncomp > 0) {
    fprintf(f,
            "\nresidues: amplitude (column units) and phase (deg) of A exp(-sigma t) cos(w t + "
            "phase)\n%4s",
            "comp");
    for (int c = 0; c < id->nch; c++)
      fprintf(f, "  %24.24s", col_name(r, c));
    fputc('\n', f);
    for (int k = 0; k < id->ncomp; k++) {
      fprintf(f, "%4d", k + 1);
      for (int c = 0; c < id->nch; c++)
        fprintf(f, "  %12.6g %+8.2f deg", id->comp[k].res_amp[c],
                id->comp[k].res_phase[c] * 180.0 / FM_PI);
      fputc('\n', f);
    }
  }
  fprintf(f, "\nstatus: %s\n", id->fit_converged ? "ok" : "fit did not converge");
  return 0;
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
    int nc = 0;
    fm_col *col = comp_cols(r->id, &nc);
    fm_cell *row = calloc((size_t)nc, sizeof *row);
    if (col && row) {
      fm_out_csv_head(f, col, nc);
      for (int k = 0; k < r->id->ncomp; k++)
        fm_out_csv_row(f, col, nc, comp_row(r->id, k, row));
    }
    free(row);
    free(col);
    if (!col || !row) {
      fclose(f);
      free(buf);
      return NULL;
    }
  } else if (render_text(f, r)) {
    fclose(f);
    free(buf);
    return NULL;
  }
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

/* The stabilization diagram's points of one status (0 new, 1 stable in
 * frequency, 2 stable; real poles are not drawn) up to ftop Hz into x, y
 * (order); returns the count. */
static int diagram(const fm_identification *id, int status, double ftop, double *x, double *y) {
  int m = 0;
  for (int i = 0; i < id->npoles; i++) {
    const fm_pole *p = &id->poles[i];
    if (!p->real && p->stable == status && p->freq <= ftop) {
      x[m] = p->freq;
      y[m++] = p->order;
    }
  }
  return m;
}

fm_status fm_plot_identify(const fm_ident_report *r, const char *path, fm_error *err) {
  enum { BUCKETS = 1500 };
  const fm_identification *id = r->id;
  const int K = id->ncomp, pencil = id->method == FM_ID_PENCIL && id->npoles > 0;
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
  size_t cap = 2 * BUCKETS + 2, np = (size_t)id->npoles;
  double *buf = malloc((6 * cap + 4 * (size_t)K + 2 * np) * sizeof *buf);
  double *model = malloc((size_t)n * sizeof *model), *mag = malloc((size_t)ns * sizeof *mag);
  fm_series *s = calloc((size_t)K + 6, sizeof *s);
  char(*lab)[48] = malloc(((size_t)K + 6) * sizeof *lab);
  fm_status st = FM_OK;
  if (!buf || !model || !mag || !s || !lab) {
    st = fm_fail(err, FM_ESYS, "out of memory");
    goto done;
  }
  double *tx = buf, *ty = tx + cap, *mx = ty + cap, *my = mx + cap, *fx = my + cap, *fy = fx + cap,
         *vl = fy + cap, *px = vl + 4 * K, *py = px + np;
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
  /* the spectrum: as it is, or on the diagram's order axis (log, scaled) */
  double ytop = pencil ? id->max_order + 2.0 : mtop, ylow = pencil ? 0.0 : mlow;
  if (pencil) {
    double l0 = log10(mlow), l1 = log10(mtop);
    for (int i = 0; i < nf; i++)
      fy[i] = l1 > l0 ? id->max_order * (log10(fy[i]) - l0) / (l1 - l0) : 0.0;
  }
  snprintf(lab[2], sizeof lab[2], pencil ? "|FFT| (log, scaled)" : "|FFT| (Hann)");
  s[2] = (fm_series){lab[2], nf, fx, fy, 0};
  int ns2 = 3;
  if (pencil) { /* the poles by status: new, stable in frequency, stable */
    static const int style[3] = {FM_SCATTER_DOT, FM_SCATTER_RING, FM_SCATTER_DISC};
    static const char *const what[3] = {"pole (new)", "stable in f", "stable in f and zeta"};
    double *x = px, *y = py;
    for (int stt = 0; stt < 3; stt++) {
      int m = diagram(id, stt, ftop, x, y);
      snprintf(lab[ns2], sizeof lab[ns2], "%s", what[stt]);
      s[ns2] = (fm_series){lab[ns2], m, x, y, style[stt]};
      ns2++;
      x += m;
      y += m;
    }
  }
  for (int k = 0; k < K; k++) {
    const fm_component *c = &id->comp[k];
    double fk = id->fit_converged ? c->freq : c->freq_fft;
    double *x = vl + 4 * k, *y = x + 2;
    x[0] = x[1] = fk;
    y[0] = ylow;
    y[1] = ytop;
    snprintf(lab[ns2 + k], sizeof lab[ns2 + k], "f%d = %.5g Hz", k + 1, fk);
    s[ns2 + k] = (fm_series){lab[ns2 + k], 2, x, y, 1};
  }
  char ylab[96];
  snprintf(ylab, sizeof ylab, "%s", r->column);
  fm_panel p[2] = {
      {"Signal and fitted model", "time t [s]", ylab, 0, 0, 0, NULL, 2, s},
      {pencil ? "Stabilization diagram over the spectrum" : "Spectrum and identified frequencies",
       "frequency f [Hz]", pencil ? "model order (poles)" : "|FFT| (amplitude units)", 0, !pencil,
       0, NULL, ns2 - 2 + K, s + 2}};
  st = fm_plot(path, p, 2, 1, 1000, 900, err);
done:
  free(buf);
  free(model);
  free(mag);
  free(s);
  free(lab);
  return st;
}

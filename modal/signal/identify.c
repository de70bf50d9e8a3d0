/*
 * identify.c -- fm_identify (fm_identify.h): the checks, the spectrum, its
 * peaks, and the hand-over to the damped-sinusoid fit (fit.c) for the FFT
 * method; the pencil method is identify_pencil.c.
 *
 * Spectrum: the mean removed, a Hann window, zero padding to 4x the next
 * power of two (FFTW r2c), magnitude scaled so that a sinusoid of amplitude
 * A shows a peak of about A.  Peaks: local maxima in [fmin, fmax] above
 * min_rel x the largest, located by a parabola through the log magnitude of
 * the three bins around the maximum.  They are taken largest first, each at
 * least two un-padded bins (2 / record length) from those already taken; a
 * peak within 8 x max(un-padded bin, half width at half maximum) of a
 * stronger one and below 5 % of it is taken for a side lobe of the window
 * (Hann's first is at -31.5 dB, 2.7 %; a decay narrows the effective window
 * and widens its lobes) and dropped, as is one from which the magnitude does
 * not fall to half on the way to a stronger peak (noise on that peak's skirt).
 */
#include "fm_identify.h"
#include "identify_internal.h"

#include <fftw3.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

fm_identify_opts fm_identify_opts_default(void) {
  return (fm_identify_opts){3, 0.01, 0.0, INFINITY, FM_ID_PENCIL, 1, 40, 0, 1e-4, 2e-3, 5, 10.0};
}

void fm_identification_free(fm_identification *id) {
  if (!id)
    return;
  free(id->spec_f);
  free(id->spec_mag);
  free(id->poles);
  free(id);
}

double fm_identify_model_ch(const fm_identification *id, int ch, double t) {
  double T = (double)id->nsamples / id->fs, u = t / T;
  double y = id->trend_coef[ch][0] + u * (id->trend_coef[ch][1] + u * id->trend_coef[ch][2]);
  for (int k = 0; k < id->ncomp + id->nout + id->ntrend; k++) { /* all that was fitted */
    const fm_component *c = &id->comp[k];
    double w = 2.0 * FM_PI * c->freq;
    y += c->res_amp[ch] * exp(-c->sigma * t) * cos(w * t + c->res_phase[ch]);
  }
  return y;
}

double fm_identify_model(const fm_identification *id, double t) {
  return fm_identify_model_ch(id, 0, t);
}

void fm_ident_take_fit(fm_identification *id, const fm_fit_result *r, int K, const double *wch) {
  id->fit_converged = r->converged;
  id->iterations = r->iterations;
  id->ncomp = K;
  for (int c = 0; c < id->nch; c++) {
    double w = wch ? wch[c] : 1.0;
    for (int d = 0; d < 3; d++)
      id->trend_coef[c][d] = r->trend[c][d] / w;
    id->rms_resid_ch[c] = r->rms_resid[c] / w;
  }
  id->offset = id->trend_coef[0][0];
  id->rms_resid = id->rms_resid_ch[0];
  for (int k = 0; k < K; k++) {
    fm_component *c = &id->comp[k];
    double s = r->sigma[k], w = r->omega[k];
    for (int ch = 0; ch < id->nch; ch++) {
      double wc = wch ? wch[ch] : 1.0, a = r->a[ch][k] / wc, b = r->b[ch][k] / wc;
      c->res_amp[ch] = hypot(a, b);
      c->res_phase[ch] = atan2(-b, a);
      c->res_amp_se[ch] = r->amp_se[ch][k] / wc;
      c->res_phase_se[ch] = r->phase_se[ch][k];
    }
    c->a = r->a[0][k] / (wch ? wch[0] : 1.0);
    c->b = r->b[0][k] / (wch ? wch[0] : 1.0);
    c->amplitude = hypot(c->a, c->b);
    c->sigma = r->converged ? s : 0.0;
    c->freq = r->converged ? w / (2.0 * FM_PI) : c->freq_fft;
    c->zeta = r->converged ? s / sqrt(s * s + w * w) : NAN;
    c->freq_se = r->omega_se[k] / (2.0 * FM_PI);
    c->zeta_se = r->zeta_se[k];
  }
}

typedef struct {
  double mag;
  long k;
} cand;

static int by_mag(const void *pa, const void *pb) {
  const cand *a = pa, *b = pb;
  return (a->mag < b->mag) - (a->mag > b->mag);
}

/* Check the arguments and the signal; fills *scale, a power of two that
 * brings max |y| into [0.5, 1), and the mean and rms of y * scale.  Every
 * later stage works on the scaled signal, so that no sum of squares under-
 * or overflows (a record of amplitude 1e-200 or 1e200 is a record like any
 * other), and the scaling by a power of two is exact. */
static fm_status check_opts(long n, const fm_identify_opts *o, int nch, fm_error *err) {
  if (o->max_peaks < 1 || o->max_peaks > FM_FIT_MAXK)
    return fm_fail(err, FM_EINPUT, "max_peaks = %d, expected 1..%d", o->max_peaks, FM_FIT_MAXK);
  if (!(o->min_rel >= 0.0 && o->min_rel < 1.0))
    return fm_fail(err, FM_EINPUT, "min_rel = %g, expected 0 <= min_rel < 1", o->min_rel);
  if (!(o->fmin >= 0.0) || !isfinite(o->fmin) || !(o->fmax > o->fmin))
    return fm_fail(err, FM_EINPUT, "band %g .. %g Hz, expected 0 <= fmin < fmax", o->fmin, o->fmax);
  if (o->method != FM_ID_PENCIL && o->method != FM_ID_FFT)
    return fm_fail(err, FM_EINPUT, "method %d, expected pencil (%d) or fft (%d)", o->method,
                   FM_ID_PENCIL, FM_ID_FFT);
  if (o->method == FM_ID_FFT && nch != 1)
    return fm_fail(err, FM_EINPUT, "%d channels: the FFT method identifies one", nch);
  if (o->trend < 0 || o->trend > 2)
    return fm_fail(err, FM_EINPUT, "trend degree %d, expected 0, 1 or 2", o->trend);
  if (o->max_order < 4 || o->max_order > FM_ID_MAXORDER || o->max_order % 2)
    return fm_fail(err, FM_EINPUT, "max_order = %d, expected an even order 4..%d", o->max_order,
                   FM_ID_MAXORDER);
  if (o->lags != 0 && (o->lags < 8 || o->lags > n / 2))
    return fm_fail(err, FM_EINPUT, "lags = %d, expected 0 (automatic) or 8..%ld (n / 2)", o->lags,
                   n / 2);
  if (!(o->stab_freq > 0.0 && o->stab_freq < 1.0) || !(o->stab_damp > 0.0 && o->stab_damp < 10.0))
    return fm_fail(err, FM_EINPUT,
                   "stabilization tolerances %g (frequency), %g (damping), expected 0 < tol < 1 "
                   "and 0 < tol < 10",
                   o->stab_freq, o->stab_damp);
  if (o->stab_orders < 2 || o->stab_orders > o->max_order / 2)
    return fm_fail(err, FM_EINPUT, "stab_orders = %d, expected 2..%d (max_order / 2)",
                   o->stab_orders, o->max_order / 2);
  if (!(o->snr_min >= 0.0) || !isfinite(o->snr_min))
    return fm_fail(err, FM_EINPUT, "snr_min = %g, expected a finite number >= 0", o->snr_min);
  return FM_OK;
}

static fm_status check(const double *y, long n, double dt, double *scale, double *mean, double *rms,
                       fm_error *err) {
  if (!y || n < 16)
    return fm_fail(err, FM_EINPUT, "%ld samples, identify needs at least 16", y ? n : 0L);
  if (!(dt > 0.0) || !isfinite(dt))
    return fm_fail(err, FM_EINPUT, "sampling interval dt = %g s, expected a finite dt > 0", dt);
  double amax = 0.0, ymin = INFINITY, ymax = -INFINITY;
  for (long i = 0; i < n; i++) {
    if (!isfinite(y[i]))
      return fm_fail(err, FM_EINPUT, "sample %ld is not finite (%g)", i + 1, y[i]);
    amax = fmax(amax, fabs(y[i]));
    ymin = fmin(ymin, y[i]);
    ymax = fmax(ymax, y[i]);
  }
  /* exactly constant: the mean's rounding (about n eps of it) must not pass
   * for a signal */
  if (ymax == ymin)
    return fm_fail(err, FM_EINPUT, "the signal is constant (%g): nothing to identify", ymin);
  int ex;
  frexp(amax, &ex);
  /* a power of two that brings the largest sample near 1 (2^1022 at most:
   * a subnormal signal stays below 1 rather than overflow the scale) */
  *scale = ldexp(1.0, ex < -1021 ? 1022 : -ex);
  double s = 0.0;
  for (long i = 0; i < n; i++)
    s += y[i] * *scale;
  *mean = s / (double)n;
  double ss = 0.0;
  for (long i = 0; i < n; i++) {
    double d = y[i] * *scale - *mean;
    ss += d * d;
  }
  *rms = sqrt(ss / (double)n);
  /* constant up to round-off, relative to the signal's own size */
  if (!(*rms > 1e-14 * fmax(fabs(*mean), DBL_MIN)))
    return fm_fail(err, FM_EINPUT, "the signal is constant (%g): nothing to identify",
                   *mean / *scale);
  return FM_OK;
}

static int by_value(const void *pa, const void *pb) {
  const double a = *(const double *)pa, b = *(const double *)pb;
  return (a > b) - (a < b);
}

/* The median of m[1..ns-1] (DC aside), using w[ns] as scratch. */
static double median(const double *m, int ns, double *w) {
  memcpy(w, m + 1, (size_t)(ns - 1) * sizeof *w);
  qsort(w, (size_t)(ns - 1), sizeof *w, by_value);
  return w[(ns - 1) / 2];
}

/* The windowed, padded magnitude spectrum into id->spec_*: of the one
 * channel, or with several the mean over channels of each one's spectrum
 * over its own floor (so that the floor is about 1 and a line stands at its
 * signal-to-noise ratio).  A channel's floor is the median of its magnitude
 * (DC aside): for white noise of rms s, 2 s sqrt(sum w^2) / sum w times the
 * Rayleigh median sqrt(ln 2), about 2.04 s / sqrt(n) with the Hann window,
 * whence id->noise_ch[c] = floor sqrt(n) / 2.04 (a record whose lines fill
 * more than half the spectrum has a higher floor); id->spec_floor is the
 * median of the spectrum kept. */
static fm_status spectrum(const double *const *y, int C, long n, const double *mean,
                          fm_identification *id, fm_error *err) {
  long p2 = 1;
  while (p2 < n)
    p2 *= 2;
  long N = 4 * p2;
  if (N > 1L << 30)
    return fm_fail(err, FM_EINPUT, "%ld samples: too many for the spectrum", n);
  double *in = fftw_malloc((size_t)N * sizeof *in);
  fftw_complex *out = fftw_malloc((size_t)(N / 2 + 1) * sizeof *out);
  id->nspec = (int)(N / 2 + 1);
  id->spec_f = malloc((size_t)id->nspec * sizeof *id->spec_f);
  id->spec_mag = calloc((size_t)id->nspec, sizeof *id->spec_mag);
  double *mc = malloc((size_t)id->nspec * sizeof *mc), *wk = malloc((size_t)id->nspec * sizeof *wk);
  fftw_plan plan = in && out ? fftw_plan_dft_r2c_1d((int)N, in, out, FFTW_ESTIMATE) : NULL;
  fm_status st = FM_OK;
  if (!plan || !id->spec_f || !id->spec_mag || !mc || !wk) {
    st = fm_fail(err, FM_ESYS, "out of memory for a %ld-point FFT", N);
    goto done;
  }
  id->bin = id->fs / (double)N;
  for (int c = 0; c < C; c++) {
    double wsum = 0.0;
    for (long i = 0; i < n; i++) {
      double w = 0.5 - 0.5 * cos(2.0 * FM_PI * (double)i / (double)(n - 1));
      in[i] = (y[c][i] - mean[c]) * w;
      wsum += w;
    }
    memset(in + n, 0, (size_t)(N - n) * sizeof *in);
    fftw_execute(plan);
    for (long k = 0; k < N / 2 + 1; k++) {
      id->spec_f[k] = (double)k * id->bin;
      mc[k] = 2.0 * hypot(out[k][0], out[k][1]) / wsum;
    }
    double fl = median(mc, id->nspec, wk);
    id->noise_ch[c] = fl * sqrt((double)n) / 2.04;
    double wc = C == 1 ? 1.0 : fl > 0.0 ? 1.0 / (fl * C) : 0.0;
    for (long k = 0; k < N / 2 + 1; k++)
      id->spec_mag[k] += mc[k] * wc;
  }
  id->spec_floor = median(id->spec_mag, id->nspec, wk);
done:
  free(mc);
  free(wk);
  if (plan)
    fftw_destroy_plan(plan);
  fftw_free(in);
  fftw_free(out);
  return st;
}

fm_status fm_ident_band_hi(const double *const *y, int C, long n, double dt, double *fhi,
                           fm_error *err) {
  *fhi = 0.0;
  long N = 1;
  while (N < 2 * n)
    N *= 2;
  double *in = fftw_malloc((size_t)N * sizeof *in);
  fftw_complex *out = fftw_malloc((size_t)(N / 2 + 1) * sizeof *out);
  double *comb = malloc((size_t)(N / 2 + 1) * sizeof *comb);
  double *mc = malloc((size_t)(N / 2 + 1) * sizeof *mc), *wk = malloc((size_t)(N / 2 + 1) * sizeof *wk);
  fm_status st = FM_OK;
  if (!in || !out || !comb || !mc || !wk) {
    st = fm_fail(err, FM_ESYS, "out of memory for the band's spectra");
    goto done;
  }
  for (long ns = n; ns >= 256 || ns == n; ns /= 4) {
    long M = 1;
    while (M < 2 * ns)
      M *= 2;
    const int nk = (int)(M / 2 + 1);
    fftw_plan plan = fftw_plan_dft_r2c_1d((int)M, in, out, FFTW_ESTIMATE);
    if (!plan) {
      st = fm_fail(err, FM_ESYS, "out of memory for a %ld-point FFT", M);
      goto done;
    }
    memset(comb, 0, (size_t)nk * sizeof *comb);
    for (int c = 0; c < C; c++) {
      double mean = 0.0;
      for (long i = 0; i < ns; i++)
        mean += y[c][i] / (double)ns;
      for (long i = 0; i < ns; i++)
        in[i] = (y[c][i] - mean) * (0.5 - 0.5 * cos(2.0 * FM_PI * (double)i / (double)(ns - 1)));
      memset(in + ns, 0, (size_t)(M - ns) * sizeof *in);
      fftw_execute(plan);
      for (int k = 0; k < nk; k++)
        mc[k] = hypot(out[k][0], out[k][1]);
      double fl = median(mc, nk, wk);
      for (int k = 0; k < nk; k++)
        comb[k] += fl > 0.0 ? mc[k] / fl : 0.0;
    }
    fftw_destroy_plan(plan);
    double fl = median(comb, nk, wk);
    for (int k = 1; k < nk; k++)
      if (comb[k] >= 10.0 * fl)
        *fhi = fmax(*fhi, (double)k / ((double)M * dt));
    if (ns < 1024)
      break;
  }
done:
  fftw_free(in);
  fftw_free(out);
  free(comb);
  free(mc);
  free(wk);
  return st;
}

/* Does the magnitude fall to half of m[k] somewhere between bin k and the
 * stronger peak at bin j?  Wiggles of noise on a peak's skirt do not. */
static int valley(const double *m, long k, long j) {
  long step = j > k ? 1 : -1;
  for (long i = k; i != j; i += step)
    if (m[i] <= 0.5 * m[k])
      return 1;
  return 0;
}

/* The peaks, largest first, into id->comp[].freq_fft, amp_fft. */
static fm_status peaks(fm_identification *id, const fm_identify_opts *o, fm_error *err) {
  const double *m = id->spec_mag;
  long k0 = (long)ceil(o->fmin / id->bin), k1 = (long)floor(fmin(o->fmax, 0.5 * id->fs) / id->bin);
  if (k0 < 1)
    k0 = 1;
  if (k1 > id->nspec - 2)
    k1 = id->nspec - 2;
  cand *c = malloc((size_t)(k1 > k0 ? k1 - k0 + 1 : 1) * sizeof *c);
  if (!c)
    return fm_fail(err, FM_ESYS, "out of memory picking peaks");
  long nc = 0;
  double top = 0.0;
  for (long k = 1; k < id->nspec; k++) /* the largest of the whole spectrum */
    top = fmax(top, m[k]);
  for (long k = k0; k <= k1; k++)
    if (m[k] > m[k - 1] && m[k] >= m[k + 1])
      c[nc++] = (cand){m[k], k};
  qsort(c, (size_t)nc, sizeof *c, by_mag);
  id->ncomp = 0;
  double amp[FM_FIT_MAXK], guard[FM_FIT_MAXK];
  long kpk[FM_FIT_MAXK];
  for (long i = 0; i < nc && id->ncomp < o->max_peaks && c[i].mag >= o->min_rel * top; i++) {
    long k = c[i].k;
    double al = log(m[k - 1]), be = log(m[k]), ga = log(m[k + 1]), d = al - 2.0 * be + ga;
    double p = m[k - 1] > 0.0 && m[k + 1] > 0.0 && d < 0.0 ? 0.5 * (al - ga) / d : 0.0;
    double f = ((double)k + p) * id->bin, a = exp(be - 0.25 * (al - ga) * p);
    int keep = 1;
    for (int j = 0; j < id->ncomp && keep; j++) {
      double df = fabs(f - id->comp[j].freq_fft);
      keep = df >= 2.0 * id->resolution && !(df < guard[j] && a < 0.05 * amp[j]) &&
             valley(m, k, kpk[j]);
    }
    if (!keep)
      continue;
    long lo = k, hi = k; /* half width at half maximum, for the side-lobe guard */
    while (lo > 0 && m[lo] > 0.5 * m[k])
      lo--;
    while (hi < id->nspec - 1 && m[hi] > 0.5 * m[k])
      hi++;
    guard[id->ncomp] = 8.0 * fmax(id->resolution, 0.5 * (double)(hi - lo) * id->bin);
    amp[id->ncomp] = a;
    kpk[id->ncomp] = k;
    id->comp[id->ncomp].freq_fft = f;
    id->comp[id->ncomp].amp_fft = a;
    id->ncomp++;
  }
  free(c);
  if (id->ncomp == 0)
    return fm_fail(err, FM_ENUM, "no spectral peak between %g and %g Hz", (double)k0 * id->bin,
                   (double)k1 * id->bin);
  return FM_OK;
}

static int by_amplitude(const void *pa, const void *pb) {
  const fm_component *a = pa, *b = pb;
  return (a->amplitude < b->amplitude) - (a->amplitude > b->amplitude);
}

/* The FFT method's fit, started from the peaks; the components sorted by
 * amplitude. */
static fm_status fit(const double *y, int trend, fm_identification *id, fm_error *err) {
  const int K = id->ncomp;
  double w0[FM_FIT_MAXK], nb[FM_FIT_MAXK];
  for (int k = 0; k < K; k++) {
    double near = 2.0 * id->resolution;
    for (int j = 0; j < K; j++)
      if (j != k)
        near = fmin(near, 0.5 * fabs(id->comp[j].freq_fft - id->comp[k].freq_fft));
    w0[k] = 2.0 * FM_PI * id->comp[k].freq_fft;
    nb[k] = 2.0 * FM_PI * near;
  }
  fm_fit_result *r = malloc(sizeof *r);
  if (!r)
    return fm_fail(err, FM_ESYS, "out of memory");
  fm_status st = fm_fit_damped(&y, 1, id->nsamples, 1.0 / id->fs, K, trend, w0, NULL, nb, 0, NULL, r, err);
  if (!st) {
    fm_ident_take_fit(id, r, K, NULL);
    if (r->converged)
      qsort(id->comp, (size_t)K, sizeof id->comp[0], by_amplitude);
  }
  free(r);
  return st;
}

fm_status fm_identify(const double *y, long n, double dt, const fm_identify_opts *opts,
                      fm_identification **out, fm_error *err) {
  return fm_identify_multi(&y, 1, n, dt, opts, out, err);
}

fm_status fm_identify_multi(const double *const *y, int nch, long n, double dt,
                            const fm_identify_opts *opts, fm_identification **out, fm_error *err) {
  *out = NULL;
  fm_identify_opts o = opts ? *opts : fm_identify_opts_default();
  if (!y || nch < 1 || nch > FM_ID_MAXCH)
    return fm_fail(err, FM_EINPUT, "%d channels, expected 1..%d", y ? nch : 0, FM_ID_MAXCH);
  double scale[FM_ID_MAXCH], mean[FM_ID_MAXCH], rms[FM_ID_MAXCH];
  fm_status st = check_opts(n, &o, nch, err);
  for (int c = 0; c < nch && !st; c++) {
    fm_error e1 = {0};
    if ((st = check(y[c], n, dt, &scale[c], &mean[c], &rms[c], &e1))) {
      if (nch > 1)
        fm_fail(err, st, "channel %d: %s", c + 1, e1.msg);
      else
        fm_fail(err, st, "%s", e1.msg);
    }
  }
  if (st)
    return st;
  fm_identification *id = calloc(1, sizeof *id);
  double *buf = malloc((size_t)n * (size_t)nch * sizeof *buf);
  if (!id || !buf) {
    free(id);
    free(buf);
    return fm_fail(err, FM_ESYS, "out of memory");
  }
  const double *ys[FM_ID_MAXCH];
  for (int c = 0; c < nch; c++) {
    for (long i = 0; i < n; i++)
      buf[(size_t)c * (size_t)n + (size_t)i] = y[c][i] * scale[c];
    ys[c] = buf + (size_t)c * (size_t)n;
  }
  id->method = o.method;
  id->opts = o;
  id->nch = nch;
  id->trend = o.trend;
  id->fs = 1.0 / dt;
  id->nsamples = n;
  id->resolution = 1.0 / ((double)n * dt);
  id->rms_signal = rms[0];
  id->rms_resid = NAN;
  if (!(st = spectrum(ys, nch, n, mean, id, err))) {
    if (o.method == FM_ID_FFT) {
      if (!(st = peaks(id, &o, err)))
        st = fit(ys[0], o.trend, id, err);
    } else
      st = fm_ident_pencil(ys, nch, n, dt, &o, id, err);
  }
  free(buf);
  if (st) {
    fm_identification_free(id);
    return st;
  }
  /* back to signal units: everything proportional to the signal */
  id->rms_signal /= scale[0];
  id->rms_resid /= scale[0];
  id->offset /= scale[0];
  for (int c = 0; c < nch; c++) {
    id->rms_resid_ch[c] /= scale[c];
    id->noise_ch[c] /= scale[c];
    for (int d = 0; d < 3; d++)
      id->trend_coef[c][d] /= scale[c];
  }
  for (int k = 0; k < id->ncomp + id->nout + id->ntrend; k++) {
    fm_component *c = &id->comp[k];
    c->amp_fft /= nch == 1 ? scale[0] : 1.0;
    c->amplitude /= scale[0];
    c->a /= scale[0];
    c->b /= scale[0];
    for (int ch = 0; ch < nch; ch++) {
      c->res_amp[ch] /= scale[ch];
      c->res_amp_se[ch] /= scale[ch];
    }
  }
  if (nch == 1) {
    for (int k = 0; k < id->nspec; k++)
      id->spec_mag[k] /= scale[0];
    id->spec_floor /= scale[0];
  }
  *out = id;
  return FM_OK;
}

/*
 * identify_pencil.c -- the pencil method of fm_identify (fm_identify.h):
 * detrend, matrix pencil over the orders (pencil.c), stabilization
 * (stabilize.c), then the joint fit (fit.c) started at the physical poles,
 * with the components under the noise floor dropped.
 *
 * The pencil sees each channel less its least-squares trend polynomial and
 * scaled to unit rms, low-pass filtered and decimated by r when the record
 * is sampled far faster than its content (a pencil of L lags sees L dt
 * seconds; r keeps L dt long enough to separate close modes at a cost of
 * O(L^2 n / r)).  The filter is a Blackman-windowed sinc of 20 r + 1 taps,
 * cut at 0.4 / r cycles per sample, and only its full-overlap output is
 * kept: an FIR filter multiplies each exponential z^i by H(z) and leaves the
 * poles where they are, so the decimated record has the poles z^r exactly
 * (and the fit that follows is on the full record).  r is the largest
 * integer with r <= 0.267 fs / f_hi (the cut-off 1.5 f_hi at least) and at
 * least 600 samples left, f_hi the highest frequency of the band where the
 * spectrum reaches min_rel of its largest value; so that every sensor weighs alike whatever its
 * units; the trend is then fitted jointly with the modes in the final fit, where it belongs (a
 * polynomial removed first would take a little of every slow decay with it).  With several channels
 * the fit weighs each by the inverse of its residual rms (a first fit gives it, a second uses it),
 * so that the residual variance s^2 that scales the standard errors is one number for the whole
 * stack, as the least-squares covariance s^2 (J^T J)^-1 assumes.
 */
#include "identify_internal.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* z = y less its least-squares polynomial of degree D in u = t / T, over n
 * samples (normal equations on the few Legendre-like monomials: D <= 2,
 * u in [0, 1), well conditioned enough); returns the rms of z. */
static double detrend(const double *y, long n, int D, double *z) {
  double G[9] = {0}, r[3] = {0};
  const int m = D + 1;
  for (long i = 0; i < n; i++) {
    double u = (double)i / (double)n, pw[3] = {1.0, u, u * u};
    for (int a = 0; a < m; a++) {
      r[a] += pw[a] * y[i];
      for (int b = 0; b < m; b++)
        G[a * m + b] += pw[a] * pw[b];
    }
  }
  int ipiv[3];
  if (LAPACKE_dgesv(LAPACK_ROW_MAJOR, m, 1, G, m, ipiv, r, 1) != 0)
    r[0] = r[1] = r[2] = 0.0;
  double ss = 0.0;
  for (long i = 0; i < n; i++) {
    double u = (double)i / (double)n;
    z[i] = y[i] - (r[0] + (m > 1 ? u * r[1] : 0.0) + (m > 2 ? u * u * r[2] : 0.0));
    ss += z[i] * z[i];
  }
  return sqrt(ss / (double)n);
}

/* The decimation factor for the band up to f_hi (see the top). */
static int decimation(const fm_identification *id, const fm_identify_opts *o, long n) {
  double top = 0.0, fhi = 0.0;
  for (int k = 1; k < id->nspec; k++)
    top = fmax(top, id->spec_mag[k]);
  for (int k = 1; k < id->nspec; k++)
    if (id->spec_mag[k] >= o->min_rel * top && id->spec_f[k] >= o->fmin && id->spec_f[k] <= o->fmax)
      fhi = id->spec_f[k];
  if (!(fhi > 0.0))
    return 1;
  double r = floor(0.267 * id->fs / fhi);
  if (r > (double)(n / 600))
    r = (double)(n / 600);
  if (r > 256.0)
    r = 256.0;
  return r < 2.0 ? 1 : (int)r;
}

/* z[0..*nz-1] = y low-pass filtered (cut 0.4 / r) and taken every r-th
 * sample, full-overlap output only; r = 1 copies; h holds the 20 r + 1 taps. */
static void decimate(const double *y, long n, int r, double *h, double *z, long *nz) {
  if (r == 1) {
    memmove(z, y, (size_t)n * sizeof *z);
    *nz = n;
    return;
  }
  const int taps = 20 * r + 1, mid = taps / 2;
  const double fc = 0.4 / r;
  double hs = 0.0;
  for (int m = 0; m < taps; m++) {
    double x = (double)(m - mid), a = 2.0 * FM_PI * m / (taps - 1);
    double sinc = m == mid ? 2.0 * fc : sin(2.0 * FM_PI * fc * x) / (FM_PI * x);
    h[m] = sinc * (0.42 - 0.5 * cos(a) + 0.08 * cos(2.0 * a));
    hs += h[m];
  }
  long k = 0;
  for (long i = taps - 1; i < n; i += r) {
    double acc = 0.0;
    for (int m = 0; m < taps; m++)
      acc += h[m] * y[i - m];
    z[k++] = acc / hs; /* in place is safe: z[k] with k <= (i - taps + 1) / r < i - m */
  }
  *nz = k;
}

/* Matched-filter SNR of component k: its fitted part's energy over all
 * (weighted) channels against the residual variance s2. */
static double snr(const fm_fit_result *r, int C, long n, double dt, int k) {
  double e = 0.0;
  for (int c = 0; c < C; c++)
    for (long i = 0; i < n; i++) {
      double t = (double)i * dt, w = r->omega[k];
      double u = exp(-r->sigma[k] * t) * (r->a[c][k] * cos(w * t) + r->b[c][k] * sin(w * t));
      e += u * u;
    }
  /* a failed start (non-finite amplitudes or residual) ranks weakest */
  if (!isfinite(e) || !isfinite(r->s2))
    return 0.0;
  return r->s2 > 0.0 ? sqrt(e / r->s2) : INFINITY;
}

static int comp_by_snr(const void *pa, const void *pb) {
  const fm_component *a = pa, *b = pb;
  return (a->snr < b->snr) - (a->snr > b->snr);
}

typedef struct {
  double w, s, f0, snr; /* start: rad/s, 1/s; the pole's frequency, Hz; SNR after the fit */
  int run;
} start;

static int by_snr(const void *pa, const void *pb) {
  const start *a = pa, *b = pb;
  return (a->snr < b->snr) - (a->snr > b->snr);
}

/* Fit the K starts to the weighted channels yw (re-weighted once when
 * C > 1); fills r and each start's snr. */
static fm_status fit_starts(const double *const *ys, double *const *yw, int C, long n, double dt,
                            int D, start *st, int K, double T, double *wch, fm_fit_result *r,
                            fm_error *err) {
  double w0[FM_FIT_MAXK], s0[FM_FIT_MAXK], nb[FM_FIT_MAXK];
  for (int k = 0; k < K; k++) {
    double near = 2.0 / T;
    for (int j = 0; j < K; j++)
      if (j != k)
        near = fmin(near, 0.5 * fabs(st[j].f0 - st[k].f0));
    w0[k] = st[k].w;
    s0[k] = st[k].s;
    nb[k] = 2.0 * FM_PI * near;
  }
  const int passes = C > 1 ? 2 : 1;
  for (int pass = 0; pass < passes; pass++) {
    for (int c = 0; c < C; c++)
      for (long i = 0; i < n; i++)
        yw[c][i] = ys[c][i] * wch[c];
    fm_status e = fm_fit_damped((const double *const *)yw, C, n, dt, K, D, w0, s0, nb, r, err);
    if (e)
      return e;
    if (!r->converged || pass == passes - 1)
      break;
    for (int c = 0; c < C; c++) /* each channel's residual rms to sqrt(s2) */
      if (r->rms_resid[c] > 0.0)
        wch[c] *= sqrt(r->s2) / r->rms_resid[c];
  }
  for (int k = 0; k < K; k++)
    st[k].snr = snr(r, C, n, dt, k);
  return FM_OK;
}

fm_status fm_ident_pencil(const double *const *ys, int C, long n, double dt,
                          const fm_identify_opts *o, fm_identification *id, fm_error *err) {
  const double T = (double)n * dt, fnyq = 0.5 / dt;
  double *buf = malloc((size_t)C * (size_t)n * sizeof *buf);
  fm_fit_result *r = malloc(sizeof *r);
  double *h = NULL;
  fm_status st = FM_OK;
  if (!buf || !r) {
    st = fm_fail(err, FM_ESYS, "out of memory");
    goto done;
  }
  double *z[FM_ID_MAXCH], wch[FM_ID_MAXCH];
  for (int c = 0; c < C; c++) {
    z[c] = buf + (size_t)c * (size_t)n;
    double rz = detrend(ys[c], n, o->trend, z[c]);
    wch[c] = rz > 0.0 ? 1.0 / rz : 1.0;
    for (long i = 0; i < n; i++)
      z[c][i] *= wch[c];
  }
  int rd = decimation(id, o, n);
  long nz = n;
  h = malloc((size_t)(20 * rd + 1) * sizeof *h);
  if (!h) {
    st = fm_fail(err, FM_ESYS, "out of memory");
    goto done;
  }
  for (int c = 0; c < C; c++)
    decimate(z[c], n, rd, h, z[c], &nz);
  int L = o->lags ? o->lags : (int)(nz / 3 < 300 ? nz / 3 : 300);
  if (L > nz / 2)
    L = (int)(nz / 2);
  id->lags = L;
  id->decimation = rd;
  id->max_order = o->max_order < L - 1 ? o->max_order : (L - 1) - (L - 1) % 2;
  if ((st = fm_pencil_poles((const double *const *)z, C, nz, dt * rd, o->max_order, L, &id->poles,
                            &id->npoles, err)))
    goto done;
  int phys[FM_FIT_MAXK], nphys = 0;
  if ((st = fm_stabilize(id->poles, id->npoles, o, o->fmin, fmin(o->fmax, fnyq), phys, &nphys,
                         FM_FIT_MAXK, err)))
    goto done;
  if (nphys == 0) {
    st = fm_fail(err, FM_ENUM,
                 "no mode: no pole between %g and %g Hz is stable over %d consecutive orders "
                 "(frequency within %g %%, damping within %g %% + %g) up to order %d: noise only, "
                 "or criteria too strict for this record",
                 o->fmin, fmin(o->fmax, fnyq), o->stab_orders, 100.0 * o->stab_freq,
                 100.0 * o->stab_damp, o->stab_freq, id->max_order);
    goto done;
  }
  start s[FM_FIT_MAXK];
  int K = nphys;
  for (int k = 0; k < K; k++) {
    const fm_pole *p = &id->poles[phys[k]];
    s[k] = (start){2.0 * FM_PI * p->freq, p->sigma, p->freq, 0.0, p->run + 1};
  }
  /* Fit; drop what is under the noise floor or beyond max_peaks, or, when
   * the fit does not converge, the weakest (by the linear start's SNR); refit. */
  for (;;) {
    if ((st = fit_starts(ys, z, C, n, dt, o->trend, s, K, T, wch, r, err)))
      goto done;
    start ranked[FM_FIT_MAXK];
    for (int k = 0; k < K; k++) { /* the next round starts from the fit */
      if (r->converged) {
        s[k].w = r->omega[k];
        s[k].s = r->sigma[k];
      }
      ranked[k] = s[k];
    }
    qsort(ranked, (size_t)K, sizeof *ranked, by_snr);
    int keep = 0;
    while (keep < K && keep < o->max_peaks && ranked[keep].snr >= o->snr_min)
      keep++;
    if (keep == K && (r->converged || K == 1))
      break; /* s[] is in the fit's order */
    if (keep == K)
      keep--;
    for (int k = keep; k < K; k++)
      id->nbelow += ranked[k].snr < o->snr_min;
    K = keep;
    memcpy(s, ranked, (size_t)K * sizeof *s);
    if (K == 0) {
      st = fm_fail(err, FM_ENUM,
                   "no mode: %d of the %d stable pole%s under the noise floor (matched-filter "
                   "SNR below %g)%s",
                   id->nbelow, nphys, nphys == 1 ? " is" : "s are", o->snr_min,
                   id->nbelow < nphys ? ", the fit of the others did not converge" : "");
      goto done;
    }
  }
  for (int k = 0; k < K; k++) {
    id->comp[k].freq_fft = s[k].f0;
    id->comp[k].stable_orders = s[k].run;
    id->comp[k].snr = r->converged ? s[k].snr : NAN;
  }
  fm_ident_take_fit(id, r, K, wch);
  if (r->converged)
    qsort(id->comp, (size_t)K, sizeof id->comp[0], comp_by_snr);
done:
  free(buf);
  free(r);
  free(h);
  return st;
}

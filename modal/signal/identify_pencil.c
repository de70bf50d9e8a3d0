/*
 * identify_pencil.c -- the pencil method of fm_identify (fm_identify.h):
 * detrend, matrix pencil over the orders (pencil.c), stabilization
 * (stabilize.c), then the joint fit (fit.c) started at the physical poles,
 * with the components under the noise floor dropped.
 *
 * The pencil sees each channel less its least-squares trend polynomial,
 * scaled to unit rms (one channel) or to unit noise (several: each divided
 * by its noise rms from its spectrum's floor, identify.c, so that a clean
 * sensor dominates the common subspace and a noisy one adds what it can),
 * low-pass filtered and decimated by r when the record is sampled far
 * faster than its content (a pencil of L lags sees L dt seconds; r keeps
 * L dt long enough to separate close modes at a cost of O(L^2 n / r)).  The
 * filter is a Blackman-windowed sinc of 40 r + 1 taps cut at 0.3 / r cycles
 * per sample: its transition band (about 5.5 / taps wide) runs from 0.23 / r
 * to 0.37 / r, below the decimated Nyquist frequency 0.5 / r, so nothing
 * that passes aliases; only its full-overlap output is kept: an FIR filter
 * multiplies each exponential z^i by H(z) and leaves the poles where they
 * are, so the decimated record has the poles z^r exactly (and the fit that
 * follows is on the full record).  r is the largest integer with
 * r <= 0.2 fs / f_hi (the pass band, 0.2 of the decimated rate, reaches
 * f_hi) and at least 600 samples left, f_hi the highest frequency where the
 * spectrum reaches min_rel of its peak.  When the spectrum stands 10 x above
 * its floor beyond that pass band (fm_ident_band_hi: the whole record and
 * its first quarters, so that a weak, short decay counts), a second pencil,
 * decimated for that band, adds its stable modes above the first's pass
 * band.  The trend
 * polynomial is fitted jointly with the modes in the final fit, where it
 * belongs (a polynomial removed first would take a little of every slow
 * decay with it), and so are the diagram's trend poles (stabilize.c); a
 * trend pole under the noise floor is dropped, and all are when the fit
 * with them does not converge.  Every stable mode up to the Nyquist
 * frequency is fitted; the band [fmin, fmax] and max_peaks choose only
 * which are reported.  With several channels the fit weighs each by the
 * inverse of its residual rms (a first fit gives it, a second uses it), so
 * that the residual variance s^2 that scales the standard errors is one
 * number for the whole stack, as the least-squares covariance
 * s^2 (J^T J)^-1 assumes.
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

/* The decimation factor for the band up to fhi Hz (see the top). */
static int decimation(const fm_identification *id, double fhi, long n) {
  if (!(fhi > 0.0))
    return 1;
  double r = floor(0.2 * id->fs / fhi);
  if (r > (double)(n / 600))
    r = (double)(n / 600);
  if (r > 256.0)
    r = 256.0;
  return r < 2.0 ? 1 : (int)r;
}

/* z[0..*nz-1] = y low-pass filtered (cut 0.3 / r) and taken every r-th
 * sample, full-overlap output only; r = 1 copies; h holds the 40 r + 1 taps. */
static void decimate(const double *y, long n, int r, double *h, double *z, long *nz) {
  if (r == 1) {
    memmove(z, y, (size_t)n * sizeof *z);
    *nz = n;
    return;
  }
  const int taps = 40 * r + 1, mid = taps / 2;
  const double fc = 0.3 / r;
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

/* Reported modes first, then the modes fitted out of the band, then the
 * trend poles (class 0, 1, 2), each by frequency, lowest first. */
static int comp_class(const fm_component *c, const fm_identify_opts *o, int trend) {
  return trend ? 2 : c->freq >= o->fmin && c->freq <= o->fmax ? 0 : 1;
}

typedef struct {
  double w, s, f0, snr; /* start: rad/s, 1/s; the pole's frequency, Hz; SNR after the fit */
  int run;
  int trend; /* 1: a slow oscillating pole (|s| < 2 pi / T): a trend term, never a mode */
  int high;  /* 1: from the second pencil (above the first one's pass band) */
} start;

static int by_snr(const void *pa, const void *pb) {
  const start *a = pa, *b = pb;
  return (a->snr < b->snr) - (a->snr > b->snr);
}

typedef struct {
  fm_component c;
  int cls;
} ranked_comp;

static int by_class_freq(const void *pa, const void *pb) {
  const ranked_comp *a = pa, *b = pb;
  if (a->cls != b->cls)
    return (a->cls > b->cls) - (a->cls < b->cls);
  return (a->c.freq > b->c.freq) - (a->c.freq < b->c.freq);
}

/* Matched-filter SNR of the real pole j, as snr() */
static double rsnr(const fm_fit_result *r, int C, long n, double dt, int j) {
  double e = 0.0;
  for (int c = 0; c < C; c++)
    for (long i = 0; i < n; i++) {
      double u = r->ra[c][j] * exp(-r->rsigma[j] * (double)i * dt);
      e += u * u;
    }
  if (!isfinite(e) || !isfinite(r->s2))
    return 0.0;
  return r->s2 > 0.0 ? sqrt(e / r->s2) : INFINITY;
}

/* Fit the K starts and the KR real trend poles rs[] to the weighted
 * channels yw (re-weighted once when C > 1); fills r, each start's snr and
 * each real pole's in rsn[]. */
static fm_status fit_starts(const double *const *ys, double *const *yw, int C, long n, double dt,
                            int D, start *st, int K, const double *rs, int KR, double *rsn,
                            double T, double *wch, fm_fit_result *r, fm_error *err) {
  double w0[FM_FIT_MAXK], s0[FM_FIT_MAXK], nb[FM_FIT_MAXK];
  for (int k = 0; k < K; k++) {
    double near = 2.0 / T;
    for (int j = 0; j < K && !st[k].trend; j++)
      if (j != k && !st[j].trend)
        near = fmin(near, 0.5 * fabs(st[j].f0 - st[k].f0));
    w0[k] = st[k].w;
    s0[k] = st[k].s;
    nb[k] = 2.0 * FM_PI * (st[k].trend ? 1.0 / T : near);
  }
  const int passes = C > 1 ? 2 : 1;
  for (int pass = 0; pass < passes; pass++) {
    for (int c = 0; c < C; c++)
      for (long i = 0; i < n; i++)
        yw[c][i] = ys[c][i] * wch[c];
    fm_status e =
        fm_fit_damped((const double *const *)yw, C, n, dt, K, D, w0, s0, nb, KR, rs, r, err);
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
  for (int j = 0; j < KR; j++)
    rsn[j] = rsnr(r, C, n, dt, j);
  return FM_OK;
}

fm_status fm_ident_pencil(const double *const *ys, int C, long n, double dt,
                          const fm_identify_opts *o, fm_identification *id, fm_error *err) {
  const double T = (double)n * dt, fnyq = 0.5 / dt;
  double *buf = malloc((size_t)C * (size_t)n * sizeof *buf);
  fm_fit_result *r = malloc(sizeof *r);
  double *h = NULL, *buf2 = NULL;
  fm_status st = FM_OK;
  if (!buf || !r) {
    st = fm_fail(err, FM_ESYS, "out of memory");
    goto done;
  }
  double *z[FM_ID_MAXCH], wch[FM_ID_MAXCH];
  for (int c = 0; c < C; c++) {
    z[c] = buf + (size_t)c * (size_t)n;
    double rz = detrend(ys[c], n, o->trend, z[c]);
    /* one channel: unit rms; several: unit noise (the spectrum's floor), so
     * that a clean sensor outweighs a noisy one */
    double sc = C == 1 ? rz : fmax(id->noise_ch[c], 1e-10 * rz);
    wch[c] = sc > 0.0 ? 1.0 / sc : 1.0;
    for (long i = 0; i < n; i++)
      z[c][i] *= wch[c];
  }
  if ((st = fm_ident_band_hi((const double *const *)z, C, n, dt, &id->band_hi, err)))
    goto done;
  /* the main pencil: decimated for the band holding all but 1e-4 of the
   * spectrum's peak power (min_rel of its magnitude), where the lags span
   * the most time; a second one, decimated less, for what stands above the
   * noise floor beyond its pass band (weak high modes) */
  double top = 0.0, flo = 0.0;
  for (int k = 1; k < id->nspec; k++)
    top = fmax(top, id->spec_mag[k]);
  for (int k = 1; k < id->nspec; k++)
    if (id->spec_mag[k] >= o->min_rel * top)
      flo = id->spec_f[k];
  int rd = decimation(id, flo, n), r2 = decimation(id, id->band_hi, n);
  const double pb1 = rd > 1 ? 0.2 / (dt * rd) : fnyq;
  if (!(id->band_hi > pb1 && r2 < rd))
    r2 = 0;
  long nz = n, nz2 = n;
  h = malloc((size_t)(40 * rd + 1) * sizeof *h);
  if (r2)
    buf2 = malloc((size_t)C * (size_t)n * sizeof *buf2);
  if (!h || (r2 && !buf2)) {
    st = fm_fail(err, FM_ESYS, "out of memory");
    goto done;
  }
  double *z2[FM_ID_MAXCH];
  for (int c = 0; c < C; c++) {
    if (r2) {
      z2[c] = buf2 + (size_t)c * (size_t)n;
      decimate(z[c], n, r2, h, z2[c], &nz2);
    }
    decimate(z[c], n, rd, h, z[c], &nz);
  }
  int L = o->lags ? o->lags : (int)(nz / 3 < 300 ? nz / 3 : 300);
  if (L > nz / 2)
    L = (int)(nz / 2);
  id->lags = L;
  id->decimation = rd;
  id->decimation2 = r2;
  id->max_order = o->max_order < L - 1 ? o->max_order : (L - 1) - (L - 1) % 2;
  if ((st = fm_pencil_poles((const double *const *)z, C, nz, dt * rd, o->max_order, L, &id->poles,
                            &id->npoles, err)))
    goto done;
  /* every stable pole up to the Nyquist frequency is fitted (a mode left out
   * would bias the others); the band only chooses which are reported */
  enum { MAXSLOW = 4 };
  int phys[FM_FIT_MAXK], nphys = 0, slow[MAXSLOW], nslow = 0, ninband = 0;
  /* with a second pencil the first one's poles stop at its pass band: above
   * it the low-pass has shaped them, and the second pencil has the same
   * modes (both would start the fit: two starts for one mode, which does not
   * converge) */
  if ((st = fm_stabilize(id->poles, id->npoles, o, 0.0, r2 ? pb1 : fnyq, 1.0 / T, phys, &nphys,
                         FM_FIT_MAXK, slow, &nslow, MAXSLOW, err)))
    goto done;
  const int npoles1 = id->npoles;
  if (r2) { /* the second pencil's modes beyond the first one's pass band */
    int L2 = (int)(nz2 / 3 < 300 ? nz2 / 3 : 300), np2 = 0, ph2[FM_FIT_MAXK], n2 = 0, ns2 = 0;
    fm_pole *p2 = NULL;
    if (o->lags && o->lags <= nz2 / 2)
      L2 = o->lags;
    if ((st = fm_pencil_poles((const double *const *)z2, C, nz2, dt * r2, o->max_order, L2, &p2,
                              &np2, err)))
      goto done;
    st = fm_stabilize(p2, np2, o, pb1, fnyq, 1.0 / T, ph2, &n2, FM_FIT_MAXK, NULL, &ns2, 0, err);
    fm_pole *all = st ? NULL : realloc(id->poles, (size_t)(id->npoles + np2) * sizeof *all);
    if (!all) {
      free(p2);
      if (!st)
        st = fm_fail(err, FM_ESYS, "out of memory");
      goto done;
    }
    for (int i = 0; i < np2; i++) {
      all[id->npoles + i] = p2[i];
      if (p2[i].prev >= 0)
        all[id->npoles + i].prev += id->npoles;
    }
    for (int k = 0; k < n2 && nphys < FM_FIT_MAXK; k++)
      phys[nphys++] = id->npoles + ph2[k];
    id->poles = all;
    id->npoles += np2;
    free(p2);
  }
  for (int k = 0; k < nphys; k++)
    ninband += id->poles[phys[k]].freq >= o->fmin && id->poles[phys[k]].freq <= o->fmax;
  if (ninband == 0) {
    st = fm_fail(err, FM_ENUM,
                 "no mode: no pole between %g and %g Hz is stable over %d consecutive orders "
                 "(frequency within %g %%, damping within %g %% + %g) up to order %d: noise only, "
                 "or criteria too strict for this record",
                 o->fmin, fmin(o->fmax, fnyq), o->stab_orders, 100.0 * o->stab_freq,
                 100.0 * o->stab_damp, o->stab_freq, id->max_order);
    goto done;
  }
  start s[FM_FIT_MAXK];
  double rs[MAXSLOW];
  int K = nphys, KR = 0, KT = 0, runr[MAXSLOW];
  for (int k = 0; k < K; k++) {
    const fm_pole *p = &id->poles[phys[k]];
    s[k] = (start){2.0 * FM_PI * p->freq, p->sigma, p->freq, 0.0, p->run + 1, 0,
                   phys[k] >= npoles1};
  }
  for (int j = 0; j < nslow; j++) { /* the trend poles: oscillating ones as components */
    const fm_pole *p = &id->poles[slow[j]];
    if (p->real) {
      runr[KR] = p->run + 1;
      rs[KR++] = p->sigma;
    } else if (K < FM_FIT_MAXK) {
      s[K++] = (start){2.0 * FM_PI * p->freq, p->sigma, p->freq, 0.0, p->run + 1, 1, 0};
      KT++;
    }
  }
  start s0[FM_FIT_MAXK];
  double rs0[MAXSLOW];
  int runr0[MAXSLOW], K0 = K, KR0 = KR, KT0 = KT, nhigh0 = 0;
  memcpy(s0, s, sizeof s0);
  memcpy(rs0, rs, sizeof rs0);
  memcpy(runr0, runr, sizeof runr0);
  for (int k = 0; k < K; k++)
    nhigh0 += s[k].high;
  /* Fit; drop what is under the noise floor or beyond max_peaks in the band,
   * or, when the fit does not converge, the trend poles first, then the
   * weakest mode (by the linear start's SNR); refit. */
  for (;;) {
    double rsn[MAXSLOW];
    if ((st = fit_starts(ys, z, C, n, dt, o->trend, s, K, rs, KR, rsn, T, wch, r, err)))
      goto done;
    if (r->converged) { /* a trend pole under the noise floor is none */
      int k2 = 0, j2 = 0, dropped = 0;
      for (int k = 0; k < K; k++)
        if (!s[k].trend || s[k].snr >= o->snr_min)
          s[k2++] = s[k];
        else
          KT--, dropped++;
      for (int j = 0; j < KR; j++)
        if (rsn[j] >= o->snr_min) {
          runr[j2] = runr[j];
          rs[j2++] = r->rsigma[j];
        } else
          dropped++;
      if (dropped) {
        K = k2;
        KR = j2;
        continue;
      }
    }
    if (!r->converged && (KR > 0 || KT > 0)) {
      /* the slow oscillating poles first (a real one is the likelier
       * drift), then all */
      int k2 = 0;
      for (int k = 0; k < K; k++)
        if (!s[k].trend)
          s[k2++] = s[k];
      K = k2;
      if (KT > 0 && KR > 0)
        KT = 0;
      else {
        KR = KT = 0;
        id->trend_dropped = 1;
      }
      continue;
    }
    start ranked[FM_FIT_MAXK], kept[FM_FIT_MAXK];
    for (int k = 0; k < K; k++) { /* the next round starts from the fit */
      if (r->converged) {
        s[k].w = r->omega[k];
        s[k].s = r->sigma[k];
      }
      ranked[k] = s[k];
    }
    if (r->converged)
      for (int j = 0; j < KR; j++)
        rs[j] = r->rsigma[j];
    qsort(ranked, (size_t)K, sizeof *ranked, by_snr);
    int keep = 0, nin = 0, nmodes = 0;
    for (int k = 0; k < K; k++) {
      double f = ranked[k].w / (2.0 * FM_PI);
      int inband = !ranked[k].trend && f >= o->fmin && f <= o->fmax;
      if (ranked[k].trend ||
          (ranked[k].snr >= o->snr_min && (!inband || nin < o->max_peaks))) {
        kept[keep++] = ranked[k];
        nin += inband;
        nmodes += !ranked[k].trend;
      } else if (inband)
        id->nbelow += ranked[k].snr < o->snr_min;
    }
    if (keep == K && !r->converged && nmodes == 1 && !id->high_dropped && nhigh0 > 0) {
      /* down to one mode and still no convergence: start again without the
       * second pencil's modes */
      K = 0;
      for (int k = 0; k < K0; k++)
        if (!s0[k].high)
          s[K++] = s0[k];
      KR = KR0;
      KT = KT0;
      memcpy(rs, rs0, sizeof rs);
      memcpy(runr, runr0, sizeof runr);
      id->high_dropped = 1;
      id->nbelow = 0;
      continue;
    }
    if (keep == K && (r->converged || nmodes == 1))
      break; /* s[] is in the fit's order */
    if (keep == K) { /* not converged: drop the weakest mode */
      int last = keep - 1;
      while (last > 0 && kept[last].trend)
        last--;
      memmove(kept + last, kept + last + 1, (size_t)(keep - last - 1) * sizeof *kept);
      keep--;
    }
    K = keep;
    memcpy(s, kept, (size_t)K * sizeof *s);
    int left = 0;
    for (int k = 0; k < K; k++)
      left += !s[k].trend && s[k].w / (2.0 * FM_PI) >= o->fmin && s[k].w / (2.0 * FM_PI) <= o->fmax;
    if (left == 0) {
      st = fm_fail(err, FM_ENUM,
                   "no mode: %d of the %d stable pole%s between %g and %g Hz under the noise floor "
                   "(matched-filter SNR below %g)%s",
                   id->nbelow, ninband, ninband == 1 ? " is" : "s are", o->fmin,
                   fmin(o->fmax, fnyq), o->snr_min,
                   id->nbelow < ninband ? ", the fit of the others did not converge" : "");
      goto done;
    }
  }
  for (int k = 0; k < K; k++) {
    id->comp[k].freq_fft = s[k].f0;
    id->comp[k].stable_orders = s[k].run;
    id->comp[k].snr = r->converged ? s[k].snr : NAN;
  }
  fm_ident_take_fit(id, r, K, wch);
  for (int j = 0; j < KR; j++) { /* the real trend poles: r exp(-sigma t) per channel */
    fm_component *c = &id->comp[K + j];
    memset(c, 0, sizeof *c);
    c->sigma = r->rsigma[j];
    c->zeta = r->rsigma[j] >= 0.0 ? 1.0 : -1.0;
    c->zeta_se = NAN;
    c->freq_se = NAN;
    c->snr = NAN;
    c->stable_orders = runr[j];
    for (int ch = 0; ch < C; ch++) {
      double a = r->ra[ch][j] / wch[ch];
      c->res_amp[ch] = fabs(a);
      c->res_phase[ch] = a < 0.0 ? FM_PI : 0.0;
      c->res_amp_se[ch] = c->res_phase_se[ch] = NAN;
    }
    c->a = r->ra[0][j] / wch[0];
    c->amplitude = fabs(c->a);
  }
  /* reported modes, then the out-of-band ones, then the trend, by frequency */
  ranked_comp *rc = malloc((size_t)(K + KR) * sizeof *rc);
  if (!rc) {
    st = fm_fail(err, FM_ESYS, "out of memory");
    goto done;
  }
  int cnt[3] = {0, 0, 0};
  for (int k = 0; k < K + KR; k++) {
    rc[k].c = id->comp[k];
    rc[k].cls = comp_class(&id->comp[k], o, k >= K || s[k].trend);
    cnt[rc[k].cls]++;
  }
  qsort(rc, (size_t)(K + KR), sizeof *rc, by_class_freq);
  for (int k = 0; k < K + KR; k++)
    id->comp[k] = rc[k].c;
  free(rc);
  id->ncomp = cnt[0];
  id->nout = cnt[1];
  id->ntrend = cnt[2];
done:
  free(buf);
  free(buf2);
  free(r);
  free(h);
  return st;
}

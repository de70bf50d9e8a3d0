/* test_identify.c -- signal identification (fm_identify.h) against signals
 * whose frequencies and damping are known by construction, and the strict
 * CSV reader (fm_table.h): exact values from a good table, FILE:LINE in the
 * message for every class of bad input. */
#include "fm_identify.h"
#include "fm_table.h"
#include "identify_internal.h" /* fm_stabilize, on hand-made poles */
#include "fm_test.h"

#include <stdint.h>
#include <stdio.h>
#include <string.h>

/* Fixed-seed Gaussian noise: xorshift64* uniforms through Box-Muller. */
static uint64_t rng = 0x9E3779B97F4A7C15ULL;
static double uniform(void) {
  rng ^= rng >> 12;
  rng ^= rng << 25;
  rng ^= rng >> 27;
  return ((double)((rng * 0x2545F4914F6CDD1DULL) >> 11) + 0.5) / 9007199254740992.0;
}
static double gauss(void) {
  return sqrt(-2.0 * log(uniform())) * cos(2.0 * FM_PI * uniform());
}

/* y = sum A_k exp(-sigma_k t) cos(w_k t + phi_k), w_k = 2 pi f_k the damped
 * frequency, sigma_k = zeta_k w_k / sqrt(1 - zeta_k^2) so that
 * zeta_k = sigma_k / sqrt(sigma_k^2 + w_k^2) exactly. */
static void damped(double *y, long n, double fs, int K, const double *f, const double *zeta,
                   const double *amp, const double *phi) {
  for (long i = 0; i < n; i++) {
    double t = (double)i / fs;
    y[i] = 0.0;
    for (int k = 0; k < K; k++) {
      double w = 2.0 * FM_PI * f[k], s = zeta[k] * w / sqrt(1.0 - zeta[k] * zeta[k]);
      y[i] += amp[k] * exp(-s * t) * cos(w * t + phi[k]);
    }
  }
}

/* Acceptance point: two damped modes in 5 % noise, frequencies to 0.1 %,
 * damping ratios to 5 % (relative). */
START_TEST(two_modes_in_noise) {
  enum { N = 5000 };
  const double fs = 500.0, f[2] = {2.7, 6.9}, zeta[2] = {0.02, 0.01}, amp[2] = {1.0, 0.4},
               phi[2] = {0.3, -1.1};
  static double y[N];
  damped(y, N, fs, 2, f, zeta, amp, phi);
  double ss = 0.0, mean = 0.0;
  for (int i = 0; i < N; i++)
    mean += y[i] / N;
  for (int i = 0; i < N; i++)
    ss += (y[i] - mean) * (y[i] - mean);
  double noise = 0.05 * sqrt(ss / N);
  for (int i = 0; i < N; i++)
    y[i] += noise * gauss();
  fm_identification *id = NULL;
  fm_error e = {0};
  ck_assert_msg(fm_identify(y, N, 1.0 / fs, NULL, &id, &e) == FM_OK, "%s", e.msg);
  ck_assert_msg(id->fit_converged, "fit did not converge");
  ck_assert_msg(id->ncomp == 2, "%d components, want 2 (2.7 and 6.9 Hz)", id->ncomp);
  for (int k = 0; k < 2; k++) {
    const fm_component *c = &id->comp[k];
    double ef = fabs(c->freq - f[k]) / f[k], ez = fabs(c->zeta - zeta[k]) / zeta[k];
    double ea = fabs(c->amplitude - amp[k]) / amp[k];
    printf("two modes: f %.6f vs %.6f (rel %.2e, se %.1e), zeta %.6f vs %.6f (rel %.2e, se "
           "%.1e), amplitude %.5f vs %.5f (rel %.2e); f_fft %.5f\n",
           c->freq, f[k], ef, c->freq_se, c->zeta, zeta[k], ez, c->zeta_se, c->amplitude, amp[k],
           ea, c->freq_fft);
    /* tolerances about 10x what this fixed-seed noise leaves (README: f to
     * 5.8e-6 and 6.1e-5, zeta to 1.1e-3 and 2.6e-3, amplitude 1.2e-3, 4.7e-3) */
    const double tf[2] = {6e-5, 6e-4}, tz[2] = {1e-2, 2.5e-2}, ta[2] = {1.2e-2, 4.5e-2};
    ck_assert_msg(ef < tf[k], "mode %d: f %.6f vs %.6f Hz, rel %.2e > tol %.0e", k + 1, c->freq,
                  f[k], ef, tf[k]);
    ck_assert_msg(ez < tz[k], "mode %d: zeta %.6f vs %.6f, rel %.2e > tol %.1e", k + 1, c->zeta,
                  zeta[k], ez, tz[k]);
    ck_assert_msg(ea < ta[k], "mode %d: amplitude %.5f vs %.5f, rel %.2e > tol %.1e", k + 1,
                  c->amplitude, amp[k], ea, ta[k]);
    /* the standard errors are honest: the truth within 5 of them */
    ck_assert_msg(fabs(c->freq - f[k]) < 5.0 * c->freq_se + 1e-12,
                  "mode %d: |f - %.6f| = %.2e beyond 5 se (%.2e)", k + 1, f[k],
                  fabs(c->freq - f[k]), c->freq_se);
  }
  double rr = id->rms_resid / noise;
  ck_assert_msg(fabs(rr - 1.0) < 0.05, "residual rms %.5g vs noise rms %.5g (ratio %.4f, tol 5 %%)",
                id->rms_resid, noise, rr);
  fm_identification_free(id);
}
END_TEST

/* A noiseless undamped sinusoid between FFT bins: the fit finds it to
 * 1e-6 (relative); the spectral peak alone is worse. */
START_TEST(sinusoid_between_bins) {
  enum { N = 1000 };
  const double fs = 100.0, bin = fs / 4096.0; /* 4 x the next power of two */
  const double f = (137.0 + 0.37) * bin, z = 0.0, a = 2.5, phi = 0.7;
  static double y[N];
  damped(y, N, fs, 1, &f, &z, &a, &phi);
  for (int i = 0; i < N; i++)
    y[i] += 0.75; /* an offset the model's c must take */
  /* the FFT method: its peak is what this test checks beside the fit */
  fm_identify_opts fo = fm_identify_opts_default();
  fo.method = FM_ID_FFT;
  fm_identification *id = NULL;
  fm_error e = {0};
  ck_assert_msg(fm_identify(y, N, 1.0 / fs, &fo, &id, &e) == FM_OK, "%s", e.msg);
  ck_assert_msg(fabs(id->bin - bin) < 1e-15, "bin %.17g, want %.17g", id->bin, bin);
  ck_assert_msg(id->fit_converged && id->ncomp == 1, "converged %d, %d components, want 1",
                id->fit_converged, id->ncomp);
  const fm_component *c = &id->comp[0];
  double efit = fabs(c->freq - f) / f, efft = fabs(c->freq_fft - f) / f;
  double ebin = fabs(round(f / bin) * bin - f) / f;
  printf("sinusoid: f %.12f Hz, fit %.12f (rel %.2e), FFT peak %.9f (rel %.2e), nearest bin "
         "rel %.2e, zeta %.2e, amplitude %.12f\n",
         f, c->freq, efit, c->freq_fft, efft, ebin, c->zeta, c->amplitude);
  /* README: the fit to 1.4e-14, the interpolated FFT peak 4.7e-6, the
   * nearest bin 0.37/137.37 = 2.7e-3 */
  ck_assert_msg(efit < 2e-13, "fit f %.15f vs %.15f Hz, rel %.2e > tol 2e-13", c->freq, f, efit);
  ck_assert_msg(efft < 1e-5, "FFT peak %.9f vs %.9f Hz, rel %.2e > tol 1e-5", c->freq_fft, f, efft);
  ck_assert_msg(fabs(ebin - 0.37 / 137.37) < 1e-12, "nearest bin rel %.3e vs 0.37/137.37", ebin);
  /* The peak interpolation against a reference computed here by another
   * route: the windowed, zero-padded DFT at the three bins around the
   * maximum by direct summation (no FFT), and the parabola through their log
   * magnitudes, vertex at k + (a - g) / (2 (a - 2b + g)). */
  {
    double mean = 0.0, mag[3];
    for (int i = 0; i < N; i++)
      mean += y[i] / N;
    for (int j = 0; j < 3; j++) {
      double re = 0.0, im = 0.0, kk = 136 + j; /* bins 136, 137, 138 of 4096 */
      for (int i = 0; i < N; i++) {
        double w = 0.5 - 0.5 * cos(2.0 * FM_PI * i / (N - 1)), ph = 2.0 * FM_PI * kk * i / 4096.0;
        re += (y[i] - mean) * w * cos(ph);
        im -= (y[i] - mean) * w * sin(ph);
      }
      mag[j] = log(hypot(re, im));
    }
    double d = mag[0] - 2.0 * mag[1] + mag[2];
    double fref = (137.0 + 0.5 * (mag[0] - mag[2]) / d) * bin;
    ck_assert_msg(fabs(c->freq_fft - fref) < 1e-12 * fref && fabs(fref / f - 1) > 1e-6,
                  "FFT peak %.12f Hz vs the direct-DFT parabola %.12f Hz (tol 1e-12; true f %.12f)",
                  c->freq_fft, fref, f);
  }
  ck_assert_msg(fabs(c->zeta) < 1e-14, "zeta %.3e, want 0 within 1e-14", c->zeta);
  ck_assert_msg(fabs(c->amplitude - a) < 1e-12 * a, "amplitude %.15f, want %.15f within 1e-12",
                c->amplitude, a);
  ck_assert_msg(fabs(id->offset - 0.75) < 1e-12, "offset %.15f, want 0.75 within 1e-12",
                id->offset);
  /* the pencil method's fit reaches the same least-squares optimum */
  fm_identification *ip = NULL;
  ck_assert_msg(fm_identify(y, N, 1.0 / fs, NULL, &ip, &e) == FM_OK, "%s", e.msg);
  ck_assert_msg(ip->fit_converged && ip->ncomp == 1, "pencil: converged %d, %d components",
                ip->fit_converged, ip->ncomp);
  double ep = fabs(ip->comp[0].freq - f) / f;
  ck_assert_msg(ep < 2e-13, "pencil: fit f %.15f vs %.15f Hz, rel %.2e > tol 2e-13",
                ip->comp[0].freq, f, ep);
  ck_assert_msg(fabs(ip->offset - 0.75) < 1e-12 && fabs(ip->trend_coef[0][1]) < 1e-12,
                "pencil: offset %.15f (want 0.75), drift %.3e (want 0), tol 1e-12", ip->offset,
                ip->trend_coef[0][1]);
  fm_identification_free(ip);
  fm_identification_free(id);
}
END_TEST

/* The standard errors against a Monte Carlo reference: 60 records of one
 * damped mode (2.7 Hz, zeta 0.02, amplitude 1, 500 Hz, 4 s) in 5 % Gaussian
 * noise of fresh draws; the scatter of the fitted f and zeta over the records
 * must be what the reported standard errors say (their mean), within the
 * sampling error of a 60-sample standard deviation (9 %: the bounds 0.7 and
 * 1.4 are about 3.5 of it). */
START_TEST(standard_errors_monte_carlo) {
  enum { N = 2000, R = 60 };
  const double fs = 500.0, f = 2.7, z = 0.02, amp = 1.0, phi = 0.4;
  static double clean[N], y[N];
  damped(clean, N, fs, 1, &f, &z, &amp, &phi);
  double sf = 0, sf2 = 0, sz = 0, sz2 = 0, sef = 0, sez = 0;
  for (int r = 0; r < R; r++) {
    for (int i = 0; i < N; i++)
      y[i] = clean[i] + 0.05 * 0.5 * gauss(); /* 5 % of the signal's rms (~0.5) */
    fm_identify_opts o = fm_identify_opts_default();
    o.max_peaks = 1;
    fm_identification *id = NULL;
    fm_error e = {0};
    ck_assert_msg(fm_identify(y, N, 1.0 / fs, &o, &id, &e) == FM_OK, "%s", e.msg);
    ck_assert_msg(id->fit_converged && id->ncomp == 1, "record %d: converged %d, %d components",
                  r, id->fit_converged, id->ncomp);
    const fm_component *c = &id->comp[0];
    sf += c->freq;
    sf2 += c->freq * c->freq;
    sz += c->zeta;
    sz2 += c->zeta * c->zeta;
    sef += c->freq_se;
    sez += c->zeta_se;
    fm_identification_free(id);
  }
  double mf = sf / R, mz = sz / R;
  double stf = sqrt((sf2 - R * mf * mf) / (R - 1)), stz = sqrt((sz2 - R * mz * mz) / (R - 1));
  double rf = stf / (sef / R), rz = stz / (sez / R);
  printf("Monte Carlo: f scatter %.3e vs se %.3e (ratio %.3f), zeta scatter %.3e vs se %.3e "
         "(ratio %.3f)\n",
         stf, sef / R, rf, stz, sez / R, rz);
  ck_assert_msg(rf > 0.7 && rf < 1.4, "f: scatter over %d records %.3e Hz, mean reported se %.3e "
                "(ratio %.3f, want 0.7 .. 1.4)", R, stf, sef / R, rf);
  ck_assert_msg(rz > 0.7 && rz < 1.4, "zeta: scatter over %d records %.3e, mean reported se "
                "%.3e (ratio %.3f, want 0.7 .. 1.4)", R, stz, sez / R, rz);
  ck_assert_msg(fabs(mf - f) < 4 * stf / sqrt(R) && fabs(mz - z) < 4 * stz / sqrt(R),
                "mean f %.7f (true %.7f), mean zeta %.6f (true %.6f): biased beyond 4 se of "
                "the mean", mf, f, mz, z);
}
END_TEST

START_TEST(identify_refuses) {
  double y[64] = {0};
  fm_identification *id = NULL;
  fm_error e = {0};
  ck_assert_int_eq(fm_identify(y, 8, 0.01, NULL, &id, &e), FM_EINPUT);
  ck_assert_msg(strstr(e.msg, "at least 16") && !id, "%s", e.msg);
  fm_error e2 = {0};
  ck_assert_int_eq(fm_identify(y, 64, 0.01, NULL, &id, &e2), FM_EINPUT);
  ck_assert_msg(strstr(e2.msg, "constant"), "%s", e2.msg);
  for (int i = 0; i < 64; i++)
    y[i] = sin(2.0 * FM_PI * 5.0 * i * 0.01);
  fm_identify_opts o = fm_identify_opts_default();
  o.fmin = 30.0; /* the band holds nothing but side lobes below min_rel */
  o.method = FM_ID_FFT;
  fm_error e3 = {0};
  ck_assert_int_eq(fm_identify(y, 64, 0.01, &o, &id, &e3), FM_ENUM);
  ck_assert_msg(strstr(e3.msg, "no spectral peak"), "%s", e3.msg);
  o.method = FM_ID_PENCIL; /* nor a pole */
  fm_error e5 = {0};
  ck_assert_int_eq(fm_identify(y, 64, 0.01, &o, &id, &e5), FM_ENUM);
  ck_assert_msg(strstr(e5.msg, "no mode: no pole between 30 and 50 Hz"), "%s", e5.msg);
  y[10] = NAN;
  fm_error e4 = {0};
  ck_assert_int_eq(fm_identify(y, 64, 0.01, NULL, &id, &e4), FM_EINPUT);
  ck_assert_msg(strstr(e4.msg, "sample 11 is not finite"), "%s", e4.msg);
}
END_TEST

/* ------------------------------------------- the pencil method (issue 17) */

/* The acceptance signal of issue 17: two modes 0.18 Hz = 1.8 / T apart
 * (2.42 and 2.60 Hz in a 10 s record at 400 Hz), damping 1 % and 2 %, in
 * channel c with residues amp[c][k], phase ph[c][k], on an offset 0.5 and a
 * drift 0.03 /s, plus Gaussian noise of 2 % of the decay's rms (fixed seed). */
enum { CM_N = 4000 };
static const double CM_FS = 400.0, CM_F[2] = {2.42, 2.60}, CM_Z[2] = {0.01, 0.02};
static const double CM_AMP[3][2] = {{1.0, 0.8}, {0.5, 0.9}, {0.3, 0.4}};
static const double CM_PH[3][2] = {{0.3, 1.3}, {-0.5, 2.0}, {1.0, -1.0}};

static void close_modes(double *y, int c, double noise_rel) {
  static double clean[CM_N];
  damped(clean, CM_N, CM_FS, 2, CM_F, CM_Z, CM_AMP[c], CM_PH[c]);
  double ss = 0.0;
  for (int i = 0; i < CM_N; i++)
    ss += clean[i] * clean[i];
  double noise = noise_rel * sqrt(ss / CM_N);
  for (int i = 0; i < CM_N; i++)
    y[i] = clean[i] + 0.5 + 0.03 * i / CM_FS + noise * gauss();
}

/* Acceptance: both frequencies within 0.1 %, both damping ratios within
 * 10 %, nothing else reported, the drift found. */
START_TEST(close_modes_with_drift) {
  static double y[CM_N];
  close_modes(y, 0, 0.02);
  fm_identification *id = NULL;
  fm_error e = {0};
  ck_assert_msg(fm_identify(y, CM_N, 1.0 / CM_FS, NULL, &id, &e) == FM_OK, "%s", e.msg);
  ck_assert_msg(id->fit_converged, "fit did not converge");
  ck_assert_msg(id->ncomp == 2, "%d components, want exactly 2 (2.42 and 2.60 Hz)", id->ncomp);
  for (int k = 0; k < 2; k++) {
    const fm_component *c = &id->comp[k];
    int j = fabs(c->freq - CM_F[0]) < fabs(c->freq - CM_F[1]) ? 0 : 1;
    double ef = fabs(c->freq - CM_F[j]) / CM_F[j], ez = fabs(c->zeta - CM_Z[j]) / CM_Z[j];
    printf("close modes: f %.6f vs %.2f (rel %.2e, se %.1e), zeta %.6f vs %.2f (rel %.2e, se "
           "%.1e), stable over %d orders, SNR %.3g\n",
           c->freq, CM_F[j], ef, c->freq_se, c->zeta, CM_Z[j], ez, c->zeta_se, c->stable_orders,
           c->snr);
    ck_assert_msg(ef < 1e-3, "mode %d: f %.6f vs %.2f Hz, rel %.2e > tol 1e-3", j + 1, c->freq,
                  CM_F[j], ef);
    ck_assert_msg(ez < 0.1, "mode %d: zeta %.6f vs %.2f, rel %.2e > tol 0.1", j + 1, c->zeta,
                  CM_Z[j], ez);
    ck_assert_msg(c->stable_orders >= 5, "mode %d: stable over %d orders, want >= 5", j + 1,
                  c->stable_orders);
  }
  ck_assert_msg(fabs(id->comp[0].freq - id->comp[1].freq) > 0.1, "the two modes merged");
  double T = CM_N / CM_FS, drift = id->trend_coef[0][1] / T;
  ck_assert_msg(id->trend == 1 && fabs(id->offset - 0.5) < 5e-3 && fabs(drift - 0.03) < 1e-3,
                "trend %d: offset %.5f (want 0.5 within 5e-3), drift %.5f /s (want 0.03 within "
                "1e-3)",
                id->trend, id->offset, drift);
  /* no real pole is a mode, and the diagram has the two modes stable */
  int st2[2] = {0, 0};
  for (int i = 0; i < id->npoles; i++) {
    const fm_pole *p = &id->poles[i];
    ck_assert_msg(!(p->real && p->stable && !p->slow), "fast real pole at order %d marked stable",
                  p->order);
    for (int j = 0; j < 2; j++)
      st2[j] += p->stable == 2 && fabs(p->freq / CM_F[j] - 1) < 1e-3;
  }
  ck_assert_msg(st2[0] >= 5 && st2[1] >= 5, "stable poles near the modes: %d, %d (want >= 5)",
                st2[0], st2[1]);
  fm_identification_free(id);
  /* the FFT method on the same record cannot separate them: the reason for the pencil */
  fm_identify_opts fo = fm_identify_opts_default();
  fo.method = FM_ID_FFT;
  fo.fmin = 1.0;
  fm_identification *iff = NULL;
  fm_error ef = {0};
  fm_status sf = fm_identify(y, CM_N, 1.0 / CM_FS, &fo, &iff, &ef);
  int both = 0;
  for (int k = 0; sf == FM_OK && iff->fit_converged && k < iff->ncomp; k++)
    for (int j = 0; j < 2; j++)
      both += fabs(iff->comp[k].freq / CM_F[j] - 1) < 1e-3;
  printf("close modes, FFT method: status %d, %d of 2 modes within 0.1 %%\n", sf, both);
  fm_identification_free(iff);
}
END_TEST

/* Acceptance: three sensors, the same two poles, different residues: one
 * set of poles, three residue columns, each amplitude within 5 % and each
 * phase within 0.05 rad. */
START_TEST(three_sensors) {
  static double y[3][CM_N];
  for (int c = 0; c < 3; c++)
    close_modes(y[c], c, 0.02);
  const double *yc[3] = {y[0], y[1], y[2]};
  fm_identification *id = NULL;
  fm_error e = {0};
  ck_assert_msg(fm_identify_multi(yc, 3, CM_N, 1.0 / CM_FS, NULL, &id, &e) == FM_OK, "%s",
                e.msg);
  ck_assert_msg(id->fit_converged && id->nch == 3, "converged %d, %d channels", id->fit_converged,
                id->nch);
  ck_assert_msg(id->ncomp == 2, "%d components, want one set of 2 poles", id->ncomp);
  for (int k = 0; k < 2; k++) {
    const fm_component *c = &id->comp[k];
    int j = fabs(c->freq - CM_F[0]) < fabs(c->freq - CM_F[1]) ? 0 : 1;
    double ef = fabs(c->freq - CM_F[j]) / CM_F[j], ez = fabs(c->zeta - CM_Z[j]) / CM_Z[j];
    ck_assert_msg(ef < 1e-3 && ez < 0.1, "mode %d: f %.6f (rel %.2e, tol 1e-3), zeta %.6f (rel "
                  "%.2e, tol 0.1)", j + 1, c->freq, ef, c->zeta, ez);
    for (int ch = 0; ch < 3; ch++) {
      double ea = fabs(c->res_amp[ch] - CM_AMP[ch][j]) / CM_AMP[ch][j];
      double dp = remainder(c->res_phase[ch] - CM_PH[ch][j], 2.0 * FM_PI);
      printf("sensor %d, mode %d: residue %.5f vs %.2f (rel %.2e, se %.1e), phase %.4f vs %.2f "
             "rad (diff %.1e, se %.1e)\n",
             ch + 1, j + 1, c->res_amp[ch], CM_AMP[ch][j], ea, c->res_amp_se[ch],
             c->res_phase[ch], CM_PH[ch][j], dp, c->res_phase_se[ch]);
      ck_assert_msg(ea < 0.05, "sensor %d, mode %d: residue %.5f vs %.2f, rel %.2e > tol 0.05",
                    ch + 1, j + 1, c->res_amp[ch], CM_AMP[ch][j], ea);
      ck_assert_msg(fabs(dp) < 0.05, "sensor %d, mode %d: phase %.4f vs %.2f rad, diff %.2e > "
                    "tol 0.05", ch + 1, j + 1, c->res_phase[ch], CM_PH[ch][j], dp);
      ck_assert_msg(fabs(id->trend_coef[ch][0] - 0.5) < 0.01,
                    "sensor %d: offset %.5f, want 0.5 within 0.01", ch + 1, id->trend_coef[ch][0]);
    }
  }
  fm_identification_free(id);
}
END_TEST

/* Acceptance: honest standard errors.  200 records of the close-modes
 * signal with fresh noise; the truth must fall within +-2 se of each of f1,
 * f2, zeta1, zeta2 at close to the normal 95.4 %: the binomial sd over 200
 * records is 1.5 %, and the rate must lie in [0.90, 0.99] (-3.6 sd, +2.4
 * sd).  The same for +-1 se (68.3 %, sd 3.3 %): [0.58, 0.79]. */
START_TEST(standard_errors_coverage) {
  enum { R = 200 };
  static double y[CM_N];
  int in2[4] = {0}, in1[4] = {0}, ok = 0;
  for (int r = 0; r < R; r++) {
    close_modes(y, 0, 0.02);
    fm_identification *id = NULL;
    fm_error e = {0};
    ck_assert_msg(fm_identify(y, CM_N, 1.0 / CM_FS, NULL, &id, &e) == FM_OK, "record %d: %s", r,
                  e.msg);
    ck_assert_msg(id->fit_converged && id->ncomp == 2, "record %d: converged %d, %d components",
                  r, id->fit_converged, id->ncomp);
    for (int k = 0; k < 2; k++) {
      const fm_component *c = &id->comp[k];
      int j = fabs(c->freq - CM_F[0]) < fabs(c->freq - CM_F[1]) ? 0 : 1;
      double zf = fabs(c->freq - CM_F[j]) / c->freq_se, zz = fabs(c->zeta - CM_Z[j]) / c->zeta_se;
      in2[2 * j] += zf <= 2.0;
      in2[2 * j + 1] += zz <= 2.0;
      in1[2 * j] += zf <= 1.0;
      in1[2 * j + 1] += zz <= 1.0;
    }
    ok++;
    fm_identification_free(id);
  }
  const char *name[4] = {"f1", "zeta1", "f2", "zeta2"};
  for (int q = 0; q < 4; q++) {
    double p2 = (double)in2[q] / ok, p1 = (double)in1[q] / ok;
    printf("coverage over %d records: %s within 2 se %.3f (normal 0.954), within 1 se %.3f "
           "(0.683)\n",
           ok, name[q], p2, p1);
    ck_assert_msg(p2 >= 0.90 && p2 <= 0.99, "%s: truth within 2 se in %.3f of %d records, want "
                  "0.90 .. 0.99 (normal 0.954)", name[q], p2, ok);
    ck_assert_msg(p1 >= 0.58 && p1 <= 0.79, "%s: truth within 1 se in %.3f of %d records, want "
                  "0.58 .. 0.79 (normal 0.683)", name[q], p1, ok);
  }
}
END_TEST

/* Pure noise: no mode (FM_ENUM, and the message says so); and with the
 * noise floor at 0 the stabilization alone still finds no mode in 1..190 Hz
 * over 8 orders. */
START_TEST(pure_noise_no_mode) {
  static double y[CM_N];
  for (int i = 0; i < CM_N; i++)
    y[i] = gauss();
  fm_identification *id = NULL;
  fm_error e = {0};
  ck_assert_int_eq(fm_identify(y, CM_N, 1.0 / CM_FS, NULL, &id, &e), FM_ENUM);
  ck_assert_msg(!id && strstr(e.msg, "no mode: "), "%s", e.msg);
  printf("pure noise: %s\n", e.msg);
  fm_identify_opts o = fm_identify_opts_default();
  o.snr_min = 0.0;
  o.stab_orders = 8;
  o.fmin = 1.0;
  o.fmax = 190.0;
  fm_error e2 = {0};
  ck_assert_int_eq(fm_identify(y, CM_N, 1.0 / CM_FS, &o, &id, &e2), FM_ENUM);
  ck_assert_msg(strstr(e2.msg, "no mode: no pole between 1 and 190 Hz is stable over 8"), "%s",
                e2.msg);
}
END_TEST

/* ------------------------------- review findings of issue 17 (each failed before its fix) */

/* Finding 1: three sensors of the same two poles (issue 17's record, offset
 * and drift), noise 0.01, 0.01 and 0.5 (the third 50 x the others: a hub
 * encoder beside two accelerometers), 10 records of fresh noise: in every
 * one the poles are found as from the two clean sensors alone, within the
 * issue's tolerances (0.1 %, 10 %) and 4 se, and each clean residue within
 * 5 %.  (Before the channels were weighted by their noise, 6 of the 10
 * failed: one merged mode at 2.41 Hz, or none.) */
START_TEST(noisy_sensor_weighs_less) {
  enum { R = 10 };
  static double y[3][CM_N];
  const double noise[3] = {0.01, 0.01, 0.5};
  int bad = 0;
  for (int r = 0; r < R; r++) {
    for (int c = 0; c < 3; c++) {
      damped(y[c], CM_N, CM_FS, 2, CM_F, CM_Z, CM_AMP[c], CM_PH[c]);
      for (int i = 0; i < CM_N; i++)
        y[c][i] += 0.5 + 0.03 * i / CM_FS + noise[c] * gauss();
    }
    const double *yc[3] = {y[0], y[1], y[2]};
    for (int nch = 2; nch <= 3; nch++) {
      fm_identification *id = NULL;
      fm_error e = {0};
      fm_status st = fm_identify_multi(yc, nch, CM_N, 1.0 / CM_FS, NULL, &id, &e);
      int ok = st == FM_OK && id->fit_converged && id->ncomp == 2;
      double worst_f = 0.0, worst_z = 0.0, worst_se = 0.0, worst_a = 0.0;
      for (int k = 0; ok && k < 2; k++) {
        const fm_component *c = &id->comp[k];
        int j = fabs(c->freq - CM_F[0]) < fabs(c->freq - CM_F[1]) ? 0 : 1;
        worst_f = fmax(worst_f, fabs(c->freq - CM_F[j]) / CM_F[j]);
        worst_z = fmax(worst_z, fabs(c->zeta - CM_Z[j]) / CM_Z[j]);
        worst_se = fmax(worst_se, fmax(fabs(c->freq - CM_F[j]) / c->freq_se,
                                       fabs(c->zeta - CM_Z[j]) / c->zeta_se));
        for (int ch = 0; ch < 2; ch++)
          worst_a = fmax(worst_a, fabs(c->res_amp[ch] - CM_AMP[ch][j]) / CM_AMP[ch][j]);
      }
      ok = ok && worst_f < 1e-3 && worst_z < 0.1 && worst_se < 4.0 && worst_a < 0.05;
      if (r == 0 || !ok)
        printf("noisy sensor, record %d, %d sensors: status %d, %d components, f to %.2e, zeta "
               "to %.2e, %.2f se, clean residues to %.2e%s\n",
               r, nch, st, st ? 0 : id->ncomp, worst_f, worst_z, worst_se, worst_a,
               ok ? "" : "  FAILED");
      bad += !ok;
      fm_identification_free(id);
    }
  }
  ck_assert_msg(bad == 0, "%d of the %d identifications (2 and 3 sensors) outside 0.1 %% / 10 %% "
                "/ 4 se / residues 5 %%", bad, 2 * R);
}
END_TEST

/* Finding 2: a strong lightly damped 3 Hz mode and a weak 60 Hz one (0.3 %
 * of its amplitude, so its spectral peak is far below 1 % of the largest),
 * in 0.02 % noise, sampled at 2000 Hz for 10 s (the record is decimated
 * before the pencil): both found, the weak one to 1e-4 in frequency and
 * 5 % in damping, and the decimation leaves 60 Hz inside its pass band. */
START_TEST(weak_high_mode_kept) {
  enum { N = 20000 };
  const double fs = 2000.0, f[2] = {3.0, 60.0}, zeta[2] = {0.01, 0.005}, amp[2] = {1.0, 0.003},
               phi[2] = {0.2, 0.9};
  static double y[N];
  damped(y, N, fs, 2, f, zeta, amp, phi);
  for (int i = 0; i < N; i++)
    y[i] += 2e-4 * gauss();
  fm_identification *id = NULL;
  fm_error e = {0};
  ck_assert_msg(fm_identify(y, N, 1.0 / fs, NULL, &id, &e) == FM_OK, "%s", e.msg);
  printf("weak high mode: decimation %d and %d, content to %g Hz, %d components", id->decimation,
         id->decimation2, id->band_hi, id->ncomp);
  for (int k = 0; k < id->ncomp; k++)
    printf(", %.6f Hz zeta %.6f", id->comp[k].freq, id->comp[k].zeta);
  printf("\n");
  ck_assert_msg(id->fit_converged && id->ncomp == 2, "converged %d, %d components (want 2: 3 and "
                "60 Hz)", id->fit_converged, id->ncomp);
  for (int j = 0; j < 2; j++) {
    int k = fabs(id->comp[0].freq - f[j]) < fabs(id->comp[1].freq - f[j]) ? 0 : 1;
    double ef = fabs(id->comp[k].freq - f[j]) / f[j], ez = fabs(id->comp[k].zeta - zeta[j]) / zeta[j];
    printf("weak high mode: %.0f Hz found at %.6f (rel %.2e), zeta %.6f (rel %.2e)\n", f[j],
           id->comp[k].freq, ef, id->comp[k].zeta, ez);
    ck_assert_msg(ef < 1e-4 && ez < 0.05, "%.0f Hz: f %.6f (rel %.2e, tol 1e-4), zeta %.6f (rel "
                  "%.2e, tol 0.05)", f[j], id->comp[k].freq, ef, id->comp[k].zeta, ez);
  }
  /* the pass band (0.2 of the decimated rate, identify_pencil.c) of the
   * second pencil reaches past 60 Hz */
  int rr = id->decimation2 ? id->decimation2 : id->decimation;
  ck_assert_msg(0.2 * fs / rr >= 60.0, "decimation %d, %d: pass band %.1f Hz < 60 Hz",
                id->decimation, id->decimation2, 0.2 * fs / rr);
  fm_identification_free(id);
}
END_TEST

/* Finding 3: a band (--fmax 10) that excludes a strong 20 Hz mode: the
 * in-band 2.42 Hz mode as found without the band (the same fit: f and zeta
 * within 0.01 se of it, the same se within 1 %), one mode reported, the
 * out-of-band one counted as fitted and not reported. */
START_TEST(band_fits_every_mode) {
  const double f[2] = {2.42, 20.0}, zeta[2] = {0.01, 0.005}, amp[2] = {0.5, 2.0},
               phi[2] = {0.3, -0.7};
  static double y[CM_N];
  damped(y, CM_N, CM_FS, 2, f, zeta, amp, phi);
  for (int i = 0; i < CM_N; i++)
    y[i] += 0.01 * gauss();
  fm_identification *all = NULL, *band = NULL;
  fm_error e = {0}, e2 = {0};
  ck_assert_msg(fm_identify(y, CM_N, 1.0 / CM_FS, NULL, &all, &e) == FM_OK, "%s", e.msg);
  ck_assert_msg(all->fit_converged && all->ncomp == 2, "no band: %d components", all->ncomp);
  fm_identify_opts o = fm_identify_opts_default();
  o.fmax = 10.0;
  ck_assert_msg(fm_identify(y, CM_N, 1.0 / CM_FS, &o, &band, &e2) == FM_OK, "%s", e2.msg);
  ck_assert_msg(band->fit_converged && band->ncomp == 1 && band->nout == 1,
                "band 0..10 Hz: converged %d, %d components (want 1), %d fitted out of band "
                "(want 1)", band->fit_converged, band->ncomp, band->nout);
  const fm_component *a = all->comp[0].freq < 10.0 ? &all->comp[0] : &all->comp[1];
  const fm_component *b = &band->comp[0];
  double ef = fabs(b->freq - f[0]) / f[0], ez = fabs(b->zeta - zeta[0]) / zeta[0];
  printf("band to 10 Hz: f %.7f vs %.7f without the band (rel %.2e to the truth, se %.2e vs "
         "%.2e), zeta %.6f vs %.6f (rel %.2e)\n",
         b->freq, a->freq, ef, b->freq_se, a->freq_se, b->zeta, a->zeta, ez);
  ck_assert_msg(fabs(b->freq - a->freq) < 0.01 * a->freq_se &&
                    fabs(b->zeta - a->zeta) < 0.01 * a->zeta_se &&
                    fabs(b->freq_se / a->freq_se - 1) < 0.01,
                "in band: f %.8f (se %.2e), zeta %.7f; without the band f %.8f (se %.2e), zeta "
                "%.7f", b->freq, b->freq_se, b->zeta, a->freq, a->freq_se, a->zeta);
  ck_assert_msg(ef < 1e-4 && ez < 0.05 && fabs(b->freq - f[0]) < 4.0 * b->freq_se,
                "in band: f %.7f (rel %.2e, tol 1e-4; %.1f se), zeta rel %.2e (tol 0.05)",
                b->freq, ef, fabs(b->freq - f[0]) / b->freq_se, ez);
  fm_identification_free(all);
  fm_identification_free(band);
}
END_TEST

/* Finding 4: issue 17's two close modes on a drift that is no polynomial
 * (1.5 exp(-t / 20) and 0.2 sin(2 pi 0.05 t) in a 10 s record, linear trend
 * as by default): the two modes within the tolerances and 4 se,
 * nothing else reported as a mode, the drift's poles reported as trend. */
START_TEST(slow_drift_is_trend) {
  static double y[CM_N];
  close_modes(y, 0, 0.02);
  for (int i = 0; i < CM_N; i++) {
    double t = i / CM_FS;
    y[i] += 1.5 * exp(-t / 20.0) + 0.2 * sin(2.0 * FM_PI * 0.05 * t);
  }
  fm_identification *id = NULL;
  fm_error e = {0};
  ck_assert_msg(fm_identify(y, CM_N, 1.0 / CM_FS, NULL, &id, &e) == FM_OK, "%s", e.msg);
  printf("slow drift: %d components, %d trend poles", id->ncomp, id->ntrend);
  for (int k = 0; k < id->ncomp; k++)
    printf(", %.6f Hz", id->comp[k].freq);
  printf("\n");
  ck_assert_msg(id->fit_converged && id->ncomp == 2, "converged %d, %d components (want 2)",
                id->fit_converged, id->ncomp);
  for (int k = 0; k < 2; k++) {
    const fm_component *c = &id->comp[k];
    int j = fabs(c->freq - CM_F[0]) < fabs(c->freq - CM_F[1]) ? 0 : 1;
    double ef = fabs(c->freq - CM_F[j]) / CM_F[j], ez = fabs(c->zeta - CM_Z[j]) / CM_Z[j];
    printf("slow drift: f %.6f vs %.2f (rel %.2e, %.1f se), zeta %.6f vs %.2f (rel %.2e, %.1f "
           "se)\n",
           c->freq, CM_F[j], ef, fabs(c->freq - CM_F[j]) / c->freq_se, c->zeta, CM_Z[j], ez,
           fabs(c->zeta - CM_Z[j]) / c->zeta_se);
    ck_assert_msg(ef < 1e-3 && ez < 0.1, "mode %d: f %.6f (rel %.2e, tol 1e-3), zeta %.6f (rel "
                  "%.2e, tol 0.1)", j + 1, c->freq, ef, c->zeta, ez);
    ck_assert_msg(fabs(c->freq - CM_F[j]) < 4.0 * c->freq_se &&
                      fabs(c->zeta - CM_Z[j]) < 4.0 * c->zeta_se,
                  "mode %d: f off %.1f se, zeta off %.1f se (want < 4)", j + 1,
                  fabs(c->freq - CM_F[j]) / c->freq_se, fabs(c->zeta - CM_Z[j]) / c->zeta_se);
  }
  ck_assert_msg(id->ntrend >= 1, "%d trend poles reported, want the drift's", id->ntrend);
  fm_identification_free(id);
}
END_TEST

/* A quadratic drift, and the options refused at the API edge. */
START_TEST(pencil_trend_and_options) {
  static double y[CM_N];
  close_modes(y, 1, 0.0);
  for (int i = 0; i < CM_N; i++) {
    double t = i / CM_FS;
    y[i] += 0.004 * t * t;
  }
  fm_identify_opts o = fm_identify_opts_default();
  o.trend = 2;
  fm_identification *id = NULL;
  fm_error e = {0};
  ck_assert_msg(fm_identify(y, CM_N, 1.0 / CM_FS, &o, &id, &e) == FM_OK, "%s", e.msg);
  ck_assert_msg(id->fit_converged && id->ncomp == 2, "quadratic: converged %d, %d components",
                id->fit_converged, id->ncomp);
  double T = CM_N / CM_FS;
  for (int k = 0; k < 2; k++) {
    int j = fabs(id->comp[k].freq - CM_F[0]) < fabs(id->comp[k].freq - CM_F[1]) ? 0 : 1;
    double ef = fabs(id->comp[k].freq / CM_F[j] - 1);
    ck_assert_msg(ef < 1e-9, "noiseless, quadratic trend: f %.12f vs %.2f, rel %.2e > 1e-9",
                  id->comp[k].freq, CM_F[j], ef);
  }
  ck_assert_msg(fabs(id->trend_coef[0][2] / (T * T) - 0.004) < 1e-9 &&
                    fabs(id->trend_coef[0][1] / T - 0.03) < 1e-9,
                "quadratic %.6g /s^2 (want 0.004), drift %.6g /s (want 0.03), tol 1e-9",
                id->trend_coef[0][2] / (T * T), id->trend_coef[0][1] / T);
  /* the model reproduces the record */
  double worst = 0.0;
  for (int i = 0; i < CM_N; i += 7)
    worst = fmax(worst, fabs(fm_identify_model(id, i / CM_FS) - y[i]));
  ck_assert_msg(worst < 1e-8, "model vs noiseless record: %.2e > 1e-8", worst);
  fm_identification_free(id);
  static const struct {
    int field;
    double v;
    const char *words;
  } BADO[] = {{0, 3, "trend degree 3"},      {1, 5, "max_order = 5"},
              {1, 200, "max_order = 200"},    {2, 4, "lags = 4"},
              {3, 0, "stabilization tol"},    {4, 20, "stabilization tol"},
              {5, 1, "stab_orders = 1"},      {6, -1, "snr_min = -1"},
              {7, 9, "method 9"}};
  for (size_t i = 0; i < sizeof BADO / sizeof BADO[0]; i++) {
    fm_identify_opts b = fm_identify_opts_default();
    switch (BADO[i].field) {
    case 0: b.trend = (int)BADO[i].v; break;
    case 1: b.max_order = (int)BADO[i].v; break;
    case 2: b.lags = (int)BADO[i].v; break;
    case 3: b.stab_freq = BADO[i].v; break;
    case 4: b.stab_damp = BADO[i].v; break;
    case 5: b.stab_orders = (int)BADO[i].v; break;
    case 6: b.snr_min = BADO[i].v; break;
    default: b.method = (int)BADO[i].v; break;
    }
    fm_error eb = {0};
    ck_assert_int_eq(fm_identify(y, CM_N, 1.0 / CM_FS, &b, &id, &eb), FM_EINPUT);
    ck_assert_msg(strstr(eb.msg, BADO[i].words), "case %zu: '%s', want '%s'", i, eb.msg,
                  BADO[i].words);
  }
  const double *two[2] = {y, y};
  fm_identify_opts f = fm_identify_opts_default();
  f.method = FM_ID_FFT;
  fm_error e3 = {0}, e4 = {0}, e5 = {0};
  ck_assert_int_eq(fm_identify_multi(two, 2, CM_N, 1.0 / CM_FS, &f, &id, &e3), FM_EINPUT);
  ck_assert_msg(strstr(e3.msg, "the FFT method identifies one"), "%s", e3.msg);
  ck_assert_int_eq(fm_identify_multi(two, 0, CM_N, 1.0 / CM_FS, NULL, &id, &e4), FM_EINPUT);
  ck_assert_msg(strstr(e4.msg, "0 channels, expected 1..16"), "%s", e4.msg);
  static double flat[CM_N];
  const double *wf[2] = {y, flat};
  ck_assert_int_eq(fm_identify_multi(wf, 2, CM_N, 1.0 / CM_FS, NULL, &id, &e5), FM_EINPUT);
  ck_assert_msg(strstr(e5.msg, "channel 2: the signal is constant"), "%s", e5.msg);
}
END_TEST

/* The stabilization rules on hand-made poles, orders 2..16: a 5 Hz pole
 * moving 1e-5 (relative) per order is stable from order 4 on (7 links); a
 * 9 Hz pole whose damping jumps by 1 % every order is stable in frequency
 * only; a 12 Hz chain broken at order 10 restarts (run 2 at order 16, under
 * stab_orders 5: not physical); a real pole is never compared; a second 5 Hz
 * chain 2e-4 away is the same mode (within 10 stab_freq) and dropped. */
START_TEST(stabilization_rules) {
  fm_pole p[64];
  int np = 0;
  for (int M = 2; M <= 16; M += 2) {
    double j = M / 2.0;
    p[np++] = (fm_pole){M, 5.0 * (1 + 1e-5 * j), 0.1, 0.01 * (1 + 1e-4 * j), 0, 0, 0, -1, 0};
    p[np++] = (fm_pole){M, 9.0, 0.2, 0.02 * (1 + 0.01 * j), 0, 0, 0, -1, 0};
    p[np++] = (fm_pole){M, M == 10 ? 12.5 : 12.0, 0.1, 0.005, 0, 0, 0, -1, 0};
    p[np++] = (fm_pole){M, 0.0, 0.3, 1.0, 1, 0, 0, -1, 0};
    if (M >= 8)
      p[np++] = (fm_pole){M, 5.001, 0.1, 0.01, 0, 0, 0, -1, 0};
  }
  fm_identify_opts o = fm_identify_opts_default();
  int phys[8], nphys = 0, slw[4], nslw = 0;
  fm_error e = {0};
  ck_assert_int_eq(fm_stabilize(p, np, &o, 0.0, 100.0, 0.01, phys, &nphys, 8, slw, &nslw, 4, &e), FM_OK);
  int run5 = -1, st9 = -1, run12 = -1, realst = 0;
  for (int i = 0; i < np; i++) {
    if (p[i].order != 16)
      continue;
    if (p[i].real)
      realst += p[i].stable;
    else if (fabs(p[i].freq - 5.0) < 1e-3)
      run5 = p[i].run;
    else if (p[i].freq == 9.0)
      st9 = p[i].stable;
    else if (p[i].freq == 12.0)
      run12 = p[i].run;
  }
  ck_assert_msg(run5 == 7 && st9 == 1 && run12 == 2 && realst == 0,
                "order 16: 5 Hz run %d (want 7), 9 Hz stable %d (want 1: frequency only), 12 Hz "
                "run %d (want 2), real pole stable %d (want 0)",
                run5, st9, run12, realst);
  ck_assert_msg(nphys == 1 && fabs(p[phys[0]].freq - 5.0) < 1e-3 && p[phys[0]].order == 16,
                "%d physical poles (want 1: 5 Hz at order 16), first %.4f Hz order %d", nphys,
                nphys ? p[phys[0]].freq : NAN, nphys ? p[phys[0]].order : 0);
  /* outside the band: none */
  ck_assert_int_eq(fm_stabilize(p, np, &o, 6.0, 100.0, 0.01, phys, &nphys, 8, slw, &nslw, 4, &e), FM_OK);
  ck_assert_msg(nphys == 0, "%d physical poles in 6..100 Hz, want 0", nphys);
}
END_TEST

/* ------------------------------------------------------------- table */

START_TEST(table_good) {
  const char text[] = "\xEF\xBB\xBF# a comment\r\n\r\n \"t\" , theta,d_rtp\r\n"
                      "0, 1.5, -2e-3\r\n# between rows\n  \n0.001,\t-0.25 ,1E+2\n";
  fm_table *t = NULL;
  fm_error e = {0};
  ck_assert_msg(fm_table_read_mem("good.csv", text, sizeof text - 1, &t, &e) == FM_OK, "%s", e.msg);
  ck_assert_int_eq(t->ncols, 3);
  ck_assert_int_eq(t->nrows, 2);
  ck_assert_str_eq(t->names[0], "t");
  ck_assert_str_eq(t->names[1], "theta");
  ck_assert_str_eq(t->names[2], "d_rtp");
  const double want[6] = {0.0, 1.5, -2e-3, 0.001, -0.25, 100.0};
  for (int i = 0; i < 6; i++)
    ck_assert_msg(fm_table_at(t, i / 3, i % 3) == want[i], "value %d: %.17g, want %.17g", i,
                  fm_table_at(t, i / 3, i % 3), want[i]);
  ck_assert_msg(t->line[0] == 4 && t->line[1] == 7, "rows on lines %d, %d, want 4, 7", t->line[0],
                t->line[1]);
  ck_assert_int_eq(fm_table_column(t, "D_RTP"), 2);
  ck_assert_int_eq(fm_table_column(t, "x"), -1);
  fm_table_free(t);
}
END_TEST

static const struct {
  const char *text;
  size_t len;        /* 0: strlen */
  const char *words; /* after "bad.csv:" */
} BAD[] = {
    {"", 0, "1: empty table"},
    {"# only\n# comments\n", 0, "2: empty table"},
    {"t,y\n", 0, "1: header but no data rows"},
    {"t,y\n# c\n\n", 0, "3: header but no data rows"},
    {"t,y\n0,1\n0.1,abc\n", 0, "3: field 2 ('y') is not a number: 'abc'"},
    {"t,y\n0,1\n0.1,1.0 mm\n", 0, "3: field 2 ('y') is not a number: '1.0 mm'"},
    {"t,y\n0,1\n0.1,nan\n", 0, "3: field 2 ('y') is not a finite number: 'nan'"},
    {"t,y\n0,inf\n", 0, "2: field 2 ('y') is not a finite number: 'inf'"},
    {"t,y\n0,1e999\n", 0, "2: field 2 ('y') is not a finite number: '1e999'"},
    {"t,y\n0,0x1p3\n", 0, "2: field 2 ('y') is not a number: '0x1p3'"},
    {"t,y\n0,\n", 0, "2: field 2 ('y') is empty"},
    {"t,theta,d_rtp,a,b\n1,2,3,4,5\n1,2,3,4,5\n1,2\n", 0,
     "4: 2 fields, expected 5 (t, theta, d_rtp, a, b)"},
    {"t,y\n0,1,2\n", 0, "2: more than 2 fields, expected 2 (t, y)"},
    {"t,,y\n0,1,2\n", 0, "1: column 2 has an empty name"},
    {"t,y,T\n0,1,2\n", 0, "1: duplicate column name 'T' (columns 1 and 3)"},
    {"0,1\n0.1,2\n", 0, "1: the first line is numbers, expected a header"},
    {"t,y\n0,1\n0.1,\0002\n", 15, "3: binary data (NUL byte)"},
};

START_TEST(table_bad) {
  int i = _i;
  fm_table *t = (fm_table *)1;
  fm_error e = {0};
  size_t len = BAD[i].len ? BAD[i].len : strlen(BAD[i].text);
  ck_assert_int_eq(fm_table_read_mem("bad.csv", BAD[i].text, len, &t, &e), FM_EINPUT);
  ck_assert_msg(t == NULL, "case %d: a table was returned", i);
  char want[160];
  snprintf(want, sizeof want, "bad.csv:%s", BAD[i].words);
  ck_assert_msg(strstr(e.msg, want) == e.msg, "case %d: message '%s', want it to start '%s'", i,
                e.msg, want);
}
END_TEST

START_TEST(table_limits) {
  /* a line of FM_TABLE_MAX_LINE characters is accepted, one more refused */
  static char text[2 * FM_TABLE_MAX_LINE + 64];
  for (int over = 0; over < 2; over++) {
    int len = snprintf(text, sizeof text, "t,y\n0,1\n");
    int body = FM_TABLE_MAX_LINE + over - 2;
    text[len++] = '0';
    text[len++] = ',';
    for (int j = 0; j < body; j++)
      text[len++] = j == 0 ? '1' : (j == 1 ? '.' : '5');
    text[len++] = '\n';
    fm_table *t = NULL;
    fm_error e = {0};
    fm_status st = fm_table_read_mem("long.csv", text, (size_t)len, &t, &e);
    if (!over)
      ck_assert_msg(st == FM_OK && t->nrows == 2, "%d-character line refused: %s",
                    FM_TABLE_MAX_LINE, e.msg);
    else
      ck_assert_msg(st == FM_EINPUT && strstr(e.msg, "long.csv:3: line longer than 4096"),
                    "%d-character line: '%s'", FM_TABLE_MAX_LINE + 1, e.msg);
    fm_table_free(t);
  }
  /* more than FM_TABLE_MAX_COLS columns */
  int len = 0;
  for (int c = 0; c <= FM_TABLE_MAX_COLS; c++)
    len += snprintf(text + len, sizeof text - (size_t)len, "%sc%d", c ? "," : "", c);
  fm_table *t = NULL;
  fm_error e = {0};
  ck_assert_int_eq(fm_table_read_mem("wide.csv", text, (size_t)len, &t, &e), FM_EINPUT);
  ck_assert_msg(strstr(e.msg, "wide.csv:1: more than 64 columns"), "%s", e.msg);
  /* files: missing, a directory */
  fm_error e2 = {0}, e3 = {0};
  ck_assert_int_eq(fm_table_read("/nonexistent/x.csv", &t, &e2), FM_EINPUT);
  ck_assert_msg(strstr(e2.msg, "/nonexistent/x.csv: cannot read table"), "%s", e2.msg);
  ck_assert_int_eq(fm_table_read("/tmp", &t, &e3), FM_EINPUT);
  ck_assert_msg(strstr(e3.msg, "/tmp: is a directory"), "%s", e3.msg);
}
END_TEST

static Suite *suite(void) {
  Suite *s = suite_create("identify");
  TCase *t = tcase_create("core");
  tcase_add_test(t, two_modes_in_noise);
  tcase_add_test(t, sinusoid_between_bins);
  tcase_add_test(t, standard_errors_monte_carlo);
  tcase_add_test(t, identify_refuses);
  tcase_add_test(t, close_modes_with_drift);
  tcase_add_test(t, three_sensors);
  tcase_add_test(t, pure_noise_no_mode);
  tcase_add_test(t, noisy_sensor_weighs_less);
  tcase_add_test(t, weak_high_mode_kept);
  tcase_add_test(t, band_fits_every_mode);
  tcase_add_test(t, slow_drift_is_trend);
  tcase_add_test(t, pencil_trend_and_options);
  tcase_add_test(t, stabilization_rules);
  tcase_add_test(t, table_good);
  tcase_add_loop_test(t, table_bad, 0, (int)(sizeof BAD / sizeof BAD[0]));
  tcase_add_test(t, table_limits);
  suite_add_tcase(s, t);
  TCase *mc = tcase_create("coverage"); /* 200 identifications: its own, longer timeout */
  tcase_set_timeout(mc, 900);
  tcase_add_test(mc, standard_errors_coverage);
  suite_add_tcase(s, mc);
  return s;
}
FM_RUN_SUITE(suite)

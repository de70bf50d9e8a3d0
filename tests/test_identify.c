/* test_identify.c -- signal identification (fm_identify.h) against signals
 * whose frequencies and damping are known by construction, and the strict
 * CSV reader (fm_table.h): exact values from a good table, FILE:LINE in the
 * message for every class of bad input. */
#include "fm_identify.h"
#include "fm_table.h"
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
  fm_identification *id = NULL;
  fm_error e = {0};
  ck_assert_msg(fm_identify(y, N, 1.0 / fs, NULL, &id, &e) == FM_OK, "%s", e.msg);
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
    ck_assert(id->fit_converged && id->ncomp == 1);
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
  fm_error e3 = {0};
  ck_assert_int_eq(fm_identify(y, 64, 0.01, &o, &id, &e3), FM_ENUM);
  ck_assert_msg(strstr(e3.msg, "no spectral peak"), "%s", e3.msg);
  y[10] = NAN;
  fm_error e4 = {0};
  ck_assert_int_eq(fm_identify(y, 64, 0.01, NULL, &id, &e4), FM_EINPUT);
  ck_assert_msg(strstr(e4.msg, "sample 11 is not finite"), "%s", e4.msg);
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
  tcase_add_test(t, table_good);
  tcase_add_loop_test(t, table_bad, 0, (int)(sizeof BAD / sizeof BAD[0]));
  tcase_add_test(t, table_limits);
  suite_add_tcase(s, t);
  return s;
}
FM_RUN_SUITE(suite)

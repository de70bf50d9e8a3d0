/* response_plot.c -- fm_plot_response (fm_responseio.h): the Bode diagram
 * and the pole-zero map of one input/output pair, through fm_plot. */
#include "fm_responseio.h"

#include "fm_plot.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

/* Phase in degrees wrapped to [-270, 90): an undamped response, real, shows
 * as 0 or -180 whichever sign the round-off gives the imaginary part. */
static double phase_deg(double complex z) {
  double p = carg(z) * 180.0 / FM_PI;
  return p >= 90.0 ? p - 360.0 : p;
}

fm_status fm_plot_response(const fm_response *r, const char *in, const char *out, const char *path,
                           fm_error *err) {
  const fm_plant *p = r->plant;
  int n = r->n, nm = p->nmodes, nz = r->nzeros;
  /* 6 frequency arrays of n, the poles 2 nm, the zeros 2 nz */
  double *buf =
      malloc(((size_t)6 * (size_t)n + 4 * (size_t)nm + 4 * (size_t)nz + 8) * sizeof(double));
  if (!buf)
    return fm_fail(err, FM_ESYS, "out of memory for the plot");
  double *emag = buf, *rmag = buf + n, *eph = buf + 2 * n, *rph = buf + 3 * n;
  double *rel = buf + 4 * n, *hz = buf + 5 * n;
  double *pre = buf + 6 * n, *pim = pre + 2 * nm, *zre = pim + 2 * nm, *zim = zre + 2 * nz;
  double *gx = zim + 2 * nz, *gy = gx + 2, *bx = gy + 2, *by = bx + 2;
  double emin = INFINITY, emax = 0.0;
  for (int k = 0; k < n; k++) {
    hz[k] = r->hz[k];
    int have = !isnan(r->err[k]) && cabs(r->exact[k]) > 0.0;
    emag[k] = have ? 20.0 * log10(cabs(r->exact[k])) : NAN;
    eph[k] = have ? phase_deg(r->exact[k]) : NAN;
    rmag[k] = cabs(r->reduced[k]) > 0.0 ? 20.0 * log10(cabs(r->reduced[k])) : NAN;
    rph[k] = phase_deg(r->reduced[k]);
    rel[k] = have ? r->err[k] : NAN;
    if (have && r->err[k] > 0.0) {
      emin = fmin(emin, r->err[k]);
      emax = fmax(emax, r->err[k]);
    }
  }
  /* poles of the reduced model: -zeta w +- i w sqrt(1 - zeta^2), rad/s (a
   * rigid mode: a double pole at 0) */
  for (int i = 0; i < nm; i++) {
    double w = 2.0 * FM_PI * p->hz[i], z = p->zeta[i];
    double re = -z * w, im = z < 1.0 ? w * sqrt(1.0 - z * z) : 0.0;
    pre[2 * i] = pre[2 * i + 1] = re;
    pim[2 * i] = im;
    pim[2 * i + 1] = -im;
  }
  /* exact zeros known for the pair: on the imaginary axis, +- i 2 pi f */
  for (int i = 0; i < nz; i++) {
    zre[2 * i] = zre[2 * i + 1] = 0.0;
    zim[2 * i] = 2.0 * FM_PI * r->zeros_hz[i];
    zim[2 * i + 1] = -zim[2 * i];
  }
  /* guides on the error panel: 1 % across, the band edge up */
  gx[0] = hz[0];
  gx[1] = hz[n - 1];
  gy[0] = gy[1] = 0.01;
  bx[0] = bx[1] = r->band_hz;
  by[0] = isfinite(emin) ? fmin(emin, 0.01) : 1e-16;
  by[1] = fmax(emax, 0.01);
  char t1[160], t2[160], t3[160], t4[200], lr[64];
  snprintf(t1, sizeof t1, "%s -> %s: magnitude", in, out);
  snprintf(t2, sizeof t2, "%s -> %s: phase", in, out);
  snprintf(t3, sizeof t3, "Error of %d modes: max %.2g below %.4g Hz", nm, r->max_err, r->band_hz);
  snprintf(t4, sizeof t4, "Poles and zeros, Im s > 0%s",
           p->nrigid ? " (and a double pole at 0)" : "");
  snprintf(lr, sizeof lr, "reduced");
  fm_series s1[] = {{"exact", n, hz, emag, 0}, {lr, n, hz, rmag, 1}};
  fm_series s2[] = {{"exact", n, hz, eph, 0}, {lr, n, hz, rph, 1}};
  fm_series s3[] = {
      {"|dG|/|G|", n, hz, rel, 0}, {"1 %", 2, gx, gy, 1}, {"band edge", 2, bx, by, 1}};
  fm_series s4[] = {
      {"poles, reduced", 2 * nm, pre, pim, FM_SCATTER_CROSS},
      {nz ? "zeros, exact" : "zeros: not computed", 2 * nz, zre, zim, FM_SCATTER_RING}};
  fm_panel pn[4] = {
      {t1, "frequency [Hz]", "|G| [dB]", 1, 0, 0, NULL, 2, s1},
      {t2, "frequency [Hz]", "phase [deg]", 1, 0, 0, NULL, 2, s2},
      {t3, "frequency [Hz]", "relative error", 1, 1, 0, NULL, 3, s3},
      {t4, "Re s [rad/s]", "Im s [rad/s]", 0, 1, 0, NULL, 2, s4},
  };
  fm_status st = fm_plot(path, pn, 4, 2, 1400, 1000, err);
  free(buf);
  return st;
}

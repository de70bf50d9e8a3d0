/* response_plot.c -- fm_plot_response (fm_responseio.h): the Bode diagram
 * and the pole-zero map of one input/output pair, through fm_plot. */
#include "fm_responseio.h"

#include "fm_plot.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Phase in degrees wrapped to [-270, 90): an undamped response, real, shows
 * as 0 or -180 whichever sign the round-off gives the imaginary part. */
static double phase_deg(double complex z) {
  double p = carg(z) * 180.0 / FM_PI;
  return p >= 90.0 ? p - 360.0 : p;
}

fm_status fm_plot_response(const fm_response *r, const char *in, const char *out, const char *path,
                           fm_error *err) {
  const fm_plant *p = r->plant;
  int n = r->n, nm = p->nmodes, nz = r->nezeros, nr = r->nrzeros;
  /* 6 frequency arrays of n, the poles 2 nm, the exact zeros 2 nz, the
   * reduced ones 2 nr (each with its conjugate) */
  double *buf = malloc(((size_t)6 * (size_t)n + 4 * (size_t)nm + 4 * (size_t)nz +
                        4 * (size_t)nr + 8) * sizeof(double));
  if (!buf)
    return fm_fail(err, FM_ESYS, "out of memory for the plot");
  double *emag = buf, *rmag = buf + n, *eph = buf + 2 * n, *rph = buf + 3 * n;
  double *rel = buf + 4 * n, *hz = buf + 5 * n;
  double *pre = buf + 6 * n, *pim = pre + 2 * nm, *zre = pim + 2 * nm, *zim = zre + 2 * nz;
  double *qre = zim + 2 * nz, *qim = qre + 2 * nr;
  double *gx = qim + 2 * nr, *gy = gx + 2, *bx = gy + 2, *by = bx + 2;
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
  /* the exact zeros (i omega of the collocated pair, the real pair
   * -sigma, +sigma of a non-collocated one) and the reduced plant's (Im >= 0
   * listed): each with its mirror image, the conjugate or -sigma, so that
   * the map is symmetric; the real ones named in the title */
  /* the map spans |s| <= R, 1.25 x the largest pole's (a reduced zero far
   * beyond, from the static correction's D, would squeeze the rest to a
   * point): what lies outside is counted in the legend */
  double R = 0.0;
  for (int i = 0; i < nm; i++)
    R = fmax(R, 2.0 * FM_PI * p->hz[i]);
  for (int i = 0; R == 0.0 && i < nz; i++)
    R = fmax(R, cabs(r->ezeros[i]));
  R = R > 0.0 ? 1.25 * R : 1.0;
  int nreal = 0, zout = 0, qout = 0, kz = 0, kq = 0;
  char reals[64] = "";
  for (int i = 0; i < nz; i++) {
    double complex z = r->ezeros[i];
    int real = cimag(z) == 0.0;
    if (cabs(z) > R) {
      zout++;
      continue;
    }
    zre[kz] = creal(z);
    zim[kz++] = cimag(z);
    zre[kz] = real ? -creal(z) : creal(z);
    zim[kz++] = -cimag(z);
    if (real && creal(z) > 0.0 && nreal < 2) {
      size_t l = strlen(reals);
      snprintf(reals + l, sizeof reals - l, "%s+-%.4g", nreal ? ", " : "", creal(z));
      nreal++;
    }
  }
  for (int i = 0; i < nr; i++) {
    if (cabs(r->rzeros[i]) > R) {
      qout += cimag(r->rzeros[i]) > 0.0 ? 2 : 1;
      continue;
    }
    qre[kq] = qre[kq + 1] = creal(r->rzeros[i]);
    qim[kq] = cimag(r->rzeros[i]);
    qim[kq + 1] = -cimag(r->rzeros[i]);
    kq += 2;
  }
  double ax[2] = {-R, R}, ay[2] = {0.0, 0.0};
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
  /* short titles: PLplot's axis exponent, (x10^3), sits at the title's left */
  char off[32] = "";
  if (zout + qout)
    snprintf(off, sizeof off, ", %d off the map", zout + qout);
  if (nreal)
    snprintf(t4, sizeof t4, "Poles, zeros (real %s 1/s)%s", reals, off);
  else if (off[0])
    snprintf(t4, sizeof t4, "Poles and zeros%s", off);
  else
    snprintf(t4, sizeof t4, "Poles and zeros%s", p->nrigid ? " (a double pole at 0)" : "");
  snprintf(lr, sizeof lr, "reduced");
  fm_series s1[] = {{"exact", n, hz, emag, 0}, {lr, n, hz, rmag, 1}};
  fm_series s2[] = {{"exact", n, hz, eph, 0}, {lr, n, hz, rph, 1}};
  fm_series s3[] = {
      {"|dG|/|G|", n, hz, rel, 0}, {"1 %", 2, gx, gy, 1}, {"band edge", 2, bx, by, 1}};
  /* the exact zeros' rings drawn last, over the reduced ones' discs */
  fm_series s4[] = {{"zeros, reduced", kq, qre, qim, FM_SCATTER_DISC},
                    {"poles, reduced", 2 * nm, pre, pim, FM_SCATTER_CROSS},
                    {nz ? "zeros, exact" : "exact: none real", kz, zre, zim, FM_SCATTER_RING},
                    {"real axis", 2, ax, ay, 1},
                    {"imaginary axis", 2, ay, ax, 1}};
  fm_panel pn[4] = {
      {t1, "frequency [Hz]", "|G| [dB]", 1, 0, 0, NULL, 2, s1},
      {t2, "frequency [Hz]", "phase [deg]", 1, 0, 0, NULL, 2, s2},
      {t3, "frequency [Hz]", "relative error", 1, 1, 0, NULL, 3, s3},
      {t4, "Re s [rad/s]", "Im s [rad/s]", 0, 0, 0, NULL, 5, s4},
  };
  fm_status st = fm_plot(path, pn, 4, 2, 1400, 1000, err);
  free(buf);
  return st;
}

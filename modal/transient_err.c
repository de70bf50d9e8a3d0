/*
 * transient_err.c -- the error estimate of a simulated history by step
 * doubling (fm_transient.h, fm_sim_result): the run at dt against its
 * companion at 2 dt.  HHT-alpha is second order, so y_dt = y + C dt^2 + ...
 * and y_2dt = y + 4 C dt^2 + ...: the error of y_dt is (y_2dt - y_dt) / 3 to
 * leading order, here counted FM_SIM_ERR_SAFETY times.
 */
#include "fm_transient.h"

#include "transient_internal.h"

#include <math.h>

void fm_sim_estimate(fm_sim_result *r, double *const *hc, double t_move) {
  const long m = (r->nout - 1) / 2;
  const double s = FM_SIM_ERR_SAFETY / 3.0;
  const double *t = r->h[FM_H_T];
  r->err_rel = 0.0;
  for (int c = 0; c < FM_H_NCOL; c++) {
    r->err_rms[c] = r->err_max[c] = r->err_rel_rms[c] = r->err_rel_free[c] = 0.0;
    if (c == FM_H_T || c == FM_H_THETA || c == FM_H_THD)
      continue;
    const double *y = r->h[c];
    double se = 0.0, sy = 0.0, sef = 0.0, syf = 0.0, emax = 0.0;
    long nf = 0;
    for (long j = 0; j <= m; j++) {
      double e = s * fabs(hc[c][j] - y[2 * j]), yy = y[2 * j];
      se += e * e;
      sy += yy * yy;
      emax = e > emax ? e : emax;
      if (t[2 * j] >= t_move * (1.0 - 1e-12)) {
        sef += e * e;
        syf += yy * yy;
        nf++;
      }
    }
    r->err_rms[c] = sqrt(se / (double)(m + 1));
    r->err_max[c] = emax;
    r->err_rel_rms[c] = sy > 0.0 ? sqrt(se / sy) : 0.0;
    r->err_rel_free[c] = nf > 1 && syf > 0.0 ? sqrt(sef / syf) : 0.0;
    if (c == FM_H_W || c == FM_H_DRTP) {
      r->err_rel = fmax(r->err_rel, r->err_rel_rms[c]);
      r->err_rel = fmax(r->err_rel, r->err_rel_free[c]);
    }
  }
}

/* identify_internal.h -- the damped-sinusoid fit behind fm_identify
 * (modal/fit.c), shared with modal/identify.c only; not installed. */
#ifndef FM_IDENTIFY_INTERNAL_H
#define FM_IDENTIFY_INTERNAL_H

#include "fm_base.h"

#define FM_FIT_MAXK 16

typedef struct {
  int converged;  /* 1: Levenberg-Marquardt converged with every frequency in its neighbourhood */
  int iterations; /* LM iterations taken */
  double a[FM_FIT_MAXK], b[FM_FIT_MAXK]; /* cos, sin amplitudes at t = 0, signal units */
  double sigma[FM_FIT_MAXK];             /* decay rates, 1/s */
  double omega[FM_FIT_MAXK];             /* damped angular frequencies, rad/s */
  double omega_se[FM_FIT_MAXK], zeta_se[FM_FIT_MAXK]; /* standard errors (NAN if unknown) */
  double offset;                                      /* c, signal units */
  double rms_resid;                                   /* rms of y - model, signal units */
} fm_fit_result;

/* Fit y_i = c + sum_k exp(-sigma_k t_i)(a_k cos w_k t_i + b_k sin w_k t_i),
 * t_i = i dt, to y[0..n-1], K components started at omega0[k] (rad/s) with
 * a, b, c from a linear least-squares fit at sigma = 0.  A frequency leaving
 * omega0[k] +- nbhd[k] (rad/s) counts as a failure.  On failure to converge
 * the result holds the linear start (sigma = 0, omega = omega0, converged =
 * 0) and FM_OK is returned; FM_ESYS only when out of memory. */
fm_status fm_fit_damped(const double *y, long n, double dt, int K, const double *omega0,
                        const double *nbhd, fm_fit_result *res, fm_error *err);

#endif

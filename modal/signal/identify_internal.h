/* identify_internal.h -- the stages behind fm_identify, shared by modal/identify*.c,
 * modal/signal/fit.c, modal/signal/pencil.c and modal/signal/stabilize.c only; not installed. */
#ifndef FM_IDENTIFY_INTERNAL_H
#define FM_IDENTIFY_INTERNAL_H

#include "fm_base.h"
#include "fm_identify.h"

#define FM_FIT_MAXK 16
#define FM_FIT_MAXCH FM_ID_MAXCH

typedef struct {
  int converged;  /* 1: Levenberg-Marquardt converged with every frequency in its neighbourhood */
  int iterations; /* LM iterations taken */
  double sigma[FM_FIT_MAXK];                          /* decay rates, 1/s (common) */
  double omega[FM_FIT_MAXK];                          /* damped angular frequencies, rad/s */
  double omega_se[FM_FIT_MAXK], zeta_se[FM_FIT_MAXK]; /* standard errors (NAN if unknown) */
  double sigma_se[FM_FIT_MAXK];                       /* 1/s */
  /* per channel: cos, sin amplitudes at t = 0 (channel units), their standard
   * errors propagated to the amplitude hypot(a, b) and the phase atan2(-b, a) (rad) */
  double a[FM_FIT_MAXCH][FM_FIT_MAXK], b[FM_FIT_MAXCH][FM_FIT_MAXK];
  double amp_se[FM_FIT_MAXCH][FM_FIT_MAXK], phase_se[FM_FIT_MAXCH][FM_FIT_MAXK];
  int KR;                                             /* real poles */
  double rsigma[FM_FIT_MAXK], rsigma_se[FM_FIT_MAXK]; /* their rates, 1/s */
  double ra[FM_FIT_MAXCH][FM_FIT_MAXK]; /* their amplitudes at t = 0 per channel, its units */
  double trend[FM_FIT_MAXCH][3];  /* c_j of sum_j c_j (t / T)^j, T = n dt, channel units */
  double rms_resid[FM_FIT_MAXCH]; /* rms of y - model per channel */
  double s2; /* ssr / (C n - p): the residual variance over all channels (of the linear
                start when not converged) */
} fm_fit_result;

/* Fit, in every channel c < C,
 *   y_c(t_i) = sum_{j<=D} c_cj (t_i/T)^j + sum_k exp(-sigma_k t_i)(a_ck cos w_k t_i + b_ck sin w_k
 * t_i) + sum_{k<KR} r_ck exp(-rsigma_k t_i), t_i = i dt, T = n dt, with the K poles
 * (sigma_k, w_k) and the KR real poles rsigma_k common to all channels, to y[c][0..n-1]; D is the
 * trend's degree, 0..2.  Started at omega0[k] (rad/s), sigma0[k] (1/s; NULL: 0) and rsigma0[k]
 * (1/s; NULL when KR = 0), with the linear parameters from a linear least-squares fit there.  A
 * real pole's rate leaving rsigma0[k] +- 2 pi / T counts as a failure.  A frequency leaving
 * omega0[k] +- nbhd[k] (rad/s) counts as a failure.  On failure to converge the result holds the
 * linear start (converged = 0, standard errors NAN) and FM_OK is returned; FM_ESYS only when out of
 * memory. */
fm_status fm_fit_damped(const double *const *y, int C, long n, double dt, int K, int D,
                        const double *omega0, const double *sigma0, const double *nbhd, int KR,
                        const double *rsigma0, fm_fit_result *res, fm_error *err);

/* Matrix pencil poles of the C channels y[c][0..n-1] (dt s apart) for every
 * model order M = 2, 4, .., max_order (poles, conjugates counted): one block
 * Hankel matrix of all channels (rows of L + 1 lags stacked), its right
 * singular vectors (QR folded in blocks, then dgesdd), and for each M the
 * eigenvalues (dgeev) of pinv(V1) V2, V1, V2 the first M singular vectors
 * less their last and first row.  Poles with Im s >= 0 only, s = ln(z)/dt.
 * *out (malloc'd, caller frees) holds *np poles, by order. */

fm_status fm_pencil_poles(const double *const *y, int C, long n, double dt, int max_order, int lags,
                          fm_pole **out, int *np, fm_error *err);

/* Marks slow / stable / run / prev of the poles (sorted by order) by the
 * criteria of o (stab_freq, stab_damp; stabilize.c), and returns in
 * phys[0..*nphys-1] (at most maxp) the indices of the poles taken as
 * physical modes in fmin..fmax Hz: the last pole of each chain of at least
 * o->stab_orders consecutive stable orders, one per mode (chains whose ends
 * lie within 10 stab_freq of a longer one are the same mode), frequency at
 * least fslow; and in slow[0..*nslow-1] (at most maxs) the trend poles, the
 * ends of the chains of slow poles (|s| < 2 pi fslow). */
fm_status fm_stabilize(fm_pole *p, int np, const fm_identify_opts *o, double fmin, double fmax,
                       double fslow, int *phys, int *nphys, int maxp, int *slow, int *nslow,
                       int maxs, fm_error *err);

/* *fhi = the highest frequency, Hz, where the Hann-windowed magnitude
 * spectrum of the channels' first n_s samples stands 10 x above its floor
 * (its median; the channels' spectra each over its own floor, summed), the
 * largest over n_s = n, n / 4, n / 16, .. (down to about 1000 samples): a
 * decay that dies early stands out in a short segment, where the window of
 * the whole record would hide it under its rise.  0 when nothing stands out.
 * White noise passes 10 x its median in a bin with probability
 * exp(-(10 sqrt(ln 2))^2) ~ 1e-30. */
fm_status fm_ident_band_hi(const double *const *y, int C, long n, double dt, double *fhi,
                           fm_error *err);

/* The fit into id->comp[0..K-1] (freq, zeta, se, residues), trend, rms;
 * wch[c] (NULL: 1) is the weight channel c was multiplied by for the fit. */
void fm_ident_take_fit(fm_identification *id, const fm_fit_result *r, int K, const double *wch);

/* The pencil method (identify_pencil.c) on the scaled channels ys[c]. */
fm_status fm_ident_pencil(const double *const *ys, int C, long n, double dt,
                          const fm_identify_opts *o, fm_identification *id, fm_error *err);

#endif

/*
 * fm_identify.h -- dominant frequencies and damping ratios of a sampled
 * signal (a simulated d_rtp, a laser-sensor record).
 *
 * Two stages:
 *  1. spectrum: mean removed, Hann window, zero-padded FFT (FFTW), peaks of
 *     the magnitude located to a fraction of a bin by parabolic interpolation
 *     of the log magnitude; peaks are at least 2 / record length apart, and
 *     one within 8 x max(1 / record length, the half width at half maximum)
 *     of a stronger peak and below 5 % of it is dropped as a side lobe, and
 *     one from which the magnitude does not fall to half on the way to a
 *     stronger peak as noise on its skirt;
 *  2. fit: y(t) = c + sum_k exp(-sigma_k t) (a_k cos w_k t + b_k sin w_k t)
 *     by Levenberg-Marquardt least squares (LAPACKE), started from the peaks;
 *     it resolves frequency far below the FFT bin, gives the decay rate, and
 *     standard errors from the residual and the Jacobian.  When the fit does
 *     not converge, or a frequency leaves its starting peak's neighbourhood
 *     (2 / record length, or half the distance to the next peak), the
 *     result keeps the spectral values: fit_converged = 0, freq = freq_fft,
 *     zeta = NAN, and a, b from a linear fit with the peaks' frequencies and
 *     no decay.
 * Damped frequency f = w/(2 pi), damping ratio zeta = sigma / sqrt(sigma^2 + w^2).
 */
#ifndef FM_IDENTIFY_H
#define FM_IDENTIFY_H

#include "fm_base.h"

typedef struct {
  int max_peaks;      /* most components fitted (default 3) */
  double min_rel;     /* peaks below min_rel x the spectrum's largest (DC aside) are
                         ignored (default 0.01) */
  double fmin, fmax;  /* band searched, Hz (defaults 0 and INFINITY = Nyquist; DC is
                         never a peak) */
} fm_identify_opts;

fm_identify_opts fm_identify_opts_default(void);

typedef struct {
  double freq_fft;    /* Hz, interpolated spectral peak */
  double amp_fft;     /* peak magnitude (arbitrary units), for ranking */
  double freq;        /* Hz, damped frequency from the fit */
  double zeta;        /* damping ratio from the fit (may be < 0 for a growing signal) */
  double amplitude;   /* initial amplitude sqrt(a^2 + b^2), signal units */
  double freq_se;     /* standard error of freq, Hz */
  double zeta_se;     /* standard error of zeta */
  double sigma;       /* decay rate, 1/s (0 when fit_converged = 0) */
  double a, b;        /* cos and sin amplitudes at the first sample, signal units */
} fm_component;

typedef struct {
  int ncomp;             /* components found, sorted by amplitude, largest first
                            (by amp_fft when fit_converged = 0) */
  fm_component comp[16];
  double fs;             /* sampling rate, Hz */
  double bin;            /* FFT bin width (after zero padding), Hz */
  double resolution;     /* 1 / record length, Hz */
  long nsamples;
  double rms_resid;      /* rms of the fit residual, signal units */
  double rms_signal;     /* rms of the signal less its mean */
  int fit_converged;     /* 1: the fit converged; 0: spectral values only */
  int iterations;        /* Levenberg-Marquardt iterations */
  double offset;         /* c of the model, signal units */
  int nspec;             /* points of the one-sided spectrum below */
  double *spec_f;        /* Hz [nspec] (for plots) */
  double *spec_mag;      /* magnitude [nspec] */
} fm_identification;

/* Identify y[0..n-1] sampled at t0 + i dt (dt > 0, n >= 16).  On success
 * *out owns the result (fm_identification_free).  FM_EINPUT when the signal
 * is too short, constant or not finite; FM_ENUM when no peak is found. */
fm_status fm_identify(const double *y, long n, double dt, const fm_identify_opts *opts,
                      fm_identification **out, fm_error *err);
void fm_identification_free(fm_identification *id);
/* The model at t seconds after the first sample (the fitted one when
 * fit_converged, else the linear start), signal units. */
double fm_identify_model(const fm_identification *id, double t);

#endif

/*
 * fm_identify.h -- dominant frequencies and damping ratios of sampled
 * signals (a simulated d_rtp, a laser-sensor record, several sensors of one
 * free decay).
 *
 * Two methods, both ending in one nonlinear least-squares fit of
 *   y_c(t) = trend_c(t) + sum_k exp(-sigma_k t) (a_ck cos w_k t + b_ck sin w_k t)
 *            [+ sum_j r_cj exp(-rsigma_j t), the pencil's real trend poles]
 * in every channel c, the poles (sigma_k, w_k) common to all channels and
 * trend_c a polynomial of degree `trend` (0 offset, 1 + linear drift, 2 +
 * quadratic) fitted jointly:
 *  - FM_ID_PENCIL (default): the matrix pencil (Hua & Sarkar 1990) of the
 *    detrended channels' stacked Hankel matrices, swept over the model order
 *    2, 4, .., max_order; the stabilization diagram keeps the poles whose
 *    frequency and damping persist across stab_orders consecutive orders
 *    (|df| <= stab_freq f, |dzeta| <= stab_damp |zeta| + stab_freq: see
 *    stabilize.c), and those start the fit.  A component whose matched-filter
 *    signal-to-noise ratio sqrt(sum_i model_k(t_i)^2) / noise rms is below
 *    snr_min is under the noise floor and dropped (the fit is then redone
 *    without it).  It resolves modes closer than 1 / record length.
 *    Every stable pole up to the Nyquist frequency is fitted, the band
 *    [fmin, fmax] only chooses which are reported (nout counts the others).
 *    Slow poles of the diagram (real, or |s| < 2 pi / record length: a drift
 *    that is no polynomial, e.g. exp(-t / 20) in a 10 s record) are trend
 *    terms fitted with the modes (real ones as r_c exp(-sigma t)), reported
 *    as trend (ntrend), never as modes.  With several channels each is
 *    weighted by its noise (noise_ch, from its spectrum's floor), so that a
 *    clean sensor dominates the common poles.
 *  - FM_ID_FFT: the spectrum's peaks (below) start the fit (a cross-check;
 *    one channel only).
 * The spectrum (both methods; for plots): mean removed, Hann window,
 * zero-padded FFT (FFTW); with several channels the mean of their magnitude
 * spectra, each relative to its own floor (median).  Its peaks are located to a
 * fraction of a bin by parabolic interpolation of the log magnitude; peaks
 * are at least 2 / record length apart, and one within 8 x max(1 / record
 * length, the half width at half maximum) of a stronger peak and below 5 %
 * of it is dropped as a side lobe, and one from which the magnitude does not
 * fall to half on the way to a stronger peak as noise on its skirt.
 * When the fit does not converge, or a frequency leaves its starting value's
 * neighbourhood (2 / record length, or half the distance to the next one),
 * the result keeps the starting values: fit_converged = 0, freq = the
 * starting frequency, zeta = NAN, and a, b from the linear fit there.
 * Damped frequency f = w/(2 pi), damping ratio zeta = sigma / sqrt(sigma^2 + w^2).
 */
#ifndef FM_IDENTIFY_H
#define FM_IDENTIFY_H

#include "fm_base.h"

#define FM_ID_MAXCH 16     /* most channels identified together */
#define FM_ID_MAXORDER 120 /* highest model order of the sweep (poles) */
#define FM_ID_MAXCOMP 20   /* components held: 16 fitted oscillating poles and 4 real trend poles */

enum { FM_ID_PENCIL = 0, FM_ID_FFT = 1 };

typedef struct {
  int max_peaks;      /* most components reported (default 3) */
  double min_rel;     /* FFT method: peaks below min_rel x the spectrum's largest (DC aside)
                         are ignored (default 0.01) */
  double fmin, fmax;  /* band searched, Hz (defaults 0 and INFINITY = Nyquist; DC is
                         never a mode) */
  int method;         /* FM_ID_PENCIL (default) or FM_ID_FFT */
  int trend;          /* degree of the trend polynomial fitted jointly, 0..2 (default 1) */
  int max_order;      /* highest model order of the pencil sweep, poles, even, 4..
                         FM_ID_MAXORDER (default 40) */
  int lags;           /* pencil parameter L (Hankel columns - 1); 0: min(n / 3, 300), n the
                         samples after the decimation (identify_pencil.c) */
  double stab_freq;   /* frequency tolerance between orders, relative (default 1e-4) */
  double stab_damp;   /* damping tolerance between orders, relative (default 2e-3) */
  int stab_orders;    /* consecutive stable orders for a physical pole (default 5) */
  double snr_min;     /* noise floor: least matched-filter SNR of a component (default 10) */
} fm_identify_opts;

fm_identify_opts fm_identify_opts_default(void);

typedef struct {
  double freq_fft;    /* Hz, interpolated spectral peak (FFT method), or the stable pole's
                         frequency (pencil method) the fit started from */
  double amp_fft;     /* peak magnitude (arbitrary units), for ranking (FFT method) */
  double freq;        /* Hz, damped frequency from the fit */
  double zeta;        /* damping ratio from the fit (may be < 0 for a growing signal) */
  double amplitude;   /* initial amplitude sqrt(a^2 + b^2) in channel 0, its units */
  double freq_se;     /* standard error of freq, Hz */
  double zeta_se;     /* standard error of zeta */
  double sigma;       /* decay rate, 1/s (0 when fit_converged = 0) */
  double a, b;        /* cos and sin amplitudes at the first sample, channel 0 */
  double snr;         /* matched-filter signal-to-noise ratio (all channels) */
  int stable_orders;  /* pencil: consecutive stable orders of its pole (0: FFT method) */
  /* residue per channel: y_c contains res_amp[c] exp(-sigma t) cos(w t + res_phase[c]) */
  double res_amp[FM_ID_MAXCH], res_amp_se[FM_ID_MAXCH];     /* channel units */
  double res_phase[FM_ID_MAXCH], res_phase_se[FM_ID_MAXCH]; /* rad */
} fm_component;

/* One pole of the stabilization diagram. */
typedef struct {
  int order;    /* model order M (poles, conjugates counted) */
  double freq;  /* Hz, Im s / (2 pi), s = ln(z) / dt */
  double sigma; /* 1/s, -Re s */
  double zeta;  /* -Re s / |s| */
  int real;     /* 1: a real pole (Im z = 0): a trend or a pure decay, not a mode */
  int stable;   /* 0 new, 1 frequency stable, 2 frequency and damping stable (a slow pole:
                   stable in the s plane, stabilize.c) */
  int run;      /* consecutive stable links (stable = 2) ending here */
  int prev;     /* index of the matched pole of the previous order, -1 none */
  int slow;     /* 1: |s| < 2 pi / record length (a real pole, near 0 Hz or overdamped that
                   slow): a trend pole, never a mode (stabilize.c) */
} fm_pole;

typedef struct {
  int ncomp;             /* modes reported (in [fmin, fmax]).  Pencil: by frequency, lowest
                            first, followed by the nout and ntrend others (below).  FFT: by
                            amplitude, largest first (the peaks' order, by amp_fft, when
                            fit_converged = 0) */
  fm_component comp[FM_ID_MAXCOMP]; /* [0, ncomp) reported, then nout, then ntrend */
  int method;            /* FM_ID_PENCIL or FM_ID_FFT */
  int nch;               /* channels */
  int trend;             /* degree of the trend fitted */
  double trend_coef[FM_ID_MAXCH][3]; /* trend_c(t) = sum_j coef[c][j] (t / T)^j, T = record */
  double fs;             /* sampling rate, Hz */
  double bin;            /* FFT bin width (after zero padding), Hz */
  double resolution;     /* 1 / record length, Hz */
  long nsamples;
  double rms_resid;      /* rms of the fit residual, channel 0 units */
  double rms_signal;     /* rms of channel 0 less its mean */
  double rms_resid_ch[FM_ID_MAXCH]; /* rms of each channel's residual, its units */
  int fit_converged;     /* 1: the fit converged; 0: starting values only */
  int iterations;        /* Levenberg-Marquardt iterations */
  double offset;         /* trend of channel 0 at the first sample, its units */
  int lags;              /* pencil parameter L used */
  int decimation;        /* the pencil's record was low-passed and decimated by this (for the
                            band holding the spectrum down to min_rel of its peak) */
  int decimation2;       /* 0, or a second pencil's decimation, for the modes that stand above
                            the noise floor beyond the first one's pass band (to band_hi) */
  int max_order;         /* highest order swept */
  int nbelow;            /* components dropped under the noise floor */
  int high_dropped;      /* 1: the fit with the second pencil's modes did not converge; they were
                            left out */
  int trend_dropped;     /* 1: the fit with the trend poles did not converge; they were left out */
  int nout;              /* modes fitted outside [fmin, fmax] and not reported: they follow the
                            reported ones, in comp[ncomp .. ncomp + nout - 1] */
  int ntrend;            /* trend poles (real, or |s| below 2 pi / record length) fitted with the
                            modes and never reported as modes: in comp[ncomp + nout ..
                            ncomp + nout + ntrend - 1] (freq 0 for a real pole) */
  fm_identify_opts opts; /* the options used */
  int npoles;            /* the stabilization diagram (pencil), by order */
  fm_pole *poles;
  double noise_ch[FM_ID_MAXCH]; /* each channel's noise rms estimated from its spectrum's
                            floor (identify.c), its units: the pencil weighs channels by it */
  double spec_floor;     /* median of spec_mag: the spectrum's noise floor */
  double band_hi;        /* Hz: the highest frequency whose spectrum stands 10 x above the floor
                            (pencil: the decimation keeps it in its pass band) */
  int nspec;             /* points of the one-sided spectrum below */
  double *spec_f;        /* Hz [nspec] (for plots) */
  double *spec_mag;      /* magnitude [nspec]: one channel's in its units; with several, the mean
                            of each one's over its floor */
} fm_identification;

/* Identify y[0..n-1] sampled at t0 + i dt (dt > 0, n >= 16): one channel.
 * On success *out owns the result (fm_identification_free).  FM_EINPUT when
 * the signal is too short, constant or not finite, or an option is out of
 * range; FM_ENUM when no peak or no physical mode is found (the message says
 * which). */
fm_status fm_identify(const double *y, long n, double dt, const fm_identify_opts *opts,
                      fm_identification **out, fm_error *err);
/* The same for nch channels y[c][0..n-1] of one record (1..FM_ID_MAXCH; the
 * FFT method takes one). */
fm_status fm_identify_multi(const double *const *y, int nch, long n, double dt,
                            const fm_identify_opts *opts, fm_identification **out, fm_error *err);
void fm_identification_free(fm_identification *id);
/* The model of channel ch at t seconds after the first sample (the fitted
 * one when fit_converged, else the linear start), its units. */
double fm_identify_model_ch(const fm_identification *id, int ch, double t);
/* fm_identify_model_ch of channel 0. */
double fm_identify_model(const fm_identification *id, double t);

#endif

/*
 * fm_fit.h -- estimating unknowns of an extended link (fm_link.h) from
 * measured natural frequencies: bounded nonlinear least squares.
 *
 * Unknowns (fm_fit_param): the cable pre-tension t0 (N), the hub stiffness
 * kt (N m/rad) and inertia jm (kg m^2), the payload offset ex, ey (m), the
 * payload mass mp (kg) and inertia jp (kg m^2), the cable stiffness k (N/m)
 * and ei_scale, a factor on every segment's EI.  Each lives in a box
 * [lo, hi]; the search works in scaled coordinates z in [0, 1]: linear
 * z = (v - lo)/(hi - lo), or logarithmic z = ln(v/lo)/ln(hi/lo) for kt, jm
 * and k (positive quantities spanning decades).  The pre-tension's upper
 * bound is kept below the critical one (fm_link_t0_critical) of the
 * starting link; a trial point that buckles the link is a rejected step.
 *
 * Residuals r_i = (f_model(mode_i) - f_meas_i) / (sigma f_meas_i), with the
 * relative measurement uncertainty sigma.  Levenberg-Marquardt on
 * sum r_i^2 with a central finite-difference Jacobian in z (one-sided at a
 * bound), steps projected onto the box.  Frequency fits are often
 * multimodal, so the search restarts from the starting link and from spread
 * points of the box (a Halton set) on a coarse mesh, then polishes the best
 * on the link's own mesh (the reported values).
 *
 * Uncertainty at the optimum, J the Jacobian of r in physical units:
 *   a priori:   C = (J^T J)^-1          (sigma is the measurement error)
 *   a posteriori: C s^2, s^2 = sum r^2 / (m - n)  (m > n only)
 * standard errors sqrt(diag C), correlations C_ij / sqrt(C_ii C_jj).
 * Identifiability: m < n, or cond(J^T J) > FM_FIT_COND_MAX with J's columns
 * scaled to unit length (a scale-free test), or a column of J that is zero,
 * flag the result as not identifiable (identifiable = 0, why says which);
 * the standard errors are then NAN, never a silent number.
 */
#ifndef FM_FIT_H
#define FM_FIT_H

#include "fm_base.h"
#include "fm_link.h"

#define FM_FIT_MAX_MEAS 32
#define FM_FIT_MAX_MINIMA 8
#define FM_FIT_MAX_WARN 8
#define FM_FIT_COND_MAX 1e12

typedef enum {
  FM_FIT_T0 = 0,   /* cable pre-tension, N */
  FM_FIT_KT,       /* hub torsional stiffness, N m/rad (log) */
  FM_FIT_JM,       /* hub inertia, kg m^2 (log) */
  FM_FIT_EX,       /* payload offset along the link, m */
  FM_FIT_EY,       /* payload offset across the link, m */
  FM_FIT_MP,       /* payload mass, kg */
  FM_FIT_JP,       /* payload rotary inertia, kg m^2 */
  FM_FIT_K,        /* cable stiffness, N/m (log) */
  FM_FIT_EI_SCALE, /* factor on every segment's EI, - */
  FM_FIT_NPARAM
} fm_fit_param;

/* "t0", "kt", ... as on the command line; "?" for a bad value. */
const char *fm_fit_param_name(fm_fit_param p);
/* The unit of a parameter ("N", "N m/rad", "-", ...). */
const char *fm_fit_param_unit(fm_fit_param p);
/* Parse a name (case-sensitive, as fm_fit_param_name); FM_EINPUT naming the
 * accepted ones otherwise. */
fm_status fm_fit_param_parse(const char *name, fm_fit_param *p, fm_error *err);
/* 1 when the parameter is searched in logarithmic coordinates. */
int fm_fit_param_log(fm_fit_param p);
/* The parameter's value in a link, and a copy of the link with it set. */
double fm_fit_param_get(const fm_link *l, fm_fit_param p);
void fm_fit_param_set(fm_link *l, fm_fit_param p, double v);

typedef struct {
  int nmeas;
  double meas_hz[FM_FIT_MAX_MEAS]; /* measured natural frequencies, Hz, > 0 */
  int mode[FM_FIT_MAX_MEAS];       /* their mode numbers, 1-based */
  int npar;
  fm_fit_param par[FM_FIT_NPARAM];             /* the unknowns, each at most once */
  double lo[FM_FIT_NPARAM], hi[FM_FIT_NPARAM]; /* bounds (physical units); NAN: default */
  double sigma;                                /* relative measurement error, > 0 (0: 0.01) */
  long search_elements; /* total elements of the coarse search mesh (0: 24; never more
                           than the link's own) */
  int restarts;         /* starting points of the search besides the link's own (-1: 8) */
} fm_fit_problem;

/* A problem with no measurements and no unknowns yet, defaults elsewhere. */
fm_fit_problem fm_fit_problem_default(void);

typedef struct {
  double v[FM_FIT_NPARAM]; /* the local minimum (physical units) */
  double cost;             /* sum r^2 there (coarse mesh) */
} fm_fit_minimum;

typedef struct {
  int nmeas, npar;
  fm_fit_param par[FM_FIT_NPARAM];
  double lo[FM_FIT_NPARAM], hi[FM_FIT_NPARAM]; /* the bounds used */
  double start[FM_FIT_NPARAM];                 /* the link's values (projected into the bounds) */
  double est[FM_FIT_NPARAM];                   /* estimates */
  double se[FM_FIT_NPARAM];       /* a-posteriori standard errors (NAN when m <= n or not
                                     identifiable) */
  double se_prior[FM_FIT_NPARAM]; /* a-priori standard errors from sigma (NAN: not
                                     identifiable) */
  double corr[FM_FIT_NPARAM * FM_FIT_NPARAM]; /* correlations (NAN: not identifiable) */
  int at_bound[FM_FIT_NPARAM];                /* -1 at lo, +1 at hi, 0 inside */
  int mode[FM_FIT_MAX_MEAS];
  double meas_hz[FM_FIT_MAX_MEAS];
  double model_hz[FM_FIT_MAX_MEAS]; /* FE at the estimates (link's mesh) */
  double exact_hz[FM_FIT_MAX_MEAS]; /* exact (fm_exact_modes) at the estimates */
  double resid[FM_FIT_MAX_MEAS];    /* r_i (units of sigma) */
  double sigma;
  double cost;       /* sum r^2 */
  double start_cost; /* sum r^2 at the link's own values */
  double cond;       /* condition number of J^T J, columns scaled (INFINITY: rank 0) */
  int identifiable;
  char why[256];    /* why not identifiable ("" when it is) */
  int converged;    /* the final polish met its tolerance */
  int iterations;   /* LM iterations of the polish */
  long evaluations; /* frequency evaluations in all */
  long search_elements, final_elements;
  int nstarts;                              /* search starts run (restarts + 1) */
  int nminima;                              /* distinct local minima found by the search */
  fm_fit_minimum minima[FM_FIT_MAX_MINIMA]; /* best first */
  double t0_crit;        /* critical pre-tension at the estimates, N (NAN: no cables) */
  double max_exact_diff; /* max |FE - exact| / exact over the measured modes */
  fm_link fitted;        /* the link with the estimates */
  int nwarn;
  char warn[FM_FIT_MAX_WARN][256];
} fm_fit_result;

/* Fit p's unknowns of l (whose values are the start) to p's measurements.
 * FM_EINPUT for a bad problem (no measurement, a bad bound, a parameter
 * given twice or not applicable, e.g. t0 without cables, a mode beyond the
 * model); FM_ENUM when no start could be evaluated; FM_ESYS out of memory.
 * A non-identifiable problem is not a failure: it returns FM_OK with
 * out->identifiable = 0. */
fm_status fm_fit_link(const fm_link *l, const fm_fit_problem *p, fm_fit_result *out, fm_error *err);

#endif

/*
 * fm_gap.h -- the experimental-gap study: how far each effect the paper
 * blames for its Section 6 gaps (cable pre-tension, payload off the link
 * axis, a torsionally flexible hub) moves modes 1 and 2 of the paper's
 * steel and copper links (Table 1; copper EI = 0.1775 * 110/207 N m^2, same
 * rho), with and without cables, beside the measured values.
 *
 * Each effect alone, from the paper's model: T0 = 0.1, 0.3, 0.6, 0.9 of the
 * critical pre-tension (cables only); kt = 1000, 100, 30, 10 N m/rad with
 * the motor inertia jm = 1e-4 kg m^2 (Table 1); ey = 5, 10, 20 mm;
 * ex = 10, 20 mm; then the fit (fm_fit.h) of t0 and kt to the measured
 * modes 1-2 (cables), of kt to mode 1 (no cable).  Every row: FE on
 * FM_GAP_ELEMENTS elements and the exact frequencies (fm_exact_modes),
 * which must agree to FM_GAP_TOL (exact_ok).
 */
#ifndef FM_GAP_H
#define FM_GAP_H

#include "fm_base.h"
#include "fm_fit.h"
#include "fm_link.h"

#define FM_GAP_CASES 4
#define FM_GAP_MAX_ROWS 16
#define FM_GAP_ELEMENTS 100
#define FM_GAP_TOL 1e-6

typedef enum { FM_GAP_PAPER, FM_GAP_T0, FM_GAP_KT, FM_GAP_EY, FM_GAP_EX, FM_GAP_FIT } fm_gap_effect;

typedef struct {
  fm_gap_effect effect;
  double value;     /* T0 (N), kt (N m/rad), ey or ex (m); NAN for the paper and the fit */
  int level;        /* 0 for the paper's model, 1.. the effect's steps (for the plot) */
  char label[96];   /* e.g. "T0 = 0.3 Tcr = 0.2932 N" */
  double fe[2];     /* FE modes 1, 2, Hz */
  double ex[2];     /* exact modes 1, 2, Hz */
  double change[2]; /* (fe - paper's fe) / paper's fe, % */
  int exact_ok;     /* |fe - ex| / ex <= FM_GAP_TOL for both */
} fm_gap_row;

typedef struct {
  char name[32]; /* "steel_cable", ... (the names of paper_reference.csv) */
  int cable;
  double ei;          /* N m^2 */
  double measured[2]; /* Sect. 6, Hz (NAN: not measured) */
  double t0_crit;     /* critical pre-tension of the paper's link, N (NAN: no cables) */
  int nrows;
  fm_gap_row rows[FM_GAP_MAX_ROWS];
  fm_fit_result fit; /* the fit behind the last row */
} fm_gap_case;

typedef struct {
  fm_gap_case c[FM_GAP_CASES]; /* steel_nocable, steel_cable, copper_nocable, copper_cable */
  int nflag;                   /* rows whose FE and exact disagree beyond FM_GAP_TOL */
} fm_gap_result;

/* The cases' names, in the order of fm_gap_result.c. */
extern const char *const FM_GAP_CASE[FM_GAP_CASES];

/* Run the study on the paper's four links base[c] (the decks of meshes/,
 * in the order of FM_GAP_CASE; their meshes are replaced by FM_GAP_ELEMENTS
 * elements) with the measured values measured[c][mode - 1] in Hz (NAN:
 * none).  *out is the caller's (fm_gap_result_free).  FM_EINPUT for a link
 * that does not match its case (cables), FM_ENUM when a solve fails. */
fm_status fm_gap_study(const fm_link base[FM_GAP_CASES], const double measured[FM_GAP_CASES][2],
                       fm_gap_result **out, fm_error *err);
void fm_gap_result_free(fm_gap_result *r);

#endif

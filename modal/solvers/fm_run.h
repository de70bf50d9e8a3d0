/*
 * fm_run.h -- one modal analysis end to end, the library's main entry point:
 * model -> FE system -> modes -> analytic roots -> comparison and checks.
 * The command line is a thin client of fm_run_modal; a user's own C program
 * (a controller, an optimizer) can call it directly.
 */
#ifndef FM_RUN_H
#define FM_RUN_H

#include "fm_analytic.h"
#include "fm_base.h"
#include "fm_fem.h"
#include "fm_modal.h"
#include "fm_model.h"

#define FM_MAX_WARN 16

typedef struct {
  fm_model model;      /* as analysed (after command-line overrides) */
  double kc;           /* cable tip stiffness, N/m */
  double mp_nd, gamma_p, k_nd; /* Eq. 39 */
  int nmodes;
  double *fe_hz;       /* FE natural frequencies, Hz [nmodes] */
  double *an_hz;       /* analytic (determinant) frequencies, Hz [nmodes] */
  double *an_bl;       /* analytic roots bL [nmodes] */
  double *rel_diff;    /* (fe - analytic) / analytic [nmodes] */
  double *fe_hz_half;  /* FE frequencies on the mesh of ceil(N/2) elements (NAN: none) */
  double *err_disc;    /* Richardson estimate of |fe - exact| / exact from the N/2 mesh,
                          O(h^4), with Roache's factor 1.25:
                          1.25 |f_N - f_N/2| / ((N/N_c)^4 - 1) / f_N (NAN: none) */
  double *err_solver;  /* the solver's bound on |fe - FE model's exact| / fe (round-off,
                          iteration) */
  double *err_total;   /* err_disc + err_solver: the estimate of |fe - exact| / exact
                          (NAN where err_disc is) */
  fm_system *sys;      /* the FE system (owned) */
  fm_modes *modes;     /* the FE modes (owned) */
  double t_assemble, t_solve, t_analytic; /* wall time, s */
  double peak_rss_mb;  /* the process's peak resident memory when the analysis ended, MB */
  double max_rel_diff; /* max |rel_diff| */
  int tol_ok;          /* max_rel_diff <= model.tol */
  int checks_ok;       /* solver converged, residual/orthogonality and Sturm checks hold */
  int refine_useless;  /* discretization below round-off for every mode */
  int nwarn;
  char warn[FM_MAX_WARN][256]; /* problems the numbers carry, for stderr and JSON */
} fm_modal_result;

/* Run the analysis of a checked model.  FM_OK when the numbers were computed
 * (even if a check failed: see tol_ok, checks_ok and warn); otherwise a
 * status with err filled and *out NULL. */
fm_status fm_run_modal(const fm_model *m, const fm_solve_opts *opts, fm_modal_result **out,
                       fm_error *err);
void fm_modal_result_free(fm_modal_result *r);

/* Scaled residual above which a mode is reported as not trustworthy. */
#define FM_RESID_MAX 100.0
/* A mode fails when its scaled residual exceeds FM_RESID_MAX (LAPACK's
 * test-suite convention), or its M-orthonormality error exceeds
 * max(FM_RESID_MAX n eps, FM_ORTH_MAX): modes from different slicing windows
 * or high in a block are orthogonal only to their vectors' accuracy. */
#define FM_ORTH_MAX 1e-9

#endif

/*
 * fm_linkmodes.h -- modes of the extended link's FE model (fm_linkfe.h),
 * checked against the exact dynamic-stiffness solution (fm_exact.h).
 *
 * Solver (modal/solvers/link_modes.c): a cascade of meshes (N/2 down to <= 600
 * elements); the coarsest starts from LAPACK's dsygvx (up to
 * FM_LINK_DENSE_MAX DOFs) or ARPACK on a CHOLMOD factorization, each level's
 * modes are interpolated onto the next and refined by subspace iteration on
 * the statics operator (fem/fm_linkflex.h), so no step carries K's
 * conditioning and the only mesh limit is memory.  The Sturm count is the
 * inertia of K - s M by a frontal LDL^T in double-double (modal/
 * link_sturm.c) at a shift s between the last mode returned and the next;
 * it is compared with nmodes and with the Wittrick-Williams count of the
 * exact model at sqrt(s).
 *
 * Pre-tension: the cables' compression can buckle the link.  The critical
 * pre-tension is the smallest T0 at which the static stiffness K(T0) stops
 * being positive definite (bisection on the inertia of K - s M at a tiny
 * negative s, so a free hub's rigid rotation counts as stable), on a mesh of
 * at most 200 elements per segment, where the critical load has converged.
 */
#ifndef FM_LINKMODES_H
#define FM_LINKMODES_H

#include "fm_base.h"
#include "fm_link.h"
#include "fm_linkfe.h"

#define FM_LINK_DENSE_MAX 1200
#define FM_LINK_MAX_WARN 8

typedef struct {
  int nmodes;
  int n;               /* FE DOFs */
  int nel;             /* FE elements */
  const char *method;  /* "dense-dsygvx" or "sparse-arpack-cholmod" */
  double *fe_hz;       /* FE natural frequencies, Hz [nmodes] (rigid modes: 0) */
  double *ex_hz;       /* exact (dynamic stiffness) frequencies, Hz [nmodes] */
  double *rel_diff;    /* (fe - exact)/exact (NAN for rigid modes) [nmodes] */
  double *resid;       /* scaled residual of the statics operator, as the paper model's
                          (modal/solvers/checks.c, fm_linkfe_info.resid) */
  int nrigid_fe;       /* FE modes with |lambda| below the rigid threshold */
  int nrigid_ex;       /* rigid modes of the exact model */
  double sturm_shift;  /* rad^2/s^2 */
  long sturm_fe;       /* FE eigenvalues below the shift (-1: not computed) */
  long ww_count;       /* exact natural frequencies below sqrt(shift) (-1: not computed) */
  double compression;  /* N in the link from the pre-tension */
  double t0_crit;      /* critical pre-tension, N (INFINITY: none below k l0; NAN: no cables) */
  double max_rel_diff; /* over the elastic modes */
  int checks_ok;       /* residuals, Sturm == W-W == nmodes, rigid counts agree */
  int nwarn;
  char warn[FM_LINK_MAX_WARN][256];
  /* fm_run_link_keep with vectors only (NULL otherwise): */
  fm_linkfe *fe;       /* the mesh solved, with its coordinate lists */
  double *lambda;      /* eigenvalues, rad^2/s^2 [nmodes] (as solved: a rigid mode's ~0) */
  double *x;           /* M-orthonormal mode shapes, column j at x + j fe->n [fe->n x nmodes]
                          (the buffer holds one more column, the Sturm guard's) */
} fm_link_result;

/* FE modes of the link, the exact frequencies beside them, and the checks.
 * FM_EINPUT when the pre-tension buckles the link (the message gives the
 * critical value); FM_ENUM when a solver fails. */
fm_status fm_run_link(const fm_link *l, int nmodes, fm_link_result **out, fm_error *err);
/* The same; vectors = 1 also keeps the mesh (fe, with its coordinate lists,
 * so M can be applied from them), the eigenvalues and the mode shapes in
 * the result, for the callers that use the modes themselves (shapes). */
fm_status fm_run_link_keep(const fm_link *l, int nmodes, int vectors, fm_link_result **out,
                           fm_error *err);
void fm_link_result_free(fm_link_result *r);

/* What a solve did.  est and resid are the caller's: arrays of p, or NULL. */
typedef struct {
  double *est;        /* relative eigenvalue error bound per mode (solve and round-off) */
  double *resid;      /* scaled residual of the statics operator per mode, as fm_modes's
                         (modal/solvers/checks.c): ||A M x - x/l||_M / (||x||_M/l max(n eps, vtol));
                         a rigid mode: x^T K x / (l_top x^T M x n eps) */
  const char *start;  /* the start's solver: "dense-dsygvx" or "sparse-arpack-cholmod" */
  int start_elements; /* elements of the mesh it ran on */
  int iterations;     /* refinement sweeps */
  int converged;      /* every mode met the tolerance (or its round-off floor) */
  double next;        /* an upper bound of the next eigenvalue (INFINITY: unknown) */
  int windows;        /* spectrum-slicing windows above the lowest FM_SLICE modes (0: none;
                         more than FM_SLICE_MIN modes are sliced) */
  double pdelta;      /* the compression's P-delta amplification of the statics
                         solve, 1 / (1 - w_b(L)) (fm_linkflex_pdelta; 1: none) */
} fm_linkfe_info;

/* The lowest p eigenpairs of (K, M) of an assembled link: lambda [p]
 * (rad^2/s^2, ascending) and, if x is not NULL, the M-orthonormal vectors
 * (n x p).  The start (dsygvx, or ARPACK on CHOLMOD, on this mesh or a
 * coarse one interpolated onto it) is refined by subspace iteration on the
 * statics operator (fm_linkflex.h, fm_refine), so the eigenvalues do not
 * carry K's conditioning.  A free hub's rigid rotation is mode 1 (lambda 0).
 * info (may be NULL) receives what the solve did. */
fm_status fm_linkfe_modes(const fm_linkfe *fe, int p, double *lambda, double *x,
                          fm_linkfe_info *info, fm_error *err);

/* Eigenvalues of (K, M) below s: the inertia of K - s M by a frontal LDL^T
 * in double-double (modal/solvers/link_sturm.c).  FM_ENUM when s is an eigenvalue
 * of a leading block (move it). */
fm_status fm_linkfe_count(const fm_linkfe *fe, double s, long *count, fm_error *err);

/* Critical pre-tension of the link (N): INFINITY if K(T0) stays positive
 * definite up to the cables' limit k l0.  Requires cables. */
fm_status fm_link_t0_critical(const fm_link *l, double *t0, fm_error *err);

/* Only the FE frequencies (Hz) of the lowest p modes, for studies and fits. */
fm_status fm_link_frequencies(const fm_link *l, int p, double *hz, fm_error *err);

#endif

/*
 * fm_modal.h -- natural modes of an fm_system: K x = lambda M x,
 * lambda = omega^2 (rad^2/s^2), the lowest nmodes pairs.
 *
 * Every solve ends in the same refinement: subspace iteration on
 * A = K^{-1} M with the statics solve fm_flex_solve (no factorization of K)
 * and Rayleigh-Ritz, until the M-norm residual of A x - x/lambda is at
 * round-off.  The starting subspace comes from
 *   dense  -- LAPACK's banded generalized driver dsbgvx, modes 1..p only;
 *   sparse -- ARPACK shift-invert Lanczos on A (fm_modal_sparse.h).
 * Both paths therefore return the same modes to round-off.  Each mode carries
 * the checks a user needs to trust it (see fm_modes).
 */
#ifndef FM_MODAL_H
#define FM_MODAL_H

#include "fm_base.h"
#include "fm_fem.h"

typedef enum { FM_SOLVER_AUTO = 0, FM_SOLVER_DENSE, FM_SOLVER_SPARSE } fm_solver_kind;

typedef struct {
  int nmodes;            /* modes wanted, 1 <= nmodes <= n */
  fm_solver_kind solver; /* starting-subspace method */
  int maxit;             /* cap on refinement iterations (default 50) */
  double tol;            /* target relative eigenvalue error of the solve (default 1e-14) */
  int lanczos_maxit;     /* cap on ARPACK restarts, sparse path (default 300) */
  double resid_max;      /* largest accepted scaled residual (default FM_RESID_MAX, 100) */
} fm_solve_opts;

fm_solve_opts fm_solve_opts_default(int nmodes);

/* Largest n the dense path accepts (dsbgvx needs an n x n work matrix). */
#define FM_DENSE_MAX_N 4000
/* Largest n for which `auto` picks the dense path.  The sparse path is
 * faster from very small models up (2 ms against 5-25 ms for dsbgvx at
 * n = 200, measured); dense also serves where Lanczos has too few DOFs. */
#define FM_AUTO_DENSE_MAX_N 64

typedef struct {
  int n;            /* DOFs */
  int nmodes;       /* modes returned */
  double *lambda;   /* eigenvalues omega^2, ascending, rad^2/s^2 [nmodes] */
  double *x;        /* eigenvectors, n x nmodes column-major, X^T M X = I */
  double *err_est;  /* estimated |lambda - lambda_exact(FE)| / lambda from the
                       solve (iteration and round-off, not discretization) */
  double *vec_est;  /* bound on sin(angle to the exact FE eigenvector), M-norm */
  double *resid;    /* scaled residual of the statics operator A = K^{-1} M:
                       ||A x - x/l||_M l / (||x||_M max(n eps, fm_vector_tol))
                       (modal/solvers/checks.c says why) */
  double *orth;     /* max_j |(X^T M X - I)_ij| per mode i */
  int iterations;   /* refinement sweeps on the finest mesh */
  int converged;    /* 1 if every mode met opts.tol (or its round-off floor) */
  int levels;       /* meshes in the cascade (1: started on this mesh) */
  const char *method; /* "dense-dsbgvx+subspace" or "sparse-arpack+subspace" */
  double *lambda_coarse; /* eigenvalues on the mesh of ceil(N/2) elements (NAN where
                            not computed), for Richardson's estimate [nmodes] */
  int nel_coarse;   /* elements of that mesh */
  double sturm_shift; /* shift of the Sturm check, just above lambda[nmodes-1] */
  long sturm_count; /* eigenvalues of (K, M) below sturm_shift (-1: undetermined) */
  int sturm_ok;     /* 1: count == nmodes; 0: a mode was missed; -1: inconclusive */
  double sturm_next; /* an upper bound of lambda[nmodes] when known, else INFINITY */
  int windows;      /* spectrum-slicing windows above the cascade's modes (0: none) */
  int sliced_from;  /* first mode (0-based) from a slicing window (windows > 0 only) */
} fm_modes;

/* Modes per spectrum-slicing window; more modes than FM_SLICE_MIN are
 * computed by slicing (modal/solvers/slice.c). */
#define FM_SLICE 100
#define FM_SLICE_MIN 150

/* Solve for the lowest opts->nmodes modes.  On success *out owns the modes
 * (fm_modes_free).  FM_ESYS out of memory, FM_ENUM a solver failure (err says
 * which), FM_EINPUT bad options.  A solve that stops short of opts->tol still
 * returns FM_OK with converged = 0: the caller decides. */
fm_status fm_modes_solve(const fm_system *s, const fm_solve_opts *opts, fm_modes **out,
                         fm_error *err);
void fm_modes_free(fm_modes *md);

/* Internal steps, exposed for tests and for the sparse module. */
fm_modes *fm_modes_new(int n, int nmodes);
/* p lowest modes by dsbgvx into x (n x p) and lambda. */
fm_status fm_dense_start(const fm_system *s, int p, double *x, double *lambda, fm_error *err);
struct fm_shift;
/* The p eigenpairs nearest sigma (ascending) by ARPACK shift-invert Lanczos on
 * (K - sigma M)^{-1} M: shift NULL means sigma = 0 with fm_flex_solve, else
 * the factored shift of fm_shift.h.  maxiter caps the restarts. */
fm_status fm_lanczos(const fm_system *s, struct fm_shift *shift, int p, int maxiter, double *x,
                     double *lambda, fm_error *err);
struct fm_op;
/* The same on any model: M by op's rows, (K - sigma M)^{-1} by shift, or
 * (shift NULL) K^{-1} by op->solve; tol is ARPACK's relative accuracy of
 * the Ritz values (fm_lanczos: 1e-12). */
fm_status fm_lanczos_op(const struct fm_op *op, struct fm_shift *shift, int p, int maxiter,
                        double tol, double *x, double *lambda, fm_error *err);
/* p lowest modes by ARPACK shift-invert Lanczos on K^{-1} M (fm_flex_solve). */
fm_status fm_sparse_start(const fm_system *s, int p, int maxiter, double *x, double *lambda,
                          fm_error *err);
/* The operator the refinement works with: M by rows and A = K^{-1} applied
 * without factoring K (fm_flex_solve for an fm_system, fm_linkflex_solve for
 * the extended link).  ctx is the model the two functions read. */
typedef struct fm_op {
  int n;            /* DOFs */
  const void *ctx;
  /* rows [r0, r1) of M X for the p columns of X (ldx) into Y (ldy) */
  void (*mass_rows)(const void *ctx, const double *x, int ldx, int p, int r0, int r1, double *y,
                    int ldy);
  /* in place: loads in, displacements u = K^{-1} f out; work: work_n doubles */
  void (*solve)(const void *ctx, double *x, double *work);
  size_t work_n;
} fm_op;
/* The operator of an fm_system (its M products and fm_flex_solve). */
fm_op fm_system_op(const fm_system *s);
/* y = M x over all op->n rows. */
void fm_op_mass(const fm_op *op, const double *x, double *y);

/* Refine the p columns of x (a basis near the lowest modes; lam: their
 * eigenvalue estimates, ascending) until the first k meet opts->tol.  On
 * return x holds the Ritz vectors, lam[0..k) = 1/rho (the flexibility
 * quotients), est[0..k) their relative error bounds and vec_est[0..k) (may be
 * NULL) the bounds on the vectors' angles.  zwork: n x p doubles of workspace,
 * or NULL to allocate it. */
fm_status fm_refine(const fm_op *op, double *x, double *lam, int p, int k,
                    const fm_solve_opts *opts, double *est, double *vec_est, double *zwork,
                    int *iters, int *converged, fm_error *err);
/* fm_refine with res[0..k) (may be NULL): the last test's residual
 * ||A x_j - rho_j x_j||_M / ||x_j||_M (A = K^{-1} M, rho_j = 1/lam[j]), the
 * one the bounds came from, so that a caller's residual check needs no more
 * solves; and twork (may be NULL: allocated): fm_refine_twork(op) doubles of
 * scratch, so that a cascade can keep its buffers from level to level. */
fm_status fm_refine_res(const fm_op *op, double *x, double *lam, int p, int k,
                        const fm_solve_opts *opts, double *est, double *vec_est, double *res,
                        double *zwork, double *twork, int *iters, int *converged, fm_error *err);
size_t fm_refine_twork(const fm_op *op);
/* Largest accepted bound on sin(angle) between a returned vector and its
 * eigenvector (||r||_M / gap), for mode 1; mode j is allowed
 * min(1e-8, max(FM_VECTOR_TOL, 64 eps lambda_j / lambda_1)), the statics
 * solve's floor. */
#define FM_VECTOR_TOL 1e-11
/* That accepted bound for the mode of eigenvalue lambdaj (rad^2/s^2), lambda1
 * the lowest. */
double fm_vector_tol(double lambda1, double lambdaj);
/* What spectrum slicing needs of a model beside its M (op->mass_rows):
 * x^T K x from sums that do not carry K's conditioning, the exact count of
 * eigenvalues below a shift (-1: undetermined) and K - sigma M factored
 * (fm_shift.h).  ctx is the model the three read. */
typedef struct {
  const fm_op *op;
  const void *ctx;
  double (*energy)(const void *ctx, const double *x);
  long (*count)(const void *ctx, double sigma);
  struct fm_shift *(*shift)(const void *ctx, double sigma, fm_error *err);
} fm_slicer;
/* Modes b..k-1 by spectrum slicing above lo, given modes 0..b-1 (in lambda
 * and, if x is not NULL, x: n x k) are those below lo (verified by a count):
 * their eigenvalues, bounds err_est and vec_est (may be NULL); *next (may be
 * NULL) an eigenvalue above the last wanted when a window found one (else
 * untouched), *windows (may be NULL) counts the windows. */
fm_status fm_slice_run(const fm_slicer *sl, const fm_solve_opts *opts, int k, int b, double lo,
                       double *x, double *lambda, double *err_est, double *vec_est, double *next,
                       int *windows, fm_error *err);
/* Fill modes b..nmodes-1 of md (md->x holds n x nmodes) by spectrum slicing
 * above lo, given modes 0..b-1 are those below lo (verified by a count). */
fm_status fm_slice_extend(const fm_system *s, const fm_solve_opts *opts, fm_modes *md, int b,
                          double lo, fm_error *err);
/* With y = M x and z = A y for an M-symmetric operator A (K^{-1} or
 * (K - sigma M)^{-1}): the quotient rho = y.z / y.x into *rho, x^T M x into
 * *xmx, and the return value ||z - rho x||_M / ||x||_M.  r, mr: n doubles of
 * scratch each. */
double fm_op_residual(const fm_op *op, const double *x, const double *y, const double *z,
                      double *r, double *mr, double *rho, double *xmx);
/* Kato-Temple / Krylov-Weinstein bound on |nu_exact - rho| from the residual
 * norm rn and the gap to the nearest other Ritz value. */
static inline double fm_kato_temple(double rn, double gap) {
  return gap > rn ? (rn < rn * rn / gap ? rn : rn * rn / gap) : rn;
}
/* Relative round-off floor of a refined eigenvalue on n DOFs. */
double fm_roundoff_floor(int n);
/* Run the Sturm check on md (next_ritz: an upper bound of the next eigenvalue,
 * INFINITY if unknown); fills sturm_shift, sturm_count, sturm_ok. */
fm_status fm_modes_sturm(const fm_system *s, fm_modes *md, double next_ritz);
/* Number of eigenvalues of (K, M) below shift (rad^2/s^2), by the inertia of
 * K - shift M in double-double arithmetic (modal/solvers/sturm.c); -1 if shift is
 * exactly an eigenvalue of a leading block (move it and ask again). */
long fm_sturm_count(const fm_system *s, double shift);
/* Fill md->resid and md->orth from the assembled K and M. */
fm_status fm_modes_check(const fm_system *s, fm_modes *md, fm_error *err);

#endif

/* modes.c -- fm_modes lifetime, options and the solve dispatcher. */
#include "fm_modal.h"

#include <stdlib.h>

fm_solve_opts fm_solve_opts_default(int nmodes) {
  fm_solve_opts o = {nmodes, FM_SOLVER_AUTO, 50, 1e-14, 300};
  return o;
}

fm_modes *fm_modes_new(int n, int nmodes) {
  fm_modes *md = calloc(1, sizeof *md);
  if (!md)
    return NULL;
  md->n = n;
  md->nmodes = nmodes;
  md->lambda = calloc((size_t)nmodes, sizeof(double));
  md->x = calloc((size_t)n * (size_t)nmodes, sizeof(double));
  md->err_est = calloc((size_t)nmodes, sizeof(double));
  md->resid = calloc((size_t)nmodes, sizeof(double));
  md->orth = calloc((size_t)nmodes, sizeof(double));
  if (!md->lambda || !md->x || !md->err_est || !md->resid || !md->orth) {
    fm_modes_free(md);
    return NULL;
  }
  return md;
}

void fm_modes_free(fm_modes *md) {
  if (!md)
    return;
  free(md->lambda);
  free(md->x);
  free(md->err_est);
  free(md->resid);
  free(md->orth);
  free(md);
}

/* Guard vectors beyond the wanted modes speed subspace iteration up: mode k
 * converges like (lambda_k / lambda_{p+1}) per step. */
static int subspace_size(int nmodes, int n) {
  int p = nmodes + (nmodes / 2 > 4 ? nmodes / 2 : 4);
  return p < n ? p : n;
}

fm_status fm_modes_solve(const fm_system *s, const fm_solve_opts *opts, fm_modes **out,
                         fm_error *err) {
  *out = NULL;
  if (opts->nmodes < 1 || opts->nmodes > s->n)
    return fm_fail(err, FM_EINPUT, "modes must be in 1..%d for %d elements (got %d)", s->n,
                   s->nel, opts->nmodes);
  fm_solver_kind kind = opts->solver;
  if (kind == FM_SOLVER_AUTO)
    kind = s->n <= FM_AUTO_DENSE_MAX_N ? FM_SOLVER_DENSE : FM_SOLVER_SPARSE;
  int p = subspace_size(opts->nmodes, s->n);
  if (kind == FM_SOLVER_SPARSE && 2 * p + 16 > s->n) /* too few DOFs for Lanczos */
    kind = FM_SOLVER_DENSE;
  if (kind == FM_SOLVER_DENSE && s->n > FM_DENSE_MAX_N)
    return fm_fail(err, FM_EINPUT,
                   "the dense solver is limited to %d DOFs (%d elements); use --solver sparse",
                   FM_DENSE_MAX_N, FM_DENSE_MAX_N / 2);

  fm_status st = FM_OK;
  double *x = malloc((size_t)s->n * (size_t)p * sizeof *x);
  double *lam = malloc((size_t)p * sizeof *lam);
  fm_modes *md = fm_modes_new(s->n, opts->nmodes);
  if (!x || !lam || !md) {
    st = fm_fail(err, FM_ESYS, "out of memory for %d modes of %d DOFs", p, s->n);
    goto done;
  }
  st = kind == FM_SOLVER_DENSE ? fm_dense_start(s, p, x, lam, err)
                               : fm_sparse_start(s, p, opts->lanczos_maxit, x, lam, err);
  if (!st)
    st = fm_refine(s, x, p, opts, md, err);
  if (!st)
    st = fm_modes_check(s, md, err);
  if (!st) {
    md->method = kind == FM_SOLVER_DENSE ? "dense-dsbgvx+subspace" : "sparse-arpack+subspace";
    *out = md;
    md = NULL;
  }
done:
  free(x);
  free(lam);
  fm_modes_free(md);
  return st;
}

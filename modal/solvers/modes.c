/*
 * modes.c -- fm_modes lifetime and the solve dispatcher: the cascade of
 * meshes, the start on the coarsest one, refinement, Richardson's
 * discretization estimate and the Sturm check.
 *
 * A mesh of N elements is solved by first solving its coarsening (N/2,
 * fm_system_coarsen) and Hermite-interpolating those modes as the start of
 * the subspace refinement on N; the recursion ends on a mesh small enough for
 * ARPACK or dsbgvx.  Interpolated coarse modes are already within O(h^2) in
 * energy of the fine ones, so each level needs one or two sweeps and the whole
 * cascade costs about twice the finest level.  The N/2 eigenvalues, kept,
 * give Richardson's estimate of the discretization error for free.
 */
#include "fm_modal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

fm_solve_opts fm_solve_opts_default(int nmodes) {
  fm_solve_opts o = {nmodes, FM_SOLVER_AUTO, 50, 1e-14, 300, 100.0};
  return o;
}

fm_modes *fm_modes_new(int n, int nmodes) {
  fm_modes *md = calloc(1, sizeof *md);
  if (!md)
    return NULL;
  md->n = n;
  md->nmodes = nmodes;
  size_t k = (size_t)nmodes;
  md->lambda = calloc(k, sizeof(double));
  md->err_est = calloc(k, sizeof(double));
  md->resid = calloc(k, sizeof(double));
  md->orth = calloc(k, sizeof(double));
  md->vec_est = calloc(k, sizeof(double));
  md->lambda_coarse = calloc(k, sizeof(double));
  if (!md->lambda || !md->err_est || !md->resid || !md->orth || !md->vec_est ||
      !md->lambda_coarse) {
    fm_modes_free(md);
    return NULL;
  }
  for (size_t j = 0; j < k; j++)
    md->lambda_coarse[j] = NAN;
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
  free(md->vec_est);
  free(md->lambda_coarse);
  free(md);
}

/* Guard vectors beyond the wanted modes speed subspace iteration up: mode k
 * converges like (lambda_k / lambda_{p+1}) per step. */
static int subspace_size(int nmodes, int n) {
  int p = nmodes + (nmodes / 2 > 4 ? nmodes / 2 : 4);
  return p < n ? p : n;
}

/* Smallest mesh worth a cascade level for p vectors. */
static int cascade_min(int p) { return 4 * p > 64 ? 4 * p : 64; }

typedef struct {
  fm_solver_kind kind; /* kind used on the coarsest level */
  int levels;          /* meshes solved, this one included */
  int iters;           /* refinement sweeps on the finest level */
  int converged;
  int p;               /* vectors refined on the finest level */
} solve_info;

/* Vectors refined on a mesh that starts from interpolated coarse modes: on
 * large meshes only two guards beyond the k wanted (the interpolated modes
 * are already converged to O(h^2) in energy, so the guards' only job left
 * is the gap in the error bound), which saves memory where it counts. */
#define FM_LEAN_N 200000
static int level_p(int n, int k, int p, int from_coarse) {
  return from_coarse && n >= FM_LEAN_N && k + 2 < p ? k + 2 : p;
}

/* Workspace (in doubles) that solve_p needs beyond x for a mesh of nel
 * elements, k wanted modes and p vectors: the refinement's Z on this mesh,
 * or the coarse mesh's x and its own workspace, whichever is larger (they
 * are used one after the other).  One allocation serves the whole cascade. */
/* Whether a mesh starts from its coarsening's modes: when the coarse mesh is
 * big enough to be worth a level, or, on the top mesh, where it is solved
 * anyway for Richardson, when it holds the p vectors comfortably. */
static int uses_coarse(int nel, int p, int cascade, int top) {
  int nc = (nel + 1) / 2;
  return cascade && p <= 2 * nc && (nc >= cascade_min(p) || (top && nc >= 2 * p));
}

static size_t work_size(int nel, int k, int p, int cascade, int top) {
  int nc = (nel + 1) / 2, pc = p < 2 * nc ? p : 2 * nc;
  int use_coarse = uses_coarse(nel, p, cascade, top);
  size_t here = 2 * (size_t)nel * (size_t)level_p(2 * nel, k, p, use_coarse);
  if (use_coarse || (top && nel >= 2)) {
    int kc = k < pc ? k : pc;
    size_t below = 2 * (size_t)nc * (size_t)pc + work_size(nc, kc, pc, cascade, 0);
    here = here > below ? here : below;
  }
  return here;
}

/* The p lowest pairs of s into x (n x p) and lam, the first k refined to
 * opts->tol (est: their bounds).  lam_half (may be NULL): the first k
 * eigenvalues of the N/2 mesh, NAN where not computed.  work: work_size()
 * doubles. */
static fm_status solve_p(const fm_system *s, int k, int p, const fm_solve_opts *opts,
                         fm_solver_kind kind, int cascade, double *x, double *lam, double *est,
                         double *vec_est, double *lam_half, double *work, solve_info *info,
                         fm_error *err) {
  fm_status st = FM_OK;
  fm_system *c = NULL;
  double *lc = NULL, *ec = NULL;
  int nc = (s->nel + 1) / 2, pc = p < 2 * nc ? p : 2 * nc;
  int use_coarse = uses_coarse(s->nel, p, cascade, lam_half != NULL);
  int want_half = lam_half && s->nel >= 2;
  if (use_coarse || want_half) {
    c = fm_system_coarsen(s, err);
    lc = malloc((size_t)pc * sizeof *lc);
    ec = malloc((size_t)pc * sizeof *ec);
    if (!c || !lc || !ec) {
      st = c ? fm_fail(err, FM_ESYS, "out of memory for the coarse mesh") : FM_ESYS;
      goto done;
    }
    double *xc = work; /* the coarse x, then the coarse workspace */
    solve_info ci = {0};
    int kc = k < pc ? k : pc;
    st = solve_p(c, kc, pc, opts, kind, cascade, xc, lc, ec, NULL, NULL,
                 xc + (size_t)c->n * (size_t)pc, &ci, err);
    if (st)
      goto done;
    if (want_half)
      for (int j = 0; j < kc; j++)
        lam_half[j] = lc[j];
    if (use_coarse) {
      p = level_p(s->n, k, p, 1);
      for (int j = 0; j < p; j++)
        fm_interp_coarse(s, c, xc + (size_t)j * (size_t)c->n, x + (size_t)j * (size_t)s->n);
      memcpy(lam, lc, (size_t)p * sizeof *lam);
      info->levels = ci.levels + 1;
      info->kind = ci.kind;
    }
  }
  if (!use_coarse) {
    if (kind == FM_SOLVER_SPARSE && 2 * p + 16 > s->n)
      kind = FM_SOLVER_DENSE; /* too few DOFs for Lanczos */
    if (kind == FM_SOLVER_DENSE && s->n > FM_DENSE_MAX_N) {
      st = fm_fail(err, FM_EINPUT,
                   "the dense solver is limited to %d DOFs (%d elements); use --solver sparse",
                   FM_DENSE_MAX_N, FM_DENSE_MAX_N / 2);
      goto done;
    }
    st = kind == FM_SOLVER_DENSE ? fm_dense_start(s, p, x, lam, err)
                                 : fm_sparse_start(s, p, opts->lanczos_maxit, x, lam, err);
    if (st)
      goto done;
    info->levels = 1;
    info->kind = kind;
  }
  info->p = p;
  fm_op op = fm_system_op(s);
  st = fm_refine(&op, x, lam, p, k, opts, est, vec_est, work, &info->iters, &info->converged,
                 err);
done:
  fm_system_free(c);
  free(lc);
  free(ec);
  return st;
}

/* The Sturm check: the number of eigenvalues below a shift just above the top
 * computed one must equal the number of modes returned. */
static void sturm_check(const fm_system *s, fm_modes *md, double next) {
  const int k = md->nmodes;
  double lk = md->lambda[k - 1];
  /* Just above lambda_k, clear of lambda_{k+1} (the next Ritz value is an
   * upper bound of it): the count's precision is ~1e-8 relative at 10^6
   * elements, the eigenvalues' ~1e-14. */
  double rel = 1e-3;
  if (next > lk)
    rel = fmin(rel, 0.5 * (next - lk) / lk);
  md->sturm_shift = lk * (1.0 + fmax(rel, 1e-7));
  md->sturm_count = fm_sturm_count(s, md->sturm_shift);
  if (md->sturm_count < 0) { /* exactly singular leading block: move the shift */
    md->sturm_shift *= 1.0 + 1e-9;
    md->sturm_count = fm_sturm_count(s, md->sturm_shift);
  }
  md->sturm_ok = md->sturm_count == k ? 1 : 0;
  if (rel < 1e-7 || md->sturm_count < 0)
    md->sturm_ok = -1; /* a cluster tighter than the count can resolve */
}

fm_status fm_modes_sturm(const fm_system *s, fm_modes *md, double next_ritz) {
  sturm_check(s, md, next_ritz);
  return FM_OK;
}

static fm_status modes_solve(const fm_system *s, const fm_solve_opts *opts, int want_half,
                             fm_modes **out, fm_error *err);

fm_status fm_modes_solve(const fm_system *s, const fm_solve_opts *opts, fm_modes **out,
                         fm_error *err) {
  return modes_solve(s, opts, 1, out, err);
}

/* The sliced modes' Richardson data: the same solve on the N/2 mesh. */
static fm_status sliced_half(const fm_system *s, const fm_solve_opts *opts, fm_modes *md,
                             fm_error *err) {
  fm_system *c = fm_system_coarsen(s, err);
  if (!c)
    return err->status;
  fm_solve_opts oc = *opts;
  oc.nmodes = md->nmodes;
  fm_modes *mc = NULL;
  fm_status st = FM_OK;
  if (oc.nmodes < c->n - FM_SLICE) {
    st = modes_solve(c, &oc, 0, &mc, err);
    if (!st)
      for (int j = 0; j < md->nmodes; j++)
        md->lambda_coarse[j] = mc->lambda[j];
  }
  fm_modes_free(mc);
  fm_system_free(c);
  return st;
}

/* Every DOF must carry mass, or M is not positive definite (a massless
 * rotational DOF, say) and no eigensolver applies. */
static fm_status mass_check(const fm_system *s, fm_error *err) {
  for (int node = 1; node <= s->nel; node++) {
    for (int d = 0; d < 2; d++) {
      double diag = 0.0;
      for (int e = node - 1; e <= node && e < s->nel; e++) {
        double h = s->h[e], c = s->rho[e] * h / 420.0;
        diag += d == 0 ? 156.0 * c : 4.0 * h * h * c;
      }
      if (node == s->nel)
        diag += d == 0 ? s->mp : s->jp;
      if (!(diag > 0.0) || !isfinite(diag))
        return fm_fail(err, FM_ENUM,
                       "the mass matrix is not positive definite: the %s DOF of node %d has mass "
                       "%g (a massless %s DOF)",
                       d ? "rotation" : "deflection", node, diag, d ? "rotational" : "transverse");
    }
  }
  return FM_OK;
}

static fm_status modes_solve(const fm_system *s, const fm_solve_opts *opts, int want_half,
                             fm_modes **out, fm_error *err) {
  *out = NULL;
  fm_status mst = mass_check(s, err);
  if (mst)
    return mst;
  const int k = opts->nmodes;
  if (k < 1 || k > s->n)
    return fm_fail(err, FM_EINPUT, "modes must be in 1..%d for %d elements (got %d)", s->n,
                   s->nel, k);
  fm_solver_kind kind = opts->solver;
  if (kind == FM_SOLVER_AUTO)
    kind = s->n <= FM_AUTO_DENSE_MAX_N ? FM_SOLVER_DENSE : FM_SOLVER_SPARSE;
  /* Many modes: the cascade gives the lowest FM_SLICE, slicing the rest. */
  const int sliced = kind == FM_SOLVER_SPARSE && k > FM_SLICE_MIN && k < s->n - FM_SLICE;
  const int k0 = sliced ? FM_SLICE : k;
  int p = subspace_size(k0, s->n);
  fm_status st = FM_OK;
  const size_t n = (size_t)s->n;
  const int cascade = kind == FM_SOLVER_SPARSE;
  const int px = uses_coarse(s->nel, p, cascade, want_half) ? level_p(s->n, k0, p, 1) : p;
  double *x = fm_alloc(n * (size_t)px * sizeof *x);
  double *lam = malloc((size_t)p * sizeof *lam), *est = malloc((size_t)p * sizeof *est);
  double *vest = malloc((size_t)p * sizeof *vest);
  double *work =
      fm_alloc(work_size(s->nel, k0, p, kind == FM_SOLVER_SPARSE, 1) * sizeof *work);
  fm_modes *md = fm_modes_new(s->n, k);
  if (!x || !lam || !est || !vest || !work || !md) {
    st = fm_fail(err, FM_ESYS, "out of memory for %d modes of %d DOFs", p, s->n);
    goto done;
  }
  solve_info info = {0};
  st = solve_p(s, k0, p, opts, kind, kind == FM_SOLVER_SPARSE, x, lam, est, vest,
               want_half ? md->lambda_coarse : NULL, work, &info, err);
  free(work);
  work = NULL;
  if (st)
    goto done;
  md->nel_coarse = (s->nel + 1) / 2;
  md->iterations = info.iters;
  md->converged = info.converged;
  md->levels = info.levels;
  md->method = info.kind == FM_SOLVER_DENSE ? "dense-dsbgvx+subspace" : "sparse-arpack+subspace";
  md->sturm_next = info.p > k0 ? lam[k0] : INFINITY;
  for (int j = 0; j < k0; j++) {
    md->lambda[j] = lam[j];
    md->err_est[j] = est[j];
    md->vec_est[j] = vest[j];
  }
  if (!sliced) {
    double *keep = realloc(x, n * (size_t)k * sizeof *x); /* the first k columns */
    md->x = keep ? keep : x;
    x = NULL;
  } else {
    md->x = fm_alloc(n * (size_t)k * sizeof *md->x);
    if (!md->x) {
      st = fm_fail(err, FM_ESYS, "out of memory for %d modes of %d DOFs", k, s->n);
      goto done;
    }
    memcpy(md->x, x, n * (size_t)k0 * sizeof *x);
    free(x);
    x = NULL;
    /* The windows start between mode k0 and the next Ritz value, which the
     * count must confirm. */
    double lo = 0.5 * (lam[k0 - 1] + (info.p > k0 ? lam[k0] : 1.01 * lam[k0 - 1]));
    long below = fm_sturm_count(s, lo);
    if (below != k0) {
      st = fm_fail(err, FM_ENUM,
                   "Sturm check: %ld eigenvalues below %.6g, %d computed: a mode was missed", below,
                   lo, k0);
      goto done;
    }
    md->sturm_next = INFINITY;
    md->sliced_from = k0;
    st = fm_slice_extend(s, opts, md, k0, lo, err);
    if (st)
      goto done;
    md->method = "sparse-arpack+subspace+slicing";
    if (want_half) {
      st = sliced_half(s, opts, md, err);
      if (st)
        goto done;
    }
  }
  st = fm_modes_check(s, md, err);
  if (st)
    goto done;
  sturm_check(s, md, md->sturm_next);
  *out = md;
  md = NULL;
done:
  free(x);
  free(work);
  free(lam);
  free(est);
  free(vest);
  fm_modes_free(md);
  return st;
}

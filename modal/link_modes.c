/*
 * link_modes.c -- eigen solution, inertia counts and the buckling check of
 * the extended link's FE model (fm_linkmodes.h).
 */
#include "fm_linkmodes.h"

#include <arpack/arpack.h>
#include <cholmod.h>
#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- CHOLMOD helpers -------------------------------------------------- */

/* a K + b M as a CHOLMOD symmetric (upper) matrix; NULL when out of memory. */
static cholmod_sparse *pencil(const fm_linkfe *fe, double a, double b, cholmod_common *c) {
  cholmod_triplet *t = cholmod_allocate_triplet((size_t)fe->n, (size_t)fe->n, (size_t)fe->nz, 1,
                                                CHOLMOD_REAL, c);
  if (!t)
    return NULL;
  int *ti = t->i, *tj = t->j;
  double *tx = t->x;
  for (long k = 0; k < fe->nz; k++) {
    ti[k] = fe->ri[k];
    tj[k] = fe->ci[k];
    tx[k] = a * fe->kv[k] + b * fe->mv[k];
  }
  t->nnz = (size_t)fe->nz;
  cholmod_sparse *m = cholmod_triplet_to_sparse(t, (size_t)fe->nz, c);
  cholmod_free_triplet(&t, c);
  return m;
}

static void start(cholmod_common *c, int ldl) {
  cholmod_start(c);
  c->print = 0;
  if (ldl) {
    c->supernodal = CHOLMOD_SIMPLICIAL;
    c->final_ll = 0;
  }
}

/* Negative pivots of the LDL^T of K - s M: eigenvalues below s. */
fm_status fm_linkfe_count(const fm_linkfe *fe, double s, long *count, fm_error *err) {
  cholmod_common c;
  start(&c, 1);
  fm_status st = FM_OK;
  cholmod_sparse *a = pencil(fe, 1.0, -s, &c);
  cholmod_factor *l = a ? cholmod_analyze(a, &c) : NULL;
  if (!a || !l) {
    st = fm_fail(err, FM_ESYS, "out of memory factoring K - s M (%d DOFs)", fe->n);
    goto done;
  }
  if (!cholmod_factorize(a, l, &c) || c.status < CHOLMOD_OK || l->is_super) {
    st = fm_fail(err, FM_ENUM, "LDL^T of K - s M failed (s = %.6g, CHOLMOD status %d)", s,
                 c.status);
    goto done;
  }
  const int *lp = l->p;
  const double *lx = l->x;
  long neg = 0;
  for (int j = 0; j < fe->n; j++) {
    if (lx[lp[j]] == 0.0 || !isfinite(lx[lp[j]])) {
      st = fm_fail(err, FM_ENUM, "K - s M is singular at s = %.6g (an eigenvalue there)", s);
      goto done;
    }
    neg += lx[lp[j]] < 0.0;
  }
  *count = neg;
done:
  cholmod_free_factor(&l, &c);
  cholmod_free_sparse(&a, &c);
  cholmod_finish(&c);
  return st;
}

/* ---- eigen solvers ---------------------------------------------------- */

/* The lowest p modes as the largest of the inverted pencil
 *   M x = mu (K + sigma M) x,  lambda = 1/mu - sigma,
 * sigma = 1e-3 of the scale (it makes a free hub's K + sigma M definite).
 * Asking dsygvx for the dominant mu rather than the smallest lambda keeps the
 * lowest modes clear of K's conditioning: (K, M) directly gave errors growing
 * like eps ||K|| / lambda_1 (2e-4 on 400 elements), this pencil 2e-9. */
static fm_status dense_modes(const fm_linkfe *fe, int p, double *lambda, double *x,
                             fm_error *err) {
  const int n = fe->n;
  size_t nn = (size_t)n * (size_t)n;
  double sigma = 1e-3 * fm_linkfe_lambda_scale(fe);
  double *a = calloc(nn, sizeof(double)), *b = calloc(nn, sizeof(double));
  double *w = malloc((size_t)n * sizeof(double)), *z = malloc((size_t)n * (size_t)p * sizeof(double));
  lapack_int *ifail = malloc((size_t)n * sizeof(lapack_int)), found = 0;
  fm_status st = FM_OK;
  if (!a || !b || !w || !z || !ifail) {
    st = fm_fail(err, FM_ESYS, "out of memory for the dense solver (%d DOFs)", n);
    goto done;
  }
  for (long q = 0; q < fe->nz; q++) { /* upper triangle, column-major */
    size_t o = (size_t)fe->ri[q] + (size_t)fe->ci[q] * (size_t)n;
    a[o] += fe->mv[q];
    b[o] += fe->kv[q] + sigma * fe->mv[q];
  }
  lapack_int info = LAPACKE_dsygvx(LAPACK_COL_MAJOR, 1, 'V', 'I', 'U', n, a, n, b, n, 0.0, 0.0,
                                   n - p + 1, n, 2.0 * LAPACKE_dlamch('S'), &found, w, z, n, ifail);
  if (info != 0 || found != p) {
    st = fm_fail(err, FM_ENUM, "dense eigensolver dsygvx failed (info %d, %d of %d modes)%s",
                 (int)info, (int)found, p,
                 info > n ? ": K + sigma M is not positive definite (the link is buckled)" : "");
    goto done;
  }
  for (int j = 0; j < p; j++) { /* mu descending = lambda ascending */
    int src = p - 1 - j;
    lambda[j] = 1.0 / w[src] - sigma;
    if (x) {
      const double *zs = z + (size_t)src * (size_t)n;
      double *xj = x + (size_t)j * (size_t)n;
      memcpy(xj, zs, (size_t)n * sizeof(double));
      double m = fm_linkfe_mass_energy(fe, xj);
      for (int i = 0; i < n; i++)
        xj[i] /= sqrt(m);
    }
  }
done:
  free(a);
  free(b);
  free(w);
  free(z);
  free(ifail);
  return st;
}

static fm_status sparse_modes(const fm_linkfe *fe, int p, double *lambda, double *x,
                              fm_error *err) {
  const a_int n = fe->n, nev = p;
  a_int ncv = 2 * nev + 1 > nev + 20 ? 2 * nev + 1 : nev + 20;
  if (ncv > n)
    ncv = n;
  if (nev >= n)
    return fm_fail(err, FM_EINPUT, "%d modes need more than %d DOFs", p, (int)n);
  cholmod_common c;
  start(&c, 0);
  fm_status st = FM_OK;
  /* a shift below the spectrum (all eigenvalues are >= 0), small against the first */
  double sigma = -1e-2 * fm_linkfe_lambda_scale(fe);
  cholmod_sparse *a = pencil(fe, 1.0, -sigma, &c), *mm = pencil(fe, 0.0, 1.0, &c);
  cholmod_factor *l = a ? cholmod_analyze(a, &c) : NULL;
  const size_t un = (size_t)n, uncv = (size_t)ncv;
  a_int lworkl = ncv * (ncv + 8), iparam[11] = {0}, ipntr[14] = {0}, ido = 0, info = 0;
  double *resid = malloc(un * sizeof(double)), *v = malloc(un * uncv * sizeof(double));
  double *workd = malloc(3 * un * sizeof(double)), *workl = malloc((size_t)lworkl * sizeof(double));
  double *d = malloc(uncv * sizeof(double));
  a_int *select = calloc(uncv, sizeof(a_int));
  cholmod_dense *b = cholmod_allocate_dense(un, 1, un, CHOLMOD_REAL, &c), *sol = NULL;
  if (!a || !mm || !l || !resid || !v || !workd || !workl || !d || !select || !b) {
    st = fm_fail(err, FM_ESYS, "out of memory for the sparse solver (%d DOFs)", (int)n);
    goto done;
  }
  if (!cholmod_factorize(a, l, &c) || c.status != CHOLMOD_OK) {
    st = fm_fail(err, FM_ENUM, "factorization of K - sigma M failed (sigma = %.3g, status %d)",
                 sigma, c.status);
    goto done;
  }
  iparam[0] = 1;
  iparam[2] = 500;
  iparam[6] = 3;
  double one[2] = {1, 0}, zero[2] = {0, 0};
  for (;;) {
    dsaupd_c(&ido, "G", n, "LM", nev, 1e-13, resid, ncv, v, n, iparam, ipntr, workd, workl,
             lworkl, &info);
    double *in = workd + ipntr[0] - 1, *outv = workd + ipntr[1] - 1;
    cholmod_dense xin = {un, 1, un, un, in, NULL, CHOLMOD_REAL, CHOLMOD_DOUBLE};
    cholmod_dense xout = {un, 1, un, un, outv, NULL, CHOLMOD_REAL, CHOLMOD_DOUBLE};
    if (ido == -1 || ido == 1) {
      if (ido == -1)
        cholmod_sdmult(mm, 0, one, zero, &xin, b, &c);
      else
        memcpy(b->x, workd + ipntr[2] - 1, un * sizeof(double));
      cholmod_free_dense(&sol, &c);
      sol = cholmod_solve(CHOLMOD_A, l, b, &c);
      if (!sol) {
        st = fm_fail(err, FM_ENUM, "solve with K - sigma M failed");
        goto done;
      }
      memcpy(outv, sol->x, un * sizeof(double));
    } else if (ido == 2) {
      cholmod_sdmult(mm, 0, one, zero, &xin, &xout, &c);
    } else {
      break;
    }
  }
  if (info != 0 || iparam[4] < nev) {
    st = fm_fail(err, FM_ENUM, "Lanczos (ARPACK) did not converge (info %d, %d of %d modes)",
                 (int)info, (int)iparam[4], p);
    goto done;
  }
  dseupd_c(1, "A", select, d, v, n, sigma, "G", n, "LM", nev, 1e-13, resid, ncv, v, n, iparam,
           ipntr, workd, workl, lworkl, &info);
  if (info != 0) {
    st = fm_fail(err, FM_ENUM, "ARPACK dseupd failed with info %d", (int)info);
    goto done;
  }
  for (int j = 0; j < p; j++) { /* ascending */
    int best = j;
    for (int i = j + 1; i < p; i++)
      if (d[i] < d[best])
        best = i;
    double t = d[j];
    d[j] = d[best];
    d[best] = t;
    for (size_t i = 0; best != j && i < un; i++) {
      double s = v[(size_t)j * un + i];
      v[(size_t)j * un + i] = v[(size_t)best * un + i];
      v[(size_t)best * un + i] = s;
    }
  }
  memcpy(lambda, d, (size_t)p * sizeof(double));
  if (x)
    memcpy(x, v, un * (size_t)p * sizeof(double));
done:
  cholmod_free_dense(&b, &c);
  cholmod_free_dense(&sol, &c);
  cholmod_free_factor(&l, &c);
  cholmod_free_sparse(&a, &c);
  cholmod_free_sparse(&mm, &c);
  cholmod_finish(&c);
  free(resid);
  free(v);
  free(workd);
  free(workl);
  free(d);
  free(select);
  return st;
}

fm_status fm_linkfe_modes(const fm_linkfe *fe, int p, double *lambda, double *x,
                          const char **method, fm_error *err) {
  if (p < 1 || p > fe->n)
    return fm_fail(err, FM_EINPUT, "%d modes asked of a model with %d DOFs", p, fe->n);
  int dense = fe->n <= FM_LINK_DENSE_MAX || p >= fe->n - 1;
  if (method)
    *method = dense ? "dense-dsygvx" : "sparse-arpack-cholmod";
  double *v = x ? x : malloc((size_t)fe->n * (size_t)p * sizeof(double));
  if (!v)
    return fm_fail(err, FM_ESYS, "out of memory for %d modes", p);
  fm_status st = dense ? dense_modes(fe, p, lambda, v, err) : sparse_modes(fe, p, lambda, v, err);
  /* Rayleigh quotients in energy form: what is left of the solver's error is
   * the square of its vectors' */
  for (int j = 0; !st && j < p; j++) {
    const double *xj = v + (size_t)j * (size_t)fe->n;
    double xm = fm_linkfe_mass_energy(fe, xj);
    if (xm > 0.0)
      lambda[j] = fm_linkfe_energy(fe, xj) / xm;
  }
  if (!x)
    free(v);
  return st;
}

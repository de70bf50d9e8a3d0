/*
 * sparse.c -- ARPACK-ng: implicitly restarted Lanczos in shift-invert mode
 * (mode 3, B = M) on OP = (K - sigma M)^{-1} M.  At sigma = 0 the inverse is
 * the statics solve fm_flex_solve: O(N) per application and no
 * factorization, so nothing loses the eps * cond(K) that a Cholesky or LU of K
 * would (fm_refine then polishes the subspace).  Away from zero the inverse
 * is a CHOLMOD LDL^T of K - sigma M (fm_shift.h).
 */
#include "fm_modal.h"
#include "fm_shift.h"

#include <arpack/arpack.h>
#include <stdlib.h>
#include <string.h>

fm_status fm_lanczos(const fm_system *s, fm_shift *shift, int p, int maxiter, double *x,
                     double *lambda, fm_error *err) {
  fm_op op = fm_system_op(s);
  return fm_lanczos_op(&op, shift, p, maxiter, 1e-12, x, lambda, err);
}

fm_status fm_lanczos_op(const fm_op *op, fm_shift *shift, int p, int maxiter, double tol,
                        double *x, double *lambda, fm_error *err) {
  const a_int n = op->n, nev = p;
  const double sigma = shift ? fm_shift_sigma(shift) : 0.0;
  a_int ncv = 2 * nev + 1 > nev + 16 ? 2 * nev + 1 : nev + 16;
  if (ncv > n)
    ncv = n;
  if (nev >= n)
    return fm_fail(err, FM_EINPUT, "sparse solver: %d modes need more than %d DOFs", p, (int)n);
  const size_t un = (size_t)n, uncv = (size_t)ncv;
  a_int lworkl = ncv * (ncv + 8), iparam[11] = {0}, ipntr[14] = {0}, ido = 0, info = 0;
  fm_status st = FM_OK;
  double *resid = fm_alloc(un * sizeof(double)), *v = fm_alloc(un * uncv * sizeof(double));
  double *workd = fm_alloc(3 * un * sizeof(double));
  double *workl = malloc((size_t)lworkl * sizeof(double));
  const size_t nw = op->work_n > un ? op->work_n : un;
  double *work = fm_alloc(nw * sizeof(double)), *d = malloc(uncv * sizeof(double));
  a_int *select = calloc(uncv, sizeof(a_int));
  if (!resid || !v || !workd || !workl || !work || !d || !select) {
    st = fm_fail(err, FM_ESYS, "out of memory for Lanczos (%d vectors of %d)", (int)ncv, (int)n);
    goto done;
  }
  iparam[0] = 1;       /* exact shifts */
  iparam[2] = maxiter; /* restarts */
  iparam[6] = 3;       /* shift-invert */
  for (;;) {
    dsaupd_c(&ido, "G", n, "LM", nev, tol, resid, ncv, v, n, iparam, ipntr, workd, workl,
             lworkl, &info);
    double *in = workd + ipntr[0] - 1, *out = workd + ipntr[1] - 1;
    if (ido == -1 || ido == 1) { /* out = (K - sigma M)^{-1} M in */
      if (ido == -1)
        fm_op_mass(op, in, out);
      else /* M in is already at ipntr[2] */
        memcpy(out, workd + ipntr[2] - 1, un * sizeof(double));
      if (!shift)
        op->solve(op->ctx, out, work);
      else if (fm_shift_solve(shift, out) != 0) {
        st = fm_fail(err, FM_ENUM, "solve with K - sigma M failed (sigma = %g)", sigma);
        goto done;
      }
    } else if (ido == 2) {
      fm_op_mass(op, in, out);
    } else {
      break;
    }
  }
  if (info == 1 || (info == 0 && iparam[4] < nev)) {
    st = fm_fail(err, FM_ENUM,
                 "Lanczos (ARPACK dsaupd) did not converge: %d of %d modes after %d restarts",
                 (int)iparam[4], (int)nev, (int)iparam[2]);
    goto done;
  }
  if (info != 0) {
    st = fm_fail(err, FM_ENUM, "Lanczos (ARPACK dsaupd) failed with info %d", (int)info);
    goto done;
  }
  dseupd_c(1, "A", select, d, v, n, sigma, "G", n, "LM", nev, tol, resid, ncv, v, n, iparam,
           ipntr, workd, workl, lworkl, &info);
  if (info != 0) {
    st = fm_fail(err, FM_ENUM, "Lanczos (ARPACK dseupd) failed with info %d", (int)info);
    goto done;
  }
  /* Ascending eigenvalues; ARPACK's order is not promised. */
  for (int j = 0; j < p; j++) {
    int best = j;
    for (int i = j + 1; i < p; i++)
      if (d[i] < d[best])
        best = i;
    double t = d[j];
    d[j] = d[best];
    d[best] = t;
    if (best != j) {
      memcpy(work, v + (size_t)j * un, un * sizeof(double));
      memcpy(v + (size_t)j * un, v + (size_t)best * un, un * sizeof(double));
      memcpy(v + (size_t)best * un, work, un * sizeof(double));
    }
  }
  memcpy(x, v, un * (size_t)p * sizeof(double));
  memcpy(lambda, d, (size_t)p * sizeof(double));
done:
  free(resid);
  free(v);
  free(workd);
  free(workl);
  free(work);
  free(d);
  free(select);
  return st;
}

fm_status fm_sparse_start(const fm_system *s, int p, int maxiter, double *x, double *lambda,
                          fm_error *err) {
  return fm_lanczos(s, NULL, p, maxiter, x, lambda, err);
}

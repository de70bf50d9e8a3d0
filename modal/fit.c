/*
 * fit.c -- Levenberg-Marquardt fit of a sum of damped sinusoids
 * (identify_internal.h), the second stage of fm_identify.
 *
 * The Jacobian J (n x p, p = 4K + 1) of a 10^6-sample record would not fit
 * in memory for many components, so it is never stored: each pass over the
 * samples builds it in blocks of BLOCK rows, [J_block | r_block], and folds
 * them into the triangular factor R of [J | r] with LAPACK's dtpqrt (QR of a
 * triangle stacked on a rectangle).  The factor carries everything the least
 * squares need: R's top-left p x p block is the R of J, its last column holds
 * Q^T r, and min ||[J; sqrt(l) D] d - [r; 0]|| has the same solution as
 * min ||[R; sqrt(l) D] d - [Q^T r; 0]||, a (2p x p) problem solved with
 * dgels.  A pass costs O(n p^2); exp, cos and sin come from a complex
 * rotation re-seeded exactly at each block.
 *
 * Parameters x: per component (a, b, sigma, omega), then c last.
 */
#include "identify_internal.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define BLOCK 512
#define MAXIT 200

typedef struct {
  const double *y;
  long n;
  double dt, ymean;
  int K, p;        /* components, parameters */
  double *blk;     /* BLOCK x (p + 1), column-major, ld BLOCK */
  double *tq, *wq; /* dtpqrt's T (nb x (p + 1)) and work */
  int nb;
} fitter;

/* One pass at x: the sum of squared residuals, and when R is not NULL the
 * triangular factor of [J | r] ((p + 1) x (p + 1), ld p + 1).  Inf or NaN
 * when the model overflows. */
static double sweep(fitter *F, const double *x, double *R) {
  const int p = F->p, K = F->K, q = p + 1;
  double ssr = 0.0;
  if (R)
    memset(R, 0, (size_t)q * (size_t)q * sizeof *R);
  double *r = F->blk + (size_t)p * BLOCK;
  for (long i0 = 0; i0 < F->n; i0 += BLOCK) {
    int m = (int)(F->n - i0 < BLOCK ? F->n - i0 : BLOCK);
    for (int j = 0; j < m; j++)
      r[j] = F->y[i0 + j] - F->ymean - x[4 * K];
    if (R)
      for (int j = 0; j < m; j++)
        F->blk[(size_t)(4 * K) * BLOCK + (size_t)j] = 1.0;
    for (int k = 0; k < K; k++) {
      const double a = x[4 * k], b = x[4 * k + 1], s = x[4 * k + 2], w = x[4 * k + 3];
      double t0 = (double)i0 * F->dt, e0 = exp(-s * t0);
      double zr = e0 * cos(w * t0), zi = e0 * sin(w * t0);
      double ed = exp(-s * F->dt), qr = ed * cos(w * F->dt), qi = ed * sin(w * F->dt);
      double *ca = F->blk + (size_t)(4 * k) * BLOCK, *cb = ca + BLOCK, *cs = cb + BLOCK,
             *cw = cs + BLOCK;
      for (int j = 0; j < m; j++) {
        double t = (double)(i0 + j) * F->dt, u = a * zr + b * zi;
        r[j] -= u;
        if (R) {
          ca[j] = zr;
          cb[j] = zi;
          cs[j] = -t * u;
          cw[j] = t * (b * zr - a * zi);
        }
        double nr = zr * qr - zi * qi;
        zi = zr * qi + zi * qr;
        zr = nr;
      }
    }
    for (int j = 0; j < m; j++)
      ssr += r[j] * r[j];
    if (!isfinite(ssr))
      return ssr;
    if (R && LAPACKE_dtpqrt_work(LAPACK_COL_MAJOR, m, q, 0, F->nb, R, q, F->blk, BLOCK, F->tq,
                                 F->nb, F->wq) != 0)
      return NAN;
  }
  return ssr;
}

/* Least squares min ||A z - rhs|| for the m x nc column-major A (ld m),
 * solution in rhs[0..nc-1]; 0 on success. */
static int lsq(int m, int nc, double *A, double *rhs) {
  double wq;
  if (LAPACKE_dgels_work(LAPACK_COL_MAJOR, 'N', m, nc, 1, A, m, rhs, m, &wq, -1) != 0)
    return -1;
  int lw = (int)wq;
  double *w = malloc((size_t)lw * sizeof *w);
  if (!w)
    return -2;
  int info = LAPACKE_dgels_work(LAPACK_COL_MAJOR, 'N', m, nc, 1, A, m, rhs, m, w, lw);
  free(w);
  return info;
}

/* a, b, c by linear least squares with sigma = 0, omega = omega0. */
static int linear_start(fitter *F, double *x, const double *omega0, double *R, double *A,
                        double *rhs) {
  const int K = F->K, p = F->p, q = p + 1;
  memset(x, 0, (size_t)p * sizeof *x);
  for (int k = 0; k < K; k++)
    x[4 * k + 3] = omega0[k];
  if (!isfinite(sweep(F, x, R)))
    return -1;
  int nc = 0, col[2 * FM_FIT_MAXK + 1];
  for (int k = 0; k < K; k++) {
    col[nc++] = 4 * k;
    col[nc++] = 4 * k + 1;
  }
  col[nc++] = 4 * K;
  for (int j = 0; j < nc; j++)
    for (int i = 0; i < p; i++)
      A[(size_t)j * (size_t)p + (size_t)i] = R[(size_t)col[j] * (size_t)q + (size_t)i];
  for (int i = 0; i < p; i++)
    rhs[i] = R[(size_t)p * (size_t)q + (size_t)i];
  int info = lsq(p, nc, A, rhs);
  if (info)
    return info;
  for (int j = 0; j < nc; j++)
    x[col[j]] = rhs[j];
  return 0;
}

/* Standard errors of omega_k and zeta_k from s^2 (J^T J)^-1 = s^2 R^-1 R^-T. */
static void std_errors(const fitter *F, const double *x, const double *R, double ssr, double *Ri,
                       fm_fit_result *res) {
  const int p = F->p, q = p + 1, K = F->K;
  for (int j = 0; j < p; j++)
    for (int i = 0; i < p; i++)
      Ri[(size_t)j * (size_t)p + (size_t)i] = i <= j ? R[(size_t)j * (size_t)q + (size_t)i] : 0.0;
  int bad = LAPACKE_dtrtri_work(LAPACK_COL_MAJOR, 'U', 'N', p, Ri, p) != 0;
  double s2 = F->n > p ? ssr / (double)(F->n - p) : NAN;
  for (int k = 0; k < K; k++) {
    res->omega_se[k] = res->zeta_se[k] = NAN;
    if (bad)
      continue;
    int is = 4 * k + 2, iw = 4 * k + 3;
    double vss = 0.0, vww = 0.0, vsw = 0.0;
    for (int l = iw; l < p; l++) { /* R^-1 is upper: row i has entries l >= i */
      double rs = Ri[(size_t)l * (size_t)p + (size_t)is],
             rw = Ri[(size_t)l * (size_t)p + (size_t)iw];
      vss += rs * rs;
      vww += rw * rw;
      vsw += rs * rw;
    }
    vss += Ri[(size_t)is * (size_t)p + (size_t)is] * Ri[(size_t)is * (size_t)p + (size_t)is];
    vss *= s2, vww *= s2, vsw *= s2;
    double s = x[is], w = x[iw], h = pow(s * s + w * w, 1.5);
    double gs = w * w / h, gw = -s * w / h; /* gradient of zeta = s / sqrt(s^2 + w^2) */
    res->omega_se[k] = sqrt(vww);
    res->zeta_se[k] = sqrt(fmax(0.0, gs * gs * vss + 2.0 * gs * gw * vsw + gw * gw * vww));
  }
}

/* The LM iterations from x; 1 when converged. */
static int iterate(fitter *F, double *x, double *R, double *A, double *rhs, double *xn, double *D,
                   int *iters) {
  const int p = F->p, q = p + 1;
  double ssr = sweep(F, x, R), ssr0 = ssr, lambda = 1e-3;
  if (!isfinite(ssr))
    return 0;
  for (int j = 0; j < p; j++)
    D[j] = 0.0;
  for (int it = 0; it < MAXIT; it++) {
    *iters = it + 1;
    if (ssr <= 1e-28 * ssr0 || ssr == 0.0)
      return 1; /* exact fit */
    for (int j = 0; j < p; j++) {
      double c2 = 0.0;
      for (int i = 0; i <= j; i++)
        c2 += R[(size_t)j * (size_t)q + (size_t)i] * R[(size_t)j * (size_t)q + (size_t)i];
      D[j] = fmax(D[j], sqrt(c2));
      if (D[j] == 0.0)
        D[j] = 1.0;
    }
    double qtr2 = 0.0;
    for (int i = 0; i < p; i++)
      qtr2 += R[(size_t)p * (size_t)q + (size_t)i] * R[(size_t)p * (size_t)q + (size_t)i];
    for (;;) { /* raise lambda until a step lowers the residual */
      const int m2 = 2 * p;
      memset(A, 0, (size_t)m2 * (size_t)p * sizeof *A);
      for (int j = 0; j < p; j++) {
        for (int i = 0; i <= j; i++)
          A[(size_t)j * (size_t)m2 + (size_t)i] = R[(size_t)j * (size_t)q + (size_t)i];
        A[(size_t)j * (size_t)m2 + (size_t)(p + j)] = sqrt(lambda) * D[j];
        rhs[j] = R[(size_t)p * (size_t)q + (size_t)j];
        rhs[p + j] = 0.0;
      }
      if (lsq(m2, p, A, rhs) != 0)
        return 0;
      double dx = 0.0, xx = 0.0, lin2 = 0.0;
      for (int i = 0; i < p; i++) {
        double rd = 0.0; /* (R d)_i */
        for (int j = i; j < p; j++)
          rd += R[(size_t)j * (size_t)q + (size_t)i] * rhs[j];
        double e = R[(size_t)p * (size_t)q + (size_t)i] - rd;
        lin2 += e * e;
        dx += D[i] * D[i] * rhs[i] * rhs[i];
        xx += D[i] * D[i] * x[i] * x[i];
        xn[i] = x[i] + rhs[i];
      }
      double pred = qtr2 - lin2, ssr_n = sweep(F, xn, NULL);
      if (sqrt(dx) <= 1e-12 * sqrt(xx))
        return 1; /* the step is below round-off: at the minimum */
      if (isfinite(ssr_n) && ssr_n < ssr) {
        double act = ssr - ssr_n;
        memcpy(x, xn, (size_t)p * sizeof *x);
        ssr = sweep(F, x, R);
        lambda = fmax(lambda * 0.2, 1e-12);
        if (!isfinite(ssr))
          return 0;
        if (act <= 1e-12 * ssr_n && pred <= 1e-12 * ssr_n)
          return 1;
        break;
      }
      lambda *= 10.0;
      if (lambda > 1e20)
        return 0;
    }
  }
  return 0;
}

fm_status fm_fit_damped(const double *y, long n, double dt, int K, const double *omega0,
                        const double *nbhd, fm_fit_result *res, fm_error *err) {
  memset(res, 0, sizeof *res);
  const int p = 4 * K + 1, q = p + 1;
  fitter F = {y, n, dt, 0.0, K, p, NULL, NULL, NULL, q < 32 ? q : 32};
  for (long i = 0; i < n; i++)
    F.ymean += y[i];
  F.ymean /= (double)n;
  F.blk = malloc((size_t)BLOCK * (size_t)q * sizeof *F.blk);
  F.tq = malloc((size_t)F.nb * (size_t)q * sizeof *F.tq);
  F.wq = malloc((size_t)F.nb * (size_t)q * sizeof *F.wq);
  double *R = malloc((size_t)q * (size_t)q * sizeof *R);
  double *A = malloc((size_t)2 * (size_t)p * (size_t)p * sizeof *A);
  double *v = malloc((size_t)5 * (size_t)p * sizeof *v); /* rhs [2p], x, xn, D */
  fm_status st = FM_OK;
  if (!F.blk || !F.tq || !F.wq || !R || !A || !v) {
    st = fm_fail(err, FM_ESYS, "out of memory fitting %d components to %ld samples", K, n);
    goto done;
  }
  double *rhs = v, *x = v + 2 * p, *xn = x + p, *D = xn + p;
  int lin = linear_start(&F, x, omega0, R, A, rhs);
  if (lin == -2) {
    st = fm_fail(err, FM_ESYS, "out of memory in the linear fit");
    goto done;
  }
  double x0[4 * FM_FIT_MAXK + 1];
  memcpy(x0, x, (size_t)p * sizeof *x);
  int ok = lin == 0 && iterate(&F, x, R, A, rhs, xn, D, &res->iterations);
  for (int k = 0; ok && k < K; k++)
    ok = isfinite(x[4 * k]) && isfinite(x[4 * k + 1]) && isfinite(x[4 * k + 2]) &&
         fabs(x[4 * k + 3] - omega0[k]) <= nbhd[k] && hypot(x[4 * k], x[4 * k + 1]) > 0.0;
  double ssr = NAN;
  if (ok) {
    ssr = sweep(&F, x, R);
    ok = isfinite(ssr);
  }
  if (ok)
    std_errors(&F, x, R, ssr, A, res);
  else {
    memcpy(x, x0, (size_t)p * sizeof *x);
    if (lin != 0)
      for (int k = 0; k < K; k++)
        x[4 * k] = x[4 * k + 1] = NAN;
    for (int k = 0; k < K; k++)
      res->omega_se[k] = res->zeta_se[k] = NAN;
  }
  res->converged = ok;
  for (int k = 0; k < K; k++) {
    res->a[k] = x[4 * k];
    res->b[k] = x[4 * k + 1];
    res->sigma[k] = x[4 * k + 2];
    res->omega[k] = x[4 * k + 3];
  }
  res->offset = x[4 * K] + F.ymean;
  res->rms_resid = ok ? sqrt(ssr / (double)n) : NAN;
done:
  free(F.blk);
  free(F.tq);
  free(F.wq);
  free(R);
  free(A);
  free(v);
  return st;
}

/*
 * fit.c -- Levenberg-Marquardt fit of a sum of damped sinusoids with poles
 * common to several channels and a polynomial trend in each
 * (identify_internal.h), the last stage of fm_identify.
 *
 * The Jacobian J (C n x p) of a 10^6-sample record would not fit in memory
 * for many components, so it is never stored: each pass over the samples
 * builds it in blocks of BLOCK rows, [J_block | r_block], and folds them into
 * the triangular factor R of [J | r] with LAPACK's dtpqrt (QR of a triangle
 * stacked on a rectangle).  The factor carries everything the least squares
 * need: R's top-left p x p block is the R of J, its last column holds Q^T r,
 * and min ||[J; sqrt(l) D] d - [r; 0]|| has the same solution as
 * min ||[R; sqrt(l) D] d - [Q^T r; 0]||, a (2p x p) problem solved with
 * dgels.  A pass costs O(C n p^2); exp, cos and sin come from a complex
 * rotation re-seeded exactly at each block.
 *
 * Parameters x: per component (sigma, omega), then the KR real poles'
 * rates sigma_r, then per channel the (a, b) of every component, the
 * amplitude of every real pole and the D + 1 trend coefficients.
 */
#include "identify_internal.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define BLOCK 512
#define MAXIT 200

typedef struct {
  const double *const *y;
  long n;
  double dt, T;
  int C, K, KR, D, p; /* channels, components, real poles, trend degree, parameters */
  double ymean[FM_FIT_MAXCH];
  double *blk;     /* BLOCK x (p + 1), column-major, ld BLOCK */
  double *tq, *wq; /* dtpqrt's T (nb x (p + 1)) and work */
  int nb;
} fitter;

/* index of channel c's first parameter (a of component 0) */
static int chan0(const fitter *F, int c) {
  return 2 * F->K + F->KR + c * (2 * F->K + F->KR + F->D + 1);
}

/* One pass at x: the sum of squared residuals, and when R is not NULL the
 * triangular factor of [J | r] ((p + 1) x (p + 1), ld p + 1); the channel
 * sums of squares into ssc[] when not NULL.  Inf or NaN when the model
 * overflows. */
static double sweep(fitter *F, const double *x, double *R, double *ssc) {
  const int p = F->p, K = F->K, KR = F->KR, q = p + 1;
  double ssr = 0.0;
  if (R)
    memset(R, 0, (size_t)q * (size_t)q * sizeof *R);
  double *r = F->blk + (size_t)p * BLOCK;
  for (int c = 0; c < F->C; c++) {
    const int o = chan0(F, c);
    double sc = 0.0;
    for (long i0 = 0; i0 < F->n; i0 += BLOCK) {
      int m = (int)(F->n - i0 < BLOCK ? F->n - i0 : BLOCK);
      if (R)
        memset(F->blk, 0, (size_t)p * BLOCK * sizeof *F->blk);
      for (int j = 0; j < m; j++) {
        double u = (double)(i0 + j) * F->dt / F->T, pw = 1.0, tr = 0.0;
        for (int d = 0; d <= F->D; d++) {
          tr += x[o + 2 * K + KR + d] * pw;
          if (R)
            F->blk[(size_t)(o + 2 * K + KR + d) * BLOCK + (size_t)j] = pw;
          pw *= u;
        }
        r[j] = F->y[c][i0 + j] - F->ymean[c] - tr;
      }
      for (int k = 0; k < K; k++) {
        const double a = x[o + 2 * k], b = x[o + 2 * k + 1], s = x[2 * k], w = x[2 * k + 1];
        double t0 = (double)i0 * F->dt, e0 = exp(-s * t0);
        double zr = e0 * cos(w * t0), zi = e0 * sin(w * t0);
        double ed = exp(-s * F->dt), qr = ed * cos(w * F->dt), qi = ed * sin(w * F->dt);
        double *cs = F->blk + (size_t)(2 * k) * BLOCK, *cw = cs + BLOCK,
               *ca = F->blk + (size_t)(o + 2 * k) * BLOCK, *cb = ca + BLOCK;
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
      for (int k = 0; k < KR; k++) { /* a real pole: a exp(-sigma_r t) */
        const double a = x[o + 2 * K + k], s = x[2 * K + k];
        double z = exp(-s * (double)i0 * F->dt), q1 = exp(-s * F->dt);
        double *cs = F->blk + (size_t)(2 * K + k) * BLOCK, *ca = F->blk + (size_t)(o + 2 * K + k) * BLOCK;
        for (int j = 0; j < m; j++) {
          double t = (double)(i0 + j) * F->dt;
          r[j] -= a * z;
          if (R) {
            ca[j] = z;
            cs[j] = -t * a * z;
          }
          z *= q1;
        }
      }
      for (int j = 0; j < m; j++)
        sc += r[j] * r[j];
      if (!isfinite(sc))
        return sc;
      if (R && LAPACKE_dtpqrt_work(LAPACK_COL_MAJOR, m, q, 0, F->nb, R, q, F->blk, BLOCK, F->tq,
                                   F->nb, F->wq) != 0)
        return NAN;
    }
    if (ssc)
      ssc[c] = sc;
    ssr += sc;
  }
  return ssr;
}

/* Least squares min ||A z - rhs|| for the m x nc column-major A (ld m),
 * solution in rhs[0..nc-1]; 0 on success, -2 out of memory. */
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

/* The linear parameters (everything after the 2K poles) by linear least
 * squares at the poles already in x. */
static int linear_start(fitter *F, double *x, double *R, double *A, double *rhs) {
  const int p = F->p, q = p + 1, l0 = 2 * F->K + F->KR, nc = p - l0;
  memset(x + l0, 0, (size_t)nc * sizeof *x);
  if (!isfinite(sweep(F, x, R, NULL)))
    return -1;
  for (int j = 0; j < nc; j++)
    for (int i = 0; i < p; i++)
      A[(size_t)j * (size_t)p + (size_t)i] = R[(size_t)(l0 + j) * (size_t)q + (size_t)i];
  for (int i = 0; i < p; i++)
    rhs[i] = R[(size_t)p * (size_t)q + (size_t)i];
  int info = lsq(p, nc, A, rhs);
  if (info)
    return info;
  for (int j = 0; j < nc; j++)
    x[l0 + j] = rhs[j];
  return 0;
}

/* Covariance s2 (R^-1 R^-T)_ij from Ri = R^-1 (upper, column-major, ld p). */
static double cov(const double *Ri, int p, int i, int j, double s2) {
  double v = 0.0;
  for (int l = i > j ? i : j; l < p; l++)
    v += Ri[(size_t)l * (size_t)p + (size_t)i] * Ri[(size_t)l * (size_t)p + (size_t)j];
  return s2 * v;
}

/* Standard errors from s^2 (J^T J)^-1 = s^2 R^-1 R^-T, propagated to zeta,
 * the amplitudes and phases by the gradient (delta method). */
static void std_errors(const fitter *F, const double *x, const double *R, double s2, double *Ri,
                       fm_fit_result *res) {
  const int p = F->p, q = p + 1, K = F->K;
  for (int j = 0; j < p; j++)
    for (int i = 0; i < p; i++)
      Ri[(size_t)j * (size_t)p + (size_t)i] = i <= j ? R[(size_t)j * (size_t)q + (size_t)i] : 0.0;
  int bad = LAPACKE_dtrtri_work(LAPACK_COL_MAJOR, 'U', 'N', p, Ri, p) != 0;
  for (int k = 0; k < K; k++) {
    int is = 2 * k, iw = 2 * k + 1;
    double vss = bad ? NAN : cov(Ri, p, is, is, s2), vww = bad ? NAN : cov(Ri, p, iw, iw, s2),
           vsw = bad ? NAN : cov(Ri, p, is, iw, s2);
    double s = x[is], w = x[iw], h = pow(s * s + w * w, 1.5);
    double gs = w * w / h, gw = -s * w / h; /* gradient of zeta = s / sqrt(s^2 + w^2) */
    res->omega_se[k] = sqrt(vww);
    res->sigma_se[k] = sqrt(vss);
    res->zeta_se[k] = sqrt(fmax(0.0, gs * gs * vss + 2.0 * gs * gw * vsw + gw * gw * vww));
    if (bad)
      res->zeta_se[k] = NAN;
    for (int c = 0; c < F->C; c++) {
      int ia = chan0(F, c) + 2 * k, ib = ia + 1;
      double a = x[ia], b = x[ib], A2 = a * a + b * b;
      double vaa = bad ? NAN : cov(Ri, p, ia, ia, s2), vbb = bad ? NAN : cov(Ri, p, ib, ib, s2),
             vab = bad ? NAN : cov(Ri, p, ia, ib, s2);
      /* amplitude hypot(a, b): gradient (a, b)/A; phase atan2(-b, a): (b, -a)/A^2 */
      res->amp_se[c][k] = sqrt(fmax(0.0, (a * a * vaa + 2 * a * b * vab + b * b * vbb) / A2));
      res->phase_se[c][k] =
          sqrt(fmax(0.0, (b * b * vaa - 2 * a * b * vab + a * a * vbb) / (A2 * A2)));
      if (bad)
        res->amp_se[c][k] = res->phase_se[c][k] = NAN;
    }
  }
  for (int k = 0; k < F->KR; k++)
    res->rsigma_se[k] = bad ? NAN : sqrt(cov(Ri, p, 2 * K + k, 2 * K + k, s2));
}

/* The LM iterations from x; 1 when converged, 0 when not, -2 out of memory. */
static int iterate(fitter *F, double *x, double *R, double *A, double *rhs, double *xn, double *D,
                   int *iters) {
  const int p = F->p, q = p + 1;
  double ssr = sweep(F, x, R, NULL), ssr0 = ssr, lambda = 1e-3;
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
      int info = lsq(m2, p, A, rhs);
      if (info != 0)
        return info == -2 ? -2 : 0;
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
      double pred = qtr2 - lin2, ssr_n = sweep(F, xn, NULL, NULL);
      if (sqrt(dx) <= 1e-12 * sqrt(xx))
        return 1; /* the step is below round-off: at the minimum */
      if (isfinite(ssr_n) && ssr_n < ssr) {
        double act = ssr - ssr_n;
        memcpy(x, xn, (size_t)p * sizeof *x);
        ssr = sweep(F, x, R, NULL);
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

/* Every amplitude finite, every frequency in its neighbourhood, each
 * component present in some channel, and each real pole's rate within
 * 2 pi / T of its start (a trend pole stays slow). */
static int plausible(const fitter *F, const double *x, const double *omega0, const double *nbhd,
                     const double *rsigma0) {
  for (int k = 0; k < F->K; k++) {
    double amp = 0.0;
    for (int c = 0; c < F->C; c++) {
      double a = x[chan0(F, c) + 2 * k], b = x[chan0(F, c) + 2 * k + 1];
      if (!isfinite(a) || !isfinite(b))
        return 0;
      amp += hypot(a, b);
    }
    if (!isfinite(x[2 * k]) || !(fabs(x[2 * k + 1] - omega0[k]) <= nbhd[k]) || !(amp > 0.0))
      return 0;
  }
  for (int k = 0; k < F->KR; k++) {
    if (!(fabs(x[2 * F->K + k] - rsigma0[k]) <= 2.0 * FM_PI / F->T))
      return 0;
    for (int c = 0; c < F->C; c++)
      if (!isfinite(x[chan0(F, c) + 2 * F->K + k]))
        return 0;
  }
  return 1;
}

fm_status fm_fit_damped(const double *const *y, int C, long n, double dt, int K, int D,
                        const double *omega0, const double *sigma0, const double *nbhd, int KR,
                        const double *rsigma0, fm_fit_result *res, fm_error *err) {
  memset(res, 0, sizeof *res);
  const int p = 2 * K + KR + C * (2 * K + KR + D + 1), q = p + 1;
  fitter F = {y, n, dt, (double)n * dt, C, K, KR, D, p, {0}, NULL, NULL, NULL, q < 32 ? q : 32};
  for (int c = 0; c < C; c++) {
    for (long i = 0; i < n; i++)
      F.ymean[c] += y[c][i];
    F.ymean[c] /= (double)n;
  }
  F.blk = malloc((size_t)BLOCK * (size_t)q * sizeof *F.blk);
  F.tq = malloc((size_t)F.nb * (size_t)q * sizeof *F.tq);
  F.wq = malloc((size_t)F.nb * (size_t)q * sizeof *F.wq);
  double *R = malloc((size_t)q * (size_t)q * sizeof *R);
  double *A = malloc((size_t)2 * (size_t)p * (size_t)p * sizeof *A);
  double *v = malloc((size_t)6 * (size_t)p * sizeof *v); /* rhs [2p], x, xn, D, x0 */
  fm_status st = FM_OK;
  if (!F.blk || !F.tq || !F.wq || !R || !A || !v) {
    st = fm_fail(err, FM_ESYS, "out of memory fitting %d components to %d x %ld samples", K, C, n);
    goto done;
  }
  double *rhs = v, *x = v + 2 * p, *xn = x + p, *Dg = xn + p, *x0 = Dg + p;
  for (int k = 0; k < K; k++) {
    x[2 * k] = sigma0 ? sigma0[k] : 0.0;
    x[2 * k + 1] = omega0[k];
  }
  for (int k = 0; k < KR; k++)
    x[2 * K + k] = rsigma0[k];
  int lin = linear_start(&F, x, R, A, rhs);
  if (lin == -2) {
    st = fm_fail(err, FM_ESYS, "out of memory in the linear fit");
    goto done;
  }
  memcpy(x0, x, (size_t)p * sizeof *x);
  int it = lin == 0 ? iterate(&F, x, R, A, rhs, xn, Dg, &res->iterations) : 0;
  if (it == -2) {
    st = fm_fail(err, FM_ESYS, "out of memory in the Levenberg-Marquardt step");
    goto done;
  }
  int ok = it == 1 && plausible(&F, x, omega0, nbhd, rsigma0);
  double ssr = NAN, ssc[FM_FIT_MAXCH];
  if (ok) {
    ssr = sweep(&F, x, R, ssc);
    ok = isfinite(ssr);
  }
  if (!ok) { /* the linear start's residual: for ranking what did not converge */
    memcpy(x, x0, (size_t)p * sizeof *x);
    ssr = lin == 0 ? sweep(&F, x, NULL, NULL) : NAN;
  }
  res->s2 = (double)C * (double)n > p ? ssr / ((double)C * (double)n - p) : NAN;
  if (ok)
    std_errors(&F, x, R, res->s2, A, res);
  else {
    for (int k = 0; k < K; k++) {
      res->omega_se[k] = res->zeta_se[k] = res->sigma_se[k] = NAN;
      for (int c = 0; c < C; c++) {
        if (lin != 0)
          x[chan0(&F, c) + 2 * k] = x[chan0(&F, c) + 2 * k + 1] = NAN;
        res->amp_se[c][k] = res->phase_se[c][k] = NAN;
      }
    }
  }
  if (!ok)
    for (int k = 0; k < KR; k++)
      res->rsigma_se[k] = NAN;
  res->converged = ok;
  res->KR = KR;
  for (int k = 0; k < K; k++) {
    res->sigma[k] = x[2 * k];
    res->omega[k] = x[2 * k + 1];
  }
  for (int k = 0; k < KR; k++)
    res->rsigma[k] = x[2 * K + k];
  for (int c = 0; c < C; c++) {
    const int o = chan0(&F, c);
    for (int k = 0; k < K; k++) {
      res->a[c][k] = x[o + 2 * k];
      res->b[c][k] = x[o + 2 * k + 1];
    }
    for (int k = 0; k < KR; k++)
      res->ra[c][k] = x[o + 2 * K + k];
    for (int d = 0; d < 3; d++)
      res->trend[c][d] = d <= D ? x[o + 2 * K + KR + d] : 0.0;
    res->trend[c][0] += F.ymean[c];
    res->rms_resid[c] = ok ? sqrt(ssc[c] / (double)n) : NAN;
  }
done:
  free(F.blk);
  free(F.tq);
  free(F.wq);
  free(R);
  free(A);
  free(v);
  return st;
}

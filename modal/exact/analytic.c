/* analytic.c -- the frequency determinant, its root count and its roots
 * (fm_analytic.h). */
#include "fm_analytic.h"
#include "fm_brent.h"
#include "fm_inertia.h"

#include <float.h>
#include <math.h>

fm_det_params fm_det_params_of(const fm_model *m) {
  fm_det_params p;
  double l3 = m->length * m->length * m->length;
  fm_model_nondim(m, &p.mp_nd, &p.gamma_p, NULL);
  p.kc_nd = fm_model_kc(m) * l3 / m->ei;
  return p;
}

/* The two combinations that cancel for small x, to full precision:
 * sm = sin x - cos x tanh x = (sin x cosh x - cos x sinh x) / cosh x
 *    = sum_j (-1)^j 4^(j+1) x^(4j+3) / (4j+3)!  / cosh x       (~ 2x^3/3),
 * dl = 1/cosh x - cos x = (1 - cos x cosh x) / cosh x
 *    = -sum_(j>=1) (-4)^j x^(4j) / (4j)!  / cosh x              (~ x^4/6),
 * from sin((1+i)x) and cos((1+i)x).  Evaluated directly, both lose all digits
 * below x ~ 1e-4 and half of them at x ~ 0.04, where the first root of a
 * payload of Mp ~ 10^6 lies. */
static void cancelling(double x, double *sm, double *dl) {
  double c = cos(x), s = sin(x), t = tanh(x), ich = 1.0 / cosh(x); /* ich -> 0, no overflow */
  if (x >= 1.0) {
    *sm = s - c * t;
    *dl = ich - c;
    return;
  }
  double x4 = x * x * x * x, a = 4.0 * x * x * x / 6.0, b = 4.0 * x4 / 24.0, ssum = 0.0,
         dsum = 0.0;
  for (int j = 0; j < 12; j++) { /* x < 1: the terms fall by > 800 each */
    ssum += a;
    dsum += b;
    double k = 4.0 * j;
    a *= -4.0 * x4 / ((k + 4) * (k + 5) * (k + 6) * (k + 7));
    b *= -4.0 * x4 / ((k + 5) * (k + 6) * (k + 7) * (k + 8));
  }
  *sm = ssum * ich;
  *dl = dsum * ich;
}

double fm_det_eval(const fm_det_params *p, double x) {
  double c = cos(x), s = sin(x), t = tanh(x), ich = 1.0 / cosh(x), sm, dl;
  cancelling(x, &sm, &dl);
  double q = p->kc_nd / (x * x * x) - p->mp_nd * x, g = p->gamma_p * x * x * x;
  return (ich + c) + q * sm - g * (c * t + s) - g * q * dl;
}

long fm_det_count(const fm_det_params *p, double x) {
  double c = cos(x), s = sin(x), t = tanh(x), sm, dl; /* dl = (1 - cos cosh)/cosh: */
  cancelling(x, &sm, &dl);                            /* the clamped-clamped determinant */
  long i = (long)floor(x / FM_PI);
  int sg = dl > 0.0 ? 1 : -1;
  long j0 = i - (1 - ((i % 2) ? -sg : sg)) / 2;
  /* Tip dynamic stiffness times dl, non-dimensional (rows scaled by EI b^3 and
   * EI b): P + dl * Q, P from the member, Q the payload and cable terms. */
  double qw = p->kc_nd / (x * x * x) - p->mp_nd * x, qt = -p->gamma_p * x * x * x;
  double a = (c * t + s) + dl * qw, b = s * t, d = sm + dl * qt;
  int neg = fm_negcount2(a, b, d);
  if (dl < 0.0) /* the matrix was multiplied by a negative number */
    neg = 2 - neg - (a * d - b * b == 0.0 ? 1 : 0);
  return j0 + neg;
}

static fm_status det_eval(void *ctx, double x, double *fx, fm_error *err) {
  (void)err;
  *fx = fm_det_eval(ctx, x);
  return FM_OK;
}

/* Roots numbered (clo, chi] lie in (lo, hi); store those numbered <= nroots. */
static fm_status isolate(const fm_det_params *p, double lo, long clo, double hi, long chi,
                         int nroots, double *x, fm_error *err, int depth) {
  if (chi <= clo || clo >= nroots)
    return FM_OK;
  if (chi - clo > 1) {
    if (depth > 60 || hi - lo <= 4.0 * DBL_EPSILON * hi)
      return fm_fail(err, FM_ENUM, "frequency determinant: %ld roots in bL = [%.17g, %.17g]",
                     chi - clo, lo, hi);
    double mid = 0.5 * (lo + hi);
    long cm = fm_det_count(p, mid);
    if (cm < clo || cm > chi)
      return fm_fail(err, FM_ENUM, "frequency determinant: root count not monotone near bL = %g",
                     mid);
    fm_status st = isolate(p, lo, clo, mid, cm, nroots, x, err, depth + 1);
    return st ? st : isolate(p, mid, cm, hi, chi, nroots, x, err, depth + 1);
  }
  /* One root by the count.  F is finite for every x > 0 but is 0 * inf at
   * x = 0 (the first interval's lower end), and near a double-counted pair
   * may not change sign: shrink by the count alone until F brackets the root
   * with finite values, then polish by Brent. */
  double flo = lo > 0.0 ? fm_det_eval(p, lo) : NAN, fhi = fm_det_eval(p, hi);
  for (int it = 0; it < 2100 && !(isfinite(flo) && isfinite(fhi) && flo * fhi <= 0.0) &&
                   hi - lo > 2.0 * DBL_EPSILON * hi;
       it++) {
    double mid = 0.5 * (lo + hi);
    if (fm_det_count(p, mid) > clo) {
      hi = mid;
      fhi = fm_det_eval(p, hi);
    } else {
      lo = mid;
      flo = fm_det_eval(p, lo);
    }
  }
  if (!(isfinite(flo) && isfinite(fhi) && flo * fhi <= 0.0)) {
    x[clo] = 0.5 * (lo + hi); /* the count's own resolution */
    return FM_OK;
  }
  fm_error unconverged; /* 200 steps from a bracket: the last iterate stands */
  fm_brent(det_eval, (void *)p, lo, flo, hi, fhi, 0.0, &x[clo], &unconverged);
  return FM_OK;
}

fm_status fm_det_roots(const fm_det_params *p, int nroots, double *x, fm_error *err) {
  if (nroots < 1)
    return fm_fail(err, FM_EINPUT, "number of roots must be >= 1 (got %d)", nroots);
  const double dx = 0.5; /* below the asymptotic spacing pi; the count refines */
  double lo = 0.0;
  long clo = 0;
  for (long k = 1; clo < nroots; k++) {
    double hi = dx * (double)k;
    long chi = fm_det_count(p, hi);
    if (chi < clo)
      return fm_fail(err, FM_ENUM, "frequency determinant: root count fell at bL = %g", hi);
    fm_status st = isolate(p, lo, clo, hi, chi, nroots, x, err, 0);
    if (st)
      return st;
    lo = hi;
    clo = chi;
  }
  return FM_OK;
}

double fm_det_hz(const fm_model *m, double x) {
  double b = x / m->length;
  return b * b * sqrt(m->ei / m->rho) / (2.0 * FM_PI);
}

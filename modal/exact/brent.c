/* brent.c -- Brent's root finder (fm_brent.h). */
#include "fm_brent.h"

#include <float.h>
#include <math.h>

fm_status fm_brent(fm_brent_fn f, void *ctx, double a, double fa, double b, double fb, double tol,
                   double *root, fm_error *err) {
  double c = a, fc = fa, d = b - a, e = d;
  for (int it = 0; it < 200; it++) {
    if ((fb > 0.0 && fc > 0.0) || (fb < 0.0 && fc < 0.0)) {
      c = a;
      fc = fa;
      e = d = b - a;
    }
    if (fabs(fc) < fabs(fb)) {
      a = b;
      b = c;
      c = a;
      fa = fb;
      fb = fc;
      fc = fa;
    }
    double tol1 = 2.0 * DBL_EPSILON * fabs(b) + 0.5 * tol, xm = 0.5 * (c - b);
    *root = b;
    if (fabs(xm) <= tol1 || fb == 0.0)
      return FM_OK;
    if (fabs(e) >= tol1 && fabs(fa) > fabs(fb)) {
      /* inverse quadratic interpolation, or the secant when a == c */
      double s = fb / fa, p, q;
      if (a == c) {
        p = 2.0 * xm * s;
        q = 1.0 - s;
      } else {
        double qa = fa / fc, r = fb / fc;
        p = s * (2.0 * xm * qa * (qa - r) - (b - a) * (r - 1.0));
        q = (qa - 1.0) * (r - 1.0) * (s - 1.0);
      }
      if (p > 0.0)
        q = -q;
      p = fabs(p);
      if (2.0 * p < fmin(3.0 * xm * q - fabs(tol1 * q), fabs(e * q))) {
        e = d;
        d = p / q;
      } else { /* bisection */
        d = xm;
        e = d;
      }
    } else {
      d = xm;
      e = d;
    }
    a = b;
    fa = fb;
    b += fabs(d) > tol1 ? d : (xm > 0.0 ? tol1 : -tol1);
    fm_status st = f(ctx, b, &fb, err);
    *root = b;
    if (st)
      return st;
  }
  return fm_fail(err, FM_ENUM, "Brent's method did not converge in 200 steps near %.17g", b);
}

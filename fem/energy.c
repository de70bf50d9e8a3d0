/*
 * energy.c -- the stiffness form x^T K y element by element, K = G^T G.
 *
 * On element e with end values (w1, t1, w2, t2) and chord slope a = (w2-w1)/h,
 * p = t1 - a and q = t2 - a measure the deformation, and the Hermite element's
 * stiffness form is exactly x^T K_e x = (3 EI/h)(p+q)^2 + (EI/h)(p-q)^2.  Rigid motions give p = q = 0 exactly, so
 * the form never subtracts two large energies: its error is quadratic in the
 * vector's error, which is what Rayleigh quotients on fine meshes need.
 */
#include "fm_fem.h"

#include <math.h>

/* The two deformation rows of element e for vector x, scaled so that the
 * element energy is g0^2 + g1^2. */
static void rows(const fm_system *s, int e, const double *x, double g[2]) {
  double w1 = e > 0 ? x[2 * e - 2] : 0.0, t1 = e > 0 ? x[2 * e - 1] : 0.0;
  double w2 = x[2 * e], t2 = x[2 * e + 1], h = s->h[e];
  double a = (w2 - w1) / h, p = t1 - a, q = t2 - a;
  g[0] = sqrt(3.0 * s->ei[e] / h) * (p + q);
  g[1] = sqrt(s->ei[e] / h) * (p - q);
}

double fm_energy(const fm_system *s, const double *x, const double *y) {
  double sum = 0.0;
  for (int e = 0; e < s->nel; e++) {
    double gx[2], gy[2];
    rows(s, e, x, gx);
    rows(s, e, y, gy);
    sum += gx[0] * gy[0] + gx[1] * gy[1];
  }
  return sum + s->kc * x[s->n - 2] * y[s->n - 2];
}

/*
 * flex.c -- u = K^{-1} f without factoring K.
 *
 * For a clamped Euler-Bernoulli link under nodal forces F_j and couples C_j,
 * the bending moment EI w''(s) = sum over loads beyond s of F_j (s_j - s) + C_j
 * is linear inside each element; integrating the curvature twice from the
 * clamp gives the nodal w and w' exactly (Hermite cubics reproduce the exact
 * statics for nodal loads), so this is the FE solve K u = f computed with sums
 * of the loads instead of eliminations on K.  Its round-off is that of the
 * sums, not eps * cond(K); the sums are compensated, so it does not grow with N.  The cable's tip spring kc is added by
 * Sherman-Morrison with the precomputed tip flexibility vtip; 1 + kc vtip_w > 1,
 * so that step cannot break down.
 */
#include "fm_fem.h"
#include "fm_ksum.h"

#include <math.h>


void fm_flex_solve(const fm_system *s, double *x, double *work) {
  const int ne = s->nel;
  /* Backward sweep: moments at the left (mL) and right (mR) end of each
   * element, from the shear V carried by the element. */
  ksum v = {0, 0}, ml = {0, 0};
  for (int e = ne - 1; e >= 0; e--) {
    kadd(&v, x[2 * e]);
    kadd(&ml, x[2 * e + 1]);
    work[2 * e + 1] = kval(&ml); /* mR */
    kadd(&ml, s->h[e] * kval(&v));
    work[2 * e] = kval(&ml); /* mL */
  }
  /* Forward sweep: integrate the (linear) curvature from the clamp. */
  ksum w = {0, 0}, t = {0, 0};
  for (int e = 0; e < ne; e++) {
    double h = s->h[e], c = 1.0 / s->ei[e], l = work[2 * e], r = work[2 * e + 1];
    kadd(&w, h * kval(&t));
    kadd(&w, h * h * (2.0 * l + r) * c / 6.0);
    kadd(&t, h * (l + r) * c / 2.0);
    x[2 * e] = kval(&w);
    x[2 * e + 1] = kval(&t);
  }
  if (s->kc > 0.0) {
    const int tip = s->n - 2;
    double a = s->kc * x[tip] / (1.0 + s->kc * s->vtip[tip]);
    for (int i = 0; i < s->n; i++)
      x[i] -= a * s->vtip[i];
  }
}

/*
 * flex.c -- u = K^{-1} f without factoring K.
 *
 * For a clamped Euler-Bernoulli link under nodal forces F_j and couples C_j,
 * the bending moment EI w''(s) = sum over loads beyond s of F_j (s_j - s) + C_j
 * is linear inside each element; integrating the curvature twice from the
 * clamp gives the nodal w and w' exactly (Hermite cubics reproduce the exact
 * statics for nodal loads), so this is the FE solve K u = f computed with sums
 * of the loads instead of eliminations on K.  Its round-off is that of the
 * sums, not eps * cond(K).  The cable's tip spring kc is added by
 * Sherman-Morrison with the precomputed tip flexibility vtip; 1 + kc vtip_w > 1,
 * so that step cannot break down.
 */
#include "fm_fem.h"

void fm_flex_solve(const fm_system *s, double *x, double *work) {
  const int ne = s->nel;
  /* Backward sweep: moments at the left (mL) and right (mR) end of each
   * element, from the shear V carried by the element. */
  double v = 0.0, ml_next = 0.0;
  for (int e = ne - 1; e >= 0; e--) {
    v += x[2 * e];
    double mr = x[2 * e + 1] + ml_next;
    double ml = mr + s->h[e] * v;
    work[2 * e] = ml;
    work[2 * e + 1] = mr;
    ml_next = ml;
  }
  /* Forward sweep: integrate the (linear) curvature from the clamp. */
  double w = 0.0, t = 0.0;
  for (int e = 0; e < ne; e++) {
    double h = s->h[e], c = 1.0 / s->ei[e], ml = work[2 * e], mr = work[2 * e + 1];
    w += h * t + h * h * (2.0 * ml + mr) * c / 6.0;
    t += h * (ml + mr) * c / 2.0;
    x[2 * e] = w;
    x[2 * e + 1] = t;
  }
  if (s->kc > 0.0) {
    const int tip = s->n - 2;
    double a = s->kc * x[tip] / (1.0 + s->kc * s->vtip[tip]);
    for (int i = 0; i < s->n; i++)
      x[i] -= a * s->vtip[i];
  }
}

/* cable.c -- tension-only cables with true lengths (fm_cable.h). */
#include "fm_cable.h"

#include <math.h>

fm_cables fm_cables_make(int on, double k, double d, double length, double t0) {
  fm_cables c = {on, k, d, length, t0, 0.0};
  if (on)
    c.ln = hypot(length, d) - t0 / k;
  return c;
}

void fm_cables_eval(const fm_cables *c, double w, double *f, double *dfdw, double *energy,
                    double tension[2]) {
  double ft = 0.0, kt = 0.0, en = 0.0, tt[2] = {0.0, 0.0};
  if (c->on) {
    for (int j = 0; j < 2; j++) {
      double dy = w - (j == 0 ? c->d : -c->d);
      double l = hypot(c->length, dy), stretch = l - c->ln;
      if (stretch > 0.0) {
        double T = c->k * stretch;
        tt[j] = T;
        ft += T * dy / l;
        kt += c->k * (dy / l) * (dy / l) + T * c->length * c->length / (l * l * l);
        en += 0.5 * c->k * stretch * stretch;
      }
    }
  }
  if (f)
    *f = ft;
  if (dfdw)
    *dfdw = kt;
  if (energy) /* relative to the pre-tensioned equilibrium w = 0 (both taut, T0 each) */
    *energy = en - (c->on && c->t0 > 0.0 ? c->t0 * c->t0 / c->k : 0.0);
  if (tension) {
    tension[0] = tt[0];
    tension[1] = tt[1];
  }
}

double fm_cables_linear(const fm_cables *c) {
  if (!c->on)
    return 0.0;
  double l0 = hypot(c->length, c->d);
  double one = c->k * c->d * c->d / (l0 * l0);
  if (c->t0 > 0.0)
    return 2.0 * (one + c->t0 * c->length * c->length / (l0 * l0 * l0));
  return one;
}

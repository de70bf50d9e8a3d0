/* cable.c -- tension-only cables with true lengths (fm_cable.h). */
#include "fm_cable.h"

#include <math.h>

fm_cables fm_cables_make(int on, double k, double d, double length, double t0) {
  fm_cables c = {on, k, d, length, t0, 0.0};
  if (on)
    c.ln = hypot(length, d) - t0 / k;
  return c;
}

void fm_cables_eval3(const fm_cables *c, double u, double w, double th0, double grad[3],
                     double hess[9], double *energy, double tension[2]) {
  double g[3] = {0.0, 0.0, 0.0}, hs[9] = {0}, en = 0.0, tt[2] = {0.0, 0.0};
  if (c->on) {
    double sn = sin(th0), cs = cos(th0);
    for (int j = 0; j < 2; j++) {
      double y = j == 0 ? c->d : -c->d;
      /* P: from the anchor to the tip; its Jacobian on (u, w, th0) */
      double px = c->length + u + y * sn, py = w - y * cs, l = hypot(px, py);
      double stretch = l - c->ln;
      if (!(stretch > 0.0))
        continue;
      double T = c->k * stretch, nx = px / l, ny = py / l;
      double jx[3] = {1.0, 0.0, y * cs}, jy[3] = {0.0, 1.0, y * sn};
      double gl[3]; /* dl/d(u, w, th0) */
      for (int a = 0; a < 3; a++)
        gl[a] = nx * jx[a] + ny * jy[a];
      tt[j] = T;
      en += 0.5 * c->k * stretch * stretch;
      for (int a = 0; a < 3; a++) {
        g[a] += T * gl[a];
        for (int b = 0; b < 3; b++) {
          /* Hess l = J^T (I - n n^T) J / l + (n . d2P/dth0^2) e_th e_th^T */
          double tx = jx[a] - nx * gl[a], ty = jy[a] - ny * gl[a];
          double hl = (tx * jx[b] + ty * jy[b]) / l;
          hs[3 * a + b] += c->k * gl[a] * gl[b] + T * hl;
        }
      }
      hs[8] += T * (nx * (-y * sn) + ny * (y * cs));
    }
  }
  if (grad)
    for (int a = 0; a < 3; a++)
      grad[a] = g[a];
  if (hess)
    for (int a = 0; a < 9; a++)
      hess[a] = hs[a];
  if (energy) /* relative to the pre-tensioned equilibrium (both taut, T0 each) */
    *energy = en - (c->on && c->t0 > 0.0 ? c->t0 * c->t0 / c->k : 0.0);
  if (tension) {
    tension[0] = tt[0];
    tension[1] = tt[1];
  }
}

void fm_cables_eval(const fm_cables *c, double w, double *f, double *dfdw, double *energy,
                    double tension[2]) {
  double g[3], hs[9];
  fm_cables_eval3(c, 0.0, w, 0.0, g, hs, energy, tension);
  if (f)
    *f = g[1];
  if (dfdw)
    *dfdw = hs[4];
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

/*
 * coarsen.c -- the same link on a mesh of half as many elements, and the
 * Hermite interpolation of its vectors back onto the fine mesh.  The modal
 * solver uses the pair for its cascade (coarse modes start the fine solve)
 * and for Richardson's estimate of the discretization error.
 */
#include "fm_fem.h"

#include <stdlib.h>

fm_system *fm_system_coarsen(const fm_system *f, fm_error *err) {
  const int nc = (f->nel + 1) / 2;
  fm_system *c = calloc(1, sizeof *c);
  if (!c)
    goto nomem;
  c->nel = nc;
  c->n = 2 * nc;
  c->mp = f->mp;
  c->jp = f->jp;
  c->kc = f->kc;
  c->h = fm_alloc((size_t)nc * sizeof(double));
  c->ei = fm_alloc((size_t)nc * sizeof(double));
  c->rho = fm_alloc((size_t)nc * sizeof(double));
  if (!c->h || !c->ei || !c->rho)
    goto nomem;
  for (int e = 0; e < nc; e++) {
    int a = 2 * e, b = 2 * e + 1 < f->nel ? 2 * e + 1 : -1;
    if (b < 0) {
      c->h[e] = f->h[a];
      c->ei[e] = f->ei[a];
      c->rho[e] = f->rho[a];
    } else { /* length-weighted: exact for a uniform pair */
      double ha = f->h[a], hb = f->h[b], h = ha + hb;
      c->h[e] = h;
      c->ei[e] = (f->ei[a] * ha + f->ei[b] * hb) / h;
      c->rho[e] = (f->rho[a] * ha + f->rho[b] * hb) / h;
    }
  }
  if (fm_system_assemble(c, err) != FM_OK) {
    fm_system_free(c);
    return NULL;
  }
  return c;
nomem:
  fm_system_free(c);
  fm_fail(err, FM_ESYS, "out of memory coarsening a %d-element mesh", f->nel);
  return NULL;
}

/* Hermite cubic on [0, 1]: value and slope (per unit length h) at xi. */
static void hermite(double xi, double h, double wa, double ta, double wb, double tb, double *w,
                    double *t) {
  double x2 = xi * xi, x3 = x2 * xi;
  *w = (1 - 3 * x2 + 2 * x3) * wa + h * (xi - 2 * x2 + x3) * ta + (3 * x2 - 2 * x3) * wb +
       h * (x3 - x2) * tb;
  *t = (-6 * xi + 6 * x2) / h * wa + (1 - 4 * xi + 3 * x2) * ta + (6 * xi - 6 * x2) / h * wb +
       (3 * x2 - 2 * xi) * tb;
}

void fm_interp_coarse(const fm_system *f, const fm_system *c, const double *xc, double *xf) {
  for (int e = 0; e < c->nel; e++) {
    double wa = e ? xc[2 * e - 2] : 0.0, ta = e ? xc[2 * e - 1] : 0.0;
    double wb = xc[2 * e], tb = xc[2 * e + 1];
    int a = 2 * e, b = 2 * e + 1;
    if (b < f->nel) { /* fine node a+1 sits inside coarse element e */
      hermite(f->h[a] / c->h[e], c->h[e], wa, ta, wb, tb, &xf[2 * a], &xf[2 * a + 1]);
      xf[2 * b] = wb;
      xf[2 * b + 1] = tb;
    } else {
      xf[2 * a] = wb;
      xf[2 * a + 1] = tb;
    }
  }
}

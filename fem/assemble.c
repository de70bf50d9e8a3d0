/* assemble.c -- build fm_system: mesh arrays, banded K and M, tip terms. */
#include "fm_fem.h"

#include <stdlib.h>
#include <string.h>

double fm_system_bytes(double nel) {
  /* h, ei, rho, vtip, two bands of 4 x 2N, flex work 2N */
  return nel * (double)sizeof(double) * (3.0 + 2.0 + 2.0 * 4.0 * 2.0 + 2.0);
}

static void add_element(fm_band *b, const int g[4], const double e[16]) {
  for (int r = 0; r < 4; r++) {
    if (g[r] < 0)
      continue;
    for (int c = 0; c < 4; c++) {
      if (g[c] < 0 || g[c] < g[r])
        continue;
      *fm_band_at(b, g[r], g[c]) += e[4 * r + c];
    }
  }
}

void fm_system_free(fm_system *s) {
  if (!s)
    return;
  free(s->h);
  free(s->ei);
  free(s->rho);
  free(s->vtip);
  fm_band_free(s->k);
  fm_band_free(s->m);
  free(s);
}

fm_system *fm_system_new(const fm_model *m, fm_error *err) {
  fm_system *s = calloc(1, sizeof *s);
  double *work = NULL;
  if (!s)
    goto nomem;
  s->nel = (int)m->elements;
  s->n = 2 * s->nel;
  s->mp = m->mp;
  s->jp = m->jp;
  s->kc = fm_model_kc(m);
  size_t ne = (size_t)s->nel, n = (size_t)s->n;
  s->h = malloc(ne * sizeof(double));
  s->ei = malloc(ne * sizeof(double));
  s->rho = malloc(ne * sizeof(double));
  s->vtip = calloc(n, sizeof(double));
  s->k = fm_band_new(s->n, FM_KD);
  s->m = fm_band_new(s->n, FM_KD);
  work = malloc(n * sizeof(double));
  if (!s->h || !s->ei || !s->rho || !s->vtip || !s->k || !s->m || !work)
    goto nomem;

  for (int e = 0; e < s->nel; e++) {
    s->h[e] = m->length / s->nel;
    s->ei[e] = m->ei;
    s->rho[e] = m->rho;
  }
  for (int e = 0; e < s->nel; e++) {
    double ke[16], me[16];
    int g[4] = {2 * e - 2, 2 * e - 1, 2 * e, 2 * e + 1}; /* element e+1: nodes e, e+1 */
    fm_element_stiffness(s->h[e], s->ei[e], ke);
    fm_element_mass(s->h[e], s->rho[e], me);
    add_element(s->k, g, ke);
    add_element(s->m, g, me);
  }
  *fm_band_at(s->m, s->n - 2, s->n - 2) += s->mp;
  *fm_band_at(s->m, s->n - 1, s->n - 1) += s->jp;
  *fm_band_at(s->k, s->n - 2, s->n - 2) += s->kc;

  /* Tip-load flexibility of the cantilever (no cable), for Sherman-Morrison. */
  double kc = s->kc;
  s->kc = 0.0;
  s->vtip[s->n - 2] = 1.0;
  fm_flex_solve(s, s->vtip, work);
  s->kc = kc;
  free(work);
  return s;

nomem:
  free(work);
  fm_system_free(s);
  fm_fail(err, FM_ESYS, "out of memory building the FE model (%ld elements, %.0f MB)",
          m->elements, fm_system_bytes((double)m->elements) / 1e6);
  return NULL;
}

/* assemble.c -- build fm_system: mesh arrays, banded K and M, tip terms. */
#include "fm_fem.h"

#include <stdlib.h>

double fm_system_bytes(double nel) {
  /* h, ei, rho, vtip, two bands of 4 x 2N, flex work 2N */
  return nel * (double)sizeof(double) * (3.0 + 2.0 + 2.0 * 4.0 * 2.0 + 2.0);
}

void fm_system_free(fm_system *s) {
  if (!s)
    return;
  free(s->h);
  free(s->ei);
  free(s->rho);
  free(s->vtip);
  free(s);
}

fm_status fm_system_assemble(fm_system *s, fm_error *err) {
  size_t n = (size_t)s->n;
  double *work = fm_alloc(n * sizeof(double));
  free(s->vtip); /* a second call (after changing the system's data) replaces it */
  s->vtip = fm_calloc(n, sizeof(double));
  if (!work || !s->vtip) {
    free(work);
    return fm_fail(err, FM_ESYS, "out of memory assembling %d elements (%.0f MB)", s->nel,
                   fm_system_bytes((double)s->nel) / 1e6);
  }
  /* Tip-load flexibility of the cantilever (no cable), for Sherman-Morrison. */
  double kc = s->kc;
  s->kc = 0.0;
  s->vtip[s->n - 2] = 1.0;
  fm_flex_solve(s, s->vtip, work);
  s->kc = kc;
  free(work);
  return FM_OK;
}

fm_system *fm_system_new(const fm_model *m, fm_error *err) {
  fm_system *s = calloc(1, sizeof *s);
  if (!s)
    goto nomem;
  s->nel = (int)m->elements;
  s->n = 2 * s->nel;
  s->mp = m->mp;
  s->jp = m->jp;
  s->kc = fm_model_kc(m);
  size_t ne = (size_t)s->nel;
  s->h = fm_alloc(ne * sizeof(double));
  s->ei = fm_alloc(ne * sizeof(double));
  s->rho = fm_alloc(ne * sizeof(double));
  if (!s->h || !s->ei || !s->rho)
    goto nomem;
  for (int e = 0; e < s->nel; e++) {
    s->h[e] = m->length / s->nel;
    s->ei[e] = m->ei;
    s->rho[e] = m->rho;
  }
  if (fm_system_assemble(s, err) != FM_OK) {
    fm_system_free(s);
    return NULL;
  }
  return s;

nomem:
  fm_system_free(s);
  fm_fail(err, FM_ESYS, "out of memory building the FE model (%ld elements, %.0f MB)",
          m->elements, fm_system_bytes((double)m->elements) / 1e6);
  return NULL;
}

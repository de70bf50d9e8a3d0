/*
 * stabilize.c -- the stabilization diagram (identify_internal.h): which of
 * the pencil's poles persist from one model order to the next.
 *
 * A pole of order M is compared with the pole of order M - 2 nearest in
 * frequency (oscillating poles only; a real pole is a trend or a pure decay,
 * never a mode).  It is stable in frequency when |f - f'| <= stab_freq f',
 * and stable in frequency and damping when also |zeta - zeta'| <=
 * stab_damp |zeta'| + stab_freq.  The floor stab_freq on the damping: a
 * pole that moves by ds in the s plane moves its frequency by Im ds / |s|
 * relative and its damping ratio by about Re ds / |s| absolute, so a pole
 * that passes the frequency test with a movement of that size must not fail
 * the damping test only because its damping is small (an undamped simulation
 * has zeta ~ 1e-7, where a purely relative 0.2 % would ask 2e-10 of it).
 * A pole is physical when it ends a chain of stab_orders consecutive orders,
 * each stable in frequency and damping against the one before.
 */
#include "identify_internal.h"

#include <math.h>
#include <stdlib.h>

typedef struct {
  int run, i;
  double freq;
} cand;

static int by_run(const void *pa, const void *pb) {
  const cand *a = pa, *b = pb;
  if (a->run != b->run)
    return (a->run < b->run) - (a->run > b->run);
  return (a->i < b->i) - (a->i > b->i); /* higher order first */
}

fm_status fm_stabilize(fm_pole *p, int np, const fm_identify_opts *o, double fmin, double fmax,
                       int *phys, int *nphys, int maxp, fm_error *err) {
  *nphys = 0;
  int lo = 0; /* first pole of the previous order */
  for (int i0 = 0; i0 < np;) {
    int i1 = i0;
    while (i1 < np && p[i1].order == p[i0].order)
      i1++;
    int prev0 = lo < i0 && p[lo].order == p[i0].order - 2 ? lo : i0;
    for (int i = i0; i < i1; i++) {
      p[i].stable = p[i].run = 0;
      p[i].prev = -1;
      if (p[i].real)
        continue;
      int best = -1;
      for (int j = prev0; j < i0; j++)
        if (!p[j].real &&
            (best < 0 || fabs(p[j].freq - p[i].freq) < fabs(p[best].freq - p[i].freq)))
          best = j;
      if (best < 0 || !(fabs(p[i].freq - p[best].freq) <= o->stab_freq * p[best].freq))
        continue;
      p[i].prev = best;
      p[i].stable = 1;
      if (fabs(p[i].zeta - p[best].zeta) <= o->stab_damp * fabs(p[best].zeta) + o->stab_freq) {
        p[i].stable = 2;
        p[i].run = p[best].run + 1;
      }
    }
    lo = i0;
    i0 = i1;
  }
  cand *c = malloc((size_t)(np > 0 ? np : 1) * sizeof *c);
  char *taken = calloc((size_t)(np > 0 ? np : 1), 1);
  if (!c || !taken) {
    free(c);
    free(taken);
    return fm_fail(err, FM_ESYS, "out of memory for the stabilization diagram");
  }
  int nc = 0;
  for (int i = 0; i < np; i++)
    if (p[i].run >= o->stab_orders - 1 && p[i].freq >= fmin && p[i].freq <= fmax)
      c[nc++] = (cand){p[i].run, i, p[i].freq};
  qsort(c, (size_t)nc, sizeof *c, by_run);
  for (int k = 0; k < nc && *nphys < maxp; k++) {
    if (taken[c[k].i])
      continue;
    int dup = 0;
    for (int j = 0; j < *nphys && !dup; j++)
      dup = fabs(p[phys[j]].freq - c[k].freq) <= 10.0 * o->stab_freq * c[k].freq;
    for (int i = c[k].i; i >= 0; i = p[i].prev) /* the chain is one mode */
      taken[i] = 1;
    if (!dup)
      phys[(*nphys)++] = c[k].i;
  }
  free(c);
  free(taken);
  return FM_OK;
}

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
 *
 * A slow pole, |s| < 2 pi fslow (fslow = 1 / record length: a real pole, a
 * pole near 0 Hz, or an overdamped one of that size), is a trend, never a
 * mode: it is compared with the slow pole of order M - 2 nearest in the s
 * plane, stable (2) when |s - s'| <= 0.1 |s'| + 0.02 (2 pi fslow) (a pole
 * this slow is seen over less than a cycle: its tolerance is wider), and
 * the ends of its chains of stab_orders orders are the trend poles, unless
 * the trend polynomial already holds them (covered() below).  An
 * oscillating pole below fslow in frequency but not slow (heavily damped) is
 * neither.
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

/* |s| of pole p, 1/s */
static double sabs(const fm_pole *p) {
  return hypot(p->sigma, 2.0 * FM_PI * p->freq);
}

static double sdist(const fm_pole *a, const fm_pole *b) {
  return hypot(a->sigma - b->sigma, 2.0 * FM_PI * (a->freq - b->freq));
}

/* Is the slow pole p what the trend polynomial of degree o->trend already
 * fits?  exp(-s t) over the record T = 1 / fslow differs from its Taylor
 * polynomial of that degree by (|s| T)^(D+1) / (D+1)! at most: below 1e-3
 * of its amplitude it is the polynomial's (a pole near s = 0 that the
 * detrending leaves, or a drift the polynomial holds). */
static int covered(const fm_pole *p, const fm_identify_opts *o, double fslow) {
  double x = sabs(p) / fslow, v = 1.0;
  for (int d = 1; d <= o->trend + 1; d++)
    v *= x / d;
  return v < 1e-3;
}

/* The ends of chains of at least o->stab_orders - 1 links among the poles
 * accepted by want (slow or not), longest first, one per mode (a chain
 * within near(.) of one taken is the same), into out[0..*nout-1]. */
static void chain_ends(fm_pole *p, int np, const fm_identify_opts *o, int slow, double fmin,
                       double fmax, double fslow, cand *c, char *taken, int *out, int *nout,
                       int maxo) {
  *nout = 0;
  int nc = 0;
  for (int i = 0; i < np; i++) {
    taken[i] = 0;
    if (p[i].run < o->stab_orders - 1 || p[i].slow != slow || (slow && covered(&p[i], o, fslow)))
      continue;
    if (!slow && !(p[i].freq >= fmin && p[i].freq <= fmax && p[i].freq >= fslow))
      continue;
    c[nc++] = (cand){p[i].run, i, p[i].freq};
  }
  qsort(c, (size_t)nc, sizeof *c, by_run);
  for (int k = 0; k < nc && *nout < maxo; k++) {
    if (taken[c[k].i])
      continue;
    int dup = 0;
    for (int j = 0; j < *nout && !dup; j++)
      dup = slow ? sdist(&p[out[j]], &p[c[k].i]) <= 0.1 * 2.0 * FM_PI * fslow
                 : fabs(p[out[j]].freq - c[k].freq) <= 10.0 * o->stab_freq * c[k].freq;
    for (int i = c[k].i; i >= 0; i = p[i].prev) /* the chain is one mode */
      taken[i] = 1;
    if (!dup)
      out[(*nout)++] = c[k].i;
  }
}

fm_status fm_stabilize(fm_pole *p, int np, const fm_identify_opts *o, double fmin, double fmax,
                       double fslow, int *phys, int *nphys, int maxp, int *slow, int *nslow,
                       int maxs, fm_error *err) {
  *nphys = 0;
  *nslow = 0;
  const double ws = 2.0 * FM_PI * fslow;
  for (int i = 0; i < np; i++)
    p[i].slow = sabs(&p[i]) < ws;
  int lo = 0; /* first pole of the previous order */
  for (int i0 = 0; i0 < np;) {
    int i1 = i0;
    while (i1 < np && p[i1].order == p[i0].order)
      i1++;
    int prev0 = lo < i0 && p[lo].order == p[i0].order - 2 ? lo : i0;
    for (int i = i0; i < i1; i++) {
      p[i].stable = p[i].run = 0;
      p[i].prev = -1;
      if (p[i].slow) {
        int best = -1;
        for (int j = prev0; j < i0; j++)
          if (p[j].slow && (best < 0 || sdist(&p[j], &p[i]) < sdist(&p[best], &p[i])))
            best = j;
        if (best >= 0 && sdist(&p[best], &p[i]) <= 0.1 * sabs(&p[best]) + 0.02 * ws) {
          p[i].prev = best;
          p[i].stable = 2;
          p[i].run = p[best].run + 1;
        }
        continue;
      }
      if (p[i].real)
        continue;
      int best = -1;
      for (int j = prev0; j < i0; j++)
        if (!p[j].real && !p[j].slow &&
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
  chain_ends(p, np, o, 0, fmin, fmax, fslow, c, taken, phys, nphys, maxp);
  chain_ends(p, np, o, 1, fmin, fmax, fslow, c, taken, slow, nslow, maxs);
  free(c);
  free(taken);
  return FM_OK;
}

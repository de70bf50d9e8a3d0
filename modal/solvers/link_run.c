/*
 * link_run.c -- one analysis of the extended link end to end (fm_run_link):
 * the buckling check, the FE modes with their residuals, the exact
 * frequencies, the Sturm and Wittrick-Williams counts.
 */
#include "fm_linkmodes.h"

#include "fm_exact.h"

#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void fm_link_result_free(fm_link_result *r) {
  if (!r)
    return;
  free(r->fe_hz);
  free(r->ex_hz);
  free(r->rel_diff);
  free(r->resid);
  free(r->lambda);
  free(r->x);
  fm_linkfe_free(r->fe);
  free(r);
}

/* The coordinate lists only where the start solver uses this mesh itself
 * (link_modes.c starts on meshes of at most 600 elements) or a caller asks
 * for them with the vectors (products with M on the caller's side). */
static int lists_wanted(const fm_link *l, int vectors) {
  long total = 0;
  for (int s = 0; s < l->nseg; s++)
    total += l->seg[s].elements;
  return vectors || total <= 1000;
}

static void warn(fm_link_result *r, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void warn(fm_link_result *r, const char *fmt, ...) {
  if (r->nwarn >= FM_LINK_MAX_WARN)
    return;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(r->warn[r->nwarn++], sizeof r->warn[0], fmt, ap);
  va_end(ap);
}

/* 1 if the static stiffness at pre-tension t0 has no negative eigenvalue:
 * the inertia of K - s M at a tiny negative s (so that a free hub's rigid
 * rotation, a zero eigenvalue, counts as stable). */
static fm_status stable_at(const fm_link *l, double t0, int *stable, fm_error *err) {
  fm_link c = *l;
  c.t0 = t0;
  /* At most 200 elements per segment: the critical load has converged to
   * ~1e-10 there, and on much finer meshes the inertia of the nearly singular
   * K (condition ~N^4) is no longer reliable in double precision. */
  for (int s = 0; s < c.nseg; s++)
    if (c.seg[s].elements > 200)
      c.seg[s].elements = 200;
  fm_linkfe *fe = fm_linkfe_new(&c, err);
  if (!fe)
    return err->status;
  double s = -1e-9 * fm_linkfe_lambda_scale(fe);
  long neg = 0;
  fm_error e2 = {0};
  fm_status st = fm_linkfe_count(fe, s, &neg, &e2);
  fm_linkfe_free(fe);
  if (st == FM_ESYS)
    return fm_fail(err, FM_ESYS, "%s", e2.msg);
  *stable = st == FM_OK && neg == 0; /* a zero pivot is the limit itself: unstable */
  return FM_OK;
}

fm_status fm_link_t0_critical(const fm_link *l, double *t0, fm_error *err) {
  if (!l->has_cable)
    return fm_fail(err, FM_EINPUT, "the buckling check needs cables");
  double l0 = hypot(fm_link_length(l), l->d), hi = l->k * l0 * (1.0 - 1e-9), lo = 0.0;
  int st_hi = 0, st_lo = 0;
  fm_status st;
  if ((st = stable_at(l, hi, &st_hi, err)))
    return st;
  if (st_hi) {
    *t0 = INFINITY;
    return FM_OK;
  }
  if ((st = stable_at(l, 0.0, &st_lo, err)))
    return st;
  if (!st_lo) {
    *t0 = 0.0;
    return FM_OK;
  }
  /* the compression grows linearly with t0: bisect on a geometric scale first */
  double probe = 1e-6 * hi;
  while (probe < hi) {
    int s = 0;
    if ((st = stable_at(l, probe, &s, err)))
      return st;
    if (!s) {
      hi = probe;
      break;
    }
    lo = probe;
    probe *= 2.0;
  }
  for (int it = 0; it < 200 && hi - lo > 1e-12 * hi; it++) {
    double mid = 0.5 * (lo + hi);
    int s = 0;
    if ((st = stable_at(l, mid, &s, err)))
      return st;
    if (s)
      lo = mid;
    else
      hi = mid;
  }
  *t0 = lo;
  return FM_OK;
}

fm_status fm_link_frequencies(const fm_link *l, int p, double *hz, fm_error *err) {
  fm_status st = fm_link_check(l, err);
  if (st)
    return st;
  fm_linkfe *fe = fm_linkfe_build(l, lists_wanted(l, 0), err);
  if (!fe)
    return err->status;
  double *lam = malloc((size_t)p * sizeof(double));
  if (!lam) {
    fm_linkfe_free(fe);
    return fm_fail(err, FM_ESYS, "out of memory");
  }
  /* buckled (a fit's trial pre-tension past the critical one): K itself has
   * a negative eigenvalue, which the inertia of K - s M at a tiny negative s
   * counts (a free hub's rigid rotation, at 0, is not counted) */
  long neg = 0;
  fm_error e2 = {0};
  st = fm_linkfe_count(fe, -1e-9 * fm_linkfe_lambda_scale(fe), &neg, &e2);
  if (st == FM_ESYS)
    st = fm_fail(err, FM_ESYS, "%s", e2.msg);
  else if (st || neg > 0)
    st = fm_fail(err, FM_EINPUT,
                 "the link is buckled: its static stiffness has %ld negative eigenvalue%s at "
                 "T0 = %g N (compression %.6g N)",
                 st ? 1L : neg, neg == 1 || st ? "" : "s", l->t0, fm_link_compression(l));
  if (!st)
    st = fm_linkfe_modes(fe, p, lam, NULL, NULL, err);
  for (int i = 0; !st && i < p; i++)
    hz[i] = sqrt(fmax(lam[i], 0.0)) / (2.0 * FM_PI);
  if (!st && lam[0] < -1e-9 * fabs(lam[p - 1]))
    st = fm_fail(err, FM_EINPUT, "the link is buckled (negative eigenvalue %.3g)", lam[0]);
  free(lam);
  fm_linkfe_free(fe);
  return st;
}

fm_status fm_run_link(const fm_link *l, int nmodes, fm_link_result **out, fm_error *err) {
  return fm_run_link_keep(l, nmodes, 0, out, err);
}

fm_status fm_run_link_keep(const fm_link *l, int nmodes, int vectors, fm_link_result **out,
                           fm_error *err) {
  *out = NULL;
  fm_status st = fm_link_check(l, err);
  if (st)
    return st;
  fm_link_result *r = calloc(1, sizeof *r);
  if (!r)
    return fm_fail(err, FM_ESYS, "out of memory");
  fm_linkfe *fe = NULL;
  double *lam = NULL, *om = NULL;
  r->nmodes = nmodes;
  r->compression = fm_link_compression(l);
  r->t0_crit = NAN;
  if (l->has_cable) {
    if ((st = fm_link_t0_critical(l, &r->t0_crit, err)))
      goto fail;
    if (l->t0 > 0.0 && !(l->t0 < r->t0_crit)) {
      double l0 = hypot(fm_link_length(l), l->d);
      char t0s[32], tcs[32];
      st = fm_fail(err, FM_EINPUT,
                   "pre-tension T0 = %s N buckles the link: its compression 2 T0 L/l0 = %.4g N "
                   "exceeds what it carries; the critical pre-tension is T0 = %s N "
                   "(compression %.6g N)",
                   fm_shortest(t0s, sizeof t0s, l->t0), r->compression,
                   fm_shortest(tcs, sizeof tcs, r->t0_crit),
                   2.0 * r->t0_crit * fm_link_length(l) / l0);
      goto fail;
    }
    if (l->t0 > 0.9 * r->t0_crit)
      warn(r, "pre-tension %g N is %.1f %% of the critical %.6g N: mode 1 is close to buckling",
           l->t0, 100.0 * l->t0 / r->t0_crit, r->t0_crit);
  }
  if (!(fe = fm_linkfe_build(l, lists_wanted(l, vectors), err))) {
    st = err->status;
    goto fail;
  }
  r->n = fe->n;
  r->nel = fe->nel;
  if (nmodes > fe->n) {
    st = fm_fail(err, FM_EINPUT, "%d modes asked of a model with %d DOFs", nmodes, fe->n);
    goto fail;
  }
  int p = nmodes < fe->n ? nmodes + 1 : nmodes;
  lam = malloc((size_t)p * sizeof(double));
  om = malloc((size_t)nmodes * sizeof(double));
  if (vectors && !(r->x = malloc((size_t)fe->n * (size_t)p * sizeof(double)))) {
    st = fm_fail(err, FM_ESYS, "out of memory for %d mode shapes of %d DOFs", p, fe->n);
    goto fail;
  }
  r->fe_hz = malloc((size_t)nmodes * sizeof(double));
  r->ex_hz = malloc((size_t)nmodes * sizeof(double));
  r->rel_diff = malloc((size_t)nmodes * sizeof(double));
  r->resid = malloc((size_t)nmodes * sizeof(double));
  if (!lam || !om || !r->fe_hz || !r->ex_hz || !r->rel_diff || !r->resid) {
    st = fm_fail(err, FM_ESYS, "out of memory for %d modes of %d DOFs", nmodes, fe->n);
    goto fail;
  }
  double *resid = malloc((size_t)p * sizeof *resid);
  if (!resid) {
    st = fm_fail(err, FM_ESYS, "out of memory");
    goto fail;
  }
  fm_linkfe_info info = {.resid = resid};
  st = fm_linkfe_modes(fe, p, lam, r->x, &info, err);
  memcpy(r->resid, resid, (size_t)nmodes * sizeof *resid);
  free(resid);
  if (st)
    goto fail;
  if (info.windows > 0)
    r->method = strcmp(info.start, "dense-dsygvx") == 0 ? "dense-dsygvx+subspace+slicing"
                : strcmp(info.start, "statics-subspace") == 0
                    ? "statics-subspace+slicing"
                    : "sparse-arpack-cholmod+subspace+slicing";
  else
    r->method = strcmp(info.start, "dense-dsygvx") == 0 ? "dense-dsygvx+subspace"
                : strcmp(info.start, "statics-subspace") == 0 ? "statics-subspace"
                                                              : "sparse-arpack-cholmod+subspace";
  if (!info.converged)
    warn(r, "the refinement stopped after %d sweeps short of its tolerance: the frequencies "
            "carry more than the round-off error", info.iterations);
  if (info.pdelta > 1e4)
    warn(r, "the compression amplifies the statics solve by %.3g (near buckling): its "
            "round-off grows as much",
         info.pdelta);

  /* rigid modes */
  r->nrigid_fe = 0;
  const int nrig = fm_link_rigid_modes(l);
  for (int j = 0; j < nmodes; j++) {
    int rigid = j < nrig; /* the free hub's rotation (fm_linkfe_modes puts it first) */
    r->nrigid_fe += rigid;
    r->fe_hz[j] = rigid ? 0.0 : sqrt(fmax(lam[j], 0.0)) / (2.0 * FM_PI);
    if (lam[j] < 0.0 && !rigid)
      warn(r, "mode %d has a negative eigenvalue %.3g: the link is unstable", j + 1, lam[j]);
  }
  /* exact */
  if ((st = fm_exact_modes(l, nmodes, om, &r->nrigid_ex, err)))
    goto fail;
  r->max_rel_diff = 0.0;
  for (int j = 0; j < nmodes; j++) {
    r->ex_hz[j] = om[j] / (2.0 * FM_PI);
    r->rel_diff[j] = r->ex_hz[j] > 0.0 ? (r->fe_hz[j] - r->ex_hz[j]) / r->ex_hz[j] : NAN;
    if (isfinite(r->rel_diff[j]))
      r->max_rel_diff = fmax(r->max_rel_diff, fabs(r->rel_diff[j]));
  }
  /* Sturm (FE) and Wittrick-Williams (exact) counts between mode nmodes and the next */
  r->sturm_fe = r->ww_count = -1;
  r->sturm_shift = NAN;
  if (p > nmodes && lam[nmodes] > lam[nmodes - 1] * (1.0 + 1e-8)) {
    r->sturm_shift = 0.5 * (lam[nmodes - 1] + lam[nmodes]);
    fm_error e2 = {0};
    if (fm_linkfe_count(fe, r->sturm_shift, &r->sturm_fe, &e2))
      warn(r, "Sturm count failed: %s", e2.msg);
    memset(&e2, 0, sizeof e2);
    if (fm_exact_count(l, sqrt(r->sturm_shift), &r->ww_count, &e2))
      warn(r, "Wittrick-Williams count failed: %s", e2.msg);
  } else
    warn(r, "mode %d and the next are (nearly) equal: no Sturm count between them", nmodes);
  r->checks_ok = r->sturm_fe == nmodes && r->ww_count == nmodes && r->nrigid_fe == r->nrigid_ex;
  for (int j = 0; j < nmodes; j++)
    if (!(r->resid[j] < 100.0))
      r->checks_ok = 0;
  if (r->sturm_fe >= 0 && r->sturm_fe != nmodes)
    warn(r, "Sturm count %ld below the shift, expected %d: a mode was missed", r->sturm_fe,
         nmodes);
  if (r->ww_count >= 0 && r->ww_count != nmodes)
    warn(r, "the exact model has %ld frequencies below the shift, the FE model %d: refine the "
            "mesh",
         r->ww_count, nmodes);
  if (r->nrigid_fe != r->nrigid_ex)
    warn(r, "FE rigid-body modes %d, exact %d", r->nrigid_fe, r->nrigid_ex);
  if (vectors) { /* the mesh, nmodes eigenvalues and vectors (the Sturm guard's dropped) */
    r->fe = fe;
    r->lambda = lam;
    fe = NULL;
    lam = NULL;
  }
  fm_linkfe_free(fe);
  free(lam);
  free(om);
  *out = r;
  return FM_OK;
fail:
  fm_linkfe_free(fe);
  free(lam);
  free(om);
  fm_link_result_free(r);
  return st ? st : FM_ESYS;
}

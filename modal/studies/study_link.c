/*
 * study_link.c -- the mesh-convergence study of an extended link
 * (fm_converge_link, fm_study.h): the link's one FE pipeline (fm_linkfe_new,
 * fm_linkfe_modes) on meshes that double every segment, against the exact
 * dynamic-stiffness frequencies (fm_exact_modes).  The bookkeeping (errors,
 * orders, round-off, recommendations) is fm_converge_finish's, shared with
 * the paper's study.
 */
#include "fm_study.h"

#include "fm_exact.h"
#include "fm_linkfe.h"
#include "fm_linkmodes.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

/* First-mesh counts: about n0 in all, spread as l's own counts, >= 1 each. */
static long first_mesh(const fm_link *l, long n0, long *c) {
  double e = 0.0;
  for (int s = 0; s < l->nseg; s++)
    e += (double)l->seg[s].elements;
  long tot = 0;
  for (int s = 0; s < l->nseg; s++) {
    c[s] = lround((double)n0 * (double)l->seg[s].elements / e);
    if (c[s] < 1)
      c[s] = 1;
    tot += c[s];
  }
  return tot;
}

fm_status fm_converge_link(const fm_link *l, long n0, long n1, int nmodes, double tol,
                           fm_progress_fn progress, void *ctx, fm_converge_result **out,
                           fm_error *err) {
  *out = NULL;
  fm_status st = fm_link_check(l, err);
  if (st)
    return st;
  if (n0 < 1 || n1 < n0 || n1 > FM_MAX_ELEMENTS)
    return fm_fail(err, FM_EINPUT, "mesh range must be 1 <= from <= to <= %ld (got %ld..%ld)",
                   FM_MAX_ELEMENTS, n0, n1);
  if (nmodes < 1)
    return fm_fail(err, FM_EINPUT, "modes must be at least 1 (got %d)", nmodes);
  long c0[FM_MAX_SEGMENTS];
  long tot0 = first_mesh(l, n0, c0);
  if (tot0 > n1)
    return fm_fail(err, FM_EINPUT,
                   "the first mesh has %ld elements (at least one per segment, %d segments), "
                   "above --to %ld",
                   tot0, l->nseg, n1);
  int nm = 0;
  for (long t = tot0; t <= n1; t *= 2)
    nm++;
  /* the finest mesh must fit before the coarse ones run (fm_linkfe_new checks
   * each mesh again, with its solve) */
  fm_link fine = *l;
  long nfine = 0;
  for (int s = 0; s < l->nseg; s++)
    nfine += fine.seg[s].elements = c0[s] << (nm - 1);
  char what[64];
  snprintf(what, sizeof what, "%ld elements (the study's finest mesh)", nfine);
  if ((st = fm_memory_check(fm_linkfe_bytes(&fine), what, err)))
    return st;
  fm_converge_result *r = fm_converge_result_new(nm, nmodes, tol);
  double *om = malloc((size_t)nmodes * sizeof *om), *lam = malloc((size_t)nmodes * sizeof *lam);
  double *est = malloc((size_t)nmodes * sizeof *est);
  fm_linkfe *fe = NULL;
  if (!r || !om || !lam || !est || !(r->seg0 = malloc((size_t)l->nseg * sizeof(long)))) {
    st = fm_fail(err, FM_ESYS, "out of memory");
    goto done;
  }
  r->reference = "dynamic stiffness";
  r->nseg = l->nseg;
  for (int s = 0; s < l->nseg; s++)
    r->seg0[s] = c0[s];
  /* before the exact solution (which would look for all nmodes first): the
   * first mesh must hold the modes, and the pre-tension must not buckle the
   * link (bad input, as modal refuses it) */
  {
    fm_link l0 = *l;
    for (int s = 0; s < l->nseg; s++)
      l0.seg[s].elements = c0[s];
    if (!(fe = fm_linkfe_build(&l0, 0, err))) {
      st = err->status;
      goto done;
    }
    int n0dof = fe->n;
    fm_linkfe_free(fe);
    fe = NULL;
    if (nmodes > n0dof) {
      st = fm_fail(err, FM_EINPUT, "modes must be in 1..%d for a first mesh of %ld elements",
                   n0dof, tot0);
      goto done;
    }
    if (l->has_cable && l->t0 > 0.0) {
      double tc = INFINITY;
      if ((st = fm_link_t0_critical(l, &tc, err)))
        goto done;
      if (!(l->t0 < tc)) {
        st = fm_fail(err, FM_EINPUT,
                     "pre-tension T0 = %g N buckles the link: the critical pre-tension is "
                     "T0 = %.6g N",
                     l->t0, tc);
        goto done;
      }
    }
  }
  int nrigid = 0;
  if ((st = fm_exact_modes(l, nmodes, om, &nrigid, err)))
    goto done;
  for (int j = 0; j < nmodes; j++)
    r->exact_hz[j] = j < nrigid ? 0.0 : om[j] / (2.0 * FM_PI);
  for (int i = 0; i < nm; i++) {
    fm_link li = *l;
    long tot = 0;
    for (int s = 0; s < l->nseg; s++)
      tot += li.seg[s].elements = c0[s] << i;
    if (!(fe = fm_linkfe_new(&li, err))) {
      st = err->status;
      goto done;
    }
    if (nmodes > fe->n) {
      st = fm_fail(err, FM_EINPUT, "modes must be in 1..%d for a first mesh of %ld elements", fe->n,
                   tot);
      goto done;
    }
    fm_linkfe_info info = {.est = est};
    if ((st = fm_linkfe_modes(fe, nmodes, lam, NULL, &info, err)))
      goto done;
    r->elements[i] = tot;
    double top = fabs(lam[nmodes - 1]);
    for (int j = 0; j < nmodes; j++) {
      size_t q = (size_t)i * (size_t)nmodes + (size_t)j;
      int rigid = j < nrigid && fabs(lam[j]) <= 1e-8 * top;
      r->hz[q] = rigid ? 0.0 : sqrt(fmax(lam[j], 0.0)) / (2.0 * FM_PI);
      r->floor[q] = 0.5 * est[j]; /* lambda relative -> frequency relative */
      /* the estimate of |FE - exact| / exact, as modal's err_total: Richardson
       * from the previous mesh (h doubled in every segment) with modal's safety
       * factor 1.25, plus the solver's part; none on the first mesh */
      r->est[q] = NAN;
      if (i > 0 && r->hz[q] > 0.0) {
        double prev = r->hz[q - (size_t)nmodes];
        r->est[q] = 1.25 * fabs(r->hz[q] - prev) / 15.0 / r->hz[q] + r->floor[q];
      }
    }
    fm_linkfe_free(fe);
    fe = NULL;
    if (progress)
      progress(ctx, i + 1, nm);
  }
  fm_converge_finish(r);
  *out = r;
  r = NULL;
done:
  fm_linkfe_free(fe);
  fm_converge_result_free(r);
  free(om);
  free(lam);
  free(est);
  return st;
}

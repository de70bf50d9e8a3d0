/*
 * gap.c -- the experimental-gap study (fm_gap.h): each effect alone on the
 * paper's four links, then the fitted combination, FE beside exact.
 */
#include "fm_gap.h"

#include "fm_exact.h"
#include "fm_linkmodes.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const char *const FM_GAP_CASE[FM_GAP_CASES] = {"steel_nocable", "steel_cable", "copper_nocable",
                                               "copper_cable"};

void fm_gap_result_free(fm_gap_result *r) {
  free(r);
}

/* The effects' steps (fm_gap.h). */
static const double T0_FRAC[] = {0.1, 0.3, 0.6, 0.9};
static const double KT[] = {1000.0, 100.0, 30.0, 10.0}; /* N m/rad */
static const double JM = 1e-4;                          /* kg m^2, Table 1's motor inertia */
static const double EY[] = {0.005, 0.010, 0.020};       /* m */
static const double EX[] = {0.010, 0.020};              /* m */

/* One row: FE and exact modes 1-2 of l. */
static fm_status row(fm_gap_case *c, const fm_link *l, fm_gap_effect e, double value, int level,
                     const char *label, fm_error *err) {
  fm_gap_row *r = &c->rows[c->nrows++];
  r->effect = e;
  r->value = value;
  r->level = level;
  snprintf(r->label, sizeof r->label, "%s", label);
  double om[2];
  int nrig = 0;
  fm_status st = fm_link_frequencies(l, 2, r->fe, err);
  if (st || (st = fm_exact_modes(l, 2, om, &nrig, err)))
    return st;
  r->exact_ok = 1;
  for (int j = 0; j < 2; j++) {
    r->ex[j] = om[j] / (2.0 * FM_PI);
    r->change[j] = 100.0 * (r->fe[j] - c->rows[0].fe[j]) / c->rows[0].fe[j];
    r->exact_ok &= fabs(r->fe[j] - r->ex[j]) <= FM_GAP_TOL * r->ex[j];
  }
  return FM_OK;
}

/* The fit of t0 and kt (cables, modes 1-2) or kt alone (no cable, mode 1). */
static fm_status fit_row(fm_gap_case *c, const fm_link *paper, fm_error *err) {
  fm_fit_problem p = fm_fit_problem_default();
  for (int j = 0; j < 2; j++)
    if (isfinite(c->measured[j])) {
      p.meas_hz[p.nmeas] = c->measured[j];
      p.mode[p.nmeas++] = j + 1;
    }
  if (p.nmeas == 0)
    return FM_OK;
  fm_link start = *paper;
  start.jm = JM;
  start.kt = 100.0;
  if (c->cable) {
    p.par[p.npar++] = FM_FIT_T0;
    start.t0 = 0.3 * c->t0_crit;
  }
  p.par[p.npar++] = FM_FIT_KT;
  p.lo[FM_FIT_KT] = 0.1;
  p.hi[FM_FIT_KT] = 1e5;
  fm_status st = fm_fit_link(&start, &p, &c->fit, err);
  if (st)
    return st;
  char lab[96];
  if (c->cable)
    snprintf(lab, sizeof lab, "fit: T0 = %.4g N, kt = %.4g N m/rad", c->fit.est[0], c->fit.est[1]);
  else
    snprintf(lab, sizeof lab, "fit: kt = %.4g N m/rad%s", c->fit.est[0],
             c->fit.at_bound[0] ? " (at its bound)" : "");
  return row(c, &c->fit.fitted, FM_GAP_FIT, NAN, 0, lab, err);
}

static fm_status run_case(fm_gap_case *c, const fm_link *base, fm_error *err) {
  fm_link paper = *base;
  long have = 0;
  for (int i = 0; i < paper.nseg; i++)
    have += paper.seg[i].elements;
  for (int i = 0; i < paper.nseg; i++) /* FM_GAP_ELEMENTS in all, by length share */
    paper.seg[i].elements = have == FM_GAP_ELEMENTS
                                ? paper.seg[i].elements
                                : (long)fmax(1.0, round(FM_GAP_ELEMENTS * paper.seg[i].length /
                                                        fm_link_length(&paper)));
  c->ei = paper.seg[0].ei;
  c->t0_crit = NAN;
  fm_status st;
  if (c->cable && (st = fm_link_t0_critical(&paper, &c->t0_crit, err)))
    return st;
  if ((st = row(c, &paper, FM_GAP_PAPER, NAN, 0, "paper's model", err)))
    return st;
  char lab[96];
  for (int i = 0; c->cable && isfinite(c->t0_crit) && i < 4; i++) {
    fm_link l = paper;
    l.t0 = T0_FRAC[i] * c->t0_crit;
    snprintf(lab, sizeof lab, "T0 = %.1f Tcr = %.4g N", T0_FRAC[i], l.t0);
    if ((st = row(c, &l, FM_GAP_T0, l.t0, i + 1, lab, err)))
      return st;
  }
  for (int i = 0; i < 4; i++) {
    fm_link l = paper;
    l.kt = KT[i];
    l.jm = JM;
    snprintf(lab, sizeof lab, "kt = %g N m/rad, jm = %g kg m^2", KT[i], JM);
    if ((st = row(c, &l, FM_GAP_KT, KT[i], i + 1, lab, err)))
      return st;
  }
  for (int i = 0; i < 3; i++) {
    fm_link l = paper;
    l.ey = EY[i];
    snprintf(lab, sizeof lab, "ey = %g mm", 1e3 * EY[i]);
    if ((st = row(c, &l, FM_GAP_EY, EY[i], i + 1, lab, err)))
      return st;
  }
  for (int i = 0; i < 2; i++) {
    fm_link l = paper;
    l.ex = EX[i];
    snprintf(lab, sizeof lab, "ex = %g mm", 1e3 * EX[i]);
    if ((st = row(c, &l, FM_GAP_EX, EX[i], i + 1, lab, err)))
      return st;
  }
  return fit_row(c, &paper, err);
}

fm_status fm_gap_study(const fm_link base[FM_GAP_CASES], const double measured[FM_GAP_CASES][2],
                       fm_gap_result **out, fm_error *err) {
  *out = NULL;
  fm_gap_result *r = calloc(1, sizeof *r);
  if (!r)
    return fm_fail(err, FM_ESYS, "out of memory");
  fm_status st = FM_OK;
  for (int k = 0; k < FM_GAP_CASES && !st; k++) {
    fm_gap_case *c = &r->c[k];
    snprintf(c->name, sizeof c->name, "%s", FM_GAP_CASE[k]);
    c->cable = strstr(c->name, "_cable") != NULL;
    if (base[k].has_cable != c->cable) {
      st = fm_fail(err, FM_EINPUT, "the %s link %s cables", c->name, c->cable ? "has no" : "has");
      break;
    }
    c->measured[0] = measured[k][0];
    c->measured[1] = measured[k][1];
    st = run_case(c, &base[k], err);
    for (int i = 0; i < c->nrows; i++)
      r->nflag += !c->rows[i].exact_ok;
  }
  if (st) {
    free(r);
    return st;
  }
  *out = r;
  return FM_OK;
}

/*
 * sweep_link.c -- parameter sweeps of an extended link (fm_study.h,
 * fm_lparam_*, fm_sweep_link): any deck quantity by its deck name, each
 * value run through the link's one analysis (fm_run_link: FE modes, exact
 * dynamic stiffness, checks), a value that buckles the link recorded in its
 * row rather than ending the sweep.
 */
#include "fm_study.h"

#include "fm_linkmodes.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

/* Every quantity: its section, key, unit (for labels) and whether it is
 * indexed ([point] and [segment] repeat). */
static const struct {
  const char *section, *key, *unit;
  int indexed;
} Q[FM_NLPARAM] = {
    [FM_LP_KT] = {"hub", "kt", "N m/rad", 0},
    [FM_LP_JM] = {"hub", "jm", "kg m#u2#d", 0},
    [FM_LP_T0] = {"cable", "pretension", "N", 0},
    [FM_LP_K] = {"cable", "k", "N/m", 0},
    [FM_LP_D] = {"cable", "D", "m", 0},
    [FM_LP_MP] = {"payload", "mass", "kg", 0},
    [FM_LP_JP] = {"payload", "inertia", "kg m#u2#d", 0},
    [FM_LP_EX] = {"payload", "offset_x", "m", 0},
    [FM_LP_EY] = {"payload", "offset_y", "m", 0},
    [FM_LP_PT_X] = {"point", "x", "m", 1},
    [FM_LP_PT_MASS] = {"point", "mass", "kg", 1},
    [FM_LP_PT_INERTIA] = {"point", "inertia", "kg m#u2#d", 1},
    [FM_LP_PT_K] = {"point", "k", "N/m", 1},
    [FM_LP_SEG_LENGTH] = {"segment", "length", "m", 1},
    [FM_LP_SEG_EI] = {"segment", "EI", "N m#u2#d", 1},
    [FM_LP_SEG_RHO] = {"segment", "rho", "kg/m", 1},
    [FM_LP_SEG_EA] = {"segment", "EA", "N", 1},
    [FM_LP_MPND] = {NULL, "Mp", "-", 0},
    [FM_LP_GAMMA] = {NULL, "Gamma_p", "-", 0},
    [FM_LP_KND] = {NULL, "K", "-", 0},
};

/* The paper's short names, as the paper's sweep spells them (case
 * sensitive: Mp and mp differ), and what they are on a link. */
static const struct {
  const char *name;
  fm_lparam_kind kind;
} LEGACY[] = {{"Mp", FM_LP_MPND},     {"Gamma_p", FM_LP_GAMMA}, {"K", FM_LP_KND},
              {"mp", FM_LP_MP},       {"Jp", FM_LP_JP},         {"k", FM_LP_K},
              {"D", FM_LP_D},         {"EI", FM_LP_SEG_EI},     {"rho", FM_LP_SEG_RHO},
              {"L", FM_LP_SEG_LENGTH}};

#define VALID                                                                                      \
  "Mp, Gamma_p, K, mp, Jp, k, D, EI, rho, L, hub.kt, hub.jm, cable.pretension, cable.k, "          \
  "cable.D, payload.mass, payload.inertia, payload.offset_x, payload.offset_y, "                   \
  "point[I].x, point[I].mass, point[I].inertia, point[I].k, segment[I].length, "                   \
  "segment[I].EI, segment[I].rho, segment[I].EA, link.length, link.EI, link.rho, link.EA"

static fm_status unknown(const char *name, fm_error *err) {
  char q[FM_QUOTE_SIZE];
  return fm_fail(err, FM_EINPUT, "unknown parameter '%s': expected " VALID " (I from 1)",
                 fm_quote(q, sizeof q, name));
}

fm_status fm_lparam_parse(const char *name, const fm_link *l, fm_lparam *p, fm_error *err) {
  memset(p, 0, sizeof *p);
  p->kind = FM_NLPARAM;
  for (size_t i = 0; i < sizeof LEGACY / sizeof LEGACY[0]; i++)
    if (!strcmp(name, LEGACY[i].name))
      p->kind = LEGACY[i].kind;
  if (p->kind == FM_NLPARAM && !strcasecmp(name, "Gamma_p"))
    p->kind = FM_LP_GAMMA;
  if (p->kind != FM_NLPARAM) {
    snprintf(p->name, sizeof p->name, "%s", name);
    if (p->kind >= FM_LP_SEG_LENGTH && l->nseg > 1) {
      char q[FM_QUOTE_SIZE];
      return fm_fail(err, FM_EINPUT,
                     "'%s' is defined for a uniform link, and this deck has %d segments: sweep "
                     "%s instead (payload.mass, payload.inertia, cable.k for Mp, Gamma_p, K)",
                     fm_quote(q, sizeof q, name), l->nseg,
                     p->kind <= FM_LP_SEG_EA ? "segment[I].EI, .rho or .length"
                                             : "the physical input");
    }
    goto check;
  }
  /* section[I].key or section.key, case-insensitive */
  char sec[16], key[16];
  const char *dot = strchr(name, '.'), *br = strchr(name, '[');
  size_t ls = (size_t)((br && dot && br < dot ? br : dot) - name);
  if (!dot || ls == 0 || ls >= sizeof sec || strlen(dot + 1) >= sizeof key)
    return unknown(name, err);
  memcpy(sec, name, ls);
  sec[ls] = '\0';
  snprintf(key, sizeof key, "%s", dot + 1);
  long idx = 0;
  if (br && br < dot) {
    char *end = NULL;
    if (!isdigit((unsigned char)br[1]))
      return unknown(name, err);
    idx = strtol(br + 1, &end, 10);
    if (end != dot - 1 || *end != ']')
      return unknown(name, err);
  }
  int link_alias = !strcasecmp(sec, "link");
  for (int k = 0; k < FM_NLPARAM && p->kind == FM_NLPARAM; k++) {
    if (!Q[k].section || strcasecmp(key, Q[k].key))
      continue;
    if (link_alias ? k >= FM_LP_SEG_LENGTH && k <= FM_LP_SEG_EA
                   : !strcasecmp(sec, Q[k].section) && (Q[k].indexed == (idx > 0)))
      p->kind = (fm_lparam_kind)k;
  }
  if (p->kind == FM_NLPARAM || (link_alias && idx > 0))
    return unknown(name, err);
  if (link_alias && l->nseg > 1) {
    char q[FM_QUOTE_SIZE];
    return fm_fail(err, FM_EINPUT, "'%s': this deck has %d segments; name one: segment[1..%d].%s",
                   fm_quote(q, sizeof q, name), l->nseg, l->nseg, Q[p->kind].key);
  }
  if (Q[p->kind].indexed && !link_alias) {
    int have = p->kind <= FM_LP_PT_K ? l->npts : l->nseg;
    if (idx > have) {
      char q[FM_QUOTE_SIZE];
      return fm_fail(err, FM_EINPUT, "'%s': the deck has %d [%s] section%s",
                     fm_quote(q, sizeof q, name), have, Q[p->kind].section, have == 1 ? "" : "s");
    }
    p->index = (int)idx - 1;
  }
  if (Q[p->kind].indexed)
    snprintf(p->name, sizeof p->name, "%s[%d].%s", Q[p->kind].section, p->index + 1,
             Q[p->kind].key);
  else
    snprintf(p->name, sizeof p->name, "%s.%s", Q[p->kind].section, Q[p->kind].key);
check:
  if ((p->kind == FM_LP_T0 || p->kind == FM_LP_K || p->kind == FM_LP_D || p->kind == FM_LP_KND) &&
      !l->has_cable)
    return fm_fail(err, FM_EINPUT, "sweeping %s needs a deck with a [cable] section", p->name);
  if (p->kind == FM_LP_JM && isinf(l->kt))
    return fm_fail(err, FM_EINPUT,
                   "sweeping %s needs a hub that turns ([hub] kt or type = free): a clamped hub "
                   "has no inertia of its own",
                   p->name);
  snprintf(p->label, sizeof p->label, "%s [%s]", p->name, Q[p->kind].unit);
  return FM_OK;
}

static double rho_l(const fm_link *l) {
  return l->seg[0].rho * fm_link_length(l);
}

double fm_lparam_get(const fm_link *l, const fm_lparam *p) {
  const double len = fm_link_length(l), l3 = len * len * len;
  const fm_point *pt = &l->pts[p->index];
  const fm_segment *sg = &l->seg[p->index];
  switch (p->kind) {
  case FM_LP_KT:
    return l->kt;
  case FM_LP_JM:
    return l->jm;
  case FM_LP_T0:
    return l->has_cable ? l->t0 : 0.0;
  case FM_LP_K:
    return l->has_cable ? l->k : 0.0;
  case FM_LP_D:
    return l->has_cable ? l->d : 0.0;
  case FM_LP_MP:
    return l->mp;
  case FM_LP_JP:
    return l->jp;
  case FM_LP_EX:
    return l->ex;
  case FM_LP_EY:
    return l->ey;
  case FM_LP_PT_X:
    return pt->x;
  case FM_LP_PT_MASS:
    return pt->mass;
  case FM_LP_PT_INERTIA:
    return pt->inertia;
  case FM_LP_PT_K:
    return pt->k;
  case FM_LP_SEG_LENGTH:
    return sg->length;
  case FM_LP_SEG_EI:
    return sg->ei;
  case FM_LP_SEG_RHO:
    return sg->rho;
  case FM_LP_SEG_EA:
    return sg->ea;
  case FM_LP_MPND:
    return l->mp / rho_l(l);
  case FM_LP_GAMMA:
    return l->jp / (rho_l(l) * len * len);
  case FM_LP_KND:
    return l->has_cable ? l->k * l3 / l->seg[0].ei : 0.0;
  default:
    return NAN;
  }
}

fm_status fm_lparam_set(const fm_link *l, const fm_lparam *p, double v, fm_link *out,
                        fm_error *err) {
  *out = *l;
  const double len = fm_link_length(l), l3 = len * len * len;
  fm_point *pt = &out->pts[p->index];
  fm_segment *sg = &out->seg[p->index];
  if (!isfinite(v))
    return fm_fail(err, FM_EINPUT, "%s = %g: must be finite", p->name, v);
  switch (p->kind) {
  case FM_LP_KT:
    out->kt = v;
    break;
  case FM_LP_JM:
    out->jm = v;
    break;
  case FM_LP_T0:
    out->t0 = v;
    break;
  case FM_LP_K:
  case FM_LP_KND: /* 0: no cables, as in the paper's sweep of K */
    out->k = p->kind == FM_LP_K ? v : v * l->seg[0].ei / l3;
    out->has_cable = v != 0.0;
    if (!out->has_cable)
      out->t0 = 0.0;
    break;
  case FM_LP_D:
    out->d = v;
    break;
  case FM_LP_MP:
    out->mp = v;
    break;
  case FM_LP_JP:
    out->jp = v;
    break;
  case FM_LP_EX:
    out->ex = v;
    break;
  case FM_LP_EY:
    out->ey = v;
    break;
  case FM_LP_PT_X:
    pt->x = v;
    break;
  case FM_LP_PT_MASS:
    pt->mass = v;
    break;
  case FM_LP_PT_INERTIA:
    pt->inertia = v;
    break;
  case FM_LP_PT_K:
    pt->k = v;
    break;
  case FM_LP_SEG_LENGTH: {
    /* the points go with the link: those on segment I stretch with it, those
     * beyond it move by the change (a point keeps its segment and its place
     * in it) */
    double a = 0.0;
    for (int s = 0; s < p->index; s++)
      a += l->seg[s].length;
    double b = a + sg->length, old = sg->length;
    sg->length = v;
    for (int q = 0; q < out->npts; q++) {
      double x = l->pts[q].x;
      if (x > b * (1.0 + 1e-12))
        out->pts[q].x = x + (v - old);
      else if (x > a)
        out->pts[q].x = a + (x - a) * v / old;
    }
    break;
  }
  case FM_LP_SEG_EI:
    sg->ei = v;
    break;
  case FM_LP_SEG_RHO:
    sg->rho = v;
    break;
  case FM_LP_SEG_EA:
    sg->ea = v;
    break;
  case FM_LP_MPND:
    out->mp = v * rho_l(l);
    break;
  case FM_LP_GAMMA:
    out->jp = v * rho_l(l) * len * len;
    break;
  default:
    return fm_fail(err, FM_EINPUT, "unknown parameter");
  }
  fm_error e2 = {0};
  if (fm_link_check(out, &e2))
    return fm_fail(err, FM_EINPUT, "%s = %g: %s", p->name, v, e2.msg);
  if (p->kind >= FM_LP_PT_X && p->kind <= FM_LP_PT_K &&
      !(pt->mass > 0.0 || pt->inertia > 0.0 || pt->k > 0.0))
    return fm_fail(err, FM_EINPUT, "%s = %g: point %d would have no mass, inertia or spring",
                   p->name, v, p->index + 1);
  return FM_OK;
}

fm_status fm_sweep_link(const fm_link *l, const fm_lparam *p, const double *values, int nv,
                        int nmodes, double tol, fm_progress_fn progress, void *ctx, double *fe_hz,
                        double *ex_hz, int *status, double *t0_crit, fm_error *err) {
  fm_link li;
  fm_status st;
  for (int i = 0; i < nv; i++) /* every value checked before any work */
    if ((st = fm_lparam_set(l, p, values[i], &li, err)))
      return st;
  for (int i = 0; i < nv; i++) {
    fm_lparam_set(l, p, values[i], &li, err);
    double *fe = fe_hz + (size_t)i * (size_t)nmodes, *ex = ex_hz + (size_t)i * (size_t)nmodes;
    fm_link_result *r = NULL;
    fm_error e2 = {0};
    /* a value that buckles the link (T0 at or past the critical pre-tension)
     * gets its row marked and the sweep goes on; anything else that stops
     * fm_run_link stops the sweep */
    t0_crit[i] = NAN;
    if (li.has_cable && li.t0 > 0.0) {
      if ((st = fm_link_t0_critical(&li, &t0_crit[i], &e2)))
        return fm_fail(err, st, "%s = %g: %s", p->name, values[i], e2.msg);
    }
    if (li.has_cable && li.t0 > 0.0 && !(li.t0 < t0_crit[i])) {
      status[i] = FM_SWEEP_BUCKLED;
      for (int j = 0; j < nmodes; j++)
        fe[j] = ex[j] = NAN;
      st = FM_OK;
    } else if ((st = fm_run_link(&li, nmodes, &r, &e2))) {
      return fm_fail(err, st, "%s = %g: %s", p->name, values[i], e2.msg);
    } else {
      for (int j = 0; j < nmodes; j++) {
        fe[j] = r->fe_hz[j];
        ex[j] = r->ex_hz[j];
      }
      t0_crit[i] = r->t0_crit;
      status[i] = r->checks_ok && r->max_rel_diff <= tol ? FM_SWEEP_OK : FM_SWEEP_CHECK_FAILED;
      fm_link_result_free(r);
    }
    if (progress)
      progress(ctx, i + 1, nv);
  }
  return FM_OK;
}

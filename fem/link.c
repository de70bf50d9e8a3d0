/* link.c -- the extended link model: construction from the paper's model,
 * derived quantities (length, axial coupling, compression), validation, the
 * payload's tip mass matrix and the cables' linearised stiffness
 * (fm_link.h). */
#include "fm_link.h"

#include <math.h>
#include <string.h>

fm_link fm_link_from_model(const fm_model *m) {
  fm_link l;
  memset(&l, 0, sizeof l);
  l.nseg = 1;
  l.seg[0].length = m->length;
  l.seg[0].ei = m->ei;
  l.seg[0].rho = m->rho;
  l.seg[0].ea = INFINITY;
  l.seg[0].elements = m->elements;
  l.kt = INFINITY;
  l.mp = m->mp;
  l.jp = m->jp;
  l.has_cable = m->has_cable;
  l.k = m->k;
  l.d = m->d;
  return l;
}

double fm_link_length(const fm_link *l) {
  double s = 0.0;
  for (int i = 0; i < l->nseg; i++)
    s += l->seg[i].length;
  return s;
}

int fm_link_axial(const fm_link *l) {
  int flexible = 0;
  for (int i = 0; i < l->nseg; i++)
    flexible |= isfinite(l->seg[i].ea);
  return flexible && (l->has_cable || l->ey != 0.0);
}

/* Unstretched-to-tip geometry: l0 = sqrt(L^2 + D^2), m. */
static double cable_l0(const fm_link *l) {
  return hypot(fm_link_length(l), l->d);
}

int fm_link_rigid_modes(const fm_link *l) {
  if (l->kt != 0.0)
    return 0;
  return fm_link_hub_mode(l);
}

int fm_link_hub_mode(const fm_link *l) {
  double ei = INFINITY;
  for (int s = 0; s < l->nseg; s++)
    ei = fmin(ei, l->seg[s].ei);
  if (!(l->kt < 1e-8 * ei / fm_link_length(l)))
    return 0;
  for (int p = 0; p < l->npts; p++)
    if (l->pts[p].k > 0.0)
      return 0;
  return 1;
}

double fm_link_compression(const fm_link *l) {
  if (!l->has_cable || !(l->t0 > 0.0))
    return 0.0;
  return 2.0 * l->t0 * fm_link_length(l) / cable_l0(l);
}

static int positive(double x) {
  return isfinite(x) && x > 0.0;
}
static int nonneg(double x) {
  return isfinite(x) && x >= 0.0;
}

fm_status fm_link_check(const fm_link *l, fm_error *err) {
  if (l->nseg < 1 || l->nseg > FM_MAX_SEGMENTS)
    return fm_fail(err, FM_EINPUT, "link: number of segments must be in 1..%d (got %d)",
                   FM_MAX_SEGMENTS, l->nseg);
  if (l->npts < 0 || l->npts > FM_MAX_POINTS)
    return fm_fail(err, FM_EINPUT, "link: number of points must be in 0..%d (got %d)",
                   FM_MAX_POINTS, l->npts);
  for (int i = 0; i < l->nseg; i++) {
    const fm_segment *s = &l->seg[i];
    if (!positive(s->length) || !positive(s->ei) || !positive(s->rho))
      return fm_fail(err, FM_EINPUT,
                     "segment %d: length, EI and rho must be finite and > 0 (got %g m, %g N m^2, "
                     "%g kg/m)",
                     i + 1, s->length, s->ei, s->rho);
    if (!(s->ea > 0.0)) /* INFINITY allowed: axially rigid */
      return fm_fail(err, FM_EINPUT, "segment %d: EA must be > 0 or infinite (got %g N)", i + 1,
                     s->ea);
    if (s->elements < 1 || s->elements > FM_MAX_ELEMENTS)
      return fm_fail(err, FM_EINPUT, "segment %d: elements must be in 1..%ld (got %ld)", i + 1,
                     FM_MAX_ELEMENTS, s->elements);
  }
  double len = fm_link_length(l), prev = 0.0;
  for (int i = 0; i < l->npts; i++) {
    const fm_point *p = &l->pts[i];
    if (!(isfinite(p->x) && p->x > 0.0 && p->x <= len * (1.0 + 1e-12)))
      return fm_fail(err, FM_EINPUT, "point %d: position must be in (0, L = %g] m (got %g)", i + 1,
                     len, p->x);
    if (p->x < prev)
      return fm_fail(err, FM_EINPUT, "point %d: positions must be ordered (%g m after %g m)", i + 1,
                     p->x, prev);
    if (!nonneg(p->mass) || !nonneg(p->inertia) || !nonneg(p->k))
      return fm_fail(err, FM_EINPUT,
                     "point %d: mass, inertia and spring must be finite and >= 0 (got %g kg, %g "
                     "kg m^2, %g N/m)",
                     i + 1, p->mass, p->inertia, p->k);
    prev = p->x;
  }
  if (!(l->kt >= 0.0)) /* INFINITY allowed: clamped */
    return fm_fail(err, FM_EINPUT, "hub stiffness kt must be >= 0 or infinite (got %g)", l->kt);
  if (!nonneg(l->jm))
    return fm_fail(err, FM_EINPUT, "hub inertia jm must be finite and >= 0 (got %g)", l->jm);
  if (!nonneg(l->friction))
    return fm_fail(err, FM_EINPUT, "hub friction must be finite and >= 0 (got %g N m s/rad)",
                   l->friction);
  if (!nonneg(l->mp) || !nonneg(l->jp))
    return fm_fail(err, FM_EINPUT,
                   "payload mass and inertia must be finite and >= 0 (got %g kg, %g kg m^2)", l->mp,
                   l->jp);
  if (!isfinite(l->ex) || !isfinite(l->ey))
    return fm_fail(err, FM_EINPUT, "payload offset must be finite (got ex = %g, ey = %g m)", l->ex,
                   l->ey);
  if (l->has_cable) {
    if (!positive(l->k) || !positive(l->d))
      return fm_fail(err, FM_EINPUT, "cable k and D must be finite and > 0 (got %g N/m, %g m)",
                     l->k, l->d);
    double l0 = cable_l0(l);
    if (!(nonneg(l->t0) && l->t0 < l->k * l0))
      return fm_fail(err, FM_EINPUT,
                     "cable pre-tension must be >= 0 and below k l0 = %g N (got %g N)", l->k * l0,
                     l->t0);
  }
  return FM_OK;
}

void fm_link_tip_mass(const fm_link *l, double mt[9]) {
  double m = l->mp, ex = l->ex, ey = l->ey;
  const double v[9] = {
      m, 0.0, -m * ey, 0.0, m, m * ex, -m * ey, m * ex, m * (ex * ex + ey * ey) + l->jp};
  memcpy(mt, v, sizeof v);
}

/* Cable j anchored at (0, y) on the hub bar: with l0 = sqrt(L^2 + y^2) and
 * q = (u_L, w_L, theta_0), the length's gradient at q = 0 is
 *   g = (L, -y, y L) / l0
 * and its Hessian is v v^T / l0^3 - diag(0, 0, y^2 / l0), v = (y, L, y^2)
 * (the anchor's second-order path (-y theta, -y theta^2/2) gives the last
 * term).  V_j = k/2 (l_j - l_n)^2 has the Hessian k g g^T + k (l0 - l_n)
 * Hess l, and k (l0 - l_n) = t0. */
void fm_link_cable_stiffness(const fm_link *l, double kc[9]) {
  memset(kc, 0, 9 * sizeof *kc);
  if (!l->has_cable)
    return;
  double len = fm_link_length(l), l0 = cable_l0(l), t0 = l->t0 > 0.0 ? l->t0 : 0.0;
  int ncab = t0 > 0.0 ? 2 : 1; /* t0 = 0: only the +D cable is taut */
  for (int j = 0; j < ncab; j++) {
    double y = j == 0 ? l->d : -l->d;
    double g[3] = {len / l0, -y / l0, y * len / l0}, v[3] = {y, len, y * y};
    for (int r = 0; r < 3; r++)
      for (int c = r; c < 3; c++)
        kc[3 * r + c] += l->k * g[r] * g[c] + t0 * v[r] * v[c] / (l0 * l0 * l0);
    kc[8] -= t0 * y * y / l0;
  }
  for (int r = 1; r < 3; r++) /* exactly symmetric */
    for (int c = 0; c < r; c++)
      kc[3 * r + c] = kc[3 * c + r];
}

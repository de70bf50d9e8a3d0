/* exact.c -- the Wittrick-Williams count and the exact natural frequencies
 * of an extended link (fm_exact.h): the link cut into pieces (segment ends,
 * point positions), each piece subdivided for the frequency at hand so that
 * every sub-member's clamped-clamped count J0 is zero, the global dynamic
 * stiffness assembled and its inertia taken from an LDL^T (banded, or
 * Bunch-Kaufman where the band's would not be stable: fm_inertia.h).  Roots
 * are bracketed and then bisected on the count alone: slower than Brent on a
 * determinant, but it cannot skip or merge distinct roots. */
#include "fm_exact.h"
#include "fm_inertia.h"

#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define CC1 4.7300407448627040 /* first root of cos x cosh x = 1 (clamped-clamped) */
#define MAX_PIECES (FM_MAX_SEGMENTS + FM_MAX_POINTS)
/* above this many DOFs the count tries the banded LDL^T first (fm_inertia.h) */
#define FM_EXACT_BANDED_MIN 64

/* One piece of the link between two nodes, and what sits at its far node. */
typedef struct {
  double h;                /* length, m */
  int seg;                 /* segment it belongs to */
  double mass, inertia, k; /* lumped at the far node: kg, kg m^2, N/m */
} piece;

typedef struct {
  const fm_link *l;
  double n; /* axial compression, N */
  int ax;   /* axial DOFs present */
  int npc;  /* pieces */
  piece pc[MAX_PIECES];
  double mt[9];           /* payload on (u_L, w_L, theta_L) */
  double kc[9];           /* cables on (u_L, w_L, theta_0) */
  int ppc[FM_MAX_POINTS]; /* the piece at whose far node each point sits */
  int real_s;             /* 1: the parameter omega is s = omega real (lambda =
                             -omega^2: fm_exact_real_axis), 0: s = i omega */
  double eta;             /* hysteretic loss factor of EI (0: undamped;
                             fm_exact_harmonic_damped, s = i omega only) */
} ctx;

/* Cut the link at segment ends and at points; points within 1e-12 L of a
 * node are lumped on it. */
static void layout(const fm_link *l, double n, ctx *c) {
  double len = fm_link_length(l), tol = 1e-12 * len, xa = 0.0;
  c->l = l;
  c->n = n;
  c->ax = fm_link_axial(l);
  c->real_s = 0;
  c->eta = 0.0;
  c->npc = 0;
  fm_link_tip_mass(l, c->mt);
  fm_link_cable_stiffness(l, c->kc);
  int ip = 0;
  for (int i = 0; i < l->nseg; i++) {
    double xb = xa + l->seg[i].length, pos = xa;
    for (; ip < l->npts && l->pts[ip].x < xb - tol; ip++) {
      const fm_point *p = &l->pts[ip];
      if (!(c->npc > 0 && p->x - pos <= tol)) {
        c->pc[c->npc++] = (piece){p->x - pos, i, 0.0, 0.0, 0.0};
        pos = p->x;
      }
      piece *q = &c->pc[c->npc - 1];
      c->ppc[ip] = c->npc - 1;
      q->mass += p->mass;
      q->inertia += p->inertia;
      q->k += p->k;
    }
    c->pc[c->npc++] = (piece){xb - pos, i, 0.0, 0.0, 0.0};
    for (; ip < l->npts && (l->pts[ip].x <= xb + tol || i == l->nseg - 1); ip++) {
      piece *q = &c->pc[c->npc - 1];
      c->ppc[ip] = c->npc - 1;
      q->mass += l->pts[ip].mass;
      q->inertia += l->pts[ip].inertia;
      q->k += l->pts[ip].k;
    }
    xa = xb;
  }
}

/* Sub-members of a piece at omega (fm_exact.h: J0 = 0, alpha h <= 4); 0 if
 * beyond any reasonable count. */
static long subdivide(const ctx *c, const piece *p, double omega) {
  const fm_segment *s = &c->l->seg[p->seg];
  double hmax = INFINITY, n = c->n;
  if (omega > 0.0)
    hmax = fmin(hmax, pow(0.4 * pow(CC1, 4) * s->ei / (s->rho * omega * omega), 0.25));
  if (n > 0.0)
    hmax = fmin(hmax, FM_PI * sqrt(2.0 * s->ei / n));
  if (n < 0.0) {
    double r = sqrt(n * n + 4.0 * s->ei * s->rho * omega * omega);
    hmax = fmin(hmax, 4.0 / sqrt((r - n) / (2.0 * s->ei)));
  }
  if (c->ax && isfinite(s->ea) && omega > 0.0)
    hmax = fmin(hmax, 0.8 * FM_PI / (omega * sqrt(s->rho / s->ea)));
  double q = ceil(p->h / hmax);
  if (!(q < 1e7))
    return 0;
  return q < 1.0 ? 1 : (long)q;
}

static void add(double *a, int ld, int i, int j, double v) {
  if (i >= 0 && j >= 0)
    a[(size_t)i + (size_t)j * (size_t)ld] += v;
}

/* A DOF of the assembly as a combination of the solver's DOFs: the far node
 * of a short member is carried relative to its near node (below). */
typedef struct {
  int n;
  int d[8];
  double c[8];
} xdof;

static xdof xd(int d) {
  return d >= 0 ? (xdof){1, {d}, {1.0}} : (xdof){0, {0}, {0.0}};
}

/* a + s b (terms beyond 8 cannot occur: at most two short members in a row
 * are merged this way, see is_short) */
static xdof xd_axpy(xdof a, double s, xdof b) {
  for (int k = 0; k < b.n && a.n < 8; k++) {
    a.d[a.n] = b.d[k];
    a.c[a.n++] = s * b.c[k];
  }
  return a;
}

static void add_x(double *a, int ld, xdof i, xdof j, double v) {
  for (int p = 0; p < i.n; p++)
    for (int q = 0; q < j.n; q++)
      add(a, ld, i.d[p], j.d[q], i.c[p] * j.c[q] * v);
}

/* A member so short that its stiffness (EI/h^3) would swamp the rest in
 * double precision: the link's length over h above 20 (a stiffness ratio
 * 8000), and its dynamic and axial terms past their first order negligible
 * ((alpha h)^4 and N h^2/EI below 1e-8). */
static int is_short(const fm_segment *s, double h, double len, double omega, double n) {
  double a4 = s->rho * omega * omega * h * h * h * h / s->ei;
  return h * 20.0 < len && a4 < 1e-8 && fabs(n) * h * h / s->ei < 1e-8;
}

/* Fill the global dynamic stiffness at omega into a (nd x nd, zeroed); with
 * c->real_s at s = omega real, lambda = -omega^2 (the members' hyperbolic and
 * trigonometric functions stay real, and the sub-division for |lambda| only
 * bounds their conditioning: there is no root below to avoid).
 *
 * A short member (is_short) from node a to node b is assembled in the
 * relative DOFs dw = w_b - w_a - h theta_a, dt = theta_b - theta_a (a unit
 * triangular congruence: the inertia, hence the count, is unchanged).  Its
 * rigid motion costs no elastic energy, so the static stiffness lands on
 * (dw, dt) alone, exactly, as the cantilever's EI/h^3 [12 -6h; -6h 4h^2];
 * its first-order terms -omega^2 M - N G (the consistent mass and geometric
 * stiffness, exact to the neglected orders) and everything else at node b
 * go through the combinations, with no large entry to cancel.  Assembled
 * directly, a 1e-7 m member's 1e21 N/m against the link's ~1 N/m lost every
 * digit and counted a negative static eigenvalue. */
/* Where the response's quantities sit in the assembly (fm_exact_harmonic). */
typedef struct {
  int th0;              /* theta_0, -1 when clamped */
  int ul;               /* u at the tip, -1 when not axial */
  xdof wl, tl;          /* w and theta at the tip */
  xdof wpc[MAX_PIECES]; /* w at each piece's far node */
  xdof m0[4];           /* the first sub-member's (w_0, theta_0, w_h, theta_h) */
  double h0;            /* its length, m */
  int seg0;             /* its segment */
} dofmap;

/* ai: NULL, or (c->eta != 0) the imaginary part of the damped assembly
 * (zeroed, nd x nd): the members' bending terms times i eta, nothing else. */
static void assemble(const ctx *c, const long *nsub, double omega, double kt, double *a,
                     double *ai, int nd, dofmap *map) {
  const fm_link *l = c->l;
  double w2 = c->real_s ? -(omega * omega) : omega * omega, len = fm_link_length(l);
  int dof = 0, th0 = -1;
  if (isfinite(kt)) {
    th0 = dof++;
    add(a, nd, th0, th0, kt - w2 * l->jm);
  }
  xdof wp = xd(-1), tp = xd(th0); /* the near node (root: w, u fixed) */
  int up = -1;
  for (int i = 0; i < c->npc; i++) {
    const piece *p = &c->pc[i];
    const fm_segment *s = &l->seg[p->seg];
    double h = p->h / (double)nsub[i];
    /* the sub-members of a piece are alike: their matrices are made once */
    double kb[16], kr[4];
    double complex kz[16];
    int got_b = 0, got_z = 0, got_r = 0;
    for (long j = 0; j < nsub[i]; j++) {
      int w = dof++, t = dof++, u = up;
      if (c->ax && isfinite(s->ea))
        u = dof++;
      xdof wb = xd(w), tb = xd(t);
      const xdof wa = wp, ta = tp;
      if (is_short(s, h, len, omega, c->n) && wp.n + tp.n + 1 <= 8) {
        double k0 = s->ei / (h * h * h);
        add(a, nd, w, w, 12.0 * k0);
        add(a, nd, w, t, -6.0 * h * k0);
        add(a, nd, t, w, -6.0 * h * k0);
        add(a, nd, t, t, 4.0 * h * h * k0);
        if (ai) { /* EI (1 + i eta): the static (bending) part only */
          add(ai, nd, w, w, c->eta * 12.0 * k0);
          add(ai, nd, w, t, c->eta * -6.0 * h * k0);
          add(ai, nd, t, w, c->eta * -6.0 * h * k0);
          add(ai, nd, t, t, c->eta * 4.0 * h * h * k0);
        }
        wb = xd_axpy(xd_axpy(xd(w), 1.0, wp), h, tp);
        tb = xd_axpy(xd(t), 1.0, tp);
        const double cm = s->rho * h / 420.0, cg = 1.0 / (30.0 * h), h2 = h * h;
        const double m0[16] = {156, 22 * h, 54,  -13 * h, 22 * h,  4 * h2,  13 * h,  -3 * h2,
                               54,  13 * h, 156, -22 * h, -13 * h, -3 * h2, -22 * h, 4 * h2};
        const double g0[16] = {36,  3 * h,  -36, 3 * h,  3 * h, 4 * h2, -3 * h, -h2,
                               -36, -3 * h, 36,  -3 * h, 3 * h, -h2,    -3 * h, 4 * h2};
        const xdof id[4] = {wp, tp, wb, tb};
        for (int r = 0; r < 4; r++)
          for (int q = 0; q < 4; q++)
            add_x(a, nd, id[r], id[q], -w2 * cm * m0[4 * r + q] - c->n * cg * g0[4 * r + q]);
      } else if (ai) {
        if (!got_z) {
          fm_exact_beam_member_damped(s->ei, s->rho, c->n, h, omega, c->eta, kz);
          got_z = 1;
        }
        const xdof id[4] = {wp, tp, wb, tb};
        for (int r = 0; r < 4; r++)
          for (int q = 0; q < 4; q++) {
            add_x(a, nd, id[r], id[q], creal(kz[4 * r + q]));
            add_x(ai, nd, id[r], id[q], cimag(kz[4 * r + q]));
          }
      } else {
        if (!got_b) {
          if (c->real_s)
            fm_exact_beam_member_real(s->ei, s->rho, c->n, h, omega, kb);
          else
            fm_exact_beam_member(s->ei, s->rho, c->n, h, omega, kb);
          got_b = 1;
        }
        const xdof id[4] = {wp, tp, wb, tb};
        for (int r = 0; r < 4; r++)
          for (int q = 0; q < 4; q++)
            add_x(a, nd, id[r], id[q], kb[4 * r + q]);
      }
      if (c->ax && isfinite(s->ea)) {
        if (!got_r) {
          if (c->real_s)
            fm_exact_rod_member_real(s->ea, s->rho, h, omega, kr);
          else
            fm_exact_rod_member(s->ea, s->rho, h, omega, kr);
          got_r = 1;
        }
        const int iu[2] = {up, u};
        for (int r = 0; r < 2; r++)
          for (int q = 0; q < 2; q++)
            add(a, nd, iu[r], iu[q], kr[2 * r + q]);
      } else if (c->ax) { /* axially rigid: moves with its near end */
        add(a, nd, u, u, -w2 * s->rho * h);
      }
      if (map && i == 0 && j == 0) {
        map->m0[0] = wa;
        map->m0[1] = ta;
        map->m0[2] = wb;
        map->m0[3] = tb;
        map->h0 = h;
        map->seg0 = p->seg;
      }
      wp = wb;
      tp = tb;
      up = u;
    }
    if (map)
      map->wpc[i] = wp; /* the piece's far node (pieces end at the points) */
    add_x(a, nd, wp, wp, p->k - w2 * p->mass);
    add(a, nd, up, up, -w2 * p->mass);
    add_x(a, nd, tp, tp, -w2 * p->inertia);
  }
  if (map) {
    map->th0 = th0;
    map->ul = c->ax ? up : -1;
    map->wl = wp;
    map->tl = tp;
  }
  const xdof ul = xd(c->ax ? up : -1);
  const xdof it[3] = {ul, wp, tp}, ic[3] = {ul, wp, xd(th0)};
  for (int r = 0; r < 3; r++)
    for (int q = 0; q < 3; q++) {
      add_x(a, nd, it[r], it[q], -w2 * c->mt[3 * r + q]);
      add_x(a, nd, ic[r], ic[q], c->kc[3 * r + q]);
    }
}

/* Number of negative eigenvalues of K(omega) (= the W-W count, J0 = 0),
 * with the hub spring kt (may differ from the link's for the static check). */
/* Sub-members of each piece at omega and the assembly's size. */
static fm_status plan(const ctx *c, double omega, double kt, long *nsub, int *ndofs,
                      fm_error *err) {
  long members = 0, flex = 0;
  for (int i = 0; i < c->npc; i++) {
    nsub[i] = subdivide(c, &c->pc[i], omega);
    if (nsub[i] == 0)
      return fm_fail(err, FM_ENUM, "exact count: omega = %g rad/s needs too many sub-members",
                     omega);
    members += nsub[i];
    if (c->ax && isfinite(c->l->seg[c->pc[i].seg].ea))
      flex += nsub[i];
  }
  long nd = (isfinite(kt) ? 1 : 0) + 2 * members + flex;
  if (nd > FM_EXACT_MAX_DOFS)
    return fm_fail(err, FM_ENUM,
                   "exact count: omega = %g rad/s needs %ld DOFs (> %d): frequency too high for "
                   "the dense count",
                   omega, nd, FM_EXACT_MAX_DOFS);
  *ndofs = (int)nd;
  return FM_OK;
}

static fm_status negcount(const ctx *c, double omega, double kt, long *neg, fm_error *err) {
  long nsub[MAX_PIECES];
  int n = 0;
  fm_status st = plan(c, omega, kt, nsub, &n, err);
  if (st)
    return st;
  double *a = calloc((size_t)n * (size_t)n, sizeof *a);
  if (!a)
    return fm_fail(err, FM_ESYS, "exact count: out of memory (%d DOFs)", n);
  assemble(c, nsub, omega, kt, a, NULL, n, NULL);
  /* a chain of members: banded but for theta_0 and the rigid segments' u */
  int rc = n > FM_EXACT_BANDED_MIN ? fm_inertia_banded(a, n, neg) : 1;
  if (rc < 0)
    st = fm_fail(err, FM_ESYS, "exact count: out of memory (%d DOFs)", n);
  else if (rc > 0) {
    fm_error e;
    if ((st = fm_inertia_dense(a, n, neg, &e)))
      st = fm_fail(err, st, "exact count at omega = %g rad/s: %s", omega, e.msg);
  }
  free(a);
  return st;
}

int fm_exact_nrigid(const fm_link *l) {
  if (l->kt != 0.0)
    return 0;
  for (int i = 0; i < l->npts; i++)
    if (l->pts[i].k > 0.0)
      return 0;
  return 1;
}

/* Smallest EI / (largest rho L^4): the link's frequency scale squared. */
static double omega_ref(const fm_link *l) {
  double ei = INFINITY, rho = 0.0, len = fm_link_length(l);
  for (int i = 0; i < l->nseg; i++) {
    ei = fmin(ei, l->seg[i].ei);
    rho = fmax(rho, l->seg[i].rho);
  }
  return sqrt(ei / (rho * len * len * len * len));
}

/* Check the inputs, lay the link out and check K(0) is positive definite
 * (a free hub replaced by a spring 1e-6 EI/L, which only the rigid mode
 * feels). */
static fm_status prepare(const fm_link *l, double n_comp, ctx *c, fm_error *err) {
  fm_status st = fm_link_check(l, err);
  if (st)
    return st;
  if (!isfinite(n_comp))
    return fm_fail(err, FM_EINPUT, "exact: axial force must be finite (got %g N)", n_comp);
  layout(l, n_comp, c);
  double ei = INFINITY;
  for (int i = 0; i < l->nseg; i++)
    ei = fmin(ei, l->seg[i].ei);
  double kt = l->kt == 0.0 ? 1e-6 * ei / fm_link_length(l) : l->kt;
  long neg = 0;
  st = negcount(c, 0.0, kt, &neg, err);
  if (st)
    return st;
  if (neg > 0)
    return fm_fail(err, FM_ENUM,
                   "exact: the link is unstable under the axial compression N = %g N (the static "
                   "stiffness has %ld negative eigenvalues)",
                   n_comp, neg);
  return FM_OK;
}

/* Rotary inertia of the whole link about the hub, kg m^2: what a rigid
 * rotation moves (the hub, the segments, the points, the offset payload). */
static double hub_inertia(const fm_link *l) {
  double j = l->jm, x = 0.0, len = fm_link_length(l);
  for (int i = 0; i < l->nseg; i++) {
    double b = x + l->seg[i].length;
    j += l->seg[i].rho * (b * b * b - x * x * x) / 3.0;
    x = b;
  }
  for (int i = 0; i < l->npts; i++)
    j += l->pts[i].mass * l->pts[i].x * l->pts[i].x + l->pts[i].inertia;
  return j + l->mp * ((len + l->ex) * (len + l->ex) + l->ey * l->ey) + l->jp;
}

/* A hub so nearly free (fm_link_hub_mode, kt > 0) that K is singular to
 * round-off: the link is solved free, and its rigid mode becomes the hub
 * mode omega^2 = kt / J (first order in kt; the neglected terms are below
 * 1e-8 of the rest by the definition). */
static int nearly_free(const fm_link *l, fm_link *free_link, double *omega_hub) {
  if (!(l->kt > 0.0) || !fm_link_hub_mode(l))
    return 0;
  *free_link = *l;
  free_link->kt = 0.0;
  *omega_hub = sqrt(l->kt / hub_inertia(l));
  return 1;
}

fm_status fm_exact_count_force(const fm_link *l, double n_comp, double w, long *count,
                               fm_error *err) {
  fm_link lf;
  double wh;
  if (nearly_free(l, &lf, &wh)) {
    fm_status st = fm_exact_count_force(&lf, n_comp, w, count, err);
    if (!st && w <= wh && *count > 0)
      (*count)--;
    return st;
  }
  ctx *c = malloc(sizeof *c);
  if (!c)
    return fm_fail(err, FM_ESYS, "exact count: out of memory");
  fm_status st = prepare(l, n_comp, c, err);
  if (!st && !(w < INFINITY))
    st = fm_fail(err, FM_EINPUT, "exact count: omega must be finite (got %g)", w);
  if (!st) {
    *count = 0;
    if (w > 0.0)
      st = negcount(c, w, l->kt, count, err);
  }
  free(c);
  return st;
}

fm_status fm_exact_count(const fm_link *l, double w, long *count, fm_error *err) {
  return fm_exact_count_force(l, fm_link_compression(l), w, count, err);
}

/* Roots numbered (clo, chi] lie in (lo, hi); store those numbered < nmodes.
 * Split by the count until one root is left, then bisect on the count. */
static fm_status isolate(const ctx *c, double lo, long clo, double hi, long chi, int nmodes,
                         double *omega, fm_error *err, int depth) {
  if (chi <= clo || clo >= nmodes)
    return FM_OK;
  if (chi - clo > 1) {
    if (hi - lo <= 4.0 * DBL_EPSILON * hi) { /* a multiple root */
      for (long i = clo; i < chi && i < nmodes; i++)
        omega[i] = 0.5 * (lo + hi);
      return FM_OK;
    }
    if (depth > 400)
      return fm_fail(err, FM_ENUM, "exact: %ld roots in omega = [%.17g, %.17g] not separated",
                     chi - clo, lo, hi);
    double mid = 0.5 * (lo + hi);
    long cm = 0;
    fm_status st = negcount(c, mid, c->l->kt, &cm, err);
    if (st)
      return st;
    if (cm < clo || cm > chi)
      return fm_fail(err, FM_ENUM, "exact: root count not monotone near omega = %.17g rad/s", mid);
    st = isolate(c, lo, clo, mid, cm, nmodes, omega, err, depth + 1);
    return st ? st : isolate(c, mid, cm, hi, chi, nmodes, omega, err, depth + 1);
  }
  for (int it = 0; it < 1200 && hi - lo > 2.0 * DBL_EPSILON * hi; it++) {
    double mid = 0.5 * (lo + hi);
    long cm = 0;
    fm_status st = negcount(c, mid, c->l->kt, &cm, err);
    if (st)
      return st;
    if (cm < clo || cm > chi)
      return fm_fail(err, FM_ENUM, "exact: root count not monotone near omega = %.17g rad/s", mid);
    if (cm > clo)
      hi = mid;
    else
      lo = mid;
  }
  omega[clo] = 0.5 * (lo + hi);
  return FM_OK;
}

fm_status fm_exact_modes_force(const fm_link *l, double n_comp, int nmodes, double *omega,
                               int *nrigid, fm_error *err) {
  if (nmodes < 1)
    return fm_fail(err, FM_EINPUT, "exact: number of modes must be >= 1 (got %d)", nmodes);
  fm_link lf;
  double wh;
  if (nearly_free(l, &lf, &wh)) {
    fm_status st = fm_exact_modes_force(&lf, n_comp, nmodes, omega, nrigid, err);
    if (!st) {
      omega[0] = wh;
      if (nrigid)
        *nrigid = 0;
    }
    return st;
  }
  ctx *c = malloc(sizeof *c);
  if (!c)
    return fm_fail(err, FM_ESYS, "exact: out of memory");
  fm_status st = prepare(l, n_comp, c, err);
  if (st)
    goto done;
  int nr = fm_exact_nrigid(l);
  for (int i = 0; i < nr && i < nmodes; i++)
    omega[i] = 0.0;
  double lo = 0.0, hi = omega_ref(l) / 8.0;
  long clo = nr;
  for (int k = 0; clo < nmodes; k++) {
    long chi = 0;
    if (k > 2000 || !(hi < DBL_MAX / 4)) {
      st = fm_fail(err, FM_ENUM, "exact: found only %ld of %d modes below %g rad/s", clo, nmodes,
                   lo);
      goto done;
    }
    st = negcount(c, hi, l->kt, &chi, err);
    if (st)
      goto done;
    if (chi < clo) {
      st = fm_fail(err, FM_ENUM,
                   "exact: root count %ld below %ld (rigid modes or lower roots) at omega = %g "
                   "rad/s",
                   chi, clo, hi);
      goto done;
    }
    st = isolate(c, lo, clo, hi, chi, nmodes, omega, err, 0);
    if (st)
      goto done;
    lo = hi;
    clo = chi;
    hi *= 2.0;
  }
  if (nrigid)
    *nrigid = nr;
done:
  free(c);
  return st;
}

fm_status fm_exact_modes(const fm_link *l, int nmodes, double *omega, int *nrigid, fm_error *err) {
  return fm_exact_modes_force(l, fm_link_compression(l), nmodes, omega, nrigid, err);
}

/* x^T u for a combination of the solver's DOFs. */
static double xdot(xdof x, const double *u) {
  double s = 0.0;
  for (int k = 0; k < x.n; k++)
    s += x.c[k] * u[x.d[k]];
  return s;
}

/* K(0) r on the free DOFs, r the rigid rotation (w = x, theta = 1, u = 0,
 * theta_0 = 1) of the whole link, per unit angle: the forces a turned but
 * undeformed link needs in the hub frame (fm_exact_harmonic_load's
 * hub_acc).  Only the ends and the springs are left: the beam-columns'
 * internal end forces cancel node by node, leaving -N on w_L (the
 * compression turned with the link); the cables' kc (0, L, 1) on (u_L, w_L);
 * the ground springs k x on their points. */
static void rigid_static_force(const ctx *c, const dofmap *map, double *f, double theta) {
  const fm_link *l = c->l;
  double len = fm_link_length(l), fw = -c->n, fu = 0.0;
  fw += c->kc[3] * 0.0 + c->kc[4] * len + c->kc[5];
  fu += c->kc[1] * len + c->kc[2];
  for (int k = 0; k < map->wl.n; k++)
    f[map->wl.d[k]] += map->wl.c[k] * fw * theta;
  if (c->ax && map->ul >= 0)
    f[map->ul] += fu * theta;
  double xa = 0.0;
  for (int i = 0; i < c->npc; i++) {
    xa += c->pc[i].h;
    for (int k = 0; k < map->wpc[i].n; k++)
      f[map->wpc[i].d[k]] += map->wpc[i].c[k] * c->pc[i].k * xa * theta;
  }
}

/* The state's amplitudes (all but the root moment) from the solution f. */
static void extract(const fm_link *l, const ctx *c, const dofmap *map, const double *f,
                    fm_exact_state *out) {
  out->theta0 = map->th0 >= 0 ? f[map->th0] : 0.0;
  out->w_tip = xdot(map->wl, f);
  out->theta_tip = xdot(map->tl, f);
  out->u_tip = c->ax && map->ul >= 0 ? f[map->ul] : 0.0;
  out->npts = l->npts;
  for (int i = 0; i < l->npts; i++)
    out->w_pt[i] = xdot(map->wpc[c->ppc[i]], f);
}

/* The response at s = i omega (real_s 0) or s = omega real (real_s 1);
 * eta > 0 (s = i omega only): hysteretic, the complex solution's parts in
 * *out and *im (im NULL when eta = 0). */
static fm_status harmonic(const fm_link *l, double omega, int real_s, double eta,
                          const fm_exact_load *q, fm_exact_state *out, fm_exact_state *im,
                          fm_error *err) {
  double *a = NULL, *f = NULL, *ai = NULL;
  double complex *az = NULL, *fz = NULL;
  lapack_int *ipiv = NULL;
  ctx *c = malloc(sizeof *c);
  dofmap *map = malloc(sizeof *map);
  fm_status st = FM_OK;
  const int damped = eta != 0.0;
  if (!c || !map) {
    st = fm_fail(err, FM_ESYS, "exact response: out of memory");
    goto fail;
  }
  if (!(omega >= 0.0 && omega < INFINITY) || !isfinite(q->torque) || !isfinite(q->force) ||
      !isfinite(q->hub_acc)) {
    st =
        fm_fail(err, FM_EINPUT, "exact response: omega (%g rad/s) and loads must be finite", omega);
    goto fail;
  }
  if (!(eta >= 0.0 && eta < INFINITY) || (damped && (real_s || !im))) {
    st = fm_fail(err, FM_EINPUT,
                 "exact response: the loss factor eta must be finite and >= 0 (got %g), on the "
                 "imaginary axis",
                 eta);
    goto fail;
  }
  if (q->torque != 0.0 && !isfinite(l->kt)) {
    st = fm_fail(err, FM_EINPUT, "exact response: a hub torque needs a hub that turns");
    goto fail;
  }
  if (q->hub_acc != 0.0 && (isfinite(l->kt) || omega == 0.0)) {
    st = fm_fail(err, FM_EINPUT,
                 isfinite(l->kt) ? "exact response: a prescribed hub acceleration needs a clamped "
                                   "hub (the motion-driven link)"
                                 : "exact response: a hub acceleration at omega = 0 has no "
                                   "harmonic angle (use the static solution)");
    goto fail;
  }
  /* the motion-driven link: solved in absolute coordinates with the hub angle
   * theta_0 = -a / lambda prescribed (a DOF of a turning hub's assembly whose
   * row is replaced), so the members see no distributed load */
  fm_link lm = *l;
  const int moving = q->hub_acc != 0.0;
  if (moving) {
    lm.kt = 0.0;
    lm.jm = 0.0;
  }
  st = prepare(&lm, fm_link_compression(l), c, err);
  if (st)
    goto fail;
  c->real_s = real_s;
  c->eta = eta;
  long nsub[MAX_PIECES];
  int n = 0;
  st = plan(c, omega, lm.kt, nsub, &n, err);
  if (st)
    goto fail;
  a = calloc((size_t)n * (size_t)n, sizeof *a);
  f = calloc((size_t)n, sizeof *f);
  ipiv = malloc((size_t)n * sizeof *ipiv);
  if (damped) {
    ai = calloc((size_t)n * (size_t)n, sizeof *ai);
    az = malloc((size_t)n * (size_t)n * sizeof *az);
    fz = malloc((size_t)n * sizeof *fz);
  }
  if (!a || !f || !ipiv || (damped && (!ai || !az || !fz))) {
    st = fm_fail(err, FM_ESYS, "exact response: out of memory (%d DOFs)", n);
    goto fail;
  }
  assemble(c, nsub, omega, lm.kt, a, ai, n, map);
  if (map->th0 >= 0)
    f[map->th0] += q->torque;
  for (int k = 0; k < map->wl.n; k++)
    f[map->wl.d[k]] += map->wl.c[k] * q->force;
  if (moving) {
    const int t = map->th0;
    const double theta = (real_s ? q->hub_acc : -q->hub_acc) / (omega * omega); /* -a/lambda */
    rigid_static_force(c, map, f, theta);
    for (int i = 0; i < n; i++) { /* move the prescribed column to the right */
      f[i] -= a[(size_t)i + (size_t)t * (size_t)n] * theta;
      a[(size_t)i + (size_t)t * (size_t)n] = a[(size_t)t + (size_t)i * (size_t)n] = 0.0;
    }
    a[(size_t)t + (size_t)t * (size_t)n] = 1.0;
    f[t] = theta;
  }
  lapack_int info;
  if (!damped)
    info = LAPACKE_dsysv(LAPACK_COL_MAJOR, 'L', n, 1, a, n, ipiv, f, n);
  else {
    /* the prescribed hub column of a moving hub: its imaginary part (the
     * first member's bending) goes to the right as well */
    for (size_t i = 0; i < (size_t)n * (size_t)n; i++)
      az[i] = a[i] + I * ai[i];
    for (int i = 0; i < n; i++)
      fz[i] = f[i];
    if (moving) {
      const int t = map->th0;
      for (int i = 0; i < n; i++) {
        fz[i] -= I * ai[(size_t)i + (size_t)t * (size_t)n] * f[t];
        az[(size_t)i + (size_t)t * (size_t)n] = az[(size_t)t + (size_t)i * (size_t)n] = 0.0;
      }
      az[(size_t)t + (size_t)t * (size_t)n] = 1.0;
      fz[t] = f[t];
    }
    info = LAPACKE_zsysv(LAPACK_COL_MAJOR, 'L', n, 1, (lapack_complex_double *)az, n, ipiv,
                         (lapack_complex_double *)fz, n);
  }
  if (info != 0) {
    st = fm_fail(err, info == LAPACK_WORK_MEMORY_ERROR ? FM_ESYS : FM_ENUM,
                 "exact response: the dynamic stiffness is singular at omega = %.17g rad/s (a "
                 "natural frequency; %s info %d)",
                 omega, damped ? "zsysv" : "dsysv", (int)info);
    goto fail;
  }
  if (damped)
    for (int i = 0; i < n; i++) {
      f[i] = creal(fz[i]);
      ai[i] = cimag(fz[i]); /* the imaginary part, reusing ai's first column */
    }
  for (int i = 0; i < n; i++)
    if (!isfinite(f[i]) || (damped && !isfinite(ai[i]))) {
      st = fm_fail(err, FM_ENUM, "exact response: not finite at omega = %.17g rad/s", omega);
      goto fail;
    }
  extract(l, c, map, f, out);
  if (damped)
    extract(l, c, map, ai, im);
  /* root moment EI w''(0+): minus the first member's generalised end force on theta_0 */
  double d[4], kb[16];
  const fm_segment *s0 = &l->seg[map->seg0];
  for (int r = 0; r < 4; r++)
    d[r] = xdot(map->m0[r], f);
  if (damped) {
    /* the complex moment EI (1 + i eta) w''(0+) over 1 + i eta */
    double complex kz[16], dz[4];
    fm_exact_beam_member_damped(s0->ei, s0->rho, c->n, map->h0, omega, eta, kz);
    for (int r = 0; r < 4; r++)
      dz[r] = d[r] + I * xdot(map->m0[r], ai);
    double complex m0 =
        -(kz[4] * dz[0] + kz[5] * dz[1] + kz[6] * dz[2] + kz[7] * dz[3]) / (1.0 + I * eta);
    out->root_moment = creal(m0);
    im->root_moment = cimag(m0);
  } else {
    if (real_s)
      fm_exact_beam_member_real(s0->ei, s0->rho, c->n, map->h0, omega, kb);
    else
      fm_exact_beam_member(s0->ei, s0->rho, c->n, map->h0, omega, kb);
    out->root_moment = -(kb[4] * d[0] + kb[5] * d[1] + kb[6] * d[2] + kb[7] * d[3]);
  }
fail:
  free(a);
  free(f);
  free(ai);
  free(az);
  free(fz);
  free(ipiv);
  free(map);
  free(c);
  return st;
}

fm_status fm_exact_harmonic(const fm_link *l, double omega, double torque, double force,
                            fm_exact_state *out, fm_error *err) {
  const fm_exact_load q = {torque, force, 0.0};
  return harmonic(l, omega, 0, 0.0, &q, out, NULL, err);
}

fm_status fm_exact_harmonic_load(const fm_link *l, double omega, const fm_exact_load *q,
                                 fm_exact_state *out, fm_error *err) {
  return harmonic(l, omega, 0, 0.0, q, out, NULL, err);
}

fm_status fm_exact_real_axis(const fm_link *l, double sigma, const fm_exact_load *q,
                             fm_exact_state *out, fm_error *err) {
  return harmonic(l, sigma, 1, 0.0, q, out, NULL, err);
}

fm_status fm_exact_harmonic_damped(const fm_link *l, double omega, double eta,
                                   const fm_exact_load *q, fm_exact_state *re, fm_exact_state *im,
                                   fm_error *err) {
  if (!(eta >= 0.0 && eta < INFINITY))
    return fm_fail(err, FM_EINPUT,
                   "exact response: the loss factor eta must be finite and >= 0 (got %g)", eta);
  if (eta == 0.0) {
    fm_status st = harmonic(l, omega, 0, 0.0, q, re, NULL, err);
    if (!st) {
      memset(im, 0, sizeof *im);
      im->npts = re->npts;
    }
    return st;
  }
  return harmonic(l, omega, 0, eta, q, re, im, err);
}

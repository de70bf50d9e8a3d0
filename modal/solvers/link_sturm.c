/*
 * link_sturm.c -- the Sturm count of the extended link (fm_linkfe_count,
 * fm_linkmodes.h): the inertia of K - s M by a frontal LDL^T without
 * pivoting in double-double arithmetic, as modal/solvers/sturm.c does for the
 * paper's link.
 *
 * The model's terms are assembled in steps: element e (bending, its
 * compression, the axial rod) at step e, together with the lumped terms of
 * its right-hand node (points) and, at step 0, the hub; the payload and the
 * cables at a last step.  A DOF is eliminated as soon as the last step that
 * touches it is in, so the front holds a node's DOFs plus the few that
 * reach far (theta_0, tied to the tip by the cables; the shared u of an
 * axially rigid segment).  Each pivot's sign is counted (Sylvester's law of
 * inertia).  The pivots of K are of order EI/h^3 while the shift's part is
 * of order s rho h: in double a count near the low modes loses eps N^4
 * (at 10^6 elements it counted 31 eigenvalues below mode 6); in
 * double-double it keeps about 32 digits.  O(N) time, O(1) memory.
 */
#include "fm_dd.h"
#include "fm_link.h"
#include "fm_linkmodes.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define FRONT 48 /* DOFs in the front at once: a node's 3 + the far-reaching ones */

typedef struct {
  int nact;
  int dof[FRONT];
  dd a[FRONT][FRONT];
  const int *last; /* step after which each DOF is complete */
  long neg;
  int zero, overflow;
} front;

static int slot(front *f, int d) {
  for (int i = 0; i < f->nact; i++)
    if (f->dof[i] == d)
      return i;
  if (f->nact == FRONT) {
    f->overflow = 1;
    return -1;
  }
  int i = f->nact++;
  f->dof[i] = d;
  for (int j = 0; j < f->nact; j++) { /* two stores (a chained one reloads its own store) */
    f->a[i][j] = D(0.0);
    f->a[j][i] = D(0.0);
  }
  return i;
}

/* Add the full symmetric block v (row-major n x n) on DOFs d (-1: fixed). */
static void assemble(front *f, const int *d, int n, const dd *v) {
  int s[6];
  for (int r = 0; r < n; r++)
    s[r] = d[r] >= 0 ? slot(f, d[r]) : -1;
  for (int r = 0; r < n; r++)
    for (int c = 0; c < n; c++)
      if (s[r] >= 0 && s[c] >= 0)
        f->a[s[r]][s[c]] = dd_add(f->a[s[r]][s[c]], v[n * r + c]);
}

static int is_zero(dd a) { return a.hi == 0.0 && a.lo == 0.0; }

/* Eliminate every DOF complete after step. */
static void eliminate(front *f, int step) {
  for (int p = 0; p < f->nact;) {
    if (f->last[f->dof[p]] != step) {
      p++;
      continue;
    }
    dd d = f->a[p][p];
    if (d.hi == 0.0) {
      f->zero = 1;
      return;
    }
    f->neg += d.hi < 0.0;
    dd inv = dd_div(D(1.0), d);
    /* exact zeros (the axial u and the bending DOFs touch only through the
     * last step's cables) change nothing: skipped, the count is the same */
    for (int i = 0; i < f->nact; i++) {
      if (i == p || is_zero(f->a[i][p]))
        continue;
      dd l = dd_mul(f->a[i][p], inv);
      for (int j = 0; j <= i; j++)
        if (j != p && !is_zero(f->a[p][j])) {
          dd v = dd_sub(f->a[i][j], dd_mul(l, f->a[p][j]));
          f->a[i][j] = v;
          f->a[j][i] = v;
        }
    }
    int q = --f->nact; /* move the last slot into p */
    f->dof[p] = f->dof[q];
    for (int j = 0; j < f->nact; j++) {
      f->a[p][j] = f->a[q][j];
      f->a[j][p] = f->a[j][q];
    }
    f->a[p][p] = f->a[q][q];
  }
}

/* (K_e - N G_e - s M_e) of a Hermite element on (w1, t1, w2, t2). */
static void beam(double h, double ei, double rho, double comp, double s, dd out[16]) {
  static const double k[16] = {12, 6, -12, 6, 6, 4, -6, 2, -12, -6, 12, -6, 6, 2, -6, 4};
  static const int kp[16] = {0, 1, 0, 1, 1, 2, 1, 2, 0, 1, 0, 1, 1, 2, 1, 2}; /* powers of h */
  static const double m[16] = {156, 22, 54, -13, 22, 4, 13, -3, 54, 13, 156, -22, -13, -3, -22, 4};
  static const double g[16] = {36, 3, -36, 3, 3, 4, -3, -1, -36, -3, 36, -3, 3, -1, -3, 4};
  dd hh = D(h), h2 = dd_mul(hh, hh), h3 = dd_mul(h2, hh);
  dd ck = dd_div(D(ei), h3);
  dd cm = dd_div(dd_mul(dd_mul(D(rho), D(s)), hh), D(420.0));
  dd cg = dd_div(D(comp), dd_mul(D(30.0), hh));
  dd pw[3] = {D(1.0), hh, h2};
  for (int i = 0; i < 16; i++) {
    dd kk = dd_mul(dd_mul(ck, D(k[i])), pw[kp[i]]);
    dd mm = dd_mul(dd_mul(cm, D(m[i])), pw[kp[i]]);
    dd gg = dd_mul(dd_mul(cg, D(g[i])), pw[kp[i]]);
    out[i] = dd_sub(dd_sub(kk, mm), gg);
  }
}

fm_status fm_linkfe_count(const fm_linkfe *fe, double s, long *count, fm_error *err) {
  const fm_link *l = &fe->link;
  int *last = malloc((size_t)fe->n * sizeof *last);
  front *f = malloc(sizeof *f);
  if (!last || !f) {
    free(last);
    free(f);
    return fm_fail(err, FM_ESYS, "out of memory for the Sturm count (%d DOFs)", fe->n);
  }
  const int tip = fe->nnodes - 1, final = fe->nel;
  /* the last step touching each DOF */
  for (int i = 0; i < fe->n; i++)
    last[i] = 0;
  for (int e = 0; e < fe->nel; e++) {
    const int d[6] = {fe->dof_w[e],     fe->dof_t[e], fe->dof_w[e + 1],
                      fe->dof_t[e + 1], fe->dof_u[e], fe->dof_u[e + 1]};
    for (int r = 0; r < 6; r++)
      if (d[r] >= 0)
        last[d[r]] = e;
  }
  const int dt[4] = {fe->dof_u[tip], fe->dof_w[tip], fe->dof_t[tip], fe->dof_t[0]};
  for (int r = 0; r < 4; r++)
    if (dt[r] >= 0)
      last[dt[r]] = final;
  memset(f, 0, sizeof *f);
  f->last = last;
  /* hub */
  if (fe->dof_t[0] >= 0) {
    dd v = dd_sub(D(l->kt), dd_mul(D(s), D(l->jm)));
    assemble(f, &fe->dof_t[0], 1, &v);
  }
  const double comp = fe->compression;
  int pt = 0;
  dd b[16];
  double ph = -1.0, pei = -1.0, prho = -1.0; /* the element matrix kept while they repeat */
  dd v[4] = {{0, 0}, {0, 0}, {0, 0}, {0, 0}};    /* and the rod's */
  double uh = -1.0, uea = -1.0, urho = -1.0;
  for (int e = 0; e < fe->nel && !f->zero && !f->overflow; e++) {
    double h = fe->x[e + 1] - fe->x[e];
    if (h != ph || fe->el_ei[e] != pei || fe->el_rho[e] != prho) {
      beam(h, fe->el_ei[e], fe->el_rho[e], comp, s, b);
      ph = h;
      pei = fe->el_ei[e];
      prho = fe->el_rho[e];
    }
    const int d[4] = {fe->dof_w[e], fe->dof_t[e], fe->dof_w[e + 1], fe->dof_t[e + 1]};
    assemble(f, d, 4, b);
    const int du[2] = {fe->dof_u[e], fe->dof_u[e + 1]};
    if (du[0] >= 0 || du[1] >= 0) {
      if (h != uh || fe->el_ea[e] != uea || fe->el_rho[e] != urho) {
        dd a = isinf(fe->el_ea[e]) ? D(0.0) : dd_div(D(fe->el_ea[e]), D(h));
        dd mr = dd_mul(dd_mul(D(s), D(fe->el_rho[e])), D(h));
        dd m3 = dd_div(mr, D(3.0)), m6 = dd_div(mr, D(6.0));
        v[0] = v[3] = dd_sub(a, m3);
        v[1] = v[2] = dd_sub(dd_neg(a), m6);
        uh = h;
        uea = fe->el_ea[e];
        urho = fe->el_rho[e];
      }
      assemble(f, du, 2, v);
    }
    for (; pt < l->npts && fe->pt_node[pt] == e + 1; pt++) {
      const fm_point *p = &l->pts[pt];
      int j = e + 1;
      dd vw = dd_sub(D(p->k), dd_mul(D(s), D(p->mass)));
      dd vu = dd_neg(dd_mul(D(s), D(p->mass))), vt = dd_neg(dd_mul(D(s), D(p->inertia)));
      assemble(f, &fe->dof_w[j], 1, &vw);
      assemble(f, &fe->dof_u[j], 1, &vu);
      assemble(f, &fe->dof_t[j], 1, &vt);
    }
    eliminate(f, e);
  }
  /* payload (3x3 on u_L, w_L, theta_L) and cables (on u_L, w_L, theta_0) */
  if (!f->zero && !f->overflow) {
    double mt[9], kc[9];
    fm_link_tip_mass(l, mt);
    fm_link_cable_stiffness(l, kc);
    dd vm[9], vc[9];
    for (int i = 0; i < 9; i++) {
      vm[i] = dd_neg(dd_mul(D(s), D(mt[i])));
      vc[i] = D(kc[i]);
    }
    const int dm[3] = {fe->dof_u[tip], fe->dof_w[tip], fe->dof_t[tip]};
    const int dc[3] = {fe->dof_u[tip], fe->dof_w[tip], fe->dof_t[0]};
    assemble(f, dm, 3, vm);
    assemble(f, dc, 3, vc);
    eliminate(f, final);
  }
  fm_status st = FM_OK;
  if (f->overflow)
    st = fm_fail(err, FM_ESYS, "Sturm count: more than %d DOFs in the front", FRONT);
  else if (f->zero || f->nact != 0)
    st = fm_fail(err, FM_ENUM, "K - s M is singular at s = %.6g (an eigenvalue there)", s);
  else
    *count = f->neg;
  free(last);
  free(f);
  return st;
}

/*
 * sturm.c -- the Sturm count: how many eigenvalues of K x = lambda M x lie
 * below a shift s, from the inertia of K - s M (Sylvester).
 *
 * K - s M is factored node by node as a frontal LDL^T without pivoting (the
 * classical Sturm-sequence check of structural codes): the 2x2 Schur
 * complement carried at node e absorbs element e+1, its two pivots are
 * eliminated, and the negative pivots are counted.  In double precision this
 * is useless on fine meshes: the pivots are of order EI/h^3 while the shift's
 * contribution is of order s rho h, so a count near the low modes loses about
 * eps N^4 relative (at 10^4 elements the count near mode 1 is already noise).
 * The elimination therefore runs in double-double arithmetic (about 32
 * digits; Dekker's products, no FMA needed), on element matrices formed in
 * double-double from h, EI and rho.  O(N) time, O(1) memory.
 */
#include "fm_dd.h"
#include "fm_modal.h"

#include <math.h>



/* (K_e - s M_e) in double-double, row-major 4x4 (fm_element_stiffness and
 * fm_element_mass, evaluated without rounding the coefficients to double). */
static void element(double h, double ei, double rho, double s, dd a[16]) {
  static const double k[16] = {12, 6, -12, 6, 6, 4, -6, 2, -12, -6, 12, -6, 6, 2, -6, 4};
  static const int kp[16] = {0, 1, 0, 1, 1, 2, 1, 2, 0, 1, 0, 1, 1, 2, 1, 2}; /* powers of h */
  static const double m[16] = {156, 22, 54, -13, 22, 4, 13, -3, 54, 13, 156, -22, -13, -3, -22, 4};
  dd hh = D(h), h2 = dd_mul(hh, hh), h3 = dd_mul(h2, hh);
  dd ck = dd_div(D(ei), h3);                          /* EI/h^3 */
  dd cm = dd_div(dd_mul(dd_mul(D(rho), D(s)), hh), D(420.0)); /* s rho h/420 */
  dd pw[3] = {D(1.0), hh, h2};
  for (int i = 0; i < 16; i++) {
    dd kk = dd_mul(dd_mul(ck, D(k[i])), pw[kp[i]]);
    dd mm = dd_mul(dd_mul(cm, D(m[i])), pw[kp[i]]);
    a[i] = dd_sub(kk, mm);
  }
}

/* Eliminate the first two rows/columns of the symmetric 4x4 front f (row-major),
 * leaving the 2x2 Schur complement in out; count negative pivots. Returns -1 if a
 * pivot is exactly zero (s is an eigenvalue of a leading block). */
static int eliminate(dd f[16], dd out[4]) {
  int neg = 0;
  for (int p = 0; p < 2; p++) {
    dd d = f[5 * p];
    if (d.hi == 0.0)
      return -1;
    neg += d.hi < 0.0;
    dd inv = dd_div(D(1.0), d);
    for (int i = p + 1; i < 4; i++) {
      dd l = dd_mul(f[4 * i + p], inv);
      for (int j = p + 1; j <= i; j++) {
        f[4 * i + j] = dd_sub(f[4 * i + j], dd_mul(l, f[4 * j + p]));
        f[4 * j + i] = f[4 * i + j];
      }
    }
  }
  out[0] = f[10];
  out[1] = f[11];
  out[2] = f[14];
  out[3] = f[15];
  return neg;
}

long fm_sturm_count(const fm_system *s, double shift) {
  dd a[16], f[16], sc[4] = {D(0), D(0), D(0), D(0)};
  long neg = 0;
  double ph = -1, pei = -1, prho = -1;
  for (int e = 0; e < s->nel; e++) {
    if (s->h[e] != ph || s->ei[e] != pei || s->rho[e] != prho) {
      element(s->h[e], s->ei[e], s->rho[e], shift, a);
      ph = s->h[e];
      pei = s->ei[e];
      prho = s->rho[e];
    }
    if (e == 0) { /* root node clamped: only the second node's block remains */
      sc[0] = a[10];
      sc[1] = a[11];
      sc[2] = a[14];
      sc[3] = a[15];
      continue;
    }
    for (int i = 0; i < 16; i++)
      f[i] = a[i];
    f[0] = dd_add(f[0], sc[0]);
    f[1] = dd_add(f[1], sc[1]);
    f[4] = dd_add(f[4], sc[2]);
    f[5] = dd_add(f[5], sc[3]);
    int c = eliminate(f, sc);
    if (c < 0)
      return -1;
    neg += c;
  }
  /* tip terms, then the last node's two pivots */
  sc[0] = dd_add(sc[0], dd_sub(D(s->kc), dd_mul(D(shift), D(s->mp))));
  sc[3] = dd_sub(sc[3], dd_mul(D(shift), D(s->jp)));
  if (sc[0].hi == 0.0)
    return -1;
  neg += sc[0].hi < 0.0;
  dd d2 = dd_sub(sc[3], dd_div(dd_mul(sc[1], sc[2]), sc[0]));
  if (d2.hi == 0.0)
    return -1;
  neg += d2.hi < 0.0;
  return neg;
}

/*
 * fm_dd.h -- double-double arithmetic (about 32 digits: Dekker's products and
 * Knuth's two-sum, no FMA needed) for the Sturm counts (modal/solvers/sturm.c,
 * modal/solvers/link_sturm.c), whose pivots lose eps N^4 in double on fine meshes.
 */
#ifndef FM_DD_H
#define FM_DD_H

typedef struct {
  double hi, lo;
} dd;

static inline dd two_sum(double a, double b) {
  double s = a + b, bb = s - a;
  return (dd){s, (a - (s - bb)) + (b - bb)};
}
static inline dd quick(double a, double b) {
  double s = a + b;
  return (dd){s, b - (s - a)};
}
static inline void split(double a, double *h, double *l) {
  double t = 134217729.0 * a; /* 2^27 + 1 */
  *h = t - (t - a);
  *l = a - *h;
}
static inline dd two_prod(double a, double b) {
  double p = a * b, ah, al, bh, bl;
  split(a, &ah, &al);
  split(b, &bh, &bl);
  return (dd){p, ((ah * bh - p) + ah * bl + al * bh) + al * bl};
}
static inline dd dd_add(dd x, dd y) {
  dd s = two_sum(x.hi, y.hi), t = two_sum(x.lo, y.lo);
  s.lo += t.hi;
  s = quick(s.hi, s.lo);
  s.lo += t.lo;
  return quick(s.hi, s.lo);
}
static inline dd dd_neg(dd x) { return (dd){-x.hi, -x.lo}; }
static inline dd dd_sub(dd x, dd y) { return dd_add(x, dd_neg(y)); }
static inline dd dd_mul(dd x, dd y) {
  dd p = two_prod(x.hi, y.hi);
  p.lo += x.hi * y.lo + x.lo * y.hi;
  return quick(p.hi, p.lo);
}
static inline dd dd_div(dd x, dd y) {
  double q1 = x.hi / y.hi;
  dd r = dd_sub(x, dd_mul((dd){q1, 0}, y));
  double q2 = r.hi / y.hi;
  r = dd_sub(r, dd_mul((dd){q2, 0}, y));
  double q3 = r.hi / y.hi;
  return dd_add(quick(q1, q2), (dd){q3, 0});
}
static inline dd D(double a) { return (dd){a, 0.0}; }

#endif

/*
 * fm_ksum.h -- compensated summation for the statics operators (fem/flex.c,
 * fem/link_flex.c), whose accuracy is that of their running sums.
 */
#ifndef FM_KSUM_H
#define FM_KSUM_H

#include <math.h>

/* Neumaier's compensated sum: s + c carries the running total to about one
 * rounding, whatever the number of terms (N can reach 10^7). */
typedef struct {
  double s, c;
} ksum;
static inline void kadd(ksum *k, double x) {
  double t = k->s + x;
  k->c += fabs(k->s) >= fabs(x) ? (k->s - t) + x : (x - t) + k->s;
  k->s = t;
}
static inline double kval(const ksum *k) { return k->s + k->c; }

#endif

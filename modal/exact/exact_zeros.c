/* exact_zeros.c -- the real transmission zeros of the distributed link
 * (fm_exact.h, fm_exact_real_zeros): the transfer function on the real s
 * axis from the dynamic stiffness at lambda = -sigma^2, its sign changes
 * bracketed on a log grid and refined by Brent's method. */
#include "fm_brent.h"
#include "fm_exact.h"

#include <float.h>
#include <math.h>

typedef struct {
  const fm_link *l;
  const fm_exact_load *q;
  fm_exact_output y;
  void *ctx;
} problem;

/* y at sigma, and whether it is above the solve's round-off: |y| >=
 * FM_EXACT_ZERO_FLOOR times the state's displacement scale (L |theta_0|,
 * |w_L|, L |theta_L|).  On the real axis the response decays like
 * exp(-beta L) along the link while the solve's error stays near eps times
 * the largest displacement, so far out the computed sign is noise. */
static fm_status eval(const problem *p, double sigma, double *g, int *ok, fm_error *err) {
  fm_exact_state s;
  fm_status st = fm_exact_real_axis(p->l, sigma, p->q, &s, err);
  if (!st) {
    double len = fm_link_length(p->l);
    double sc = fmax(len * fabs(s.theta0), fmax(fabs(s.w_tip), len * fabs(s.theta_tip)));
    *g = p->y(&s, p->ctx);
    if (ok)
      *ok = fabs(*g) >= FM_EXACT_ZERO_FLOOR * sc;
  }
  return st;
}

static fm_status eval_brent(void *ctx, double sigma, double *g, fm_error *err) {
  return eval(ctx, sigma, g, NULL, err);
}

fm_status fm_exact_real_zeros(const fm_link *l, const fm_exact_load *q, fm_exact_output y,
                              void *ctx, double lo, double hi, int max, double *sigma, int *n,
                              double *upto, fm_error *err) {
  *n = 0;
  *upto = lo;
  if (!(lo > 0.0 && hi > lo && hi < INFINITY) || max < 1)
    return fm_fail(err, FM_EINPUT, "exact zeros: expected 0 < lo < hi finite (got %g, %g)", lo, hi);
  const problem p = {l, q, y, ctx};
  const int per_decade = 40;
  const int steps = (int)ceil(per_decade * log10(hi / lo));
  double s0 = lo, g0 = 0.0;
  int ok = 0;
  fm_status st = eval(&p, s0, &g0, &ok, err);
  if (st || !ok)
    return st;
  for (int k = 1; k <= steps; k++) {
    double s1 = lo * pow(hi / lo, (double)k / steps), g1 = 0.0;
    if ((st = eval(&p, s1, &g1, &ok, err)) || !ok)
      break; /* beyond here the sign cannot be vouched for */
    if ((g0 > 0.0) != (g1 > 0.0)) {
      if (*n == max)
        return fm_fail(err, FM_ENUM, "exact zeros: more than %d real zeros below %g 1/s", max, s1);
      st = fm_brent(eval_brent, (void *)&p, s0, g0, s1, g1, FM_EXACT_ZERO_RTOL * s1, &sigma[*n],
                    err);
      if (st == FM_ENUM)
        st = fm_fail(err, FM_ENUM, "exact zeros: Brent did not converge near sigma = %.17g 1/s",
                     sigma[*n]);
      if (st)
        break;
      (*n)++;
    }
    s0 = s1;
    g0 = g1;
    *upto = s1;
  }
  return st;
}

/* motion.c -- hub rotation profiles (fm_motion.h). */
#include "fm_motion.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

fm_motion fm_motion_smooth(fm_profile p, double angle, double start, double duration) {
  fm_motion mo;
  memset(&mo, 0, sizeof mo);
  mo.profile = p;
  mo.angle = angle;
  mo.start = start;
  mo.duration = duration;
  return mo;
}

void fm_motion_clear(fm_motion *mo) {
  if (!mo)
    return;
  free(mo->t);
  free(mo->th);
  free(mo->m);
  mo->t = mo->th = mo->m = NULL;
  mo->npts = 0;
}

/* Second derivatives of the clamped cubic spline (zero end slopes): the
 * tridiagonal system of the standard formulation, solved by Thomas'
 * algorithm (diagonally dominant, no pivoting needed). */
static void spline_solve(const double *x, const double *y, int n, double *m, double *c) {
  /* c: n scratch (modified super-diagonal) */
  double h0 = x[1] - x[0];
  double b = h0 / 3.0, up = h0 / 6.0, r = (y[1] - y[0]) / h0; /* S'(x0) = 0 */
  c[0] = up / b;
  m[0] = r / b;
  for (int i = 1; i < n; i++) {
    double hl = x[i] - x[i - 1], lo = hl / 6.0;
    double diag, rhs;
    if (i < n - 1) {
      double hr = x[i + 1] - x[i];
      diag = (hl + hr) / 3.0;
      up = hr / 6.0;
      rhs = (y[i + 1] - y[i]) / hr - (y[i] - y[i - 1]) / hl;
    } else {
      diag = hl / 3.0; /* S'(xn) = 0 */
      up = 0.0;
      rhs = -(y[i] - y[i - 1]) / hl;
    }
    double den = diag - lo * c[i - 1];
    c[i] = up / den;
    m[i] = (rhs - lo * m[i - 1]) / den;
  }
  for (int i = n - 2; i >= 0; i--)
    m[i] -= c[i] * m[i + 1];
}

fm_status fm_motion_table(fm_motion *mo, const double *t, const double *th, int npts,
                          fm_error *err) {
  memset(mo, 0, sizeof *mo);
  mo->profile = FM_PROFILE_TABLE;
  if (npts < 2)
    return fm_fail(err, FM_EINPUT, "a motion table needs at least 2 points, got %d", npts);
  for (int i = 0; i < npts; i++) {
    if (!isfinite(t[i]) || !isfinite(th[i]))
      return fm_fail(err, FM_EINPUT, "motion table point %d is not finite", i + 1);
    if (i && !(t[i] > t[i - 1]))
      return fm_fail(err, FM_EINPUT,
                     "motion table times must increase strictly: point %d (t = %g s) "
                     "follows t = %g s",
                     i + 1, t[i], t[i - 1]);
  }
  size_t sz = (size_t)npts * sizeof(double);
  mo->t = malloc(sz);
  mo->th = malloc(sz);
  mo->m = malloc(sz);
  double *c = malloc(sz);
  if (!mo->t || !mo->th || !mo->m || !c) {
    free(c);
    fm_motion_clear(mo);
    return fm_fail(err, FM_ESYS, "out of memory for a motion table of %d points", npts);
  }
  memcpy(mo->t, t, sz);
  memcpy(mo->th, th, sz);
  mo->npts = npts;
  spline_solve(t, th, npts, mo->m, c);
  free(c);
  mo->start = t[0];
  mo->duration = t[npts - 1] - t[0];
  mo->angle = th[npts - 1] - th[0];
  return FM_OK;
}

fm_status fm_motion_copy(fm_motion *dst, const fm_motion *src, fm_error *err) {
  if (src->profile != FM_PROFILE_TABLE) {
    *dst = *src;
    dst->t = dst->th = dst->m = NULL;
    dst->npts = 0;
    return FM_OK;
  }
  return fm_motion_table(dst, src->t, src->th, src->npts, err);
}

double fm_motion_end(const fm_motion *mo) {
  if (mo->profile == FM_PROFILE_HOLD)
    return mo->start;
  return mo->start + mo->duration;
}

double fm_motion_final(const fm_motion *mo) {
  if (mo->profile == FM_PROFILE_HOLD)
    return 0.0;
  if (mo->profile == FM_PROFILE_TABLE)
    return mo->th[mo->npts - 1];
  return mo->angle;
}

static void table_eval(const fm_motion *mo, double t, double *th, double *thd, double *thdd) {
  int n = mo->npts;
  if (t <= mo->t[0] || t >= mo->t[n - 1]) {
    *th = t <= mo->t[0] ? mo->th[0] : mo->th[n - 1];
    *thd = *thdd = 0.0;
    return;
  }
  int lo = 0, hi = n - 1; /* bisection: t in [t_lo, t_hi) */
  while (hi - lo > 1) {
    int mid = lo + (hi - lo) / 2;
    if (mo->t[mid] <= t)
      lo = mid;
    else
      hi = mid;
  }
  double h = mo->t[hi] - mo->t[lo], a = (mo->t[hi] - t) / h, b = (t - mo->t[lo]) / h;
  double ml = mo->m[lo], mh = mo->m[hi], yl = mo->th[lo], yh = mo->th[hi];
  *th = a * yl + b * yh + ((a * a * a - a) * ml + (b * b * b - b) * mh) * h * h / 6.0;
  *thd = (yh - yl) / h - (3.0 * a * a - 1.0) / 6.0 * h * ml + (3.0 * b * b - 1.0) / 6.0 * h * mh;
  *thdd = a * ml + b * mh;
}

void fm_motion_eval(const fm_motion *mo, double t, double *th, double *thd, double *thdd) {
  *th = *thd = *thdd = 0.0;
  switch (mo->profile) {
  case FM_PROFILE_HOLD:
    return;
  case FM_PROFILE_TABLE:
    table_eval(mo, t, th, thd, thdd);
    return;
  case FM_PROFILE_QUINTIC:
  case FM_PROFILE_CYCLOIDAL:
    break;
  }
  double T = mo->duration, s = (t - mo->start) / T, A = mo->angle;
  if (s <= 0.0)
    return;
  if (s >= 1.0) {
    *th = A;
    return;
  }
  if (mo->profile == FM_PROFILE_QUINTIC) {
    double s2 = s * s, s3 = s2 * s;
    *th = A * s3 * (10.0 - 15.0 * s + 6.0 * s2);
    *thd = A / T * s2 * (30.0 - 60.0 * s + 30.0 * s2);
    *thdd = A / (T * T) * s * (60.0 - 180.0 * s + 120.0 * s2);
  } else {
    double w = 2.0 * FM_PI * s;
    *th = A * (s - sin(w) / (2.0 * FM_PI));
    *thd = A / T * (1.0 - cos(w));
    *thdd = A / (T * T) * 2.0 * FM_PI * sin(w);
  }
}

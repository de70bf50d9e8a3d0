/*
 * fit_link.c -- unknowns of an extended link from measured natural
 * frequencies (fm_fit.h): bounded Levenberg-Marquardt in scaled
 * coordinates, restarts on a coarse mesh, a polish on the link's own mesh,
 * and the covariance, correlations and identifiability at the optimum.
 * (modal/signal/fit.c is the unrelated signal fit of `identify`.)
 */
#include "fm_fit.h"

#include "fm_exact.h"
#include "fm_linkmodes.h"

#include <lapacke.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

static const char *const NAME[FM_FIT_NPARAM] = {"t0", "kt", "jm", "ex",      "ey",
                                                "mp", "jp", "k",  "ei_scale"};
static const char *const UNIT[FM_FIT_NPARAM] = {"N",  "N m/rad", "kg m^2", "m", "m",
                                                "kg", "kg m^2",  "N/m",    "-"};

const char *fm_fit_param_name(fm_fit_param p) {
  return (unsigned)p < FM_FIT_NPARAM ? NAME[p] : "?";
}

const char *fm_fit_param_unit(fm_fit_param p) {
  return (unsigned)p < FM_FIT_NPARAM ? UNIT[p] : "?";
}

fm_status fm_fit_param_parse(const char *name, fm_fit_param *p, fm_error *err) {
  for (int i = 0; i < FM_FIT_NPARAM; i++)
    if (!strcmp(name, NAME[i])) {
      *p = (fm_fit_param)i;
      return FM_OK;
    }
  char q[FM_QUOTE_SIZE];
  return fm_fail(err, FM_EINPUT, "unknown parameter '%s' (t0, kt, jm, ex, ey, mp, jp, k, ei_scale)",
                 fm_quote(q, sizeof q, name));
}

int fm_fit_param_log(fm_fit_param p) {
  return p == FM_FIT_KT || p == FM_FIT_JM || p == FM_FIT_K;
}

/* ei_scale is relative to the link it is applied to: the start is 1. */
double fm_fit_param_get(const fm_link *l, fm_fit_param p) {
  switch (p) {
  case FM_FIT_T0:
    return l->t0;
  case FM_FIT_KT:
    return l->kt;
  case FM_FIT_JM:
    return l->jm;
  case FM_FIT_EX:
    return l->ex;
  case FM_FIT_EY:
    return l->ey;
  case FM_FIT_MP:
    return l->mp;
  case FM_FIT_JP:
    return l->jp;
  case FM_FIT_K:
    return l->k;
  default:
    return 1.0;
  }
}

void fm_fit_param_set(fm_link *l, fm_fit_param p, double v) {
  switch (p) {
  case FM_FIT_T0:
    l->t0 = v;
    break;
  case FM_FIT_KT:
    l->kt = v;
    break;
  case FM_FIT_JM:
    l->jm = v;
    break;
  case FM_FIT_EX:
    l->ex = v;
    break;
  case FM_FIT_EY:
    l->ey = v;
    break;
  case FM_FIT_MP:
    l->mp = v;
    break;
  case FM_FIT_JP:
    l->jp = v;
    break;
  case FM_FIT_K:
    l->k = v;
    break;
  default:
    for (int i = 0; i < l->nseg; i++)
      l->seg[i].ei *= v;
  }
}

fm_fit_problem fm_fit_problem_default(void) {
  fm_fit_problem p;
  memset(&p, 0, sizeof p);
  for (int i = 0; i < FM_FIT_NPARAM; i++)
    p.lo[i] = p.hi[i] = NAN;
  p.sigma = 0.01;
  p.restarts = -1;
  return p;
}

/* ---- the problem in scaled coordinates ---------------------------------- */

typedef struct {
  const fm_link *base; /* the starting link (ei_scale multiplies its EI) */
  fm_link coarse;      /* base on the search mesh */
  const fm_fit_problem *p;
  fm_fit_result *r;
  int pmax; /* highest mode measured */
  int full; /* 1: evaluate on the link's mesh */
} ctx;

static void warn(fm_fit_result *r, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void warn(fm_fit_result *r, const char *fmt, ...) {
  if (r->nwarn >= FM_FIT_MAX_WARN)
    return;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(r->warn[r->nwarn++], sizeof r->warn[0], fmt, ap);
  va_end(ap);
}

static double z_to_v(const fm_fit_result *r, int j, double z) {
  if (fm_fit_param_log(r->par[j]))
    return r->lo[j] * pow(r->hi[j] / r->lo[j], z);
  return r->lo[j] + (r->hi[j] - r->lo[j]) * z;
}

static double v_to_z(const fm_fit_result *r, int j, double v) {
  double z = fm_fit_param_log(r->par[j]) ? log(v / r->lo[j]) / log(r->hi[j] / r->lo[j])
                                         : (v - r->lo[j]) / (r->hi[j] - r->lo[j]);
  return fmin(fmax(z, 0.0), 1.0);
}

/* dz/dv at v: converts the Jacobian to physical units. */
static double dz_dv(const fm_fit_result *r, int j, double v) {
  if (fm_fit_param_log(r->par[j]))
    return 1.0 / (v * log(r->hi[j] / r->lo[j]));
  return 1.0 / (r->hi[j] - r->lo[j]);
}

static fm_link link_at(const ctx *c, const double *z, int full) {
  fm_link l = full ? *c->base : c->coarse;
  for (int j = 0; j < c->r->npar; j++)
    fm_fit_param_set(&l, c->r->par[j], z_to_v(c->r, j, z[j]));
  return l;
}

/* Residuals at z; *cost = sum r^2, INFINITY when the link cannot be
 * evaluated there (buckled, out of the cables' range).  Only FM_ESYS is an
 * error. */
static fm_status resid(ctx *c, const double *z, double *res, double *cost, fm_error *err) {
  fm_link l = link_at(c, z, c->full);
  double f[512]; /* pmax <= 512 (setup) */
  fm_error e2 = {0};
  c->r->evaluations++;
  fm_status st = fm_link_frequencies(&l, c->pmax, f, &e2);
  if (st == FM_ESYS)
    return fm_fail(err, FM_ESYS, "%s", e2.msg);
  *cost = 0.0;
  for (int i = 0; i < c->p->nmeas; i++) {
    double fm = c->p->meas_hz[i];
    res[i] = st ? NAN : (f[c->p->mode[i] - 1] - fm) / (c->r->sigma * fm);
    *cost += res[i] * res[i];
  }
  if (st || !isfinite(*cost))
    *cost = INFINITY;
  return FM_OK;
}

/* Jacobian dr/dz (m x n, row-major) by central differences, one-sided at a
 * bound or where one side cannot be evaluated. 0: ok, 1: not evaluable. */
static fm_status jacobian(ctx *c, const double *z, const double *r0, double *jac, int *bad,
                          fm_error *err) {
  const int m = c->p->nmeas, n = c->r->npar;
  const double h = 1e-4; /* z units; FE noise ~1e-7 relative (see README) */
  double zp[FM_FIT_NPARAM], rp[FM_FIT_MAX_MEAS], rm[FM_FIT_MAX_MEAS], cp, cm;
  *bad = 0;
  for (int j = 0; j < n; j++) {
    memcpy(zp, z, (size_t)n * sizeof *zp);
    double a = fmax(z[j] - h, 0.0), b = fmin(z[j] + h, 1.0);
    zp[j] = b;
    fm_status st = resid(c, zp, rp, &cp, err);
    if (st)
      return st;
    zp[j] = a;
    if ((st = resid(c, zp, rm, &cm, err)))
      return st;
    const double *hi = rp, *lo = rm;
    if (!isfinite(cp)) /* the + side buckles: one-sided from the centre */
      hi = r0, b = z[j];
    if (!isfinite(cm))
      lo = r0, a = z[j];
    if (!(b > a) || (!isfinite(cp) && !isfinite(cm))) {
      *bad = 1;
      return FM_OK;
    }
    for (int i = 0; i < m; i++)
      jac[i * n + j] = (hi[i] - lo[i]) / (b - a);
  }
  return FM_OK;
}

/* Solve the small SPD system a x = b (n x n, overwritten) by Cholesky. 0 ok. */
static int chol_solve(int n, double *a, double *b) {
  if (LAPACKE_dposv(LAPACK_ROW_MAJOR, 'U', n, 1, a, n, b, 1) != 0)
    return 1;
  return 0;
}

/* Levenberg-Marquardt from z (updated in place) on the mesh c->full.
 * Variables at a bound whose gradient points outward are held there. */
static fm_status lm(ctx *c, double *z, int maxit, double *cost, int *iters, int *converged,
                    fm_error *err) {
  const int m = c->p->nmeas, n = c->r->npar;
  double r0[FM_FIT_MAX_MEAS], rt[FM_FIT_MAX_MEAS], jac[FM_FIT_MAX_MEAS * FM_FIT_NPARAM];
  double zt[FM_FIT_NPARAM], g[FM_FIT_NPARAM], a[FM_FIT_NPARAM * FM_FIT_NPARAM], dz[FM_FIT_NPARAM];
  int fr[FM_FIT_NPARAM];
  double lambda = 1e-3, ct;
  fm_status st;
  *converged = 0;
  *iters = 0;
  if ((st = resid(c, z, r0, cost, err)) || !isfinite(*cost))
    return st;
  for (int it = 0; it < maxit; it++) {
    int bad = 0;
    *iters = it + 1;
    if ((st = jacobian(c, z, r0, jac, &bad, err)))
      return st;
    if (bad)
      return FM_OK;
    double jtj[FM_FIT_NPARAM * FM_FIT_NPARAM];
    for (int p = 0; p < n; p++) {
      g[p] = 0.0;
      for (int i = 0; i < m; i++)
        g[p] += jac[i * n + p] * r0[i];
      for (int q = 0; q < n; q++) {
        double s = 0.0;
        for (int i = 0; i < m; i++)
          s += jac[i * n + p] * jac[i * n + q];
        jtj[p * n + q] = s;
      }
    }
    int nf = 0;
    for (int p = 0; p < n; p++)
      if (!((z[p] <= 0.0 && g[p] > 0.0) || (z[p] >= 1.0 && g[p] < 0.0)))
        fr[nf++] = p;
    if (nf == 0 || *cost < 1e-28) {
      *converged = 1;
      return FM_OK;
    }
    int accepted = 0;
    while (!accepted) {
      double dmax = 0.0;
      for (int p = 0; p < nf; p++) {
        for (int q = 0; q < nf; q++)
          a[p * nf + q] = jtj[fr[p] * n + fr[q]];
        a[p * nf + p] += lambda * (jtj[fr[p] * n + fr[p]] + 1e-12);
        dz[p] = -g[fr[p]];
      }
      if (chol_solve(nf, a, dz)) {
        lambda *= 10.0;
        if (lambda > 1e16)
          return FM_OK;
        continue;
      }
      memcpy(zt, z, (size_t)n * sizeof *zt);
      for (int p = 0; p < nf; p++) {
        zt[fr[p]] = fmin(fmax(z[fr[p]] + dz[p], 0.0), 1.0);
        dmax = fmax(dmax, fabs(zt[fr[p]] - z[fr[p]]));
      }
      if (dmax < 1e-13) { /* nowhere left to go */
        *converged = 1;
        return FM_OK;
      }
      if ((st = resid(c, zt, rt, &ct, err)))
        return st;
      if (ct < *cost) {
        double drop = *cost - ct;
        memcpy(z, zt, (size_t)n * sizeof *z);
        memcpy(r0, rt, (size_t)m * sizeof *r0);
        *cost = ct;
        lambda = fmax(lambda / 3.0, 1e-12);
        accepted = 1;
        if (dmax < 1e-11 || drop <= 1e-15 * ct) {
          *converged = 1;
          return FM_OK;
        }
      } else {
        lambda *= 4.0;
        if (lambda > 1e16) { /* no descent along the gradient either: a minimum */
          *converged = 1;
          return FM_OK;
        }
      }
    }
  }
  return FM_OK;
}

/* ---- set-up ----------------------------------------------------------- */

static fm_status default_bounds(const fm_link *l, fm_fit_param p, double *lo, double *hi,
                                fm_error *err) {
  switch (p) {
  case FM_FIT_T0: {
    double tc;
    fm_status st = fm_link_t0_critical(l, &tc, err);
    if (st)
      return st;
    if (!isfinite(tc))
      tc = l->k * hypot(fm_link_length(l), l->d);
    *lo = 0.0, *hi = 0.999 * tc;
    return FM_OK;
  }
  case FM_FIT_KT:
    *lo = 0.1, *hi = 1e5;
    break;
  case FM_FIT_JM:
    *lo = 1e-6, *hi = 1e-2;
    break;
  case FM_FIT_EX:
    *lo = -0.05, *hi = 0.05;
    break;
  case FM_FIT_EY:
    *lo = 0.0, *hi = 0.05;
    break;
  case FM_FIT_MP:
    *lo = 0.0, *hi = fmax(10.0 * l->mp, 0.1);
    break;
  case FM_FIT_JP:
    *lo = 0.0, *hi = fmax(10.0 * l->jp, 0.01);
    break;
  case FM_FIT_K:
    *lo = l->k > 0 ? l->k / 100.0 : 1.0, *hi = l->k > 0 ? 100.0 * l->k : 1e6;
    break;
  default:
    *lo = 0.25, *hi = 4.0;
  }
  return FM_OK;
}

static fm_status setup(const fm_link *l, const fm_fit_problem *p, fm_fit_result *r, fm_error *err) {
  if (p->nmeas < 1 || p->nmeas > FM_FIT_MAX_MEAS)
    return fm_fail(err, FM_EINPUT, "%d measured frequencies: give 1 to %d", p->nmeas,
                   FM_FIT_MAX_MEAS);
  if (p->npar < 1 || p->npar > FM_FIT_NPARAM)
    return fm_fail(err, FM_EINPUT, "%d unknowns: give 1 to %d", p->npar, FM_FIT_NPARAM);
  if (!(p->sigma >= 0.0) || !isfinite(p->sigma))
    return fm_fail(err, FM_EINPUT, "sigma = %g: give a relative error > 0", p->sigma);
  r->sigma = p->sigma > 0.0 ? p->sigma : 0.01;
  r->nmeas = p->nmeas;
  r->npar = p->npar;
  for (int i = 0; i < p->nmeas; i++) {
    if (!(p->meas_hz[i] > 0.0) || !isfinite(p->meas_hz[i]))
      return fm_fail(err, FM_EINPUT, "measured frequency %d is %g Hz: it must be > 0", i + 1,
                     p->meas_hz[i]);
    if (p->mode[i] < 1 || p->mode[i] > 512)
      return fm_fail(err, FM_EINPUT, "mode number %d: give 1..512", p->mode[i]);
    for (int k = 0; k < i; k++)
      if (p->mode[k] == p->mode[i])
        return fm_fail(err, FM_EINPUT, "mode %d is measured twice", p->mode[i]);
    r->mode[i] = p->mode[i];
    r->meas_hz[i] = p->meas_hz[i];
  }
  for (int j = 0; j < p->npar; j++) {
    fm_fit_param q = p->par[j];
    if ((unsigned)q >= FM_FIT_NPARAM)
      return fm_fail(err, FM_EINPUT, "unknown parameter index %d", (int)q);
    for (int k = 0; k < j; k++)
      if (p->par[k] == q)
        return fm_fail(err, FM_EINPUT, "parameter %s is given twice", NAME[q]);
    if ((q == FM_FIT_T0 || q == FM_FIT_K) && !l->has_cable)
      return fm_fail(err, FM_EINPUT, "parameter %s needs a link with cables", NAME[q]);
    r->par[j] = q;
    double lo, hi;
    fm_status st = default_bounds(l, q, &lo, &hi, err);
    if (st)
      return st;
    double tmax = hi;
    if (isfinite(p->lo[q]) || isfinite(p->hi[q])) {
      lo = p->lo[q], hi = p->hi[q];
      if (!isfinite(lo) || !isfinite(hi) || !(lo < hi))
        return fm_fail(err, FM_EINPUT, "%s: bounds %g:%g, need finite lo < hi", NAME[q], lo, hi);
    }
    if (fm_fit_param_log(q) && !(lo > 0.0))
      return fm_fail(err, FM_EINPUT, "%s is fitted in log space: its lower bound %g must be > 0",
                     NAME[q], lo);
    if ((q == FM_FIT_T0 || q == FM_FIT_MP || q == FM_FIT_JP || q == FM_FIT_EI_SCALE) && lo < 0.0)
      return fm_fail(err, FM_EINPUT, "%s: lower bound %g must be >= 0", NAME[q], lo);
    if (q == FM_FIT_EI_SCALE && !(lo > 0.0))
      return fm_fail(err, FM_EINPUT, "ei_scale: lower bound must be > 0");
    if (q == FM_FIT_T0 && hi > tmax) {
      if (!(lo < tmax))
        return fm_fail(err, FM_EINPUT,
                       "t0: lower bound %g N is not below the critical pre-tension %.6g N", lo,
                       tmax / 0.999);
      warn(r, "t0: upper bound %g N lowered to %.6g N, just below the critical pre-tension", hi,
           tmax);
      hi = tmax;
    }
    r->lo[j] = lo, r->hi[j] = hi;
    double v = fm_fit_param_get(l, q);
    r->start[j] = isfinite(v) ? fmin(fmax(v, lo), hi) : (v > 0 ? hi : lo);
  }
  return FM_OK;
}

/* The coarse search mesh: about total elements, in proportion per segment. */
static fm_link coarse_mesh(const fm_link *l, long total, long *used) {
  fm_link c = *l;
  long have = 0, got = 0;
  for (int i = 0; i < l->nseg; i++)
    have += l->seg[i].elements;
  if (total <= 0)
    total = 24;
  if (total >= have) {
    *used = have;
    return c;
  }
  for (int i = 0; i < l->nseg; i++) {
    long e = (long)llround((double)l->seg[i].elements * (double)total / (double)have);
    c.seg[i].elements = e < 1 ? 1 : e;
    got += c.seg[i].elements;
  }
  *used = got;
  return c;
}

static double halton(int i, int base) {
  double f = 1.0, x = 0.0;
  for (int k = i; k > 0; k /= base) {
    f /= base;
    x += f * (k % base);
  }
  return x;
}

/* Covariance, correlations, condition and identifiability at z (full mesh). */
static fm_status uncertainty(ctx *c, const double *z, const double *r0, fm_error *err) {
  fm_fit_result *r = c->r;
  const int m = r->nmeas, n = r->npar;
  double jac[FM_FIT_MAX_MEAS * FM_FIT_NPARAM], nrm[FM_FIT_NPARAM * FM_FIT_NPARAM];
  double d[FM_FIT_NPARAM], w[FM_FIT_NPARAM];
  int bad = 0;
  fm_status st = jacobian(c, z, r0, jac, &bad, err);
  if (st)
    return st;
  for (int j = 0; j < n; j++) {
    r->se[j] = r->se_prior[j] = NAN;
    for (int k = 0; k < n; k++)
      r->corr[j * n + k] = NAN;
  }
  r->cond = INFINITY;
  if (bad) {
    snprintf(r->why, sizeof r->why, "the Jacobian cannot be evaluated at the estimates");
    return FM_OK;
  }
  for (int j = 0; j < n; j++) { /* physical units */
    double s = dz_dv(r, j, r->est[j]);
    for (int i = 0; i < m; i++)
      jac[i * n + j] *= s;
  }
  for (int j = 0; j < n; j++) {
    double s = 0.0;
    for (int i = 0; i < m; i++)
      s += jac[i * n + j] * jac[i * n + j];
    d[j] = sqrt(s);
  }
  for (int j = 0; j < n; j++)
    if (!(d[j] > 0.0)) {
      snprintf(r->why, sizeof r->why, "the frequencies do not depend on %s here (zero column)",
               NAME[r->par[j]]);
      return FM_OK;
    }
  for (int p = 0; p < n; p++)
    for (int q = 0; q < n; q++) {
      double s = 0.0;
      for (int i = 0; i < m; i++)
        s += jac[i * n + p] * jac[i * n + q];
      nrm[p * n + q] = s / (d[p] * d[q]);
    }
  if (LAPACKE_dsyev(LAPACK_ROW_MAJOR, 'V', 'U', n, nrm, n, w) != 0)
    return fm_fail(err, FM_ENUM, "eigenvalues of J^T J did not converge");
  r->cond = w[0] > 0.0 ? w[n - 1] / w[0] : INFINITY;
  if (m < n)
    snprintf(r->why, sizeof r->why, "fewer measurements (%d) than unknowns (%d)", m, n);
  else if (!(r->cond <= FM_FIT_COND_MAX))
    snprintf(r->why, sizeof r->why,
             "J^T J is rank-deficient: condition number %.3g > %.0e (the measured modes "
             "cannot separate the unknowns)",
             r->cond, FM_FIT_COND_MAX);
  if (r->why[0])
    return FM_OK;
  r->identifiable = 1;
  /* C = D^-1 V W^-1 V^T D^-1 (nrm now holds V, eigenvectors in columns) */
  double s2 = m > n ? r->cost / (double)(m - n) : NAN;
  for (int p = 0; p < n; p++)
    for (int q = 0; q < n; q++) {
      double s = 0.0;
      for (int k = 0; k < n; k++)
        s += nrm[p * n + k] * nrm[q * n + k] / w[k];
      r->corr[p * n + q] = s / (d[p] * d[q]); /* the covariance for now */
    }
  for (int j = 0; j < n; j++) {
    r->se_prior[j] = sqrt(r->corr[j * n + j]);
    r->se[j] = sqrt(r->corr[j * n + j] * s2);
  }
  for (int p = 0; p < n; p++)
    for (int q = 0; q < n; q++)
      if (p != q)
        r->corr[p * n + q] /= r->se_prior[p] * r->se_prior[q];
  for (int j = 0; j < n; j++)
    r->corr[j * n + j] = 1.0;
  return FM_OK;
}

/* The exact frequencies and the critical pre-tension at the estimates. */
static fm_status crosscheck(ctx *c, fm_error *err) {
  fm_fit_result *r = c->r;
  double om[512];
  int nrig = 0;
  fm_error e2 = {0};
  r->max_exact_diff = NAN;
  if (fm_exact_modes(&r->fitted, c->pmax, om, &nrig, &e2) == FM_OK) {
    r->max_exact_diff = 0.0;
    for (int i = 0; i < r->nmeas; i++) {
      r->exact_hz[i] = om[r->mode[i] - 1] / (2.0 * FM_PI);
      r->max_exact_diff =
          fmax(r->max_exact_diff, fabs(r->model_hz[i] - r->exact_hz[i]) / r->exact_hz[i]);
    }
  } else {
    for (int i = 0; i < r->nmeas; i++)
      r->exact_hz[i] = NAN;
    warn(r, "no exact frequencies at the estimates: %s", e2.msg);
  }
  r->t0_crit = NAN;
  if (r->fitted.has_cable) {
    fm_status st = fm_link_t0_critical(&r->fitted, &r->t0_crit, err);
    if (st)
      return st;
    if (r->fitted.t0 > 0.9 * r->t0_crit)
      warn(r, "t0 = %.4g N is %.1f %% of the critical pre-tension %.4g N", r->fitted.t0,
           100.0 * r->fitted.t0 / r->t0_crit, r->t0_crit);
  }
  return FM_OK;
}

/* Store a local minimum of the search unless it repeats one (z within 1e-3). */
static void add_minimum(fm_fit_result *r, const double *z, double cost) {
  if (!isfinite(cost))
    return;
  for (int k = 0; k < r->nminima; k++) {
    double dmax = 0.0;
    for (int j = 0; j < r->npar; j++)
      dmax = fmax(dmax, fabs(z[j] - r->minima[k].v[j]));
    if (dmax < 1e-3) {
      if (cost < r->minima[k].cost) {
        memcpy(r->minima[k].v, z, (size_t)r->npar * sizeof *z);
        r->minima[k].cost = cost;
      }
      return;
    }
  }
  int k = r->nminima < FM_FIT_MAX_MINIMA ? r->nminima++ : FM_FIT_MAX_MINIMA - 1;
  if (k == FM_FIT_MAX_MINIMA - 1 && r->nminima == FM_FIT_MAX_MINIMA && !(cost < r->minima[k].cost))
    return;
  memcpy(r->minima[k].v, z, (size_t)r->npar * sizeof *z);
  r->minima[k].cost = cost;
  for (; k > 0 && r->minima[k].cost < r->minima[k - 1].cost; k--) {
    fm_fit_minimum t = r->minima[k];
    r->minima[k] = r->minima[k - 1];
    r->minima[k - 1] = t;
  }
}

fm_status fm_fit_link(const fm_link *l, const fm_fit_problem *p, fm_fit_result *out,
                      fm_error *err) {
  memset(out, 0, sizeof *out);
  fm_fit_result *r = out;
  fm_status st = fm_link_check(l, err);
  if (st || (st = setup(l, p, r, err)))
    return st;
  ctx c = {l, *l, p, r, 0, 0};
  for (int i = 0; i < p->nmeas; i++)
    c.pmax = p->mode[i] > c.pmax ? p->mode[i] : c.pmax;
  for (int i = 0; i < l->nseg; i++)
    r->final_elements += l->seg[i].elements;
  c.coarse = coarse_mesh(l, p->search_elements, &r->search_elements);
  const int n = r->npar;
  double z0[FM_FIT_NPARAM], z[FM_FIT_NPARAM], res[FM_FIT_MAX_MEAS];
  for (int j = 0; j < n; j++)
    z0[j] = v_to_z(r, j, r->start[j]);
  c.full = 1;
  if ((st = resid(&c, z0, res, &r->start_cost, err)))
    return st;
  /* the search: the link's own values, then Halton points of the box */
  static const int PRIME[FM_FIT_NPARAM] = {2, 3, 5, 7, 11, 13, 17, 19, 23};
  int nstart = 1 + (p->restarts < 0 ? 8 : p->restarts);
  c.full = 0;
  for (int s = 0; s < nstart; s++) {
    for (int j = 0; j < n; j++)
      z[j] = s == 0 ? z0[j] : 0.05 + 0.9 * halton(s, PRIME[j]);
    double cost;
    int it, conv;
    if ((st = lm(&c, z, 60, &cost, &it, &conv, err)))
      return st;
    r->nstarts++;
    add_minimum(r, z, cost);
  }
  if (r->nminima == 0)
    return fm_fail(err, FM_ENUM,
                   "no starting point of the fit could be evaluated (the link "
                   "buckles or leaves the model's range everywhere tried)");
  /* the polish on the link's mesh */
  memcpy(z, r->minima[0].v, (size_t)n * sizeof *z);
  c.full = 1;
  if ((st = lm(&c, z, 100, &r->cost, &r->iterations, &r->converged, err)))
    return st;
  if (!isfinite(r->cost))
    return fm_fail(err, FM_ENUM, "the fit's optimum cannot be evaluated on the link's mesh");
  if ((st = resid(&c, z, res, &r->cost, err)))
    return st;
  for (int j = 0; j < n; j++) {
    r->est[j] = z_to_v(r, j, z[j]);
    r->at_bound[j] = z[j] <= 1e-9 ? -1 : z[j] >= 1.0 - 1e-9 ? 1 : 0;
    if (r->at_bound[j])
      warn(r, "%s is at its %s bound %g %s: its standard error is not meaningful", NAME[r->par[j]],
           r->at_bound[j] < 0 ? "lower" : "upper", r->est[j], UNIT[r->par[j]]);
  }
  r->fitted = link_at(&c, z, 1);
  for (int i = 0; i < r->nmeas; i++) {
    r->resid[i] = res[i];
    r->model_hz[i] = r->meas_hz[i] * (1.0 + r->sigma * res[i]);
  }
  if (!r->converged)
    warn(r, "the polish stopped after %d iterations without meeting its tolerance", r->iterations);
  if (r->nminima > 1 && r->minima[1].cost < 1.0 + 4.0 * r->minima[0].cost)
    warn(r,
         "the search found %d local minima; the second best fits nearly as well "
         "(sum r^2 %.3g against %.3g): the estimate may not be unique",
         r->nminima, r->minima[1].cost, r->minima[0].cost);
  for (int k = 0; k < r->nminima; k++)
    for (int j = 0; j < n; j++)
      r->minima[k].v[j] = z_to_v(r, j, r->minima[k].v[j]);
  if ((st = uncertainty(&c, z, res, err)))
    return st;
  return crosscheck(&c, err);
}

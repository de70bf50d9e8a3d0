/*
 * integrate.c -- the time loop of fm_simulate (fm_transient.h): HHT-alpha
 * with Newton iterations, step halving where Newton does not converge, and
 * the energy bookkeeping of every kept step.
 */
#include "fm_transient.h"

#include "transient_internal.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define NEWTON_MAXIT 25
#define NEWTON_TOL 1e-11 /* |dq|_inf relative to |q|_inf */
#define MAX_HALVINGS 10

void fm_sim_warn(fm_sim_result *res, const char *fmt, ...) {
  if (res->nwarn >= FM_SIM_MAX_WARN)
    return;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(res->warn[res->nwarn++], sizeof res->warn[0], fmt, ap);
  va_end(ap);
}

void fm_sim_result_free(fm_sim_result *r) {
  if (!r)
    return;
  for (int c = 0; c < FM_H_NCOL; c++)
    free(r->h[c]);
  fm_identification_free(r->id);
  free(r);
}

typedef struct {
  const fm_simsys *ss;
  const fm_motion *mo;
  double alpha, beta, gamma;
  double *q, *v, *a;       /* state at the current time */
  double *q1, *v1, *a1;    /* trial state at the end of the step */
  double *r, *f, *fold, *tmp, *gq;
  double *mq, *bcol, *ccol; /* driven: Mth q, the Newton matrix's border column and row */
  double power, cvv;       /* torque x theta-dot and v^T C v at the current time */
  /* driven (fm_drive): the hub's state, the controller's integral, the torque */
  double th, thd, thdd, z, th1, thd1, thdd1, z1;
  double tau, tau1, terms[5], terms1[5], ref, ref1;
  double work, diss;       /* their integrals since t = 0, J */
  long substeps, iters, taken;
  int newton_max;
  /* reuse (none changes a number): the Newton matrix's coefficients at its
   * last factorisation (c0, c1, s1, sth, sg of step), jvalid 0 until then;
   * zvalid 1 while ss->z holds J^-1 of the cables' columns for that factor
   * (constant columns: without the compression); has_c 0 when C = 0; kq_ok
   * (mq_ok) 1 while kq (mthq) holds K q (Mth q) of the current q (record
   * makes them, the next step's start reads them, commit drops them) */
  double jkey[5];
  int jvalid, zvalid, has_c, kq_ok, mq_ok;
  double *kq, *mthq;
} integ;

static double dot(const double *x, const double *y, int n) {
  double s = 0.0;
  for (int i = 0; i < n; i++)
    s += x[i] * y[i];
  return s;
}

static double amax(const double *x, int n) {
  double m = 0.0;
  for (int i = 0; i < n; i++)
    m = fabs(x[i]) > m ? fabs(x[i]) : m;
  return m;
}

/* The cables' arguments at q: u = -q^T G1 q / 2 (the tip's foreshortening),
 * w = e^T q, theta_0 = e0^T q; gq = -G1 q (du/dq) into it->gq. */
static void tip_state(integ *it, const double *q, double *u, double *w, double *th0) {
  const fm_simsys *ss = it->ss;
  int n = ss->n;
  if (!ss->compression) { /* the paper's model: the cables on (L, w) */
    *u = 0.0;
    memset(it->gq, 0, (size_t)n * sizeof(double));
  } else {
    fm_band_mv(ss->G1, q, it->gq);
    for (int i = 0; i < n; i++)
      it->gq[i] = -it->gq[i];
    *u = 0.5 * dot(q, it->gq, n);
  }
  *w = dot(ss->e, q, n);
  *th0 = ss->e0 ? dot(ss->e0, q, n) : 0.0;
}

/* out = C v + (K - thd^2 Mth) q + D^T grad V_c, D = d(u, w, theta_0)/dq the
 * columns (gq, e, e0); the cables' gradient in grad[3] and Hessian in hess[9]
 * (on (u, w, theta_0)), which cables are taut (bit 0: +D, bit 1: -D) in *taut
 * (may be NULL); it->gq holds du/dq on return. */
static void internal_force(integ *it, const double *q, const double *v, double thd, double *out,
                           double grad[3], double hess[9], int *taut) {
  const fm_simsys *ss = it->ss;
  int n = ss->n;
  const int cur = q == it->q; /* the current state: record's products */
  const double *kq = cur && it->kq_ok ? it->kq : NULL;
  if (!kq)
    fm_band_mv(ss->K, q, it->tmp);
  if (it->has_c) {
    fm_band_mv(ss->C, v, out);
    for (int i = 0; i < n; i++)
      out[i] += kq ? kq[i] : it->tmp[i];
  } else
    memcpy(out, kq ? kq : it->tmp, (size_t)n * sizeof(double));
  if (thd != 0.0) {
    const double *mq = cur && it->mq_ok ? it->mthq : NULL;
    if (!mq)
      fm_band_mv(ss->Mth, q, it->tmp);
    for (int i = 0; i < n; i++)
      out[i] -= thd * thd * (mq ? mq[i] : it->tmp[i]);
  }
  double u, w, th0, ten[2];
  tip_state(it, q, &u, &w, &th0);
  fm_cables_eval3(&ss->cables, u, w, th0, grad, hess, NULL, ten);
  if (!ss->compression) {
    grad[0] = 0.0;
    hess[0] = hess[1] = hess[2] = hess[3] = hess[6] = 0.0;
  }
  if (taut)
    *taut = (ten[0] > 0.0) | (ten[1] > 0.0) << 1;
  if (grad[0] != 0.0 || grad[1] != 0.0 || grad[2] != 0.0)
    for (int i = 0; i < n; i++)
      out[i] += grad[0] * it->gq[i] + grad[1] * ss->e[i] + (ss->e0 ? grad[2] * ss->e0[i] : 0.0);
}

/* Hub torque on link and payload, tau = dH/dt with H = fth^T v + thd irig +
 * thd q^T Mth q at the current state; Mth q into it->mthq (mq_ok). */
static double torque(integ *it, double thd, double thdd) {
  const fm_simsys *ss = it->ss;
  int n = ss->n;
  if (!it->mq_ok)
    fm_band_mv(ss->Mth, it->q, it->mthq);
  it->mq_ok = 1;
  return dot(ss->fth, it->a, n) + thdd * ss->irig + thdd * dot(it->q, it->mthq, n) +
         2.0 * thd * dot(it->v, it->mthq, n);
}

static double vcv(integ *it, const double *v) {
  if (!it->has_c)
    return 0.0;
  fm_band_mv(it->ss->C, v, it->tmp);
  return dot(v, it->tmp, it->ss->n);
}

/* Factor J (band) and solve J x = b (nrhs columns of n) in place; 0 or the
 * pivot that is not positive. */
static int band_solve(fm_band *J, double *b, int nrhs) {
  int info = fm_sim_band_factor(J);
  if (!info)
    fm_sim_band_solve(J, b, nrhs);
  return info;
}

/* Assemble and factor the Newton matrix
 *   J = c0 M + s1 (c1 C + K) - sth Mth - sg G1
 * into ss->J unless it holds the factor of these coefficients already (after
 * the move, without the compression, one factor serves every step of a
 * run); 0 or the pivot that is not positive. */
static int newton_matrix(integ *it, double c0, double c1, double s1, double sth, double sg) {
  const fm_simsys *ss = it->ss;
  const double key[5] = {c0, c1, s1, sth, sg};
  if (it->jvalid && !memcmp(key, it->jkey, sizeof key))
    return 0;
  const size_t nb = (size_t)(ss->kd + 1) * (size_t)ss->n;
  double *J = ss->J->ab;
  for (size_t k = 0; k < nb; k++)
    J[k] = c0 * ss->M->ab[k] + s1 * (c1 * ss->C->ab[k] + ss->K->ab[k]) - sth * ss->Mth->ab[k] -
           sg * ss->G1->ab[k];
  it->jvalid = it->zvalid = 0;
  int info = fm_sim_band_factor(ss->J);
  if (info)
    return info;
  memcpy(it->jkey, key, sizeof key);
  it->jvalid = 1;
  return 0;
}

/* Newton converged after iters iterations: count them (0). */
static int newton_done(integ *it, int iters) {
  it->iters += iters;
  it->taken++;
  if (iters > it->newton_max)
    it->newton_max = iters;
  return 0;
}

/* Solve the m x m system a x = b (row-major, partial pivoting) in place; -1
 * when singular. */
static int small_solve(int m, double *a, double *b) {
  for (int c = 0; c < m; c++) {
    int p = c;
    for (int r = c + 1; r < m; r++)
      if (fabs(a[m * r + c]) > fabs(a[m * p + c]))
        p = r;
    if (!(fabs(a[m * p + c]) > 0.0))
      return -1;
    for (int k = 0; k < m; k++) {
      double t = a[m * c + k];
      a[m * c + k] = a[m * p + k];
      a[m * p + k] = t;
    }
    double t = b[c];
    b[c] = b[p];
    b[p] = t;
    for (int r = c + 1; r < m; r++) {
      double f = a[m * r + c] / a[m * c + c];
      for (int k = c; k < m; k++)
        a[m * r + k] -= f * a[m * c + k];
      b[r] -= f * b[c];
    }
  }
  for (int c = m - 1; c >= 0; c--) {
    for (int k = c + 1; k < m; k++)
      b[c] -= a[m * c + k] * b[k];
    b[c] /= a[m * c + c];
  }
  return 0;
}

/* Solve (B + U S U^T) x = b in place for nrhs right-hand sides (columns of
 * n in b): B = ss->J (band, factored by newton_matrix), U the columns (gq,
 * e, e0) of the cables' arguments, S = s1 hess (Woodbury: the columns couple
 * the tip, and theta_0 with it, beyond the band). */
static int newton_solve(integ *it, const double *hess, double s1, double *b, int nrhs) {
  const fm_simsys *ss = it->ss;
  const int n = ss->n, m = ss->e0 ? 3 : 2;
  int any = 0;
  for (int k = 0; k < 9; k++)
    any |= hess[k] != 0.0;
  const double *u[3] = {it->gq, ss->e, ss->e0};
  if (any && !it->zvalid) { /* Z = B^-1 U, kept while B and U stay (no compression) */
    for (int c = 0; c < m; c++)
      memcpy(ss->z + (size_t)c * (size_t)n, u[c], (size_t)n * sizeof(double));
    fm_sim_band_solve(ss->J, ss->z, m);
    it->zvalid = !ss->compression;
  }
  fm_sim_band_solve(ss->J, b, nrhs);
  if (!any)
    return 0;
  /* cap = I + S U^T Z, rhs = S U^T y */
  double utz[9], cap0[9];
  for (int a = 0; a < m; a++)
    for (int c = 0; c < m; c++)
      utz[m * a + c] = dot(u[a], ss->z + (size_t)c * (size_t)n, n);
  for (int a = 0; a < m; a++)
    for (int c = 0; c < m; c++) {
      double v = 0.0;
      for (int k = 0; k < m; k++)
        v += s1 * hess[3 * a + k] * utz[m * k + c];
      cap0[m * a + c] = (a == c) + v;
    }
  for (int j = 0; j < nrhs; j++) {
    double *bj = b + (size_t)j * (size_t)n, uty[3], cap[9], rhs[3];
    memcpy(cap, cap0, sizeof cap);
    for (int a = 0; a < m; a++)
      uty[a] = dot(u[a], bj, n);
    for (int a = 0; a < m; a++) {
      rhs[a] = 0.0;
      for (int c = 0; c < m; c++)
        rhs[a] += s1 * hess[3 * a + c] * uty[c];
    }
    if (small_solve(m, cap, rhs))
      return -1;
    for (int c = 0; c < m; c++) {
      const double *zc = ss->z + (size_t)c * (size_t)n;
      for (int i = 0; i < n; i++)
        bj[i] -= zc[i] * rhs[c];
    }
  }
  return 0;
}

/* The motor torque of a driven hub (transient_internal.h). */
double fm_sim_drive_torque(const fm_simsys *ss, const fm_motion *mo, double t, double th,
                           double thd, double z, double w, double mr, double terms[5],
                           double *ref, double dtau[5], int *sat) {
  const fm_drive *d = &ss->drive;
  double raw;
  for (int k = 0; k < 5; k++)
    terms[k] = dtau[k] = 0.0;
  *ref = 0.0;
  if (d->kind == FM_DRIVE_PID) {
    double r, rd, rdd;
    fm_motion_eval(mo, t, &r, &rd, &rdd);
    *ref = r;
    terms[0] = d->kp * (r - th);
    terms[1] = d->kd * (rd - thd);
    terms[2] = d->ki * z;
    terms[3] = d->kw * w + 0.0; /* + 0: no -0 in the history at rest */
    terms[4] = d->km * mr + 0.0;
    raw = terms[0] + terms[1] + terms[2] + terms[3] + terms[4];
    dtau[0] = -d->kp;
    dtau[1] = -d->kd;
    dtau[2] = d->ki;
    dtau[3] = d->kw;
    dtau[4] = d->km;
  } else { /* the table, linear between its points, 0 after it ends (and before it starts) */
    const double *tt = d->tab_t, *tq = d->tab_tau;
    int nt = d->ntab;
    raw = 0.0;
    if (t >= tt[0] && t <= tt[nt - 1]) {
      int lo = 0, hi = nt - 1;
      while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (tt[mid] <= t)
          lo = mid;
        else
          hi = mid;
      }
      double f = (t - tt[lo]) / (tt[hi] - tt[lo]);
      raw = tq[lo] + f * (tq[hi] - tq[lo]);
    }
  }
  double lim = d->torque_limit > 0.0 ? d->torque_limit : INFINITY;
  *sat = fabs(raw) >= lim;
  if (*sat) {
    for (int k = 0; k < 5; k++)
      dtau[k] = 0.0;
    return copysign(lim, raw);
  }
  return raw;
}

/* One HHT step of length h from t: the trial state in q1, v1, a1.
 * 0 on convergence, -1 if Newton did not converge or J was not positive
 * definite. */
static int step(integ *it, double t, double h) {
  const fm_simsys *ss = it->ss;
  const int n = ss->n;
  const double al = it->alpha, be = it->beta, ga = it->gamma;
  double th, thd0, thdd0, thd1, thdd1, grad[3], hess[9];
  fm_motion_eval(it->mo, t, &th, &thd0, &thdd0);
  fm_motion_eval(it->mo, t + h, &th, &thd1, &thdd1);
  internal_force(it, it->q, it->v, thd0, it->fold, grad, hess, NULL);
  for (int i = 0; i < n; i++) {
    it->fold[i] += thdd0 * ss->fth[i];
    it->q1[i] = it->q[i] + h * it->v[i] + 0.5 * h * h * it->a[i];
  }
  const double c0 = 1.0 / (be * h * h), c1 = ga / (be * h), ca = 1.0 / (2.0 * be) - 1.0;
  double rprev = INFINITY;
  int taut_prev = -1;
  for (int iter = 1; iter <= NEWTON_MAXIT; iter++) {
    for (int i = 0; i < n; i++) {
      it->a1[i] = c0 * (it->q1[i] - it->q[i] - h * it->v[i]) - ca * it->a[i];
      it->v1[i] = it->v[i] + h * ((1.0 - ga) * it->a[i] + ga * it->a1[i]);
    }
    int taut;
    internal_force(it, it->q1, it->v1, thd1, it->f, grad, hess, &taut);
    fm_band_mv(ss->M, it->a1, it->r);
    for (int i = 0; i < n; i++)
      it->r[i] = -(it->r[i] + (1.0 + al) * (it->f[i] + thdd1 * ss->fth[i]) - al * it->fold[i]);
    /* Round-off floor: the residual stopped falling while the cables kept
     * their state, so the last (already applied) correction was the last one
     * that meant anything.  Fine meshes reach it before NEWTON_TOL. */
    double rn = amax(it->r, n);
    if (rn == 0.0 || (iter > 2 && taut == taut_prev && rn > 0.25 * rprev))
      return newton_done(it, iter - 1);
    rprev = rn;
    taut_prev = taut;
    /* the band part: inertia, damping, structure, spin and the compression
     * grad[0] G1 the cables' pull puts into the link; the cables' Hessian on
     * (u, w, theta_0) by Woodbury */
    const double s1 = 1.0 + al, sth = s1 * thd1 * thd1, sg = s1 * grad[0];
    if (newton_matrix(it, c0, c1, s1, sth, sg) || newton_solve(it, hess, s1, it->r, 1))
      return -1;
    for (int i = 0; i < n; i++)
      it->q1[i] += it->r[i];
    double dq = amax(it->r, n), qn = amax(it->q1, n);
    if (dq <= NEWTON_TOL * qn || dq == 0.0) {
      for (int i = 0; i < n; i++) {
        it->a1[i] = c0 * (it->q1[i] - it->q[i] - h * it->v[i]) - ca * it->a[i];
        it->v1[i] = it->v[i] + h * ((1.0 - ga) * it->a[i] + ga * it->a1[i]);
      }
      return newton_done(it, iter);
    }
  }
  return -1;
}

/* The reference's error e = theta_ref - theta at t (0 unless a PID drive). */
static double track_error(const integ *it, double t, double th) {
  if (it->ss->drive.kind != FM_DRIVE_PID)
    return 0.0;
  double r, rd, rdd;
  fm_motion_eval(it->mo, t, &r, &rd, &rdd);
  return r - th;
}

/* One HHT step of a driven hub (fm_drive): the unknowns are q and theta at
 * t + h; the hub's row
 *   R_th = fth^T a + I(q) thdd + (1 + al) g(t + h) - al g(t),
 *   I(q) = irig + jm + q^T Mth q,  g = 2 thd q^T Mth v + c thd - tau,
 * borders the band rows of q, which carry fth thdd as inertia; Newton's
 * matrix [J b; c^T d] is solved by bordering (two solves with the band and
 * the cables' Woodbury, then a scalar).  0 on convergence, -1 if not. */
static int step_driven(integ *it, double t, double h) {
  const fm_simsys *ss = it->ss;
  const int n = ss->n;
  const double al = it->alpha, be = it->beta, ga = it->gamma, s1 = 1.0 + al;
  const double len = ss->length, jtot = ss->irig + ss->jm, cf = ss->friction;
  double grad[3], hess[9], dtau[5];
  int sat;
  internal_force(it, it->q, it->v, it->thd, it->fold, grad, hess, NULL);
  fm_band_mv(ss->Mth, it->q, it->mq);
  const double g0 = 2.0 * it->thd * dot(it->v, it->mq, n) + cf * it->thd - it->tau;
  const double e0 = track_error(it, t, it->th);
  for (int i = 0; i < n; i++)
    it->q1[i] = it->q[i] + h * it->v[i] + 0.5 * h * h * it->a[i];
  it->th1 = it->th + h * it->thd + 0.5 * h * h * it->thdd;
  const double c0 = 1.0 / (be * h * h), c1 = ga / (be * h), ca = 1.0 / (2.0 * be) - 1.0;
  double rprev = INFINITY;
  int taut_prev = -1, sat_prev = -1;
  for (int iter = 1; iter <= NEWTON_MAXIT; iter++) {
    for (int i = 0; i < n; i++) {
      it->a1[i] = c0 * (it->q1[i] - it->q[i] - h * it->v[i]) - ca * it->a[i];
      it->v1[i] = it->v[i] + h * ((1.0 - ga) * it->a[i] + ga * it->a1[i]);
    }
    it->thdd1 = c0 * (it->th1 - it->th - h * it->thd) - ca * it->thdd;
    it->thd1 = it->thd + h * ((1.0 - ga) * it->thdd + ga * it->thdd1);
    it->z1 = it->z + 0.5 * h * (e0 + track_error(it, t + h, it->th1));
    int taut;
    internal_force(it, it->q1, it->v1, it->thd1, it->f, grad, hess, &taut);
    double w1 = dot(ss->e, it->q1, n), m1 = dot(ss->er, it->q1, n);
    it->tau1 = fm_sim_drive_torque(ss, it->mo, t + h, it->th1, it->thd1, it->z1, w1, m1,
                                   it->terms1, &it->ref1, dtau, &sat);
    fm_band_mv(ss->Mth, it->q1, it->mq);
    const double qmq = dot(it->q1, it->mq, n), qmv = dot(it->v1, it->mq, n);
    const double inert = jtot + qmq;
    fm_band_mv(ss->M, it->a1, it->r);
    for (int i = 0; i < n; i++)
      it->r[i] = -(it->r[i] + ss->fth[i] * it->thdd1 + s1 * it->f[i] - al * it->fold[i]);
    const double g1 = 2.0 * it->thd1 * qmv + cf * it->thd1 - it->tau1;
    const double rth = -(dot(ss->fth, it->a1, n) + inert * it->thdd1 + s1 * g1 - al * g0);
    double rn = fmax(amax(it->r, n), fabs(rth) / len);
    if (rn == 0.0 || (iter > 2 && taut == taut_prev && sat == sat_prev && rn > 0.25 * rprev))
      return newton_done(it, iter - 1);
    rprev = rn;
    taut_prev = taut;
    sat_prev = sat;
    const double sth = s1 * it->thd1 * it->thd1, sg = s1 * grad[0];
    if (newton_matrix(it, c0, c1, s1, sth, sg))
      return -1;
    /* the border: b = dR_q/dth, c = dR_th/dq, d = dR_th/dth */
    fm_band_mv(ss->Mth, it->v1, it->tmp);
    for (int i = 0; i < n; i++) {
      it->bcol[i] = c0 * ss->fth[i] - s1 * 2.0 * it->thd1 * c1 * it->mq[i];
      it->ccol[i] = c0 * ss->fth[i] + 2.0 * it->thdd1 * it->mq[i] +
                    s1 * (2.0 * it->thd1 * (it->tmp[i] + c1 * it->mq[i]) - dtau[3] * ss->e[i] -
                               dtau[4] * ss->er[i]);
    }
    const double dtot = dtau[0] + dtau[1] * c1 - dtau[2] * 0.5 * h *
                                                      (ss->drive.kind == FM_DRIVE_PID);
    const double dd = c0 * inert + s1 * (c1 * (2.0 * qmv + cf) - dtot);
    if (newton_solve(it, hess, s1, it->r, 2)) /* r and bcol: adjacent columns */
      return -1;
    const double den = dd - dot(it->ccol, it->bcol, n);
    if (!(fabs(den) > 0.0))
      return -1;
    const double dth = (rth - dot(it->ccol, it->r, n)) / den;
    for (int i = 0; i < n; i++) {
      it->r[i] -= it->bcol[i] * dth;
      it->q1[i] += it->r[i];
    }
    it->th1 += dth;
    double dq = fmax(amax(it->r, n), fabs(dth) * len);
    double qn = fmax(amax(it->q1, n), fabs(it->th1) * len);
    if (dq <= NEWTON_TOL * qn || dq == 0.0) {
      for (int i = 0; i < n; i++) {
        it->a1[i] = c0 * (it->q1[i] - it->q[i] - h * it->v[i]) - ca * it->a[i];
        it->v1[i] = it->v[i] + h * ((1.0 - ga) * it->a[i] + ga * it->a1[i]);
      }
      it->thdd1 = c0 * (it->th1 - it->th - h * it->thd) - ca * it->thdd;
      it->thd1 = it->thd + h * ((1.0 - ga) * it->thdd + ga * it->thdd1);
      it->z1 = it->z + 0.5 * h * (e0 + track_error(it, t + h, it->th1));
      it->tau1 = fm_sim_drive_torque(ss, it->mo, t + h, it->th1, it->thd1, it->z1,
                                     dot(ss->e, it->q1, n), dot(ss->er, it->q1, n), it->terms1,
                                     &it->ref1, dtau, &sat);
      return newton_done(it, iter);
    }
  }
  return -1;
}

/* Accept the trial state at time t (end of a step of length h). */
static void commit(integ *it, double t, double h) {
  double *sw;
  sw = it->q, it->q = it->q1, it->q1 = sw;
  sw = it->v, it->v = it->v1, it->v1 = sw;
  sw = it->a, it->a = it->a1, it->a1 = sw;
  it->kq_ok = it->mq_ok = 0;
  double th, thd, thdd, p, c = vcv(it, it->v);
  if (it->ss->driven) { /* the motor's work and the friction's loss */
    it->th = it->th1, it->thd = it->thd1, it->thdd = it->thdd1, it->z = it->z1;
    it->tau = it->tau1, it->ref = it->ref1;
    memcpy(it->terms, it->terms1, sizeof it->terms);
    p = it->tau * it->thd;
    c += it->ss->friction * it->thd * it->thd;
  } else {
    fm_motion_eval(it->mo, t, &th, &thd, &thdd);
    p = torque(it, thd, thdd) * thd;
  }
  it->work += 0.5 * h * (it->power + p);
  it->diss += 0.5 * h * (it->cvv + c);
  it->power = p;
  it->cvv = c;
}

/* Advance from t by h, halving where Newton fails. */
static int advance(integ *it, double t, double h, int depth) {
  if ((it->ss->driven ? step_driven(it, t, h) : step(it, t, h)) == 0) {
    commit(it, t + h, h);
    return 0;
  }
  if (depth >= MAX_HALVINGS)
    return -1;
  it->substeps++;
  if (advance(it, t, 0.5 * h, depth + 1))
    return -1;
  return advance(it, t + 0.5 * h, 0.5 * h, depth + 1);
}

static void record(integ *it, double *const *hist, long k, double t) {
  const fm_simsys *ss = it->ss;
  int n = ss->n;
  double th, thd, thdd, ten[2], vc, u, w, th0;
  if (ss->driven)
    th = it->th, thd = it->thd, thdd = it->thdd;
  else
    fm_motion_eval(it->mo, t, &th, &thd, &thdd);
  tip_state(it, it->q, &u, &w, &th0);
  fm_cables_eval3(&ss->cables, u, w, th0, NULL, NULL, &vc, ten);
  hist[FM_RUN_UC][k] = u;
  hist[FM_RUN_TH0][k] = th0;
  if (!ss->compression) { /* the foreshortening, whether the cables see it or not */
    fm_band_mv(ss->G1, it->q, it->tmp);
    u = -0.5 * dot(it->q, it->tmp, n);
  } /* else tip_state's, 0.5 q^T (-G1 q): the same number */
  fm_band_mv(ss->M, it->v, it->tmp);
  double kin = 0.5 * dot(it->v, it->tmp, n) + thd * dot(ss->fth, it->v, n) +
               0.5 * thd * thd * ss->irig;
  if (!it->mq_ok) /* commit's torque made it */
    fm_band_mv(ss->Mth, it->q, it->mthq);
  it->mq_ok = 1;
  const double qmq = dot(it->q, it->mthq, n);
  kin += 0.5 * thd * thd * (qmq + ss->jm);
  fm_band_mv(ss->K, it->q, it->kq);
  it->kq_ok = 1;
  double strain = 0.5 * dot(it->q, it->kq, n);
  double *const *h = hist;
  h[FM_H_T][k] = t;
  h[FM_H_THETA][k] = th;
  h[FM_H_THD][k] = thd;
  h[FM_H_W][k] = w;
  h[FM_H_SLOPE][k] = dot(ss->es, it->q, n);
  h[FM_RUN_UF][k] = u;
  h[FM_H_DRTP][k] = fm_sim_drtp(ss->length, w, u);
  h[FM_H_T1][k] = ten[0];
  h[FM_H_T2][k] = ten[1];
  h[FM_H_KIN][k] = kin;
  h[FM_H_STRAIN][k] = strain;
  h[FM_H_CABLE][k] = vc;
  h[FM_H_TOTAL][k] = kin + strain + vc;
  h[FM_H_WORK][k] = it->work;
  h[FM_H_DISS][k] = it->diss;
  h[FM_H_TORQUE][k] = ss->driven ? it->tau
                                  : dot(ss->fth, it->a, n) + thdd * ss->irig + thdd * qmq +
                                        2.0 * thd * dot(it->v, it->mthq, n); /* torque() */
  h[FM_H_THREF][k] = ss->driven ? it->ref : 0.0;
  h[FM_H_TAU_P][k] = ss->driven ? it->terms[0] : 0.0;
  h[FM_H_TAU_D][k] = ss->driven ? it->terms[1] : 0.0;
  h[FM_H_TAU_I][k] = ss->driven ? it->terms[2] : 0.0;
  h[FM_H_TAU_W][k] = ss->driven ? it->terms[3] : 0.0;
  h[FM_H_TAU_M][k] = ss->driven ? it->terms[4] : 0.0;
  hist[FM_RUN_Z][k] = ss->driven ? it->z : 0.0;
  hist[FM_RUN_MR][k] = ss->driven ? dot(ss->er, it->q, n) : 0.0;
}

/* 1 when the state (q, v, a) is finite. */
static int finite_state(const integ *it) {
  for (int i = 0; i < it->ss->n; i++)
    if (!isfinite(it->q[i]) || !isfinite(it->v[i]) || !isfinite(it->a[i]))
      return 0;
  return 1;
}

/* 1 when the trial state of the last step tried is finite. */
static int finite_trial(const integ *it) {
  for (int i = 0; i < it->ss->n; i++)
    if (!isfinite(it->q1[i]) || !isfinite(it->v1[i]))
      return 0;
  return 1;
}

/* 1 when every column of history row k is finite (energies and torque
 * overflow before the state does). */
static int finite_row(double *const *h, long k) {
  for (int c = 0; c < FM_H_NCOL; c++)
    if (!isfinite(h[c][k]))
      return 0;
  return 1;
}

/* The run stops where a number stops being one: no inf or nan reaches the
 * summary or the history. */
static fm_status diverged(fm_error *err, double t, const integ *it) {
  double th, thd, thdd;
  fm_motion_eval(it->mo, t, &th, &thd, &thdd);
  if (it->ss->driven)
    th = it->th, thd = it->thd, thdd = it->thdd;
  return fm_fail(err, FM_ENUM,
                 "diverged at t = %.6g s: the state is no longer finite (hub angle %.3g rad, "
                 "rate %.3g rad/s, acceleration %.3g rad/s^2); the motion is beyond what "
                 "this model integrates",
                 t, th, thd, thdd);
}

/* Keep every `every`-th recorded step and the last one. */
static void thin_history(fm_sim_result *r, int every) {
  if (every <= 1)
    return;
  long j = 0;
  for (long k = 0; k < r->nout; k++)
    if (k % every == 0 || k == r->nout - 1) {
      for (int c = 0; c < FM_H_NCOL; c++)
        r->h[c][j] = r->h[c][k];
      j++;
    }
  r->nout = j;
  for (int c = 0; c < FM_H_NCOL; c++) {
    double *shrunk = realloc(r->h[c], (size_t)j * sizeof(double));
    if (shrunk) /* else the longer block stays: correct, only bigger */
      r->h[c] = shrunk;
  }
}

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

fm_status fm_simulate(const fm_model *m, const fm_sim_opts *o, fm_sim_result **out,
                      fm_error *err) {
  *out = NULL;
  fm_status st = fm_model_check(m, err);
  if (st)
    return st;
  fm_link l = fm_link_from_model(m);
  fm_sim_opts om = *o;
  if (!om.resolve_modes && !om.basis) /* the model's `modes` (fm_sim_opts) */
    om.resolve_modes = m->modes < 2 * (int)m->elements ? m->modes : 2 * (int)m->elements;
  return fm_simulate_link(&l, &om, out, err);
}

/* Counters of one integration. */
typedef struct {
  long substeps, iters, taken;
  int newton_max;
} run_stats;

/* Integrate the system from rest (tip at w0) over nsteps steps of dt,
 * recording every step into h[c][0..nsteps]. */
static fm_status integrate_run(fm_simsys *ss, const fm_sim_opts *o, long nsteps, double dt,
                               double *const *h, run_stats *rs, fm_error *err) {
  int n = ss->n;
  fm_status st = FM_OK;
  double *buf = fm_calloc((size_t)n * 17, sizeof(double));
  if (!buf)
    return fm_fail(err, FM_ESYS, "out of memory for the integrator");
  integ it = {.ss = ss, .mo = &o->motion, .alpha = o->hht_alpha};
  it.gamma = 0.5 - it.alpha;
  it.beta = 0.25 * (1.0 - it.alpha) * (1.0 - it.alpha);
  double *p = buf;
  it.q = p, p += n;
  it.v = p, p += n;
  it.a = p, p += n;
  it.q1 = p, p += n;
  it.v1 = p, p += n;
  it.a1 = p, p += n;
  it.r = p, p += n;
  it.bcol = p, p += n; /* right after r: newton_solve's second column */
  it.ccol = p, p += n;
  it.mq = p, p += n;
  it.f = p, p += n;
  it.fold = p, p += n;
  it.gq = p, p += n;
  it.kq = p, p += n;
  it.mthq = p, p += n;
  it.tmp = p;
  for (size_t k = 0; k < (size_t)(ss->kd + 1) * (size_t)n; k++)
    it.has_c |= ss->C->ab[k] != 0.0;
  /* initial state: at rest, the tip deflected by w0; a0 from the equations */
  for (int i = 0; i < n; i++)
    it.q[i] = o->w0 * ss->shape0[i];
  double th, thd, thdd, g3[3], h9[9];
  fm_motion_eval(it.mo, 0.0, &th, &thd, &thdd);
  if (ss->driven) /* at rest: the hub's acceleration is solved for below */
    thd = thdd = 0.0;
  internal_force(&it, it.q, it.v, thd, it.a, g3, h9, NULL);
  for (int i = 0; i < n; i++)
    it.a[i] = -(it.a[i] + thdd * ss->fth[i]);
  memcpy(ss->J->ab, ss->M->ab, (size_t)(ss->kd + 1) * (size_t)n * sizeof(double));
  if (ss->driven) { /* [M fth; fth^T I] [a; thdd] = [-f; tau - c thd] at rest */
    double dtau[5];
    int sat;
    it.th = 0.0; /* at rest at 0: a reference that starts elsewhere (a table) is a step */
    it.thd = 0.0;
    it.tau = fm_sim_drive_torque(ss, it.mo, 0.0, it.th, 0.0, 0.0, dot(ss->e, it.q, n),
                                 dot(ss->er, it.q, n), it.terms, &it.ref, dtau, &sat);
    memcpy(it.bcol, ss->fth, (size_t)n * sizeof(double));
    memcpy(it.r, it.a, (size_t)n * sizeof(double));
    int info = band_solve(ss->J, it.r, 2);
    fm_band_mv(ss->Mth, it.q, it.mq);
    double inert = ss->irig + ss->jm + dot(it.q, it.mq, n);
    double den = inert - dot(ss->fth, it.bcol, n);
    if (info || !(den > 0.0)) {
      st = fm_fail(err, FM_ENUM, "the mass matrix is not positive definite");
      goto done;
    }
    it.thdd = (it.tau - dot(ss->fth, it.r, n)) / den;
    for (int i = 0; i < n; i++)
      it.a[i] = it.r[i] - it.bcol[i] * it.thdd;
    it.power = 0.0;
  } else {
    if (band_solve(ss->J, it.a, 1)) {
      st = fm_fail(err, FM_ENUM, "the mass matrix is not positive definite");
      goto done;
    }
    it.power = torque(&it, thd, thdd) * thd;
  }
  it.cvv = vcv(&it, it.v);
  record(&it, h, 0, 0.0);
  for (long i = 1; i <= nsteps; i++) {
    double t = (double)(i - 1) * dt;
    if (!finite_state(&it)) {
      st = diverged(err, t, &it);
      goto done;
    }
    if (advance(&it, t, dt, 0)) {
      double th1, thd1, thdd1;
      fm_motion_eval(it.mo, t + dt, &th1, &thd1, &thdd1);
      if (!isfinite(th1) || !isfinite(thd1) || !isfinite(thdd1) || !finite_trial(&it)) {
        st = diverged(err, t + dt, &it);
        goto done;
      }
      st = fm_fail(err, FM_ENUM,
                   "Newton iterations did not converge at t = %.6g s even with the step "
                   "halved %d times (dt = %.3g s): the cable nonlinearity or the spin "
                   "softening is too strong for this step",
                   t, MAX_HALVINGS, dt / pow(2.0, MAX_HALVINGS));
      goto done;
    }
    record(&it, h, i, (double)i * dt);
    if (!finite_state(&it) || !finite_row(h, i)) {
      st = diverged(err, (double)i * dt, &it);
      goto done;
    }
  }
  rs->substeps += it.substeps;
  rs->iters += it.iters;
  rs->taken += it.taken;
  rs->newton_max = it.newton_max > rs->newton_max ? it.newton_max : rs->newton_max;
done:
  free(buf);
  return st;
}

/* A history of nsteps + 1 rows per column into h (NULLs on failure). */
static fm_status history_alloc(double **h, int ncol, long nsteps, fm_error *err) {
  for (int c = 0; c < ncol; c++)
    if (!(h[c] = malloc((size_t)(nsteps + 1) * sizeof(double)))) {
      for (int j = 0; j <= c; j++) {
        free(h[j]);
        h[j] = NULL;
      }
      return fm_fail(err, FM_ESYS, "out of memory for a history of %ld steps", nsteps + 1);
    }
  return FM_OK;
}

static void history_free(double **h, int ncol) {
  for (int c = 0; c < ncol; c++) {
    free(h[c]);
    h[c] = NULL;
  }
}

/* History steps to t_end for a step near dt: even (the runs take 2 and 4
 * times as many steps at dt/2 and half as many at 2 dt), at least 2; 0 when
 * the finest run would exceed FM_SIM_MAX_STEPS. */
static long even_steps(double t_end, double dt) {
  double nst = ceil(t_end / dt * (1.0 - 1e-12));
  if (2.0 * nst > FM_SIM_MAX_STEPS)
    return 0;
  long n = nst < 2.0 ? 2 : (long)nst;
  return n + (n & 1);
}

/* The runs of one history of nh steps of dt = t_end / nh, finest first:
 * extrapolated (o->extrapolate), y[0] at dt/2 (2 nh steps), y[1] at dt,
 * y[2] at 2 dt; plain, y[0] at dt, y[1] at 2 dt.  Those already there (the
 * previous, twice coarser history's finer runs, moved down by the caller)
 * are kept. */
static fm_status run_levels(fm_simsys *ss, const fm_sim_opts *o, long nh,
                            double *y[3][FM_RUN_NCOL], run_stats *rs, fm_sim_result *r,
                            fm_error *err) {
  int nlev = o->extrapolate ? 3 : 2;
  long finest = o->extrapolate ? 2 * nh : nh;
  for (int lv = 0; lv < nlev; lv++) {
    if (y[lv][0])
      continue;
    long ns = finest >> lv;
    fm_status st = history_alloc(y[lv], FM_RUN_NCOL, ns, err);
    if (!st)
      st = integrate_run(ss, o, ns, o->t_end / (double)ns, y[lv], rs, err);
    if (st == FM_ENUM && lv == nlev - 1) {
      /* the coarsest run serves the estimate only: the history stands, its
       * error is unknown (err_rel infinite: error control halves dt) */
      fm_sim_warn(r, "the run at 2 dt = %.3g s for the error estimate failed (%.120s): no "
                     "estimate at dt = %.3g s",
                  2.0 * o->t_end / (double)nh, err->msg, o->t_end / (double)nh);
      history_free(y[lv], FM_RUN_NCOL);
      err->status = FM_OK;
      err->msg[0] = '\0';
      continue;
    }
    if (st)
      return st;
  }
  return FM_OK;
}

fm_status fm_simulate_link(const fm_link *l, const fm_sim_opts *o, fm_sim_result **out,
                           fm_error *err) {
  *out = NULL;
  fm_status st = fm_link_check(l, err);
  if (st || (st = fm_sim_opts_check_link(l, o, err)))
    return st;
  fm_sim_result *r = calloc(1, sizeof *r);
  if (!r)
    return fm_fail(err, FM_ESYS, "out of memory for the simulation result");
  r->fund = -1;
  r->driven = o->drive.kind;
  r->rtol = o->dt > 0.0 ? 0.0 : o->rtol;
  fm_simsys *ss = NULL;
  if ((st = fm_simsys_build(l, o, &ss, r, err)))
    goto fail;
  /* the default step, and the first of an error-controlled run: 20 per
   * period of mode resolve_modes */
  r->dt_default = 2.0 * FM_PI / ss->omega_res / 20.0;
  double dt = o->dt > 0.0 ? o->dt : r->dt_default;
  long nsteps = even_steps(o->t_end, dt);
  if (!nsteps) {
    st = fm_fail(err, FM_EINPUT,
                 "%.3g steps of %.3g s: more than %.0e; give a larger dt or fewer "
                 "resolve_modes",
                 ceil(o->t_end / dt), dt, FM_SIM_MAX_STEPS);
    goto fail;
  }
  dt = o->t_end / (double)nsteps;
  /* A move that falls between two steps is not simulated: the hub would jump. */
  const fm_motion *mo = &o->motion;
  if (mo->profile != FM_PROFILE_HOLD && mo->profile != FM_PROFILE_TABLE && mo->duration < dt) {
    st = fm_fail(err, FM_EINPUT,
                 "motion 'duration' = %.3g s is shorter than the time step dt = %.3g s: the "
                 "move would fall between two steps; give a longer duration or a smaller dt",
                 mo->duration, dt);
    goto fail;
  }
  /* Every step is recorded: the summary and the identification read them all,
   * and `every` thins the history only afterwards (thin_history).  The
   * history is the Richardson extrapolation of the runs at dt/2 and dt, its
   * error estimated against that of the runs at dt and 2 dt, or the run at
   * dt, its error estimated against the run at 2 dt (transient_err.c). */
  run_stats rs = {0};
  double t0 = now(), *y[3][FM_RUN_NCOL] = {{0}};
  if ((st = run_levels(ss, o, nsteps, y, &rs, r, err)))
    goto fail_runs;
  /* Error control: halve dt until rtol is met (the two finer runs are reused
   * as the next history's coarser ones), at most FM_SIM_MAX_TRIES histories. */
  r->tries = 1;
  for (;;) {
    history_free(r->h, FM_H_NCOL);
    if ((st = history_alloc(r->h, FM_H_NCOL, nsteps, err)))
      goto fail_runs;
    r->nout = nsteps + 1;
    r->nsteps = nsteps;
    r->dt = o->t_end / (double)nsteps;
    if (o->extrapolate)
      fm_sim_extrapolate(ss, y, nsteps, fm_sim_move_end(o), r);
    else
      fm_sim_step_doubling(ss, y, nsteps, fm_sim_move_end(o), r);
    if (!(r->rtol > 0.0) || (r->err_rel <= r->rtol && r->err_events_ok) ||
        r->tries >= FM_SIM_MAX_TRIES)
      break;
    if (!even_steps(o->t_end, 0.5 * r->dt)) {
      fm_sim_warn(r, "rtol = %g needs more than %.0e steps; the run keeps dt = %.3g s", r->rtol,
                  FM_SIM_MAX_STEPS, r->dt);
      break;
    }
    int top = o->extrapolate ? 2 : 1; /* the coarsest run, dropped */
    history_free(y[top], FM_RUN_NCOL);
    for (int lv = top; lv > 0; lv--)
      memcpy(y[lv], y[lv - 1], sizeof y[lv]);
    memset(y[0], 0, sizeof y[0]);
    nsteps *= 2;
    if ((st = run_levels(ss, o, nsteps, y, &rs, r, err)))
      goto fail_runs;
    r->tries++;
  }
  for (int lv = 0; lv < 3; lv++)
    history_free(y[lv], FM_RUN_NCOL);
  r->err_ok = (r->rtol > 0.0 ? r->err_rel <= r->rtol : 1) && r->err_events_ok;
  if (!r->err_events_ok)
    fm_sim_warn(r, "the runs at %s (dt = %.3g s) disagree on the cables' slack/taut "
                   "switches (%ld, %ld): a cable grazes slack, the error is not smooth in dt "
                   "and the estimate %.3g is no bound on it; give a smaller dt, or rtol",
                o->extrapolate ? "dt/2 and dt" : "dt and 2 dt", r->dt,
                r->err_switches[o->extrapolate ? 0 : 1], r->err_switches[o->extrapolate ? 1 : 2],
                r->err_rel);
  if (!(r->rtol > 0.0) && r->err_rel > FM_SIM_ERR_WARN && isfinite(r->err_rel))
    fm_sim_warn(r, "the history's estimated relative rms error is %.3g at the fixed dt = %.3g s: "
                   "give a smaller dt, or rtol",
                r->err_rel, r->dt);
  if (r->rtol > 0.0 && !(r->err_rel <= r->rtol))
    fm_sim_warn(r, "the estimated history error %.3g exceeds rtol = %g after %d halvings of "
                   "dt (dt = %.3g s)",
                r->err_rel, r->rtol, r->tries - 1, r->dt);
  r->wall = now() - t0;
  r->substeps = rs.substeps;
  r->newton_max = rs.newton_max;
  r->newton_mean = (double)rs.iters / (double)(rs.taken ? rs.taken : 1);
  fm_simsys_free(ss);
  ss = NULL;
  if ((st = fm_sim_summarize(l, o, r, err)))
    goto fail;
  thin_history(r, o->every);
  *out = r;
  return FM_OK;

fail_runs:
  for (int lv = 0; lv < 3; lv++)
    history_free(y[lv], FM_RUN_NCOL);
fail:
  fm_simsys_free(ss);
  fm_sim_result_free(r);
  return st;
}

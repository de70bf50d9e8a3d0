/* response.c -- the exact and the reduced frequency response of one pair
 * (fm_response.h). */
#include "fm_response.h"

#include "fm_exact.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The exact output per unit input from the harmonic state at omega. */
static double complex exact_output(const fm_link *l, const fm_plant_output *o,
                                   const fm_exact_state *s, double omega) {
  double len = fm_link_length(l);
  switch (o->kind) {
  case FM_OUT_HUB_ANGLE:
    return s->theta0;
  case FM_OUT_HUB_RATE:
    return I * omega * s->theta0;
  case FM_OUT_TIP_DEFLECTION:
    return s->w_tip - len * s->theta0;
  case FM_OUT_TIP_POSITION:
    return s->w_tip;
  case FM_OUT_TIP_ACCELERATION:
    return -omega * omega * s->w_tip;
  case FM_OUT_ROOT_MOMENT:
    return s->root_moment;
  case FM_OUT_CABLE_TENSION: { /* fm_plant.h: the +D cable, linearised */
    const double l0 = hypot(len, l->d);
    return l->k * (len * s->u_tip - l->d * s->w_tip + l->d * len * s->theta0) / l0;
  }
  case FM_OUT_POINT_DEFLECTION:
    return s->w_pt[o->point] - l->pts[o->point].x * s->theta0;
  }
  return NAN;
}

/* The viscous hub friction c (fm_link.friction) closed around the undamped
 * exact response: the damped dynamic stiffness D + i omega c e e^T (e on
 * theta_0) is D's rank-one update, so (Sherman-Morrison, no approximation)
 * the damper's torque is tau = -i omega c theta_0 of the damped state,
 * tau = -i omega c theta_q / (1 + i omega c theta_t), theta_q the undamped
 * hub angle under the load q (*s) and theta_t under a unit torque, and the
 * output *y (undamped, per unit input, on entry) gains y_t tau, y_t the
 * output under the unit torque.  With eta > 0 D is the hysteretic one
 * (fm_exact_harmonic_damped; *si the imaginary parts) and the same holds in
 * complex arithmetic.  The undamped D is real and symmetric
 * (fm_exact_harmonic_load); at its natural frequencies it is singular, and
 * so is this (FM_ENUM), though the damped link is not. */
static fm_status hub_friction(const fm_link *l, const fm_plant_output *o, const fm_exact_load *q,
                              double eta, const fm_exact_state *s, const fm_exact_state *si,
                              double omega, double complex *y, fm_error *err) {
  const double complex ic = I * omega * l->friction;
  fm_exact_state t = *s, ti = eta != 0.0 ? *si : *s;
  if (q->torque != 1.0 || q->force != 0.0 || q->hub_acc != 0.0) {
    const fm_exact_load qt = {1.0, 0.0, 0.0};
    fm_status st = eta == 0.0 ? fm_exact_harmonic_load(l, omega, &qt, &t, err)
                              : fm_exact_harmonic_damped(l, omega, eta, &qt, &t, &ti, err);
    if (st)
      return st;
  }
  /* the states are complex with eta: re + i im */
  const double complex th_q = s->theta0 + (eta != 0.0 ? I * si->theta0 : 0.0);
  const double complex th_t = t.theta0 + (eta != 0.0 ? I * ti.theta0 : 0.0);
  double complex yt = exact_output(l, o, &t, omega);
  if (eta != 0.0)
    yt += I * exact_output(l, o, &ti, omega);
  const double complex tau = -ic * th_q / (1.0 + ic * th_t);
  *y += yt * tau;
  return FM_OK;
}

/* The exact response per unit input at omega (rad/s): undamped, or
 * hysteretic with eta > 0, and with the hub friction closed around it when
 * friction > 0 (a hub that turns). */
static fm_status exact_point(const fm_link *l, const fm_plant_output *o, const fm_exact_load *q,
                             double eta, double friction, double omega, double complex *y,
                             fm_error *err) {
  fm_exact_state s, si;
  fm_status st = eta == 0.0 ? fm_exact_harmonic_load(l, omega, q, &s, err)
                            : fm_exact_harmonic_damped(l, omega, eta, q, &s, &si, err);
  if (st)
    return st;
  *y = exact_output(l, o, &s, omega);
  if (eta != 0.0) /* the outputs are linear in the state: re + i im */
    *y += I * exact_output(l, o, &si, omega);
  return friction > 0.0 ? hub_friction(l, o, q, eta, &s, &si, omega, y, err) : FM_OK;
}

/* The reduced plant's first output with hysteretic damping eta, in the
 * frequency domain (fm_response.h): as only EI is damped, the kept modes'
 * equations gain i eta Phi^T K_b Phi (fm_plant.kb_modal; the Galerkin
 * projection of i eta K_b, which couples the modes where cables or springs
 * carry part of their strain energy; on a link of bending alone it is
 * diagonal and mode i's term is 1 / (omega_i^2 (1 + i eta) - omega^2)), the
 * rigid mode untouched; an acceleration output's stiffness part of C
 * (C[2i] = -g omega_i, from eta'' = -omega_i^2 eta + ...) likewise; a
 * displacement output's D (the static correction's residual flexibility,
 * the truncated modes', mostly bending) over 1 + i eta; eta = 0 is the
 * undamped C (i omega I - A)^-1 B + D.  a is nx x nx complex scratch, x nx,
 * piv nx. */
static fm_status reduced_output(const fm_plant *p, fm_plant_kind kind, double eta, double omega,
                                double complex *a, double complex *x, lapack_int *piv,
                                double complex *g, fm_error *err) {
  const int n = p->nx;
  const double complex h = 1.0 + I * eta;
  const int acc = kind == FM_OUT_TIP_ACCELERATION, disp = kind != FM_OUT_HUB_RATE && !acc;
  for (int i = 0; i < n; i++) {
    for (int j = 0; j < n; j++)
      a[(size_t)i + (size_t)j * (size_t)n] = -p->a[(size_t)i * (size_t)n + (size_t)j];
    a[(size_t)i + (size_t)i * (size_t)n] += I * omega;
    x[i] = p->b[i];
  }
  /* eta'' gains -i eta sum_j B_ij eta_j, B = Phi^T K_b Phi (fm_plant.kb_modal),
   * eta_j = x[2j] / omega_j */
  const int nm = p->nmodes;
  for (int i = p->nrigid; i < nm && eta != 0.0; i++)
    for (int j = p->nrigid; j < nm; j++) {
      const double om = 2.0 * FM_PI * p->hz[j];
      a[(2 * (size_t)i + 1) + 2 * (size_t)j * (size_t)n] +=
          I * eta * p->kb_modal[(size_t)i * (size_t)nm + (size_t)j] / om;
    }
  lapack_int info = LAPACKE_zgesv(LAPACK_COL_MAJOR, n, 1, (lapack_complex_double *)a, n, piv,
                                  (lapack_complex_double *)x, n);
  if (info != 0)
    return fm_fail(err, info < 0 ? FM_ESYS : FM_ENUM,
                   "response: the reduced model is singular at %.17g rad/s (%s; zgesv info %d)",
                   omega, eta == 0.0 ? "a pole on the axis" : "damped", (int)info);
  double complex s = disp && eta != 0.0 ? p->d[0] / h : p->d[0];
  for (int i = 0; i < n; i++)
    s += p->c[i] * x[i];
  if (acc && eta != 0.0) /* the acceleration's stiffness part: C[2i] = -g_i omega_i holds g_i */
    for (int i = p->nrigid; i < nm; i++) {
      const double gi = -p->c[2 * i] / (2.0 * FM_PI * p->hz[i]);
      for (int j = p->nrigid; j < nm; j++)
        s += -I * eta * gi * p->kb_modal[(size_t)i * (size_t)nm + (size_t)j] /
             (2.0 * FM_PI * p->hz[j]) * x[2 * j];
    }
  *g = s;
  return FM_OK;
}

static double tip_position(const fm_exact_state *s, void *ctx) {
  (void)ctx;
  return s->w_tip;
}

/* The exact zeros known for the pair (fm_response.h), the reduced plant's,
 * and the nearest of these to each of those. */
static fm_status zeros(const fm_link *l, const fm_plant_opts *o, const fm_exact_load *q,
                       fm_response *r, fm_error *err) {
  const fm_plant *p = r->plant;
  fm_status st = fm_plant_zeros(p, 0, &r->rzeros, &r->nrzeros, err);
  if (st)
    return st;
  const int ne = p->nmodes - p->nrigid;
  if (o->input == FM_IN_HUB_TORQUE && o->out[0].kind == FM_OUT_TIP_POSITION && ne > 0) {
    enum { MAXZ = 64 };
    double sig[MAXZ], w1 = 2.0 * FM_PI * p->hz[p->nrigid], wt = 2.0 * FM_PI * p->hz[p->nmodes - 1];
    int ns = 0;
    st = fm_exact_real_zeros(l, q, tip_position, NULL, w1 / 100.0, fmax(20.0 * w1, 2.0 * wt), MAXZ,
                             sig, &ns, &r->zeros_upto, err);
    if (st)
      return st;
    if (ns && !(r->ezeros = malloc(2 * (size_t)ns * sizeof *r->ezeros)))
      return fm_fail(err, FM_ESYS, "response: out of memory");
    for (int i = 0; i < ns; i++) {
      r->ezeros[2 * i] = -sig[i];
      r->ezeros[2 * i + 1] = sig[i];
    }
    r->nezeros = 2 * ns;
  } else if (r->nzeros) {
    if (!(r->ezeros = malloc((size_t)r->nzeros * sizeof *r->ezeros)))
      return fm_fail(err, FM_ESYS, "response: out of memory");
    for (int i = 0; i < r->nzeros; i++)
      r->ezeros[i] = I * 2.0 * FM_PI * r->zeros_hz[i];
    r->nezeros = r->nzeros;
  }
  if (r->nezeros && !(r->zmatch = malloc((size_t)r->nezeros * sizeof *r->zmatch)))
    return fm_fail(err, FM_ESYS, "response: out of memory");
  for (int i = 0; i < r->nezeros; i++) {
    r->zmatch[i] = -1;
    for (int j = 0; j < r->nrzeros; j++)
      if (r->zmatch[i] < 0 ||
          cabs(r->rzeros[j] - r->ezeros[i]) < cabs(r->rzeros[r->zmatch[i]] - r->ezeros[i]))
        r->zmatch[i] = j;
  }
  return FM_OK;
}

fm_status fm_response_new(const fm_link *l, const fm_plant_opts *o, double from, double to, int n,
                          fm_response **out, fm_error *err) {
  return fm_response_new_damped(l, o, 0.0, from, to, n, out, err);
}

fm_status fm_response_new_damped(const fm_link *l, const fm_plant_opts *o, double eta, double from,
                                 double to, int n, fm_response **out, fm_error *err) {
  *out = NULL;
  if (!(eta >= 0.0 && eta < 1.0))
    return fm_fail(err, FM_EINPUT,
                   "--eta: expected a loss factor 0 <= eta < 1 (hysteretic damping), got %g", eta);
  if (!(from > 0.0 && from < INFINITY))
    return fm_fail(err, FM_EINPUT, "--from: expected a finite frequency > 0 Hz (got %g)", from);
  if (!(to >= from && to < INFINITY))
    return fm_fail(err, FM_EINPUT, "--to: expected a finite frequency >= --from (%g Hz), got %g",
                   from, to);
  if (n < 1 || (n == 1 && to != from) || (n > 1 && to == from))
    return fm_fail(err, FM_EINPUT,
                   "--points: expected >= 2 points on a range (1 when --from = --to), got %d", n);
  if (o->nout != 1)
    return fm_fail(err, FM_EINPUT, "--output: expected one output (got %d)", o->nout);
  fm_response *r = calloc(1, sizeof *r);
  double complex *a = NULL, *x = NULL;
  lapack_int *piv = NULL;
  fm_status st = FM_OK;
  if (!r) {
    st = fm_fail(err, FM_ESYS, "response: out of memory");
    goto fail;
  }
  st = fm_plant_new(l, o, &r->plant, err);
  if (st)
    goto fail;
  r->n = n;
  r->hz = malloc((size_t)n * sizeof *r->hz);
  r->exact = malloc((size_t)n * sizeof *r->exact);
  r->reduced = malloc((size_t)n * sizeof *r->reduced);
  r->err = malloc((size_t)n * sizeof *r->err);
  int nx = r->plant->nx;
  a = malloc((size_t)nx * (size_t)nx * sizeof *a);
  x = malloc((size_t)nx * sizeof *x);
  piv = malloc((size_t)nx * sizeof *piv);
  if (!r->hz || !r->exact || !r->reduced || !r->err || !a || !x || !piv) {
    st = fm_fail(err, FM_ESYS, "response: out of memory (%d points)", n);
    goto fail;
  }
  r->eta = eta;
  r->friction = isinf(l->kt) ? 0.0 : l->friction; /* a clamped hub's is moot */
  r->band_hz = 0.5 * r->plant->hz[r->plant->nmodes - 1];
  r->max_err = NAN;
  const fm_exact_load q = {o->input == FM_IN_HUB_TORQUE ? 1.0 : 0.0,
                           o->input == FM_IN_TIP_FORCE ? 1.0 : 0.0,
                           o->input == FM_IN_HUB_ACCELERATION ? 1.0 : 0.0};
  for (int k = 0; k < n; k++) {
    double hz = n == 1 ? from : from * pow(to / from, (double)k / (double)(n - 1));
    double omega = 2.0 * FM_PI * hz;
    r->hz[k] = hz;
    st = reduced_output(r->plant, o->out[0].kind, eta, omega, a, x, piv, &r->reduced[k], err);
    if (st)
      goto fail;
    fm_error e2 = {0};
    fm_status se = exact_point(l, &o->out[0], &q, eta, r->friction, omega, &r->exact[k], &e2);
    if (se == FM_ENUM && strstr(e2.msg, "singular")) {
      r->exact[k] = NAN;
      r->err[k] = NAN;
      r->nsingular++;
      continue;
    }
    if (se) {
      *err = e2;
      st = se;
      goto fail;
    }
    double me = cabs(r->exact[k]);
    r->err[k] = fabs(cabs(r->reduced[k]) - me) / me;
    if (hz < r->band_hz && (isnan(r->max_err) || r->err[k] > r->max_err))
      r->max_err = r->err[k];
  }
  int ne = r->plant->nmodes - r->plant->nrigid;
  if (o->input == FM_IN_HUB_TORQUE && o->out[0].kind == FM_OUT_HUB_ANGLE && ne > 0) {
    /* collocated: the zeros are the natural frequencies with the hub clamped */
    fm_link lc = *l;
    lc.kt = INFINITY;
    r->zeros_hz = malloc((size_t)ne * sizeof *r->zeros_hz);
    if (!r->zeros_hz) {
      st = fm_fail(err, FM_ESYS, "response: out of memory");
      goto fail;
    }
    st = fm_exact_modes(&lc, ne, r->zeros_hz, NULL, err);
    if (st)
      goto fail;
    for (int i = 0; i < ne; i++)
      r->zeros_hz[i] /= 2.0 * FM_PI;
    r->nzeros = ne;
  }
  st = zeros(l, o, &q, r, err);
  if (st)
    goto fail;
  free(a);
  free(x);
  free(piv);
  *out = r;
  return FM_OK;
fail:
  free(a);
  free(x);
  free(piv);
  fm_response_free(r);
  return st;
}

void fm_response_free(fm_response *r) {
  if (!r)
    return;
  fm_plant_free(r->plant);
  free(r->hz);
  free(r->exact);
  free(r->reduced);
  free(r->err);
  free(r->zeros_hz);
  free(r->ezeros);
  free(r->rzeros);
  free(r->zmatch);
  free(r);
}

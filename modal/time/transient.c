/*
 * transient.c -- the hub-move simulation (fm_transient.h): the matrices of
 * the turning frame, the optional modal projection, and the HHT-alpha /
 * Newton time loop.  The summary (peaks, settling, identification) is in
 * transient_post.c.
 */
#include "fm_transient.h"

#include "fm_fem.h"
#include "fm_linkfe.h"
#include "fm_linkmodes.h"
#include "fm_modal.h"
#include "transient_internal.h"

#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

const char *const fm_history_names[FM_H_NCOL] = {
    "t",       "theta", "theta_dot", "w_tip", "slope_tip", "d_rtp", "T1", "T2",
    "kinetic", "strain", "cable",    "total", "work",      "dissipated", "torque",
    "theta_ref", "tau_p", "tau_d", "tau_i", "tau_w", "tau_m"};
const char *const fm_history_units[FM_H_NCOL] = {
    "s", "rad", "rad/s", "m", "rad", "m", "N", "N", "J", "J", "J", "J", "J", "J", "N m",
    "rad", "N m", "N m", "N m", "N m", "N m"};

fm_sim_opts fm_sim_opts_default(void) {
  fm_sim_opts o;
  memset(&o, 0, sizeof o);
  o.every = 1;
  o.compression = -1;
  o.motion = fm_motion_smooth(FM_PROFILE_QUINTIC, FM_PI / 2.0, 0.0, 1.0);
  return o;
}

static long link_elements(const fm_link *l) {
  long n = 0;
  for (int s = 0; s < l->nseg; s++)
    n += l->seg[s].elements;
  return n + l->npts;
}

fm_status fm_sim_opts_check(const fm_model *m, const fm_sim_opts *o, fm_error *err) {
  fm_link l = fm_link_from_model(m);
  return fm_sim_opts_check_link(&l, o, err);
}

fm_status fm_sim_opts_check_link(const fm_link *l, const fm_sim_opts *o, fm_error *err) {
  long nel = link_elements(l);
  double len = fm_link_length(l);
  if (!(o->t_end > 0.0) || !isfinite(o->t_end))
    return fm_fail(err, FM_EINPUT, "'t_end' must be a finite time > 0 s, got %g", o->t_end);
  if (o->dt < 0.0 || !isfinite(o->dt))
    return fm_fail(err, FM_EINPUT, "'dt' must be > 0 s (or absent for the default)");
  if (o->dt > 0.0 && o->t_end / o->dt > FM_SIM_MAX_STEPS)
    return fm_fail(err, FM_EINPUT, "t_end / dt = %.3g steps: at most %.0e", o->t_end / o->dt,
                   FM_SIM_MAX_STEPS);
  if (!(o->rtol >= 0.0 && o->rtol < 1.0))
    return fm_fail(err, FM_EINPUT,
                   "'rtol' must lie in [0, 1) (a relative rms error; 0: off), got %g", o->rtol);
  if (!(o->hht_alpha >= -1.0 / 3.0 && o->hht_alpha <= 0.0))
    return fm_fail(err, FM_EINPUT, "'alpha' (HHT) must lie in [-1/3, 0], got %g", o->hht_alpha);
  if (o->basis < 0 || o->basis > 2 * nel || o->basis > FM_SIM_MAX_BASIS)
    return fm_fail(err, FM_EINPUT, "'basis' must be 0 (full FE model) or 1..%ld modes, got %d",
                   2 * nel < FM_SIM_MAX_BASIS ? 2 * nel : FM_SIM_MAX_BASIS, o->basis);
  if (o->resolve_modes < 0 || o->resolve_modes > 2 * nel || o->resolve_modes > FM_SIM_MAX_BASIS)
    return fm_fail(err, FM_EINPUT, "'resolve_modes' must be 0 (the default) or 1..%ld, got %d",
                   2 * nel < FM_SIM_MAX_BASIS ? 2 * nel : FM_SIM_MAX_BASIS, o->resolve_modes);
  if (!(o->ray_a >= 0.0) || !(o->ray_b >= 0.0) || !isfinite(o->ray_a) || !isfinite(o->ray_b))
    return fm_fail(err, FM_EINPUT, "Rayleigh coefficients 'alpha_m' and 'beta_k' must be >= 0");
  if (!(o->zeta >= 0.0 && o->zeta < 1.0))
    return fm_fail(err, FM_EINPUT, "'ratio' (modal damping) must lie in [0, 1), got %g", o->zeta);
  if (o->zeta > 0.0 && o->basis == 0)
    return fm_fail(err, FM_EINPUT,
                   "modal damping 'ratio' needs a modal basis ([simulate] basis = m); the full FE "
                   "model takes Rayleigh damping (alpha_m, beta_k)");
  if (!(o->t0 >= 0.0) || !isfinite(o->t0))
    return fm_fail(err, FM_EINPUT, "'pretension' must be >= 0 N, got %g", o->t0);
  if (o->t0 > 0.0 && !l->has_cable)
    return fm_fail(err, FM_EINPUT, "'pretension' needs cables ([cable] k and D)");
  if (l->has_cable && o->t0 >= l->k * hypot(len, l->d))
    return fm_fail(err, FM_EINPUT,
                   "'pretension' = %g N would stretch the cables beyond twice their length "
                   "(k l0 = %g N)",
                   o->t0, l->k * hypot(len, l->d));
  if (!isfinite(o->w0) || fabs(o->w0) > 0.1 * len)
    return fm_fail(err, FM_EINPUT,
                   "'initial_tip' must be within 10 %% of the link length (small deflections), "
                   "got %g m",
                   o->w0);
  if (o->every < 1)
    return fm_fail(err, FM_EINPUT, "'every' must be >= 1");
  if (o->compression < -1 || o->compression > 1)
    return fm_fail(err, FM_EINPUT, "'compression' must be on, off or auto (got %d)",
                   o->compression);
  if (!(o->settle_tol >= 0.0) || !isfinite(o->settle_tol))
    return fm_fail(err, FM_EINPUT, "'settle_tol' must be >= 0 m");
  const fm_motion *mo = &o->motion;
  if (mo->profile != FM_PROFILE_HOLD && mo->profile != FM_PROFILE_TABLE) {
    if (!(mo->duration > 0.0) || !isfinite(mo->duration))
      return fm_fail(err, FM_EINPUT, "motion 'duration' must be > 0 s");
    if (!isfinite(mo->angle) || !isfinite(mo->start) || mo->start < 0.0)
      return fm_fail(err, FM_EINPUT, "motion 'angle' and 'start' (>= 0 s) must be finite");
  }
  const fm_drive *dr = &o->drive;
  if (!(l->friction >= 0.0) || !isfinite(l->friction))
    return fm_fail(err, FM_EINPUT, "hub: 'friction' must be >= 0 N m s/rad, got %g", l->friction);
  if (dr->kind != FM_DRIVE_MOTION) {
    if (l->kt != 0.0)
      return fm_fail(err, FM_EINPUT,
                     "hub: a motor torque ([control] or [motor] torque) drives a free hub: give "
                     "[hub] type = free (the hub here is %s)",
                     isinf(l->kt) ? "clamped" : "compliant");
    if (dr->kind == FM_DRIVE_PID &&
        (!isfinite(dr->kp) || !isfinite(dr->kd) || !isfinite(dr->ki) || !isfinite(dr->kw) || !isfinite(dr->km) ||
         dr->kp < 0.0 || dr->kd < 0.0 || dr->ki < 0.0))
      return fm_fail(err, FM_EINPUT,
                     "control: 'kp', 'kd', 'ki' must be finite and >= 0, 'tip_gain' and 'moment_gain' "
                     "finite");
    if (dr->kind == FM_DRIVE_PID && !(dr->kp > 0.0))
      return fm_fail(err, FM_EINPUT, "control: 'kp' must be > 0 N m/rad (nothing else holds "
                                     "the free hub to its reference)");
    if (!(dr->torque_limit >= 0.0))
      return fm_fail(err, FM_EINPUT, "motor: 'torque_limit' must be > 0 N m");
    if (dr->kind == FM_DRIVE_TABLE) {
      if (dr->ntab < 2 || !dr->tab_t || !dr->tab_tau)
        return fm_fail(err, FM_EINPUT, "motor: a torque table needs at least 2 rows");
      for (int i = 0; i < dr->ntab; i++)
        if (!isfinite(dr->tab_t[i]) || !isfinite(dr->tab_tau[i]) || dr->tab_t[i] < 0.0 ||
            (i && !(dr->tab_t[i] > dr->tab_t[i - 1])))
          return fm_fail(err, FM_EINPUT,
                         "motor: the torque table's times must be finite, >= 0 and increase "
                         "strictly, its torques finite (row %d)",
                         i + 1);
    }
  }
  /* what the turning-frame equations cannot hold (fm_simulate_link) */
  if (l->kt == 0.0 && dr->kind == FM_DRIVE_MOTION)
    return fm_fail(err, FM_EINPUT,
                   "hub: a free hub (kt = 0) cannot follow a prescribed [motion]: nothing "
                   "connects the motor to the link root; give the hub spring kt > 0, or drive "
                   "the free hub by a motor torque ([control] or [motor] torque)");
  if (l->ey != 0.0)
    return fm_fail(err, FM_EINPUT,
                   "payload offset_y = %g m puts the payload's centre off the link's axis: in "
                   "the turning frame it feels a centrifugal load across the link and a Coriolis "
                   "coupling (2 thd mp ey (w_L thd_L - theta_L wd_L)) that these equations, "
                   "written for masses on the axis, do not have; offset_x along the axis is "
                   "simulated",
                   l->ey);
  if (fm_link_axial(l))
    return fm_fail(err, FM_EINPUT,
                   "axial: an axially flexible link (finite EA with cables) moves its axial "
                   "DOFs under the centrifugal load thd^2 rho x and the Coriolis force 2 thd w_t "
                   "of the turning frame, which these equations (masses moving across the "
                   "axis only) leave out; simulate takes the link axially rigid (EA absent or "
                   "axial = rigid), `modal` analyses the axial rods");
  return FM_OK;
}

/* ---- the matrices of the turning frame ---------------------------------- */

void fm_simsys_free(fm_simsys *ss) {
  if (!ss)
    return;
  fm_band *b[] = {ss->M, ss->K, ss->Mth, ss->C, ss->G1, ss->J};
  for (size_t i = 0; i < sizeof b / sizeof b[0]; i++)
    fm_band_free(b[i]);
  free(ss->fth);
  free(ss->e);
  free(ss->es);
  free(ss->er);
  free(ss->e0);
  free(ss->z);
  free(ss->shape0);
  free(ss);
}

/* out = Phi^T A Phi (m x m) into a full band (kd = m - 1). */
static void project(const fm_band *a, const double *phi, int nfe, int m, double *y, fm_band *out) {
  int ld = out->kd + 1;
  for (int j = 0; j < m; j++) {
    fm_band_mv(a, phi + (size_t)j * (size_t)nfe, y);
    for (int i = 0; i <= j; i++) {
      const double *pi = phi + (size_t)i * (size_t)nfe;
      double sum = 0.0;
      for (int k = 0; k < nfe; k++)
        sum += pi[k] * y[k];
      out->ab[(size_t)(out->kd + i - j) + (size_t)j * (size_t)ld] = sum;
    }
  }
}

static fm_band *band_new(int n, int kd, int *bad) {
  fm_band *b = fm_band_new(n, kd);
  if (!b)
    *bad = 1;
  return b;
}

/* Band width of a mesh's coordinate lists. */
static int list_kd(const fm_linkfe *fe) {
  int kd = 1;
  for (long k = 0; k < fe->nz; k++)
    kd = fe->ci[k] - fe->ri[k] > kd ? fe->ci[k] - fe->ri[k] : kd;
  return kd;
}

/* M, K (the structural mesh's lists: no cables, no compression) and
 * G1 = -dK/dN into bands. */
static void lists_to_bands(const fm_linkfe *fe, fm_band *M, fm_band *K, fm_band *G1) {
  for (long k = 0; k < fe->nz; k++) {
    int i = fe->ri[k], j = fe->ci[k];
    *fm_band_at(M, i, j) += fe->mv[k];
    *fm_band_at(K, i, j) += fe->kv[k];
    *fm_band_at(G1, i, j) -= fe->gv[k];
  }
}

/* The spin tension's geometric stiffness (centrifugal option) on the mesh:
 * P(x) = int_x^L rho s ds + the points beyond x (m_p x_p) + mp (L + ex). */
static void spin_band(const fm_linkfe *fe, fm_band *g) {
  const fm_link *l = &fe->link;
  double len = fe->x[fe->nnodes - 1], p_end = l->mp * (len + l->ex);
  for (int e = fe->nel - 1; e >= 0; e--) {
    double x0 = fe->x[e], x1 = fe->x[e + 1], ke[16];
    for (int p = 0; p < l->npts; p++)
      if (fe->pt_node[p] == e + 1)
        p_end += l->pts[p].mass * x1;
    fm_element_geometric(x1 - x0, x1, p_end, fe->el_rho[e], 1, ke);
    int d[4] = {fe->dof_w[e], fe->dof_t[e], fe->dof_w[e + 1], fe->dof_t[e + 1]};
    for (int i = 0; i < 4; i++)
      for (int j = 0; j < 4; j++)
        if (d[i] >= 0 && d[j] >= 0 && d[i] <= d[j] && (d[i] < d[j] || i == j))
          *fm_band_at(g, d[i], d[j]) += ke[4 * i + j];
    p_end += 0.5 * fe->el_rho[e] * (x1 * x1 - x0 * x0);
  }
}

/* Factor a copy of the band a into f and solve f x = b in place; 0 or LAPACK's info. */
static int band_solve_copy(const fm_band *a, fm_band *f, double *b) {
  memcpy(f->ab, a->ab, (size_t)(a->kd + 1) * (size_t)a->n * sizeof(double));
  int info = LAPACKE_dpbtrf(LAPACK_COL_MAJOR, 'U', f->n, f->kd, f->ab, f->kd + 1);
  if (info)
    return info;
  return LAPACKE_dpbtrs(LAPACK_COL_MAJOR, 'U', f->n, f->kd, 1, f->ab, f->kd + 1, b, f->n);
}

fm_status fm_simsys_build(const fm_link *link, const fm_sim_opts *o, fm_simsys **out,
                          fm_sim_result *res, fm_error *err) {
  *out = NULL;
  fm_status st = FM_OK;
  fm_link l = *link, ls;
  l.t0 = l.has_cable ? o->t0 : 0.0;
  const int driven = o->drive.kind != FM_DRIVE_MOTION;
  if (driven) { /* the link clamped to the free hub, whose angle is a state */
    l.kt = INFINITY;
    l.jm = 0.0;
  }
  ls = l; /* the structure without the cables: the same DOFs (no axial DOF, checked) */
  ls.has_cable = 0;
  ls.t0 = 0.0;
  fm_linkfe *fe = NULL, *fs = NULL;
  double *y = NULL, *lambda = NULL, *phi = NULL, *r = NULL;
  fm_band *fM = NULL, *fK = NULL, *fMth = NULL, *fG1 = NULL, *work = NULL;
  /* Refuse, before allocating, a run the machine cannot hold: the two meshes,
   * the modes, the four FE bands of the turning frame, the six of the
   * integrated model with the factor of its step matrix (full FE model), and
   * about 20 vectors over the FE DOFs. */
  double nel_d = (double)link_elements(&l), nfe_d = 2.0 * nel_d + 1.0;
  double band = 8.0 * (FM_KD + 1) * nfe_d;
  int nm_d = o->resolve_modes > o->basis ? o->resolve_modes : o->basis;
  if (!nm_d)
    nm_d = 1;
  double need = 2.0 * fm_linkfe_bytes(&l) + 8.0 * nfe_d * (3.0 * (nm_d + 4.0) + nm_d) +
                5.0 * band + (o->basis ? 0.0 : 8.0 * band) + 20.0 * 8.0 * nfe_d;
  char what[64];
  snprintf(what, sizeof what, "%.0f elements in a simulation", nel_d);
  if ((st = fm_memory_check(need, what, err)))
    return st;
  if (l.has_cable && l.t0 > 0.0) {
    double tc = INFINITY;
    if ((st = fm_link_t0_critical(&l, &tc, err)))
      return st;
    if (!(l.t0 < tc))
      return fm_fail(err, FM_EINPUT,
                     "pre-tension %g N buckles the link: its compression 2 T0 L/l0 = %g N "
                     "reaches the critical pre-tension %.6g N",
                     l.t0, fm_link_compression(&l), tc);
  }
  fm_simsys *ss = calloc(1, sizeof *ss);
  if (!ss)
    return fm_fail(err, FM_ESYS, "out of memory setting up the simulation");
  double len = fm_link_length(&l);
  ss->cables = fm_cables_make(l.has_cable, l.k, l.d, len, l.t0);
  ss->driven = driven;
  ss->drive = o->drive;
  ss->jm = driven ? link->jm : 0.0;
  ss->friction = link->friction;
  ss->motion = &o->motion;
  ss->compression = o->compression < 0 ? l.t0 > 0.0 : o->compression != 0;
  res->compression = l.has_cable && ss->compression;
  res->k_lin = fm_cables_linear(&ss->cables);
  res->root_turns = 0;
  res->k_wth0 = res->k_th0 = 0.0;
  if (l.has_cable && isfinite(l.kt)) { /* the anchors turn with theta_0 */
    /* without a pre-tension both are slack at w_L = 0: one side's cable, taut
     * for w_L > 0 (the other's by symmetry the same), as kc is one side's */
    double hess[9], w = l.t0 > 0.0 ? 0.0 : 1e-9 * len;
    fm_cables_eval3(&ss->cables, 0.0, w, 0.0, NULL, hess, NULL, NULL);
    res->root_turns = 1;
    res->k_wth0 = hess[5];
    res->k_th0 = hess[8];
  }

  /* The linearised model: the extended link's FE model, cables and compression
   * included (`modal`'s); the structure alone for the turning-frame matrices. */
  if (!(fe = fm_linkfe_new(&l, err)) || !(fs = fm_linkfe_new(&ls, err)))
    goto fail;
  if (fe->n != fs->n) {
    st = fm_fail(err, FM_EINPUT, "internal: the cables change the mesh's DOFs");
    goto fail;
  }
  int nfe = fe->n, nres = o->resolve_modes ? o->resolve_modes : (o->basis ? o->basis : 1);
  int nm = nres > o->basis ? nres : o->basis;
  if (nm > nfe)
    nm = nfe;
  if (nres > nm)
    nres = nm;
  lambda = fm_alloc((size_t)nm * sizeof(double));
  phi = fm_alloc((size_t)nm * (size_t)nfe * sizeof(double));
  if (!lambda || !phi)
    goto nomem;
  fm_linkfe_info info = {0};
  if ((st = fm_linkfe_modes(fe, nm, lambda, phi, &info, err)) != FM_OK)
    goto fail;
  if (!info.converged)
    fm_sim_warn(res, "the modes of the linearised model did not converge: the default step "
                     "and the modal basis are suspect");
  res->nmodal = nm < 16 ? nm : 16;
  for (int i = 0; i < res->nmodal; i++)
    res->modal_hz[i] = fm_hz_from_lambda(lambda[i]);
  ss->omega_res = sqrt(lambda[nres - 1]);

  /* FE matrices of the turning frame; the cables are not in K. */
  int bad = 0, kdf = list_kd(fs);
  fM = band_new(nfe, kdf, &bad);
  fK = band_new(nfe, kdf, &bad);
  fMth = band_new(nfe, kdf, &bad);
  fG1 = band_new(nfe, kdf, &bad);
  work = band_new(nfe, kdf, &bad);
  y = fm_calloc((size_t)nfe, sizeof(double));
  r = fm_calloc((size_t)nfe, sizeof(double));
  double *fth = fm_calloc((size_t)nfe, sizeof(double));
  double *shape = fm_calloc((size_t)nfe, sizeof(double));
  if (bad || !y || !r || !fth || !shape) {
    free(fth);
    free(shape);
    goto nomem;
  }
  lists_to_bands(fs, fM, fK, fG1);
  /* Mth: M less the rotary inertias (jp, the points', jm: no theta-dot^2 term) */
  memcpy(fMth->ab, fM->ab, (size_t)(kdf + 1) * (size_t)nfe * sizeof(double));
  int tip = fe->nnodes - 1;
  *fm_band_at(fMth, fe->dof_t[tip], fe->dof_t[tip]) -= l.jp;
  for (int p = 0; p < l.npts; p++)
    *fm_band_at(fMth, fe->dof_t[fe->pt_node[p]], fe->dof_t[fe->pt_node[p]]) -= l.pts[p].inertia;
  if (fe->dof_t[0] >= 0)
    *fm_band_at(fMth, fe->dof_t[0], fe->dof_t[0]) -= l.jm;
  if (o->centrifugal) {
    fm_band *g = fm_band_new(nfe, kdf);
    if (!g) {
      free(fth);
      free(shape);
      goto nomem;
    }
    spin_band(fs, g);
    for (size_t i = 0; i < (size_t)(kdf + 1) * (size_t)nfe; i++)
      fMth->ab[i] -= g->ab[i];
    fm_band_free(g);
  }
  /* f_th = M r, r the rigid rotation (w = x, theta = 1 at every node, theta_0 = 1) */
  if (fe->dof_t[0] >= 0)
    r[fe->dof_t[0]] = 1.0;
  for (int j = 1; j < fe->nnodes; j++) {
    r[fe->dof_w[j]] = fe->x[j];
    r[fe->dof_t[j]] = 1.0;
  }
  fm_band_mv(fM, r, fth);
  ss->irig = 0.0;
  for (int i = 0; i < nfe; i++)
    ss->irig += r[i] * fth[i];
  if (fe->dof_t[0] < 0) { /* a clamped root turns with the hub too: its slope is 1 in r */
    double me[16];
    fm_element_mass(fe->x[1], fe->el_rho[0], me);
    for (int i = 2; i < 4; i++) {
      int g = i == 2 ? fe->dof_w[1] : fe->dof_t[1];
      fth[g] += me[4 * i + 1];
      ss->irig += 2.0 * r[g] * me[4 * i + 1];
    }
    ss->irig += me[5];
  }
  /* the static shape of a tip load on the structure (no cable), unit tip deflection */
  shape[fe->dof_w[tip]] = 1.0;
  if (band_solve_copy(fK, work, shape)) {
    free(fth);
    free(shape);
    st = fm_fail(err, FM_ENUM, "the link's stiffness is not positive definite");
    goto fail;
  }
  double wt = shape[fe->dof_w[tip]];
  for (int i = 0; i < nfe; i++)
    shape[i] /= wt;

  int n = o->basis ? o->basis : nfe, kd = o->basis ? o->basis - 1 : kdf;
  ss->n = n;
  ss->kd = kd;
  ss->basis = o->basis;
  ss->length = len;
  ss->M = band_new(n, kd, &bad);
  ss->K = band_new(n, kd, &bad);
  ss->Mth = band_new(n, kd, &bad);
  ss->G1 = band_new(n, kd, &bad);
  ss->C = band_new(n, kd, &bad);
  ss->J = band_new(n, kd, &bad);
  /* the root moment M_root = EI w''(0+) of the first element, EI (6 w_1 - 2 h
   * theta_1 - 4 h theta_0) / h^2 (theta_0: a compliant hub's turn; fm_plant's
   * FM_OUT_ROOT_MOMENT) */
  const double rm_h = fe->x[1] - fe->x[0], rm_ei = fe->el_ei[0];
  const int rm_dof[3] = {fe->dof_w[1], fe->dof_t[1], fe->dof_t[0]};
  const double rm_c[3] = {6.0 * rm_ei / (rm_h * rm_h), -2.0 * rm_ei / rm_h, -4.0 * rm_ei / rm_h};
  ss->e = fm_calloc((size_t)n, sizeof(double));
  ss->es = fm_calloc((size_t)n, sizeof(double));
  ss->er = fm_calloc((size_t)n, sizeof(double));
  ss->z = fm_calloc((size_t)n * 3, sizeof(double));
  if (fe->dof_t[0] >= 0 && !(ss->e0 = fm_calloc((size_t)n, sizeof(double))))
    bad = 1;
  if (bad || !ss->e || !ss->es || !ss->er || !ss->z) {
    free(fth);
    free(shape);
    goto nomem;
  }
  if (!o->basis) {
    ss->fth = fth;
    ss->shape0 = shape;
    size_t bytes = (size_t)(kd + 1) * (size_t)n * sizeof(double);
    memcpy(ss->M->ab, fM->ab, bytes);
    memcpy(ss->K->ab, fK->ab, bytes);
    memcpy(ss->Mth->ab, fMth->ab, bytes);
    memcpy(ss->G1->ab, fG1->ab, bytes);
    ss->e[fe->dof_w[tip]] = 1.0;
    ss->es[fe->dof_t[tip]] = 1.0;
    if (ss->e0)
      ss->e0[fe->dof_t[0]] = 1.0;
    for (int k = 0; k < 3; k++)
      if (rm_dof[k] >= 0)
        ss->er[rm_dof[k]] += rm_c[k];
  } else {
    project(fM, phi, nfe, n, y, ss->M);
    project(fK, phi, nfe, n, y, ss->K);
    project(fMth, phi, nfe, n, y, ss->Mth);
    project(fG1, phi, nfe, n, y, ss->G1);
    ss->fth = fm_alloc((size_t)n * sizeof(double));
    ss->shape0 = fm_alloc((size_t)n * sizeof(double));
    if (!ss->fth || !ss->shape0) {
      free(fth);
      free(shape);
      goto nomem;
    }
    /* eta0 = Phi^T M q0 (the M-orthogonal projection of the initial shape) */
    fm_band_mv(fM, shape, y);
    for (int j = 0; j < n; j++) {
      const double *pj = phi + (size_t)j * (size_t)nfe;
      double a = 0.0, b = 0.0;
      for (int k = 0; k < nfe; k++) {
        a += pj[k] * fth[k];
        b += pj[k] * y[k];
      }
      ss->fth[j] = a;
      ss->shape0[j] = b;
      ss->e[j] = pj[fe->dof_w[tip]];
      ss->es[j] = pj[fe->dof_t[tip]];
      if (ss->e0)
        ss->e0[j] = pj[fe->dof_t[0]];
      for (int k = 0; k < 3; k++)
        if (rm_dof[k] >= 0)
          ss->er[j] += rm_c[k] * pj[rm_dof[k]];
    }
    free(fth);
    free(shape);
  }
  /* damping */
  for (size_t i = 0; i < (size_t)(kd + 1) * (size_t)n; i++)
    ss->C->ab[i] = o->ray_a * ss->M->ab[i] + o->ray_b * ss->K->ab[i];
  if (o->basis && o->zeta > 0.0)
    for (int i = 0; i < n; i++)
      *fm_band_at(ss->C, i, i) += 2.0 * o->zeta * sqrt(lambda[i]);
  res->basis = o->basis;
  res->ndof = n;
  goto done;

nomem:
  st = fm_fail(err, FM_ESYS, "out of memory setting up the simulation (%.0f elements)", nel_d);
fail:
  if (!st)
    st = err->status ? err->status : FM_ESYS;
  fm_simsys_free(ss);
  ss = NULL;
done:
  fm_band_free(fM);
  fm_band_free(fK);
  fm_band_free(fMth);
  fm_band_free(fG1);
  fm_band_free(work);
  free(y);
  free(r);
  free(lambda);
  free(phi);
  fm_linkfe_free(fe);
  fm_linkfe_free(fs);
  *out = ss;
  return ss ? FM_OK : st;
}

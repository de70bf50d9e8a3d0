/*
 * transient.c -- the hub-move simulation (fm_transient.h): the matrices of
 * the turning frame, the optional modal projection, and the HHT-alpha /
 * Newton time loop.  The summary (peaks, settling, identification) is in
 * transient_post.c.
 */
#include "fm_transient.h"

#include "fm_fem.h"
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
    "kinetic", "strain", "cable",    "total", "work",      "dissipated", "torque"};
const char *const fm_history_units[FM_H_NCOL] = {"s", "rad", "rad/s", "m", "rad", "m", "N", "N",
                                                 "J", "J",   "J",     "J", "J",   "J", "N m"};

fm_sim_opts fm_sim_opts_default(void) {
  fm_sim_opts o;
  memset(&o, 0, sizeof o);
  o.every = 1;
  o.motion = fm_motion_smooth(FM_PROFILE_QUINTIC, FM_PI / 2.0, 0.0, 1.0);
  return o;
}

fm_status fm_sim_opts_check(const fm_model *m, const fm_sim_opts *o, fm_error *err) {
  if (!(o->t_end > 0.0) || !isfinite(o->t_end))
    return fm_fail(err, FM_EINPUT, "'t_end' must be a finite time > 0 s, got %g", o->t_end);
  if (o->dt < 0.0 || !isfinite(o->dt))
    return fm_fail(err, FM_EINPUT, "'dt' must be > 0 s (or absent for the default)");
  if (o->dt > 0.0 && o->t_end / o->dt > FM_SIM_MAX_STEPS)
    return fm_fail(err, FM_EINPUT, "t_end / dt = %.3g steps: at most %.0e", o->t_end / o->dt,
                   FM_SIM_MAX_STEPS);
  if (!(o->hht_alpha >= -1.0 / 3.0 && o->hht_alpha <= 0.0))
    return fm_fail(err, FM_EINPUT, "'alpha' (HHT) must lie in [-1/3, 0], got %g", o->hht_alpha);
  if (o->basis < 0 || o->basis > 2 * m->elements || o->basis > FM_SIM_MAX_BASIS)
    return fm_fail(err, FM_EINPUT, "'basis' must be 0 (full FE model) or 1..%ld modes, got %d",
                   2 * m->elements < FM_SIM_MAX_BASIS ? 2 * m->elements : FM_SIM_MAX_BASIS,
                   o->basis);
  if (o->resolve_modes < 0 || o->resolve_modes > 2 * m->elements ||
      o->resolve_modes > FM_SIM_MAX_BASIS)
    return fm_fail(err, FM_EINPUT, "'resolve_modes' must be 0 (the default) or 1..%ld, got %d",
                   2 * m->elements < FM_SIM_MAX_BASIS ? 2 * m->elements : FM_SIM_MAX_BASIS,
                   o->resolve_modes);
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
  if (o->t0 > 0.0 && !m->has_cable)
    return fm_fail(err, FM_EINPUT, "'pretension' needs cables ([cable] k and D)");
  if (m->has_cable && o->t0 >= m->k * hypot(m->length, m->d))
    return fm_fail(err, FM_EINPUT,
                   "'pretension' = %g N would stretch the cables beyond twice their length "
                   "(k l0 = %g N)",
                   o->t0, m->k * hypot(m->length, m->d));
  if (!isfinite(o->w0) || fabs(o->w0) > 0.1 * m->length)
    return fm_fail(err, FM_EINPUT,
                   "'initial_tip' must be within 10 %% of the link length (small deflections), "
                   "got %g m",
                   o->w0);
  if (o->every < 1)
    return fm_fail(err, FM_EINPUT, "'every' must be >= 1");
  if (!(o->settle_tol >= 0.0) || !isfinite(o->settle_tol))
    return fm_fail(err, FM_EINPUT, "'settle_tol' must be >= 0 m");
  const fm_motion *mo = &o->motion;
  if (mo->profile != FM_PROFILE_HOLD && mo->profile != FM_PROFILE_TABLE) {
    if (!(mo->duration > 0.0) || !isfinite(mo->duration))
      return fm_fail(err, FM_EINPUT, "motion 'duration' must be > 0 s");
    if (!isfinite(mo->angle) || !isfinite(mo->start) || mo->start < 0.0)
      return fm_fail(err, FM_EINPUT, "motion 'angle' and 'start' (>= 0 s) must be finite");
  }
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
  free(ss->shape0);
  free(ss);
}

/* f_th = M_full r_full over the free DOFs, and r^T M r, element by element:
 * r = (x, 1) at every node, the clamped root's slope included. */
static void rigid_load(const fm_system *s, double *f, double *irig) {
  memset(f, 0, (size_t)s->n * sizeof(double));
  double x = 0.0, ir = 0.0;
  for (int e = 0; e < s->nel; e++) {
    double me[16], r[4] = {x, 1.0, x + s->h[e], 1.0};
    fm_element_mass(s->h[e], s->rho[e], me);
    for (int i = 0; i < 4; i++) {
      double fi = 0.0;
      for (int j = 0; j < 4; j++)
        fi += me[4 * i + j] * r[j];
      ir += r[i] * fi;
      int g = 2 * e - 2 + i;
      if (g >= 0)
        f[g] += fi;
    }
    x += s->h[e];
  }
  f[s->n - 2] += s->mp * x;
  f[s->n - 1] += s->jp;
  *irig = ir + s->mp * x * x + s->jp;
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

fm_status fm_simsys_build(const fm_model *m, const fm_sim_opts *o, fm_simsys **out,
                          fm_sim_result *res, fm_error *err) {
  *out = NULL;
  fm_model mm = *m;
  fm_status st = FM_OK;
  fm_system *s = NULL;
  fm_modes *md = NULL;
  double *y = NULL, *tmp = NULL;
  fm_band *fM = NULL, *fK = NULL, *fMth = NULL, *fG1 = NULL;
  /* Refuse, before allocating, a run the machine cannot hold (as fm_run_modal
   * does): the modal core's system and its modes, the four FE bands of the
   * turning frame, the six of the integrated model with the factor of its
   * step matrix (full FE model), and about 16 vectors over the FE DOFs. */
  double nfe_d = 2.0 * (double)m->elements, band = 8.0 * (FM_KD + 1) * nfe_d;
  int nm_d = o->resolve_modes > o->basis ? o->resolve_modes : o->basis;
  if (nm_d < m->modes && !o->resolve_modes && !o->basis)
    nm_d = m->modes;
  double need = fm_system_bytes((double)m->elements) +
                8.0 * nfe_d * (3.0 * (nm_d + 4.0) + nm_d) + 4.0 * band +
                (o->basis ? 0.0 : 8.0 * band) + 16.0 * 8.0 * nfe_d;
  char what[64];
  snprintf(what, sizeof what, "%ld elements in a simulation", m->elements);
  if ((st = fm_memory_check(need, what, err)))
    return st;
  fm_simsys *ss = calloc(1, sizeof *ss);
  if (!ss)
    return fm_fail(err, FM_ESYS, "out of memory setting up the simulation");
  ss->cables = fm_cables_make(m->has_cable, m->k, m->d, m->length, o->t0);
  res->k_lin = fm_cables_linear(&ss->cables);

  /* The linearised model: the modal core's system with the cables' k_lin. */
  s = fm_system_new(&mm, err);
  if (!s)
    goto fail;
  s->kc = res->k_lin;
  free(s->vtip);
  s->vtip = NULL;
  if ((st = fm_system_assemble(s, err)) != FM_OK)
    goto fail;
  int nfe = s->n, nres = o->resolve_modes ? o->resolve_modes : (o->basis ? o->basis : m->modes);
  int nm = nres > o->basis ? nres : o->basis;
  if (nm > nfe)
    nm = nfe;
  fm_solve_opts so = fm_solve_opts_default(nm);
  if ((st = fm_modes_solve(s, &so, &md, err)) != FM_OK)
    goto fail;
  if (!md->converged || md->sturm_ok == 0)
    fm_sim_warn(res, "the modes of the linearised model did not pass their checks "
                     "(converged %d, Sturm %d): the default step and the modal basis are "
                     "suspect",
                md->converged, md->sturm_ok);
  res->nmodal = nm < 16 ? nm : 16;
  for (int i = 0; i < res->nmodal; i++)
    res->modal_hz[i] = fm_hz_from_lambda(md->lambda[i]);
  ss->omega_res = sqrt(md->lambda[(nres < nm ? nres : nm) - 1]);

  /* FE matrices of the turning frame; the cables are not in K. */
  int bad = 0;
  fM = band_new(nfe, FM_KD, &bad);
  fK = band_new(nfe, FM_KD, &bad);
  fMth = band_new(nfe, FM_KD, &bad);
  fG1 = band_new(nfe, FM_KD, &bad);
  tmp = fm_alloc((size_t)nfe * sizeof(double));
  y = fm_alloc((size_t)nfe * sizeof(double));
  if (bad || !tmp || !y)
    goto nomem;
  s->kc = 0.0;
  fm_matrix_band(s, FM_MASS, fM->ab);
  fm_matrix_band(s, FM_STIFFNESS, fK->ab);
  fm_geometric_band(s, FM_AXIAL_UNIT, fG1->ab);
  memcpy(fMth->ab, fM->ab, (size_t)(FM_KD + 1) * (size_t)nfe * sizeof(double));
  *fm_band_at(fMth, nfe - 1, nfe - 1) -= s->jp; /* Jp: no theta-dot^2 term */
  if (o->centrifugal) {
    fm_band *g = fm_band_new(nfe, FM_KD);
    if (!g)
      goto nomem;
    fm_geometric_band(s, FM_AXIAL_SPIN, g->ab);
    for (size_t i = 0; i < (size_t)(FM_KD + 1) * (size_t)nfe; i++)
      fMth->ab[i] -= g->ab[i];
    fm_band_free(g);
  }
  double *fth = fm_alloc((size_t)nfe * sizeof(double));
  double *shape = fm_calloc((size_t)nfe, sizeof(double));
  if (!fth || !shape) {
    free(fth);
    free(shape);
    goto nomem;
  }
  rigid_load(s, fth, &ss->irig);
  /* cantilever tip-load shape scaled to a unit tip deflection */
  shape[nfe - 2] = 1.0;
  fm_flex_solve(s, shape, tmp);
  double wt = shape[nfe - 2];
  for (int i = 0; i < nfe; i++)
    shape[i] /= wt;

  int n = o->basis ? o->basis : nfe, kd = o->basis ? o->basis - 1 : FM_KD;
  ss->n = n;
  ss->kd = kd;
  ss->basis = o->basis;
  ss->length = m->length;
  ss->M = band_new(n, kd, &bad);
  ss->K = band_new(n, kd, &bad);
  ss->Mth = band_new(n, kd, &bad);
  ss->G1 = band_new(n, kd, &bad);
  ss->C = band_new(n, kd, &bad);
  ss->J = band_new(n, kd, &bad);
  ss->e = fm_calloc((size_t)n, sizeof(double));
  ss->es = fm_calloc((size_t)n, sizeof(double));
  if (bad || !ss->e || !ss->es) {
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
    ss->e[n - 2] = 1.0;
    ss->es[n - 1] = 1.0;
    ss->e_idx = n - 2;
  } else {
    const double *phi = md->x;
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
      ss->e[j] = pj[nfe - 2];
      ss->es[j] = pj[nfe - 1];
    }
    ss->e_idx = -1;
    free(fth);
    free(shape);
  }
  /* damping */
  for (size_t i = 0; i < (size_t)(kd + 1) * (size_t)n; i++)
    ss->C->ab[i] = o->ray_a * ss->M->ab[i] + o->ray_b * ss->K->ab[i];
  if (o->basis && o->zeta > 0.0)
    for (int i = 0; i < n; i++)
      *fm_band_at(ss->C, i, i) += 2.0 * o->zeta * sqrt(md->lambda[i]);
  res->basis = o->basis;
  res->ndof = n;
  goto done;

nomem:
  st = fm_fail(err, FM_ESYS, "out of memory setting up the simulation (%ld elements)",
               m->elements);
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
  free(tmp);
  free(y);
  fm_modes_free(md);
  fm_system_free(s);
  *out = ss;
  return ss ? FM_OK : st;
}

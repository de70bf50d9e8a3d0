/* plant.c -- the link's reduced state-space plant (fm_plant.h). */
#include "fm_plant.h"

#include "fm_linkflex.h"
#include "fm_study.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const IN_NAME[] = {"hub_torque", "hub_acceleration", "tip_force"};
static const char *const IN_UNIT[] = {"N m", "rad/s^2", "N"};
static const char *const OUT_NAME[] = {"hub_angle",       "hub_rate",         "tip_deflection",
                                       "tip_position",    "tip_acceleration", "root_moment",
                                       "cable_tension",   "point.deflection"};
static const char *const OUT_UNIT[] = {"rad", "rad/s", "m", "m", "m/s^2", "N m", "N", "m"};

int fm_plant_input_parse(const char *s, fm_plant_input *in) {
  for (int i = 0; i < 3; i++)
    if (!strcmp(s, IN_NAME[i])) {
      *in = (fm_plant_input)i;
      return 1;
    }
  return 0;
}

int fm_plant_output_parse(const char *s, fm_plant_output *out) {
  for (int i = 0; i < FM_OUT_POINT_DEFLECTION; i++)
    if (!strcmp(s, OUT_NAME[i])) {
      *out = (fm_plant_output){(fm_plant_kind)i, 0};
      return 1;
    }
  int k = 0, used = 0;
  if (sscanf(s, "point[%d].deflection%n", &k, &used) == 1 && used == (int)strlen(s) && k >= 1 &&
      k <= FM_MAX_POINTS && s[6] >= '1' && s[6] <= '9') {
    *out = (fm_plant_output){FM_OUT_POINT_DEFLECTION, k - 1};
    return 1;
  }
  return 0;
}

const char *fm_plant_input_name(fm_plant_input in) {
  return IN_NAME[in];
}
const char *fm_plant_input_unit(fm_plant_input in) {
  return IN_UNIT[in];
}

const char *fm_plant_output_name(const fm_plant_output *o, char *buf, size_t len) {
  if (o->kind == FM_OUT_POINT_DEFLECTION)
    snprintf(buf, len, "point[%d].deflection", o->point + 1);
  else
    snprintf(buf, len, "%s", OUT_NAME[o->kind]);
  return buf;
}

const char *fm_plant_output_unit(const fm_plant_output *o) {
  return OUT_UNIT[o->kind];
}

void fm_plant_free(fm_plant *p) {
  if (!p)
    return;
  free(p->a);
  free(p->b);
  free(p->c);
  free(p->d);
  free(p->hz);
  free(p->zeta);
  free(p->kb_modal);
  free(p->dc_full);
  free(p->dc_reduced);
  free(p->dc_uncorr);
  fm_link_result_free(p->run);
  free(p);
}

enum { DISP, RATE, ACC };

/* The output's displacement functional c (n doubles) and its kind. */
static int output_vector(const fm_linkfe *fe, const fm_plant_output *o, double *c) {
  const int t = fe->nnodes - 1, d0 = fe->dof_t[0];
  const double len = fe->x[t];
  memset(c, 0, (size_t)fe->n * sizeof *c);
  switch (o->kind) {
  case FM_OUT_HUB_ANGLE:
  case FM_OUT_HUB_RATE:
    c[d0] = 1.0;
    return o->kind == FM_OUT_HUB_ANGLE ? DISP : RATE;
  case FM_OUT_TIP_DEFLECTION:
    c[fe->dof_w[t]] = 1.0;
    if (d0 >= 0)
      c[d0] = -len;
    return DISP;
  case FM_OUT_TIP_POSITION:
  case FM_OUT_TIP_ACCELERATION:
    c[fe->dof_w[t]] = 1.0;
    return o->kind == FM_OUT_TIP_POSITION ? DISP : ACC;
  case FM_OUT_ROOT_MOMENT: { /* EI (-4 h theta_0 + 6 w_1 - 2 h theta_1) / h^2 */
    const double h = fe->x[1] - fe->x[0], ei = fe->el_ei[0];
    if (d0 >= 0)
      c[d0] += -4.0 * ei / h;
    c[fe->dof_w[1]] += 6.0 * ei / (h * h);
    c[fe->dof_t[1]] += -2.0 * ei / h;
    return DISP;
  }
  case FM_OUT_CABLE_TENSION: { /* k g . (u_L, w_L, theta_0), g of the +D cable */
    const fm_link *l = &fe->link;
    const double l0 = hypot(len, l->d);
    if (fe->dof_u[t] >= 0) /* an axially flexible link */
      c[fe->dof_u[t]] = l->k * len / l0;
    c[fe->dof_w[t]] = -l->k * l->d / l0;
    if (d0 >= 0)
      c[d0] = l->k * l->d * len / l0;
    return DISP;
  }
  case FM_OUT_POINT_DEFLECTION: {
    int j = fe->pt_node[o->point];
    c[fe->dof_w[j]] = 1.0;
    if (d0 >= 0)
      c[d0] = -fe->x[j];
    return DISP;
  }
  }
  return DISP;
}

static double dot(const double *x, const double *y, int n) {
  double s = 0.0;
  for (int i = 0; i < n; i++)
    s += x[i] * y[i];
  return s;
}

/* u := the full model's static response to the load in u: K^{-1} u, or
 * (free hub, rig the rigid rotation r, mr = M r, jr = r^T M r) the elastic
 * flexibility with inertia relief, u balanced against the rigid inertia and
 * the result made M-orthogonal to r. */
static void static_solve(const fm_linkflex *fl, const double *rig, const double *mr, double jr,
                         int n, double *u, double *work) {
  if (rig) {
    double rb = dot(rig, u, n);
    for (int i = 0; i < n; i++)
      u[i] -= mr[i] * rb / jr;
  }
  fm_linkflex_solve(fl, u, work);
  if (rig) {
    double rmu = dot(mr, u, n);
    for (int i = 0; i < n; i++)
      u[i] -= rig[i] * rmu / jr;
  }
}

/* What the hub configuration does not have: FM_EINPUT naming the option. */
static fm_status check_pair(const fm_link *l, const fm_plant_opts *o, fm_error *err) {
  const int clamped = isinf(l->kt);
  if (o->input == FM_IN_HUB_TORQUE && clamped)
    return fm_fail(err, FM_EINPUT,
                   "--input hub_torque needs a hub that turns ([hub] type = free, or kt with "
                   "jm); this deck's hub is clamped (for a prescribed hub motion use --input "
                   "hub_acceleration)");
  if (o->input == FM_IN_HUB_ACCELERATION && !clamped)
    return fm_fail(err, FM_EINPUT,
                   "--input hub_acceleration is the motion-driven setting of a clamped hub "
                   "(Section 4); this deck's hub turns (kt = %g N m/rad): use --input hub_torque",
                   l->kt);
  for (int i = 0; i < o->nout; i++) {
    char nm[64];
    fm_plant_output_name(&o->out[i], nm, sizeof nm);
    fm_plant_kind k = o->out[i].kind;
    if (clamped && (k == FM_OUT_HUB_ANGLE || k == FM_OUT_HUB_RATE || k == FM_OUT_TIP_POSITION))
      return fm_fail(err, FM_EINPUT,
                     "--output %s: a clamped hub has no hub angle in the plant's states "
                     "(%s); use tip_deflection, tip_acceleration, root_moment or "
                     "point[i].deflection",
                     nm,
                     o->input == FM_IN_HUB_ACCELERATION ? "the hub's motion is the input"
                                                        : "it does not turn");
    if (k == FM_OUT_CABLE_TENSION && !l->has_cable)
      return fm_fail(err, FM_EINPUT, "--output %s: the deck has no [cable]", nm);
    if (k == FM_OUT_POINT_DEFLECTION && o->out[i].point >= l->npts)
      return fm_fail(err, FM_EINPUT, "--output %s: the link has %d point%s", nm, l->npts,
                     l->npts == 1 ? "" : "s");
  }
  return FM_OK;
}

void fm_plant_opts_init(fm_plant_opts *o, fm_plant_input in, int modes) {
  memset(o, 0, sizeof *o);
  o->input = in;
  o->modes = modes;
  o->nzeta = 1;
  o->static_correction = 1;
}

fm_status fm_plant_new(const fm_link *l, const fm_plant_opts *o, fm_plant **out, fm_error *err) {
  *out = NULL;
  fm_status st = check_pair(l, o, err);
  if (st)
    return st;
  if (o->nout < 1 || o->nout > FM_PLANT_MAX_OUT)
    return fm_fail(err, FM_EINPUT, "--output expects 1 to %d names, got %d", FM_PLANT_MAX_OUT,
                   o->nout);
  fm_plant *p = calloc(1, sizeof *p);
  fm_linkfe *fe = NULL;
  fm_linkflex *fl = NULL;
  double *lam = NULL, *x = NULL, *bv = NULL, *cv = NULL, *u = NULL, *work = NULL, *mr = NULL,
         *phi0 = NULL, *beta = NULL, *pol = NULL;
  int *kind = NULL;
  if (!p)
    return fm_fail(err, FM_ESYS, "out of memory");
  p->opts = *o;
  if (!(fe = fm_linkfe_new(l, err)))
    goto fail;
  const int n = fe->n, nm = o->modes, ny = o->nout;
  if (nm < 1 || nm > n) {
    fm_fail(err, FM_EINPUT, "--modes expects 1..%d (the model's DOFs), got %d", n, nm);
    goto fail;
  }
  if (!(o->ray_a >= 0.0 && o->ray_b >= 0.0 && isfinite(o->ray_a) && isfinite(o->ray_b))) {
    fm_fail(err, FM_EINPUT, "Rayleigh damping alpha_m = %g 1/s, beta_k = %g s: expected finite "
            "values >= 0", o->ray_a, o->ray_b);
    goto fail;
  }
  if (o->nzeta != 1 && o->nzeta != nm) {
    fm_fail(err, FM_EINPUT, "--zeta expects one ratio or one per kept mode (%d), got %d", nm,
            o->nzeta);
    goto fail;
  }
  if (fm_run_link(l, nm, &p->run, err)) /* checks, buckling, exact frequencies */
    goto fail;
  const double tol = o->tol > 0.0 ? o->tol : 1e-6;
  p->checks_ok = p->run->checks_ok && p->run->max_rel_diff <= tol;
  if (p->run->max_rel_diff > tol && p->run->nwarn < FM_LINK_MAX_WARN)
    snprintf(p->run->warn[p->run->nwarn++], sizeof p->run->warn[0],
             "FE and exact frequencies differ by %.3g > tolerance %.3g: refine the mesh "
             "(--elements) or relax [analysis] tolerance",
             p->run->max_rel_diff, tol);
  const int nr = fm_link_rigid_modes(l);
  if (o->nzeta == nm && nr && o->zeta[0] != 0.0) {
    fm_fail(err, FM_EINPUT,
            "--zeta: mode 1 is the free hub's rigid rotation (its ratio is 0), "
            "got %g",
            o->zeta[0]);
    goto fail;
  }
  const int pm = nm < n ? nm + 1 : nm; /* the run's own solve (the Sturm guard) */
  const size_t nz = (size_t)n;
  p->nmodes = nm;
  p->nrigid = nr;
  p->nx = 2 * nm;
  p->ny = ny;
  const size_t nx = (size_t)p->nx;
  lam = malloc((size_t)pm * sizeof *lam);
  x = malloc(nz * (size_t)pm * sizeof *x);
  bv = calloc(nz, sizeof *bv);
  cv = malloc(nz * (size_t)ny * sizeof *cv);
  u = malloc(nz * sizeof *u);
  mr = malloc(nz * sizeof *mr);
  phi0 = malloc(nz * sizeof *phi0);
  pol = malloc(2 * nz * sizeof *pol);
  beta = malloc((size_t)nm * sizeof *beta);
  kind = malloc((size_t)ny * sizeof *kind);
  p->a = calloc(nx * nx, sizeof *p->a);
  p->b = calloc(nx, sizeof *p->b);
  p->c = calloc((size_t)ny * nx, sizeof *p->c);
  p->d = calloc((size_t)ny, sizeof *p->d);
  p->hz = malloc((size_t)nm * sizeof *p->hz);
  p->zeta = malloc((size_t)nm * sizeof *p->zeta);
  p->kb_modal = calloc((size_t)nm * (size_t)nm, sizeof *p->kb_modal);
  p->dc_full = calloc((size_t)ny, sizeof *p->dc_full);
  p->dc_reduced = calloc((size_t)ny, sizeof *p->dc_reduced);
  p->dc_uncorr = calloc((size_t)ny, sizeof *p->dc_uncorr);
  if (!lam || !x || !bv || !cv || !u || !mr || !phi0 || !pol || !beta || !kind || !p->a || !p->b || !p->c ||
      !p->d || !p->hz || !p->zeta || !p->kb_modal || !p->dc_full || !p->dc_reduced || !p->dc_uncorr) {
    fm_fail(err, FM_ESYS, "out of memory for a plant of %d modes on %d DOFs", nm, n);
    goto fail;
  }
  if (fm_linkfe_modes(fe, pm, lam, x, NULL, err))
    goto fail;
  if (!(fl = fm_linkflex_new(fe, err)) || !(work = malloc(fm_linkflex_work(fl) * sizeof *work))) {
    if (fl)
      fm_fail(err, FM_ESYS, "out of memory");
    goto fail;
  }
  /* the input's load b */
  const int tip = fe->nnodes - 1;
  double jr = 0.0; /* rigid inertia about the hub, kg m^2 */
  if (fm_link_rigid_load(fe, mr, &jr, err))
    goto fail;
  if (o->input == FM_IN_HUB_TORQUE)
    bv[fe->dof_t[0]] = 1.0;
  else if (o->input == FM_IN_TIP_FORCE)
    bv[fe->dof_w[tip]] = 1.0;
  else
    for (int i = 0; i < n; i++)
      bv[i] = -mr[i];
  for (int k = 0; k < ny; k++)
    kind[k] = output_vector(fe, &o->out[k], cv + (size_t)k * nz);
  /* the rigid mode: r / sqrt(r^T M r), exactly (the solver's vector is the same
   * to round-off) */
  const double *rig = nr ? fm_linkflex_rigid(fl) : NULL;
  if (nr) {
    if (!rig) {
      fm_fail(err, FM_ESYS, "internal: a free hub without the statics operator's rigid rotation");
      goto fail;
    }
    for (int i = 0; i < n; i++)
      phi0[i] = rig[i] / sqrt(jr);
  }
  /* modes, states */
  for (int i = 0; i < nm; i++) {
    const double *ph = i < nr ? phi0 : x + (size_t)i * nz;
    const double om = i < nr ? 0.0 : sqrt(fmax(lam[i], 0.0));
    const double z = i < nr ? 0.0
                            : o->zeta[o->nzeta == 1 ? 0 : i] + 0.5 * o->ray_a / om +
                                  0.5 * o->ray_b * om;
    p->hz[i] = om / (2.0 * FM_PI);
    p->zeta[i] = z;
    if (i >= nr) /* K_b's modal matrix by polarization of the energy (sums of squares) */
      for (int j = nr; j <= i; j++) {
        double bij = fm_linkfe_energy_bending(fe, ph);
        if (j < i) {
          const double *pj = x + (size_t)j * nz;
          for (int q = 0; q < n; q++) {
            pol[q] = ph[q] + pj[q];
            pol[nz + (size_t)q] = ph[q] - pj[q];
          }
          bij = 0.25 * (fm_linkfe_energy_bending(fe, pol) - fm_linkfe_energy_bending(fe, pol + nz));
        }
        p->kb_modal[(size_t)i * (size_t)nm + (size_t)j] = bij;
        p->kb_modal[(size_t)j * (size_t)nm + (size_t)i] = bij;
      }
    beta[i] = dot(ph, bv, n);
    const size_t r0 = 2 * (size_t)i, r1 = r0 + 1;
    if (i < nr) {
      p->a[r0 * nx + r1] = 1.0;
      p->a[r1 * nx + r1] = -o->ray_a;
    } else {
      p->a[r0 * nx + r1] = om;
      p->a[r1 * nx + r0] = -om;
      p->a[r1 * nx + r1] = z > 0.0 ? -2.0 * z * om : 0.0;
    }
    p->b[r1] = beta[i];
    for (int k = 0; k < ny; k++) {
      double g = dot(ph, cv + (size_t)k * nz, n), *ck = p->c + (size_t)k * nx;
      if (kind[k] == DISP)
        ck[r0] = i < nr ? g : g / om;
      else if (kind[k] == RATE)
        ck[r1] = g;
      else {
        if (i >= nr) {
          ck[r0] = -g * om;
          ck[r1] = z > 0.0 ? -2.0 * z * om * g : 0.0;
        } else
          ck[r1] = -o->ray_a * g;
        p->d[k] += g * beta[i];
      }
    }
  }
  /* viscous hub friction c: the FE damping c e e^T on theta_0 (e its unit
   * vector) is not proportional, phi_i^T C phi_j = c h_i h_j (h_i = phi_i's
   * theta_0), so every kept mode's velocity row gets -c h_i h_j on every
   * kept mode's rate (the rigid one's too), and the acceleration outputs,
   * c^T q'' = sum_i g_i eta_i'', the same through their rows */
  const double cf = isinf(l->kt) ? 0.0 : l->friction; /* a clamped hub's is moot */
  p->friction = cf;
  if (cf > 0.0) {
    const int d0 = fe->dof_t[0];
    double *h = malloc((size_t)nm * sizeof *h);
    if (!h) {
      fm_fail(err, FM_ESYS, "out of memory");
      goto fail;
    }
    for (int i = 0; i < nm; i++)
      h[i] = (i < nr ? phi0 : x + (size_t)i * nz)[d0];
    for (int i = 0; i < nm; i++) {
      const size_t r1 = 2 * (size_t)i + 1;
      for (int j = 0; j < nm; j++)
        p->a[r1 * nx + 2 * (size_t)j + 1] -= cf * h[i] * h[j];
      for (int k = 0; k < ny; k++) {
        if (kind[k] != ACC)
          continue;
        const double g = dot(i < nr ? phi0 : x + (size_t)i * nz, cv + (size_t)k * nz, n);
        for (int j = 0; j < nm; j++)
          p->c[(size_t)k * nx + 2 * (size_t)j + 1] -= g * cf * h[i] * h[j];
      }
    }
    free(h);
  }
  /* the full model's static gain: u = K^{-1} b, or (free hub) the elastic
   * flexibility with inertia relief */
  memcpy(u, bv, nz * sizeof *u);
  static_solve(fl, rig, mr, jr, n, u, work);
  /* the full model's and the reduced model's static gains, the latter from the
   * matrices: D + sum over the elastic blocks of C_i (-A_i^{-1}) B_i =
   * D + C[2i] beta_i / omega_i (the rigid block's is left out: the free hub's
   * elastic compliance) */
  p->dc_err = p->dc_err_uncorr = 0.0;
  for (int k = 0; k < ny; k++) {
    const double *ck = cv + (size_t)k * nz, *crow = p->c + (size_t)k * nx;
    double kept = 0.0;
    for (int i = nr; i < nm; i++)
      kept += crow[2 * i] * beta[i] / sqrt(lam[i]);
    double full = 0.0;
    if (kind[k] == DISP) {
      full = dot(ck, u, n);
      if (o->static_correction)
        p->d[k] = full - kept;
    } else if (kind[k] == ACC) {
      /* a constant input: no elastic acceleration; the rigid one remains (the
       * free hub's, or the hub frame's L a of the motion-driven tip) */
      full = nr ? dot(ck, rig, n) * dot(rig, bv, n) / jr : 0.0;
      if (o->input == FM_IN_HUB_ACCELERATION) {
        p->d[k] += fe->x[tip];
        full += fe->x[tip];
      }
    }
    p->dc_full[k] = full;
    p->dc_reduced[k] = p->d[k] + kept;
    p->dc_uncorr[k] = (kind[k] == DISP ? 0.0 : p->d[k]) + kept;
    if (kind[k] == DISP && fabs(full) > 0.0) {
      p->dc_err = fmax(p->dc_err, fabs(p->dc_reduced[k] - full) / fabs(full));
      p->dc_err_uncorr = fmax(p->dc_err_uncorr, fabs(p->dc_uncorr[k] - full) / fabs(full));
    }
  }
  /* the truncated modes' share of the hub damper's torque -c theta_0': a
   * displacement output k gains -c r_k theta_0' (theta_0' = sum_j h_j
   * eta_j', the kept modes' hub rate), r_k = c_k^T (G - sum_kept phi phi^T /
   * omega^2) e its residual flexibility to a hub torque (D_k itself for
   * hub_torque), so that the damper acts on the truncated modes as the
   * input does (for hub_torque the damper is then the state feedback
   * u -> u - c theta_0' of the corrected plant, whose zeros it keeps) */
  if (cf > 0.0 && o->static_correction) {
    const int d0 = fe->dof_t[0];
    memset(u, 0, nz * sizeof *u);
    u[d0] = 1.0;
    static_solve(fl, rig, mr, jr, n, u, work);
    for (int k = 0; k < ny; k++) {
      if (kind[k] != DISP)
        continue;
      const double *ck = cv + (size_t)k * nz;
      double rk = dot(ck, u, n);
      for (int i = nr; i < nm; i++) {
        const double *ph = x + (size_t)i * nz;
        rk -= dot(ph, ck, n) * ph[d0] / lam[i];
      }
      for (int j = 0; j < nm; j++)
        p->c[(size_t)k * nx + 2 * (size_t)j + 1] -=
            cf * rk * (j < nr ? phi0 : x + (size_t)j * nz)[d0];
    }
  }
  *out = p;
  p = NULL; /* the caller's now: nothing below frees it */
fail:
  fm_linkfe_free(fe);
  fm_linkflex_free(fl);
  free(lam);
  free(x);
  free(bv);
  free(cv);
  free(u);
  free(work);
  free(mr);
  free(phi0);
  free(pol);
  free(beta);
  free(kind);
  if (*out)
    return FM_OK;
  fm_plant_free(p);
  return err->status;
}

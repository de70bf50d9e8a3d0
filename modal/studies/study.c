/* study.c -- mesh convergence, parameter sweeps, hub participation
 * (fm_study.h). */
#include "fm_study.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

void fm_converge_result_free(fm_converge_result *r) {
  if (!r)
    return;
  free(r->elements);
  free(r->exact_hz);
  free(r->hz);
  free(r->err);
  free(r->est);
  free(r->floor);
  free(r->order);
  free(r->roundoff);
  free(r->seg0);
  free(r);
}

fm_converge_result *fm_converge_result_new(int nmeshes, int nmodes, double tol) {
  fm_converge_result *r = calloc(1, sizeof *r);
  if (!r)
    return NULL;
  size_t t = (size_t)nmeshes * (size_t)nmodes;
  r->nmeshes = nmeshes;
  r->nmodes = nmodes;
  r->tol = tol;
  r->reference = "frequency determinant";
  r->nseg = 1;
  r->elements = calloc((size_t)nmeshes, sizeof(long));
  r->exact_hz = calloc((size_t)nmodes, sizeof(double));
  r->hz = calloc(t, sizeof(double));
  r->err = calloc(t, sizeof(double));
  r->est = calloc(t, sizeof(double));
  r->floor = calloc(t, sizeof(double));
  r->order = calloc(t, sizeof(double));
  r->roundoff = calloc(t, sizeof(int));
  if (!r->elements || !r->exact_hz || !r->hz || !r->err || !r->est || !r->floor || !r->order ||
      !r->roundoff) {
    fm_converge_result_free(r);
    return NULL;
  }
  return r;
}

void fm_converge_finish(fm_converge_result *r) {
  const int nm = r->nmeshes, nmodes = r->nmodes;
  for (int i = 0; i < nm; i++)
    for (int j = 0; j < nmodes; j++) {
      size_t q = (size_t)i * (size_t)nmodes + (size_t)j;
      /* a rigid-body mode (exact 0) has nothing to converge */
      r->err[q] = r->exact_hz[j] > 0.0 ? fabs(r->hz[q] - r->exact_hz[j]) / r->exact_hz[j] : 0.0;
      /* at the round-off level: within 2x of the solver's floor */
      r->roundoff[q] = r->exact_hz[j] > 0.0 ? r->err[q] <= 2.0 * r->floor[q] : 1;
      r->order[q] = NAN;
      if (i > 0 && !r->roundoff[q] && !r->roundoff[q - (size_t)nmodes] && r->err[q] > 0)
        r->order[q] = log2(r->err[q - (size_t)nmodes] / r->err[q]);
    }
  r->recommended = r->predicted = 0;
  for (int i = 0; i < nm && !r->recommended; i++) {
    int ok = 1;
    for (int j = 0; j < nmodes; j++)
      ok &= r->err[(size_t)i * (size_t)nmodes + (size_t)j] <= r->tol;
    if (ok)
      r->recommended = r->elements[i];
  }
  for (int i = nm - 1; i >= 0 && !r->predicted; i--) {
    double need = 0.0;
    int usable = 1;
    for (int j = 0; j < nmodes; j++) {
      size_t q = (size_t)i * (size_t)nmodes + (size_t)j;
      if (!(r->exact_hz[j] > 0.0))
        continue;
      usable &= !r->roundoff[q];
      need = fmax(need, (double)r->elements[i] * pow(r->err[q] / r->tol, 0.25));
    }
    if (usable && need > 0.0)
      r->predicted = (long)ceil(need);
  }
}

fm_status fm_converge(const fm_model *m, long n0, long n1, int nmodes, double tol,
                      fm_progress_fn progress, void *ctx, fm_converge_result **out,
                      fm_error *err) {
  *out = NULL;
  if (n0 < 1 || n1 < n0 || n1 > FM_MAX_ELEMENTS)
    return fm_fail(err, FM_EINPUT, "mesh range must be 1 <= from <= to <= %ld (got %ld..%ld)",
                   FM_MAX_ELEMENTS, n0, n1);
  if (nmodes < 1 || nmodes > 2 * n0)
    return fm_fail(err, FM_EINPUT, "modes must be in 1..%ld for a first mesh of %ld elements",
                   2 * n0, n0);
  int nm = 0;
  for (long n = n0; n <= n1; n *= 2)
    nm++;
  fm_converge_result *r = fm_converge_result_new(nm, nmodes, tol);
  if (!r)
    return fm_fail(err, FM_ESYS, "out of memory");
  fm_status st = FM_OK;
  long n = n0;
  for (int i = 0; i < nm; i++, n *= 2) {
    fm_model mi = *m;
    mi.elements = n;
    mi.modes = nmodes;
    fm_solve_opts o = fm_solve_opts_default(nmodes);
    fm_modal_result *res = NULL;
    st = fm_run_modal(&mi, &o, &res, err);
    if (st)
      goto fail;
    r->elements[i] = n;
    for (int j = 0; j < nmodes; j++) {
      size_t q = (size_t)i * (size_t)nmodes + (size_t)j;
      r->exact_hz[j] = res->an_hz[j];
      r->hz[q] = res->fe_hz[j];
      r->est[q] = res->err_total[j];
      r->floor[q] = res->err_solver[j];
    }
    fm_modal_result_free(res);
    if (progress)
      progress(ctx, i + 1, nm);
  }
  fm_converge_finish(r);
  *out = r;
  return FM_OK;
fail:
  fm_converge_result_free(r);
  return st;
}

static const struct {
  const char *name, *label;
} PARAMS[FM_NPARAM] = {
    {"Mp", "M#dp#u = m#dp#u / (#gr L)"},
    {"Gamma_p", "#gG#dp#u = J#dp#u / (#gr L#u3#d)"},
    {"K", "K = k L#u3#d / EI"},
    {"mp", "payload mass m#dp#u [kg]"},
    {"Jp", "payload inertia J#dp#u [kg m#u2#d]"},
    {"k", "cable stiffness k [N/m]"},
    {"D", "hub bar half-length D [m]"},
    {"EI", "bending stiffness EI [N m#u2#d]"},
    {"rho", "mass per length #gr [kg/m]"},
    {"L", "link length L [m]"},
};

fm_status fm_param_parse(const char *name, fm_param *p, fm_error *err) {
  for (int i = 0; i < FM_NPARAM; i++)
    if (!strcmp(name, PARAMS[i].name)) {
      *p = (fm_param)i;
      return FM_OK;
    }
  return fm_fail(err, FM_EINPUT,
                 "unknown parameter '%s': expected Mp, Gamma_p, K, mp, Jp, k, D, EI, rho or L",
                 fm_quote((char[FM_QUOTE_SIZE]){0}, FM_QUOTE_SIZE, name));
}

const char *fm_param_name(fm_param p) { return PARAMS[p].name; }
const char *fm_param_label(fm_param p) { return PARAMS[p].label; }

double fm_param_get(const fm_model *m, fm_param p) {
  double mp, gp, k;
  fm_model_nondim(m, &mp, &gp, &k);
  switch (p) {
  case FM_P_MP: return mp;
  case FM_P_GAMMA: return gp;
  case FM_P_K: return k;
  case FM_P_MASS: return m->mp;
  case FM_P_JP: return m->jp;
  case FM_P_KCABLE: return m->has_cable ? m->k : 0.0;
  case FM_P_D: return m->has_cable ? m->d : 0.0;
  case FM_P_EI: return m->ei;
  case FM_P_RHO: return m->rho;
  case FM_P_L: return m->length;
  default: return NAN;
  }
}

fm_status fm_param_set(const fm_model *m, fm_param p, double v, fm_model *out, fm_error *err) {
  *out = *m;
  double l = m->length, l3 = l * l * l;
  int needs_cable = p == FM_P_K || p == FM_P_KCABLE || p == FM_P_D;
  if (needs_cable && !m->has_cable)
    return fm_fail(err, FM_EINPUT, "sweeping %s needs a deck with a [cable] section",
                   PARAMS[p].name);
  switch (p) {
  case FM_P_MP: out->mp = v * m->rho * l; break;
  case FM_P_GAMMA: out->jp = v * m->rho * l3; break;
  case FM_P_K: /* K = 0: no cable */
    out->k = v * m->ei / l3;
    out->has_cable = v != 0.0;
    break;
  case FM_P_MASS: out->mp = v; break;
  case FM_P_JP: out->jp = v; break;
  case FM_P_KCABLE:
    out->k = v;
    out->has_cable = v != 0.0;
    break;
  case FM_P_D: out->d = v; break;
  case FM_P_EI: out->ei = v; break;
  case FM_P_RHO: out->rho = v; break;
  case FM_P_L: out->length = v; break;
  default: break;
  }
  fm_error e2 = {0};
  if (fm_model_check(out, &e2) != FM_OK)
    return fm_fail(err, FM_EINPUT, "%s = %g: %s", PARAMS[p].name, v, e2.msg);
  return FM_OK;
}

fm_status fm_sweep(const fm_model *m, fm_param p, const double *values, int nv, int nmodes,
                   fm_progress_fn progress, void *ctx, double *fe_hz, double *an_hz,
                   fm_error *err) {
  for (int i = 0; i < nv; i++) {
    fm_model mi;
    fm_status st = fm_param_set(m, p, values[i], &mi, err);
    if (st)
      return st;
    mi.modes = nmodes;
    fm_solve_opts o = fm_solve_opts_default(nmodes);
    fm_modal_result *r = NULL;
    st = fm_run_modal(&mi, &o, &r, err);
    if (st)
      return st;
    for (int j = 0; j < nmodes; j++) {
      fe_hz[(size_t)i * (size_t)nmodes + (size_t)j] = r->fe_hz[j];
      an_hz[(size_t)i * (size_t)nmodes + (size_t)j] = r->an_hz[j];
    }
    fm_modal_result_free(r);
    if (progress)
      progress(ctx, i + 1, nv);
  }
  return FM_OK;
}

void fm_node_positions(const fm_system *s, double *pos) {
  pos[0] = 0.0;
  for (int e = 0; e < s->nel; e++)
    pos[e + 1] = pos[e] + s->h[e];
}

void fm_hub_participation(const fm_system *s, const fm_modes *md, double *gamma, double *meff,
                          double *total) {
  const size_t n = (size_t)s->n;
  double *r = fm_alloc(n * sizeof *r), *mr = fm_alloc(n * sizeof *mr);
  double *pos = malloc(((size_t)s->nel + 1) * sizeof *pos);
  if (!r || !mr || !pos) {
    for (int j = 0; j < md->nmodes; j++)
      gamma[j] = meff[j] = NAN;
    *total = NAN;
    goto done;
  }
  fm_node_positions(s, pos);
  for (int i = 1; i <= s->nel; i++) { /* rigid rotation about the hub */
    r[2 * i - 2] = pos[i];
    r[2 * i - 1] = 1.0;
  }
  fm_matrix_mv(s, FM_MASS, r, mr);
  double t = 0.0;
  for (size_t i = 0; i < n; i++)
    t += r[i] * mr[i];
  /* The clamped root's slope turns with the hub too: add its coupling to the
   * free DOFs (element 1's M_fc) to the load, and its own mass to the total,
   * which is then exactly rho L^3/3 + mp L^2 + Jp. */
  double me[16];
  fm_element_mass(s->h[0], s->rho[0], me);
  t += 2.0 * (r[0] * me[4 * 2 + 1] + r[1] * me[4 * 3 + 1]) + me[4 * 1 + 1];
  mr[0] += me[4 * 2 + 1];
  mr[1] += me[4 * 3 + 1];
  *total = t;
  for (int j = 0; j < md->nmodes; j++) {
    const double *x = md->x + (size_t)j * n;
    double g = 0.0;
    for (size_t i = 0; i < n; i++)
      g += x[i] * mr[i];
    gamma[j] = g;
    meff[j] = g * g;
  }
done:
  free(r);
  free(mr);
  free(pos);
}

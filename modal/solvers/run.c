/* run.c -- fm_run_modal: the whole modal analysis of one model (fm_run.h). */
#include "fm_run.h"

#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static void warn(fm_modal_result *r, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void warn(fm_modal_result *r, const char *fmt, ...) {
  if (r->nwarn >= FM_MAX_WARN)
    return;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(r->warn[r->nwarn++], sizeof r->warn[0], fmt, ap);
  va_end(ap);
}

void fm_modal_result_free(fm_modal_result *r) {
  if (!r)
    return;
  free(r->fe_hz);
  free(r->an_hz);
  free(r->an_bl);
  free(r->rel_diff);
  free(r->fe_hz_half);
  free(r->err_disc);
  free(r->err_solver);
  free(r->err_total);
  fm_system_free(r->sys);
  fm_modes_free(r->modes);
  free(r);
}

fm_status fm_run_modal(const fm_model *m, const fm_solve_opts *opts, fm_modal_result **out,
                       fm_error *err) {
  *out = NULL;
  fm_status st = fm_model_check(m, err);
  if (st)
    return st;
  /* Refuse, before allocating, a model the machine cannot hold: the mesh
   * arrays, the vectors of the solve (about 3 n (k + 4) doubles at the top of
   * the cascade) and the modes kept. */
  double ndof = 2.0 * (double)m->elements, nk = opts->nmodes;
  double need = fm_system_bytes((double)m->elements) + 8.0 * ndof * (3.0 * (nk + 4.0) + nk);
  char what[64];
  snprintf(what, sizeof what, "%ld elements and %d modes", m->elements, opts->nmodes);
  if ((st = fm_memory_check(need, what, err)))
    return st;
  fm_modal_result *r = calloc(1, sizeof *r);
  if (!r)
    return fm_fail(err, FM_ESYS, "out of memory");
  r->model = *m;
  r->nmodes = opts->nmodes;
  r->kc = fm_model_kc(m);
  fm_model_nondim(m, &r->mp_nd, &r->gamma_p, &r->k_nd);
  size_t k = (size_t)opts->nmodes;
  r->fe_hz = calloc(k, sizeof(double));
  r->an_hz = calloc(k, sizeof(double));
  r->an_bl = calloc(k, sizeof(double));
  r->rel_diff = calloc(k, sizeof(double));
  r->fe_hz_half = calloc(k, sizeof(double));
  r->err_disc = calloc(k, sizeof(double));
  r->err_solver = calloc(k, sizeof(double));
  r->err_total = calloc(k, sizeof(double));
  if (!r->fe_hz || !r->an_hz || !r->an_bl || !r->rel_diff || !r->fe_hz_half || !r->err_disc ||
      !r->err_solver || !r->err_total) {
    st = fm_fail(err, FM_ESYS, "out of memory");
    goto fail;
  }

  double t0 = now();
  r->sys = fm_system_new(m, err);
  if (!r->sys) {
    st = FM_ESYS;
    goto fail;
  }
  double t1 = now();
  st = fm_modes_solve(r->sys, opts, &r->modes, err);
  if (st)
    goto fail;
  double t2 = now();
  fm_det_params dp = fm_det_params_of(m);
  st = fm_det_roots(&dp, opts->nmodes, r->an_bl, err);
  if (st)
    goto fail;
  double t3 = now();
  r->t_assemble = t1 - t0;
  r->t_solve = t2 - t1;
  r->t_analytic = t3 - t2;

  r->checks_ok = r->modes->converged;
  if (!r->modes->converged)
    warn(r, "eigensolver did not reach its tolerance %.1e in %d iterations", opts->tol,
         r->modes->iterations);
  const fm_modes *md = r->modes;
  const double ratio4 = pow((double)m->elements / md->nel_coarse, 4.0) - 1.0;
  int ndisc = 0, nuseless = 0;
  for (int j = 0; j < opts->nmodes; j++) {
    r->fe_hz[j] = fm_hz_from_lambda(md->lambda[j]);
    r->err_solver[j] = 0.5 * md->err_est[j]; /* lambda relative -> frequency relative */
    r->fe_hz_half[j] = isfinite(md->lambda_coarse[j]) ? fm_hz_from_lambda(md->lambda_coarse[j])
                                                       : NAN;
    /* Richardson for O(h^4), with Roache's safety factor 1.25 (GCI) */
    r->err_disc[j] = isfinite(r->fe_hz_half[j]) && ratio4 > 0.0
                         ? 1.25 * fabs(r->fe_hz[j] - r->fe_hz_half[j]) / ratio4 / r->fe_hz[j]
                         : NAN;
    r->err_total[j] = r->err_disc[j] + r->err_solver[j]; /* NAN: no discretization estimate */
    if (isfinite(r->err_disc[j])) {
      ndisc++;
      nuseless += r->err_disc[j] <= r->err_solver[j];
    }
    r->an_hz[j] = fm_det_hz(m, r->an_bl[j]);
    r->rel_diff[j] = (r->fe_hz[j] - r->an_hz[j]) / r->an_hz[j];
    r->max_rel_diff = fmax(r->max_rel_diff, fabs(r->rel_diff[j]));
    if (!(r->modes->resid[j] <= opts->resid_max)) {
      r->checks_ok = 0;
      warn(r, "mode %d: scaled residual %.3g exceeds %g", j + 1, r->modes->resid[j],
           opts->resid_max);
    }
    double orth_max = fmax(FM_RESID_MAX * (double)r->sys->n * DBL_EPSILON, FM_ORTH_MAX);
    if (!(r->modes->orth[j] <= orth_max)) {
      r->checks_ok = 0;
      warn(r, "mode %d: M-orthonormality error %.3g exceeds %.3g", j + 1, r->modes->orth[j],
           orth_max);
    }
  }
  if (md->sturm_ok != 1) {
    r->checks_ok = 0;
    if (md->sturm_ok == 0)
      warn(r,
           "Sturm check failed: %ld eigenvalues lie below %.6g rad^2/s^2 (just above mode %d), "
           "%d were computed: a mode was missed",
           md->sturm_count, md->sturm_shift, md->nmodes, md->nmodes);
    else
      warn(r, "Sturm check inconclusive at %.6g rad^2/s^2: modes %d and %d too close to separate",
           md->sturm_shift, md->nmodes, md->nmodes + 1);
  }
  /* Richardson needs the N/2 mesh in the asymptotic range: at least two
   * elements per half-wavelength of the mode (bL / pi half-waves). */
  int first_coarse = 0;
  for (int j = 0; j < opts->nmodes && !first_coarse; j++) {
    double bl = m->length * pow(md->lambda[j] * m->rho / m->ei, 0.25);
    if (isfinite(r->err_disc[j]) && md->nel_coarse < 2.0 * bl / FM_PI)
      first_coarse = j + 1;
  }
  if (first_coarse)
    warn(r,
         "discretization estimates from mode %d up are unreliable: the %d-element mesh of the "
         "Richardson estimate has fewer than two elements per half-wavelength there",
         first_coarse, md->nel_coarse);
  if (ndisc < opts->nmodes)
    warn(r,
         "no discretization estimate for modes %d..%d: the %d-element mesh of the Richardson "
         "estimate has too few DOFs for them",
         ndisc + 1, opts->nmodes, md->nel_coarse);
  r->refine_useless = ndisc > 0 && nuseless == ndisc;
  if (r->refine_useless)
    warn(r,
         "the mesh is finer than helps: every mode's discretization error (Richardson) is below "
         "its round-off level; fewer elements give the same frequencies");
  r->tol_ok = r->max_rel_diff <= m->tol;
  if (!r->tol_ok) {
    int worst = 0;
    for (int j = 1; j < opts->nmodes; j++)
      if (fabs(r->rel_diff[j]) > fabs(r->rel_diff[worst]))
        worst = j;
    warn(r,
         "FE and analytic frequencies differ by %.3g (mode %d) > tolerance %.3g: refine the "
         "mesh (more elements) or relax the tolerance",
         r->max_rel_diff, worst + 1, m->tol);
  }
  struct rusage ru;
  if (getrusage(RUSAGE_SELF, &ru) == 0)
    r->peak_rss_mb = (double)ru.ru_maxrss / 1024.0;
  *out = r;
  return FM_OK;
fail:
  fm_modal_result_free(r);
  return st;
}

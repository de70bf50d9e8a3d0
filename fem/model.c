/* model.c -- defaults, derived quantities and validation of fm_model. */
#include "fm_model.h"

#include <math.h>

fm_model fm_model_default(void) {
  fm_model m = {0};
  m.elements = 100;
  m.modes = 5;
  m.tol = 1e-6;
  return m;
}

double fm_model_kc(const fm_model *m) {
  if (!m->has_cable)
    return 0.0;
  double d2 = m->d * m->d;
  return m->k * d2 / (d2 + m->length * m->length);
}

void fm_model_nondim(const fm_model *m, double *mp_nd, double *gamma_p, double *k_nd) {
  double l = m->length;
  if (mp_nd)
    *mp_nd = m->mp / (m->rho * l);
  if (gamma_p)
    *gamma_p = m->jp / (m->rho * l * l * l);
  if (k_nd)
    *k_nd = m->has_cable ? m->k * l * l * l / m->ei : 0.0;
}

static int positive(double x) { return isfinite(x) && x > 0.0; }
static int nonneg(double x) { return isfinite(x) && x >= 0.0; }

fm_status fm_model_check(const fm_model *m, fm_error *err) {
  if (!positive(m->length))
    return fm_fail(err, FM_EINPUT, "link length must be finite and > 0 (got %g)", m->length);
  if (!positive(m->ei))
    return fm_fail(err, FM_EINPUT, "EI must be finite and > 0 (got %g)", m->ei);
  if (!positive(m->rho))
    return fm_fail(err, FM_EINPUT, "rho must be finite and > 0 (got %g)", m->rho);
  if (!nonneg(m->mp))
    return fm_fail(err, FM_EINPUT, "payload mass must be finite and >= 0 (got %g)", m->mp);
  if (!nonneg(m->jp))
    return fm_fail(err, FM_EINPUT, "payload inertia must be finite and >= 0 (got %g)", m->jp);
  if (m->has_cable && !positive(m->k))
    return fm_fail(err, FM_EINPUT, "cable k must be finite and > 0 (got %g)", m->k);
  if (m->has_cable && !positive(m->d))
    return fm_fail(err, FM_EINPUT, "cable D must be finite and > 0 (got %g)", m->d);
  if (m->elements < 1 || m->elements > FM_MAX_ELEMENTS)
    return fm_fail(err, FM_EINPUT, "elements must be in 1..%ld (got %ld)", FM_MAX_ELEMENTS,
                   m->elements);
  if (m->modes < 1)
    return fm_fail(err, FM_EINPUT, "modes must be >= 1 (got %d)", m->modes);
  /* Derived scales must be representable with room to spare: the element
   * matrices' entries (EI/h^3 ... EI/h, rho h ... rho h^3), the eigenvalue
   * scale EI/(rho L^4) and the non-dimensional tip terms, each within
   * 1e-150 .. 1e150, so that no factorization or norm inside LAPACK
   * overflows or underflows. */
  if (m->elements >= 1) {
    double l = m->length, h = l / (double)m->elements;
    const double sc[] = {m->ei / (h * h * h), m->ei / h, m->rho * h, m->rho * h * h * h,
                         m->ei / (m->rho * l * l * l * l)};
    for (size_t i = 0; i < sizeof sc / sizeof *sc; i++)
      if (!(sc[i] > 1e-150 && sc[i] < 1e150))
        return fm_fail(err, FM_EINPUT,
                       "the model's scales are out of range (EI = %g N m^2, rho = %g kg/m, L = "
                       "%g m, %ld elements): check the units",
                       m->ei, m->rho, l, m->elements);
    const double nd[] = {fm_model_kc(m) * l * l * l / m->ei, m->mp / (m->rho * l),
                         m->jp / (m->rho * l * l * l)};
    for (size_t i = 0; i < sizeof nd / sizeof *nd; i++)
      if (!(nd[i] < 1e150))
        return fm_fail(err, FM_EINPUT,
                       "the payload or cable is out of range against the link (Kc, Mp or "
                       "Gamma_p above 1e150): check the units");
  }
  if (!(isfinite(m->tol) && m->tol > 0.0))
    return fm_fail(err, FM_EINPUT, "tolerance must be finite and > 0 (got %g)", m->tol);
  return FM_OK;
}

double fm_hz_from_lambda(double lambda) {
  return sqrt(lambda > 0.0 ? lambda : 0.0) / (2.0 * FM_PI);
}

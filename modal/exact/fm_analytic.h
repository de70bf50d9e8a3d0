/*
 * fm_analytic.h -- the exact natural frequencies of the clamped link with tip
 * mass, tip inertia and the cable's tip spring (paper Eqs. 28-35), computed
 * independently of the FE model.
 *
 * With x = bL, b^4 = omega^2 rho/EI, Mp = mp/(rho L), Gamma_p = Jp/(rho L^3)
 * and Kc = kc L^3/EI, the 2x2 boundary determinant of the clamped link is
 *   Delta(x)/2 = (1 + c C) + q (s C - c S) - g (c S + s C) - g q (1 - c C),
 * c = cos x, s = sin x, C = cosh x, S = sinh x, q = Kc/x^3 - Mp x,
 * g = Gamma_p x^3.  We use F(x) = Delta(x) / (2 cosh x), which has the same
 * roots, is an entire function and never overflows.
 *
 * Roots are counted by the Wittrick-Williams algorithm: the number of natural
 * frequencies with bL < x is J0(x) + s{K_tip(x)}, J0 the clamped-clamped count
 * of the uniform member and s{} the number of negative eigenvalues of the 2x2
 * tip dynamic stiffness (with the payload and cable terms).  Every root is
 * bracketed by the count before it is polished on F, so none can be skipped.
 */
#ifndef FM_ANALYTIC_H
#define FM_ANALYTIC_H

#include "fm_base.h"
#include "fm_model.h"

typedef struct {
  double mp_nd;   /* Mp = mp/(rho L) */
  double gamma_p; /* Gamma_p = Jp/(rho L^3) */
  double kc_nd;   /* Kc = kc L^3/EI (the linearised cable, not the paper's K) */
} fm_det_params;

/* Parameters of the frequency determinant for a model. */
fm_det_params fm_det_params_of(const fm_model *m);

/* Scaled determinant F(x) (see the file comment), x = bL > 0. */
double fm_det_eval(const fm_det_params *p, double x);

/* Number of natural frequencies with bL < x (Wittrick-Williams), x > 0. */
long fm_det_count(const fm_det_params *p, double x);

/* The first nroots roots bL (ascending) into x.  FM_ENUM if the count and the
 * determinant disagree (never expected; it would mean a root could be
 * missed), FM_EINPUT if nroots < 1. */
fm_status fm_det_roots(const fm_det_params *p, int nroots, double *x, fm_error *err);

/* Natural frequency in Hz of root x = bL for the model's L, EI, rho. */
double fm_det_hz(const fm_model *m, double x);

#endif

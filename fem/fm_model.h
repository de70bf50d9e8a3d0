/*
 * fm_model.h -- the physical model of one cable-stiffened flexible link, as a
 * deck describes it (REFERENCE.md, "The system").  Plain data, SI units; the
 * deck reader (io/) fills it, fem/ turns it into matrices and modal/ into modes.
 */
#ifndef FM_MODEL_H
#define FM_MODEL_H

#include "fm_base.h"

typedef struct {
  double length; /* L, link length, m */
  double ei;     /* EI, bending stiffness, N m^2 */
  double rho;    /* mass per unit length, kg/m */
  double mp;     /* tip payload mass, kg (0: none) */
  double jp;     /* tip payload rotary inertia about the tip, kg m^2 (0: none) */
  int has_cable; /* 1: two cables from (0, +-D) to the tip, one taut at a time */
  double k;      /* spring constant of each cable, N/m */
  double d;      /* half-length of the rigid bar across the hub, m */
  long elements; /* number of Hermite beam elements along the link */
  int modes;     /* number of modes wanted */
  double tol;    /* largest accepted |FE - analytic| / analytic per mode */
} fm_model;

/* Largest mesh any command accepts (the memory check refuses smaller ones
 * the machine cannot hold). */
#define FM_MAX_ELEMENTS 10000000L

/* A model with the defaults of every optional field: no payload, no cable,
 * 100 elements, 5 modes, tol 1e-6.  length, ei and rho are 0 (unset). */
fm_model fm_model_default(void);

/* Equivalent transverse tip stiffness of the taut cable, kc = k D^2/(D^2+L^2)
 * (paper Eq. 6), N/m; 0 without cables. */
double fm_model_kc(const fm_model *m);

/* The paper's non-dimensional parameters (Eq. 39): Mp = mp/(rho L),
 * Gamma_p = Jp/(rho L^3), K = k L^3/EI (k, not kc; 0 without cables). */
void fm_model_nondim(const fm_model *m, double *mp_nd, double *gamma_p, double *k_nd);

/* Check the model is physically meaningful (finite, positive where the physics
 * needs it, 1 <= elements <= FM_MAX_ELEMENTS, modes >= 1).  FM_EINPUT and a
 * message naming the field on failure.  Library callers that build a model by
 * hand should call this; the deck reader already does. */
fm_status fm_model_check(const fm_model *m, fm_error *err);

/* Natural frequency in Hz from an eigenvalue lambda = omega^2 (rad^2/s^2). */
double fm_hz_from_lambda(double lambda);

#endif

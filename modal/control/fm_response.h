/*
 * fm_response.h -- the frequency response of one input/output pair two ways
 * (issue 14, stage 2): the reduced plant's (fm_plant.h), G(i omega) =
 * C (i omega I - A)^-1 B + D, and the exact one of the distributed link
 * (fm_exact_harmonic: no modes, no mesh), with the reduced model's error.
 *
 * The exact response is undamped (modal damping has no exact counterpart);
 * compare it with a reduced model at zeta = 0, the default.  Or both carry
 * hysteretic (structural) damping of loss factor eta, frequency domain only
 * (fm_response_new_damped): the exact one EI -> EI (1 + i eta) in every
 * segment (fm_exact_harmonic_damped), the reduced one the same EI in its
 * kept modes, i eta Phi^T K_b Phi (fm_plant.kb_modal, K_b the bending
 * stiffness alone: full where cables, springs or the axial force carry part
 * of a mode's strain energy, diagonal, 1 / (omega_i^2 (1 + i eta) - omega^2),
 * on a link of bending alone; the rigid mode undamped) and the static
 * correction's residual flexibility over 1 + i eta (the truncated modes,
 * mostly bending).  With every mode kept the two agree with the FE model's
 * (K + i eta K_b - omega^2 M) x = b.
 * The zeros stay the undamped link's.  The one discrete damper both sides
 * have is the viscous hub friction (fm_link.friction): the exact side closes
 * it around its dynamic stiffness (i omega c on theta_0, exactly, by a
 * rank-one update), undamped or hysteretic.  Inputs
 * hub_torque and tip_force (a hub that turns or a clamped one), and
 * hub_acceleration (a clamped hub: the base-excited link).
 */
#ifndef FM_RESPONSE_H
#define FM_RESPONSE_H

#include "fm_plant.h"

#include <complex.h>

typedef struct {
  int n;                   /* frequencies */
  double *hz;              /* Hz, ascending (log-spaced) [n] */
  double complex *exact;   /* exact response per unit input [n]; NAN at a natural frequency */
  double complex *reduced; /* the reduced model's [n] */
  double *err;             /* | |reduced| - |exact| | / |exact| [n] (NAN where exact is) */
  double band_hz;          /* half the highest kept mode's frequency, Hz */
  double max_err;          /* max err over hz < band_hz (NAN when no point is there) */
  int nsingular;           /* points where the exact D(omega) was singular */
  int nzeros;              /* exact zeros known (hub_torque -> hub_angle only; else 0) */
  double *zeros_hz;        /* them, Hz: the clamped-hub link's natural frequencies
                              (Wittrick-Williams), as many as the kept elastic modes */
  int nezeros;             /* exact zeros known, s-plane */
  double complex *ezeros;  /* them, rad/s: i omega for the collocated pair (the
                              clamped-hub frequencies above), the real pair
                              -sigma, +sigma for hub_torque -> tip_position
                              (fm_exact_real_zeros on [omega_e1 / 100,
                              max(20 omega_e1, 2 omega_top)], omega_e1 the
                              first elastic mode's, omega_top the highest
                              kept one's, cut where the sign is no longer
                              above round-off); ascending |s| */
  double zeros_upto;       /* the real zeros are complete on (0, this], 1/s
                              (0: not searched) */
  int nrzeros;             /* the reduced plant's finite zeros (fm_plant_zeros) */
  double complex *rzeros;  /* them, rad/s, Im >= 0, ascending |s| */
  int *zmatch;             /* per exact zero, the nearest reduced zero's index
                              (-1: the reduced plant has none) [nezeros] */
  double eta;              /* the hysteretic loss factor of both (0: undamped) */
  double friction;         /* the hub friction both sides carry, N m s/rad (fm_link) */
  fm_plant *plant;         /* the reduced plant (one output) */
} fm_response;

/* The response of o->out[0] (o->nout must be 1) to o->input over n points
 * log-spaced on [from, to] Hz (0 < from <= to finite; n >= 1, from == to
 * when n is 1).  FM_EINPUT naming the option (--from, --to, --points,
 * --input, --output) for bad input, FM_ENUM when a solver fails. */
fm_status fm_response_new(const fm_link *l, const fm_plant_opts *o, double from, double to, int n,
                          fm_response **out, fm_error *err);
/* The same with hysteretic damping of loss factor eta (0 <= eta < 1,
 * FM_EINPUT naming --eta otherwise; eta = 0 is fm_response_new, bit for
 * bit): exact[] is finite at the natural frequencies (nsingular 0 but at a
 * rigid mode's omega = 0, which the band excludes). */
fm_status fm_response_new_damped(const fm_link *l, const fm_plant_opts *o, double eta, double from,
                                 double to, int n, fm_response **out, fm_error *err);
void fm_response_free(fm_response *r);

#endif

/*
 * fm_plant.h -- the link as a plant for control design (issue 14, stage 1):
 * a reduced state-space model (A, B, C, D) in modal coordinates from the
 * mass-normalised modes of the one link model (fm_linkfe_modes), with modal
 * damping and a static correction for the truncated modes.
 *
 * Settings (fm_link's hub):
 *   torque-driven: a free (kt = 0) or compliant hub with the inertia jm, input
 *     hub_torque (N m on theta_0) or tip_force; a free hub's rigid rotation is
 *     a double integrator;
 *   motion-driven: a clamped hub whose angle is prescribed (the paper's
 *     Section 4), input hub_acceleration (rad/s^2): the link, in the hub frame,
 *     carries the load -M r a, r the rigid rotation's field (fm_link_rigid_load);
 *     the points' springs and the cables act in the hub frame; or tip_force.
 *
 * States, for each kept mode i (omega_i = 2 pi f_i, eta_i the modal
 * coordinate of the mass-normalised phi_i, sqrt(kg) m):
 *   elastic: x = (omega_i eta_i, d eta_i/dt), both sqrt(kg) m/s, block
 *     A_i = [0 omega_i; -omega_i -2 zeta_i omega_i], B_i = [0; phi_i^T b]:
 *     poles -zeta omega +- i omega sqrt(1 - zeta^2), with no dependence on
 *     the scale of omega (a balanced form: the eigenvalues of A come out to
 *     round-off of each omega, not of the largest);
 *   rigid (free hub): x = (eta_0, d eta_0/dt), A = [0 1; 0 0].
 * Outputs y = c^T q (displacements, c on the DOFs), their rates, or
 * accelerations (c^T q'', with the feedthrough of phi^T b; motion-driven:
 * tip_acceleration is the tip's absolute acceleration L a + w'').
 *
 * Static correction (residual flexibility): D of each displacement output
 * gets c^T (G - sum_kept phi phi^T / omega^2) b, G = K^{-1} (the statics
 * operator, fm_linkflex) or, for a free hub, the elastic flexibility with
 * inertia relief (b balanced against the rigid inertia, the result made
 * M-orthogonal to r), so that the reduced model's static gain (free hub:
 * without the rigid mode) equals the full model's.
 *
 * cable_tension (N): the tension change of the cable anchored at (0, +D) on
 * the hub's bar (it runs to the tip at (L, 0)), linearised about the
 * undeformed link: dT = k (L u_L - D w_L + D L theta_0) / l0, l0 =
 * sqrt(L^2 + D^2), k the cable's stiffness (fm_link_cable_stiffness's
 * gradient g), u_L the tip's axial displacement (0 on an axially rigid
 * link), w_L absolute: it tightens as the tip moves toward -y or the hub
 * turns by +theta_0.  With a pre-tension t0 > 0 both cables are taut and the
 * -D cable's change is k (L u_L + D w_L - D L theta_0) / l0; with t0 = 0 the
 * linear model is the paper's, where the +D cable alone is taut, so a
 * negative value means it has gone slack (by the symmetry of that model,
 * |dT| is then the -D cable's tension under the mirrored motion).  Needs a
 * [cable].
 *
 * Viscous hub friction (fm_link.friction, c in N m s/rad, a hub that turns):
 * the FE damping matrix c e e^T on theta_0 is not proportional: in modal
 * coordinates phi_i^T C phi_j = c h_i h_j (h_i the theta_0 of phi_i), so A's
 * velocity rows carry a full damping block coupling every kept mode, the
 * rigid one included (its pole moves from 0 to about -c / J), on top of the
 * diagonal zeta / Rayleigh terms; the acceleration outputs' C rows with it.
 * With every mode kept the poles are the full FE model's damped
 * eigenvalues.  A damper leaves the statics alone: a compliant hub's static
 * gain, and D's residual flexibility, are those without it.  For a free
 * hub the "elastic static compliance" above is the quasi-static deflection
 * of the accelerating link at zero hub rate (inertia relief, the damper's
 * torque c theta_0' still zero, as when starting from rest); under a
 * constant torque the hub then tends to the rate T / c and, the friction
 * balancing the torque at the hub, the link to no deflection.  The damper
 * acts as -c theta_0' on the hub torque's own DOF, so for hub_torque it is
 * the state feedback -B c (hub rate) and the plant's transmission zeros
 * are those without it.  The truncated modes' share of the damper force is
 * left out of D (it is a rate feedthrough, c theta_0' times their
 * flexibility at the hub).
 */
#ifndef FM_PLANT_H
#define FM_PLANT_H

#include "fm_base.h"
#include "fm_link.h"
#include "fm_linkmodes.h"

#include <complex.h>

#define FM_PLANT_MAX_OUT 16
#define FM_PLANT_MAX_ZETA 1000

typedef enum { FM_IN_HUB_TORQUE, FM_IN_HUB_ACCELERATION, FM_IN_TIP_FORCE } fm_plant_input;

typedef enum {
  FM_OUT_HUB_ANGLE,
  FM_OUT_HUB_RATE,
  FM_OUT_TIP_DEFLECTION, /* w(L) - L theta_0: in the hub frame */
  FM_OUT_TIP_POSITION,   /* w(L) = L theta_0 + the deflection */
  FM_OUT_TIP_ACCELERATION,
  FM_OUT_ROOT_MOMENT,     /* EI w''(0+) of the first element */
  FM_OUT_CABLE_TENSION,   /* the +D cable's tension change, linearised (below) */
  FM_OUT_POINT_DEFLECTION /* w(x_i) - x_i theta_0 of the deck's point i */
} fm_plant_kind;

typedef struct {
  fm_plant_kind kind;
  int point; /* FM_OUT_POINT_DEFLECTION: index in link.pts, from 0 */
} fm_plant_output;

typedef struct {
  fm_plant_input input;
  int nout;
  fm_plant_output out[FM_PLANT_MAX_OUT];
  int modes; /* kept modes, >= 1 (the rigid one counts) */
  int nzeta; /* 1: zeta[0] for every mode; else one per kept mode */
  double zeta[FM_PLANT_MAX_ZETA];
  double ray_a, ray_b;   /* Rayleigh damping C = ray_a M + ray_b K (1/s, s; the deck's
                            [damping] alpha_m, beta_k), on top of zeta: mode i's ratio
                            gains ray_a / (2 omega_i) + ray_b omega_i / 2; a rigid mode
                            (omega 0) gets eta'' = -ray_a eta' + ... */
  int static_correction; /* 1: D carries the truncated modes' flexibility */
  double tol;            /* accepted |FE - exact| / exact of the kept modes (0: 1e-6) */
} fm_plant_opts;

typedef struct {
  int nx, ny;           /* states, outputs (one input) */
  int nmodes, nrigid;   /* kept modes; rigid among them (0 or 1, the first) */
  double *a;            /* nx x nx, row-major */
  double *b;            /* nx */
  double *c;            /* ny x nx, row-major */
  double *d;            /* ny */
  double *hz;           /* the kept modes' frequencies, Hz [nmodes] (rigid: 0) */
  double *zeta;         /* their damping ratios [nmodes] */
  double *kb_modal;     /* phi_i^T K_b phi_j of the kept modes (K_b: the bending
                           stiffness alone, EI), row-major [nmodes x nmodes], 0 on the
                           rigid mode's row and column; its diagonal over omega_i^2 is
                           mode i's bending share of its strain energy (a hysteretic EI's
                           damping in the modal basis: fm_response_new_damped) */
  double *dc_full;      /* the full model's static gain of each output [ny] (free
                           hub: elastic, with inertia relief; rates 0) */
  double *dc_reduced;   /* the reduced model's, as built [ny] */
  double *dc_uncorr;    /* the reduced model's without the static correction [ny] */
  double dc_err;        /* max |dc_reduced - dc_full| / |dc_full| over displacements */
  double dc_err_uncorr; /* the same without the correction */
  double friction;      /* the hub friction in A, N m s/rad (0: none, or a clamped hub) */
  fm_link_result *run;  /* the modal run (checks, exact frequencies) */
  int checks_ok;        /* the run's checks passed and FE agrees with exact to opts.tol */
  fm_plant_opts opts;
} fm_plant;

/* Parse an input or output name (as the command line gives them:
 * hub_torque, ..., point[i].deflection with i from 1); 0 when unknown. */
int fm_plant_input_parse(const char *s, fm_plant_input *in);
int fm_plant_output_parse(const char *s, fm_plant_output *out);
const char *fm_plant_input_name(fm_plant_input in);
const char *fm_plant_input_unit(fm_plant_input in);
/* Name (point[i].deflection with i from 1) into buf; returns buf. */
const char *fm_plant_output_name(const fm_plant_output *o, char *buf, size_t len);
const char *fm_plant_output_unit(const fm_plant_output *o);

/* Build the plant of a checked link.  FM_EINPUT (message naming --input,
 * --output, --modes or --zeta) for a pair the hub does not have: hub_torque
 * on a clamped hub, hub_acceleration on one that turns, hub_angle /
 * hub_rate / tip_position on a clamped hub, a point the link has not, more
 * modes than DOFs, a --zeta list of the wrong length; FM_ENUM when a solver
 * fails.  The modal run's checks are in (*out)->run. */
/* *o cleared to the defaults: the input in, modes kept (0: the caller's to set),
 * zeta 0 for every mode, no Rayleigh terms, the static correction on, no
 * outputs yet (o->out, o->nout are the caller's). */
void fm_plant_opts_init(fm_plant_opts *o, fm_plant_input in, int modes);

fm_status fm_plant_new(const fm_link *l, const fm_plant_opts *o, fm_plant **out, fm_error *err);
void fm_plant_free(fm_plant *p);

/* The transmission zeros of output k (from 0) to the input: the finite
 * eigenvalues s of the Rosenbrock pencil [A B; C_k D_k] v = s [I 0; 0 0] v
 * (LAPACK dggev), rad/s.  Generalized eigenvalues with |beta| <=
 * FM_PLANT_ZERO_BETA (QZ's beta is at most 1 here; an infinite one's is
 * round-off) are infinite and discarded.  Of a conjugate pair only Im s > 0
 * is kept; real zeros (both members of a +-sigma pair) are kept with Im s =
 * 0; sorted by |s|, then Re s.  *zeros (malloc'd, *nzeros of them; NULL when
 * none) is the caller's.  FM_ENUM when the QZ iteration fails. */
#define FM_PLANT_ZERO_BETA 1e-10
fm_status fm_plant_zeros(const fm_plant *p, int k, double complex **zeros, int *nzeros,
                         fm_error *err);

#endif

/*
 * fm_exact.h -- the exact natural frequencies of an extended link (fm_link.h)
 * by the dynamic stiffness method with the Wittrick-Williams algorithm,
 * independent of the FE model.
 *
 * Members.  The link is cut at its segment ends and point positions, and each
 * piece is subdivided into sub-members; each sub-member is an exact
 * Euler-Bernoulli beam-column, EI w'''' + N w'' - rho omega^2 w = 0 with the
 * uniform compression N (> 0 compression, < 0 tension), whose end forces are
 * the variational ones: shear (EI w''' + N w') and moment EI w'', so the
 * free end of a column under a dead load N has EI w'' = 0 and
 * EI w''' + N w' = 0 (buckling load pi^2 EI / (4 L^2)).  Its 4x4 dynamic
 * stiffness on (w, theta) at both ends comes from the transfer matrix
 * exp(A h) of the ODE (scaling and squaring of a Taylor series), in
 * non-dimensional form.  When the link is axially flexible (fm_link_axial),
 * a sub-member also carries the exact rod (EA gamma / sin(gamma h))
 * [cos(gamma h), -1; -1, cos(gamma h)], gamma = omega sqrt(rho/EA); an
 * axially rigid segment in an axially flexible link moves as one body
 * (its u is that of its near end, its mass rho h on that u).
 *
 * Wittrick-Williams.  The sub-members are made short enough that none has a
 * clamped-clamped natural frequency below omega (J0 = 0 provably, not
 * computed): from the Rayleigh quotient on clamped functions,
 *   omega_cc^2 >= (EI/rho) (4.7300407/h)^4 (1 - N h^2 / (4 pi^2 EI)),
 * (the clamped-clamped beam's first root and buckling load), and every
 * sub-member has rho omega^2 h^4 / EI <= 0.4 * 4.7300407^4 and
 * N h^2 <= 2 pi^2 EI; the rod has gamma h <= 0.8 pi; in tension alpha h <= 4
 * (conditioning only).  Sub-members are not long in wavelengths, so nothing
 * overflows.  The number of natural frequencies below omega is then the
 * number of negative eigenvalues of the assembled symmetric K(omega)
 * (Bunch-Kaufman LDL^T, LAPACK dsytrf, dense; at most FM_EXACT_MAX_DOFS).
 *
 * Nodal terms: point masses -omega^2 m on w (and u), rotary inertias
 * -omega^2 J on theta, ground springs +k on w; the payload -omega^2
 * fm_link_tip_mass on (u_L, w_L, theta_L) (u dropped when not axial); the
 * cables fm_link_cable_stiffness on (u_L, w_L, theta_0); the hub
 * kt - omega^2 jm on theta_0, which is eliminated when kt = INFINITY.
 * Root u = w = 0.
 *
 * Rigid-body modes: with kt = 0 and no ground spring (k > 0 at some point)
 * the link has exactly one (omega = 0); it is counted, not searched for.
 * Stability: every call checks first that K(0) (with kt = 0 replaced by a
 * small positive spring) is positive definite, i.e. that the compression
 * does not buckle the link; FM_ENUM otherwise.
 */
#ifndef FM_EXACT_H
#define FM_EXACT_H

#include "fm_base.h"
#include "fm_link.h"

#include <complex.h>

/* Largest global dynamic stiffness (DOFs) the dense count factors. */
#define FM_EXACT_MAX_DOFS 2000

/* Natural frequencies with omega < w (rad/s), rigid-body modes (omega = 0) included. */
fm_status fm_exact_count(const fm_link *l, double w, long *count, fm_error *err);
/* The lowest nmodes natural frequencies (rad/s, ascending, rigid modes first as exact 0), and how
 * many are rigid. */
fm_status fm_exact_modes(const fm_link *l, int nmodes, double *omega, int *nrigid, fm_error *err);

/* As fm_exact_count and fm_exact_modes, with the link's axial force given
 * (n_comp, N: > 0 compression, < 0 tension, finite) instead of
 * fm_link_compression(l); the cables' stiffness is still l's.  For studies
 * of the beam-column alone (e.g. a column under a dead load). */
fm_status fm_exact_count_force(const fm_link *l, double n_comp, double w, long *count,
                               fm_error *err);
fm_status fm_exact_modes_force(const fm_link *l, double n_comp, int nmodes, double *omega,
                               int *nrigid, fm_error *err);

/* The link's harmonic response at omega (rad/s), undamped and exact (no
 * modes, no mesh): D(omega) u = f, the dynamic stiffness above with the hub
 * torque (N m, on theta_0; needs kt < INFINITY) and the tip force (N, on
 * w_L) as f.  Amplitudes in phase with the loads (negative: in antiphase);
 * w absolute (L theta_0 + the deflection in the hub frame).  FM_ENUM at a
 * natural frequency (singular D) or when omega needs more than
 * FM_EXACT_MAX_DOFS; FM_EINPUT for a non-finite omega or load or a torque on
 * a clamped hub.  At omega = 0 a free hub (kt = 0) is singular.  Structural
 * damping: fm_exact_harmonic_damped; the hub acceleration: see
 * fm_exact_real_axis. */
typedef struct {
  double theta0;              /* hub angle, rad (0 when clamped) */
  double w_tip, theta_tip;    /* tip displacement (m) and slope (rad) */
  double u_tip;               /* tip axial displacement, m (0 when axially rigid) */
  int npts;                   /* the link's points */
  double w_pt[FM_MAX_POINTS]; /* w at each point, m */
  double root_moment;         /* EI w''(0+), N m */
} fm_exact_state;

fm_status fm_exact_harmonic(const fm_link *l, double omega, double torque, double force,
                            fm_exact_state *out, fm_error *err);

/* The loads of fm_exact_harmonic_load and fm_exact_real_axis: amplitudes
 * in phase. */
typedef struct {
  double torque;  /* N m on theta_0 (a hub that turns) */
  double force;   /* N on w_L */
  double hub_acc; /* rad/s^2: the prescribed hub acceleration of a clamped
                     (motion-driven) hub; 0 otherwise */
} fm_exact_load;

/* As fm_exact_harmonic at s = i omega (rad/s) with the loads q. */
fm_status fm_exact_harmonic_load(const fm_link *l, double omega, const fm_exact_load *q,
                                 fm_exact_state *out, fm_error *err);

/* As fm_exact_harmonic_load with hysteretic (structural) damping of loss
 * factor eta (finite, 0 <= eta; 0 is fm_exact_harmonic_load itself, bit for
 * bit): EI -> EI (1 + i eta) in every segment's bending (the beam-columns'
 * complex wavenumbers beta^4 = rho omega^2 / (EI (1 + i eta)); the axial
 * force's geometric stiffness, the rods (EA), the cables, the points'
 * springs and the hub spring stay real).  The response is complex: *re and
 * *im are the parts of each amplitude (re + i im, per unit load in phase
 * with it); root_moment is EI w''(0+) with the nominal (real) EI, what a
 * strain gauge at the root reads (the complex bending moment over
 * 1 + i eta).  With eta > 0 D(omega) is regular at the natural frequencies
 * (the response is finite there), except a rigid mode's omega = 0.
 * FM_EINPUT for a bad eta (and the cases of fm_exact_harmonic_load). */
fm_status fm_exact_harmonic_damped(const fm_link *l, double omega, double eta,
                                   const fm_exact_load *q, fm_exact_state *re, fm_exact_state *im,
                                   fm_error *err);

/* The same on the real s axis, s = sigma >= 0 (1/s): lambda = omega^2 =
 * -sigma^2 (responses in e^{sigma t}), where the members' functions are
 * hyperbolic/trigonometric and stay real and the stable link's D(lambda) is
 * positive definite.  That is the transfer function on the real axis, whose
 * roots are the real transmission zeros (fm_exact_real_zeros).
 *
 * hub_acc (clamped hub, omega or sigma > 0): the base-excited link.  The hub
 * angle theta_0 = -hub_acc / lambda is prescribed and the link solved in
 * absolute coordinates (the members carry no distributed load: the
 * hub-frame inertia load -rho x a is the absolute motion's own inertia),
 * with the forces a turned, undeformed link needs in the hub frame (the
 * compression turned with it, the cables, the ground springs acting on the
 * deflection) added; theta0 in *out is that prescribed angle, w absolute,
 * so the hub-frame deflection is w - x theta0 (it loses (omega/omega_1)^2 of
 * relative precision to that difference: 1e-12 at omega_1/100). */
fm_status fm_exact_real_axis(const fm_link *l, double sigma, const fm_exact_load *q,
                             fm_exact_state *out, fm_error *err);

/* One output of the exact state (e.g. w_tip), for fm_exact_real_zeros. */
typedef double (*fm_exact_output)(const fm_exact_state *s, void *ctx);

/* The real transmission zeros s = sigma in [lo, hi] (1/s, 0 < lo < hi) of
 * the load q to the output y: the roots of y(fm_exact_real_axis at sigma),
 * which is smooth there (D(-sigma^2) is positive
 * definite: no pole on the real axis).  Sign changes are bracketed on a
 * log grid of 40 points per decade (two roots closer than a grid step
 * cancel and are missed, a limit stated, not checked) and refined by
 * Brent's method to |delta sigma| <= FM_EXACT_ZERO_RTOL sigma + 4 eps
 * sigma.  On the real axis the response decays like exp(-beta L) along the
 * link, and the solve's error stays near eps times its largest displacement:
 * the scan stops at the first grid point where |y| falls below
 * FM_EXACT_ZERO_FLOOR times the state's displacement scale (L |theta_0|,
 * |w_L|, L |theta_L|), and *upto (1/s) is the last point whose sign is
 * vouched for: zeros above it are not claimed.  The zeros of an undamped
 * link come in pairs +-sigma; the positive ones, ascending, go to
 * sigma[0 .. *n - 1] (at most max; FM_ENUM when there are more). */
#define FM_EXACT_ZERO_RTOL 1e-13
#define FM_EXACT_ZERO_FLOOR 1e-6
fm_status fm_exact_real_zeros(const fm_link *l, const fm_exact_load *q, fm_exact_output y,
                              void *ctx, double lo, double hi, int max, double *sigma, int *n,
                              double *upto, fm_error *err);

/* Number of rigid-body modes of the link: 1 when kt = 0 and no point has a
 * ground spring, else 0. */
int fm_exact_nrigid(const fm_link *l);

/* Exact dynamic stiffness of one beam-column member of length h (m), EI
 * (N m^2), rho (kg/m), compression n (N), at omega (rad/s): row-major 4x4 on
 * (w_0, theta_0, w_h, theta_h), symmetric.  Valid (and accurate) for short
 * members: rho omega^2 h^4/EI and |n| h^2/EI up to a few hundred. */
void fm_exact_beam_member(double ei, double rho, double n, double h, double omega, double k[16]);

/* Exact dynamic stiffness of an axial rod member (EA in N): row-major 2x2
 * on (u_0, u_h).  gamma h must stay below pi (sin(gamma h) > 0). */
void fm_exact_rod_member(double ea, double rho, double h, double omega, double k[4]);

/* The two members on the real s axis, s = sigma (1/s): lambda = -sigma^2
 * (the rod's sin and cos become sinh and cosh). */
/* fm_exact_beam_member with the hysteretic EI (1 + i eta) (eta finite):
 * complex symmetric; the axial force's part (N) stays real. */
void fm_exact_beam_member_damped(double ei, double rho, double n, double h, double omega,
                                 double eta, double complex k[16]);

void fm_exact_beam_member_real(double ei, double rho, double n, double h, double sigma,
                               double k[16]);
void fm_exact_rod_member_real(double ea, double rho, double h, double sigma, double k[4]);

#endif

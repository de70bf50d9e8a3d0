/*
 * fm_link.h -- the extended link model (beyond the paper): a piecewise-uniform
 * link of several segments, point masses / rotary inertias / transverse
 * springs along it, a compliant hub, a payload whose centre of mass is offset
 * from the tip node, and two cables with pre-tension acting as 2-D tension
 * elements.  The paper's model (fm_model) is the special case of one
 * segment, clamped hub, zero offset, T0 = 0, axially rigid link
 * (fm_link_from_model).
 *
 * Coordinates: x along the undeformed link from the root (0) to the tip (L =
 * sum of segment lengths), y across it.  DOFs of a node: axial displacement u
 * (only when the link is axially flexible, see fm_link_axial), transverse
 * deflection w and rotation theta = w'.  SI units throughout.
 *
 * Root (hub): u(0) = 0, w(0) = 0; the root rotation theta_0 is
 *   kt = INFINITY: clamped (theta_0 = 0, the paper);
 *   0 < kt < INFINITY: the hub turns against the torsional spring kt between
 *     the (held) motor and the link root, carrying the hub inertia jm;
 *   kt = 0 (hub = free): pinned with the inertia jm; the link has a rigid-body
 *     mode (omega = 0) unless a transverse ground spring prevents it.
 * The hub bar carrying the cable anchors turns with the link root (theta_0).
 *
 * Payload: mass mp and rotary inertia jp about its own centre of mass, which
 * sits at (ex, ey) from the tip node in the tip's frame.  Its centre moves by
 * (u_L - ey theta_L, w_L + ex theta_L): the tip mass matrix on (u_L, w_L,
 * theta_L) is mp [1 0 -ey; 0 1 ex; -ey ex ex^2+ey^2] + diag(0, 0, jp)
 * (fm_link_tip_mass).  With ex = ey = 0 it is the paper's mp, Jp.
 *
 * Cables: each of stiffness k, from its anchor (0, +D) or (0, -D) on the hub
 * bar to the tip node (L, 0), pre-tension t0 at equilibrium (both taut when
 * t0 > 0; with t0 = 0 the paper's one taut cable, taken as the +D one).  Their
 * linearised stiffness on (u_L, w_L, theta_0) follows from the second-order
 * expansion of V = sum_j k/2 (l_j - l_n)^2 + (the work of t0), l_j the true
 * cable length with the anchor turned by theta_0 (fm_link_cable_stiffness).
 * The pre-tension puts the compression N = sum_j t0 L / l0 (= 2 t0 L/l0 for
 * two taut cables) into every segment of the link: the geometric stiffness
 * -N int w'^2 dx of each beam (the beam-column equation
 * EI w'''' + N w'' - rho omega^2 w = 0 on the exact side).
 */
#ifndef FM_LINK_H
#define FM_LINK_H

#include "fm_base.h"
#include "fm_model.h"

#define FM_MAX_SEGMENTS 32
#define FM_MAX_POINTS 32

typedef struct {
  double length; /* m, > 0 */
  double ei;     /* bending stiffness, N m^2, > 0 */
  double rho;    /* mass per length, kg/m, > 0 */
  double ea;     /* axial stiffness, N; INFINITY: axially rigid */
  long elements; /* FE elements in this segment, >= 1 */
} fm_segment;

typedef struct {
  double x;       /* position from the root, m, 0 < x <= L */
  double mass;    /* lumped mass, kg (>= 0) */
  double inertia; /* lumped rotary inertia, kg m^2 (>= 0) */
  double k;       /* transverse spring to ground, N/m (>= 0) */
} fm_point;

typedef struct {
  int nseg;
  fm_segment seg[FM_MAX_SEGMENTS];
  int npts;
  fm_point pts[FM_MAX_POINTS];
  double kt;     /* hub torsional spring, N m/rad: INFINITY clamped, 0 free */
  double jm;     /* hub inertia on the link side of kt, kg m^2 (ignored when clamped) */
  double friction; /* viscous hub friction c, N m s/rad (>= 0; the torque -c dtheta_0/dt
                      on theta_0; ignored when clamped; simulate: a free hub's under a
                      torque drive, fm_transient.h) */
  double mp, jp; /* payload mass (kg) and rotary inertia about its centre (kg m^2) */
  double ex, ey; /* payload centre offset from the tip node, along / across, m */
  int has_cable;
  double k;      /* each cable, N/m */
  double d;      /* anchor half-spacing D, m */
  double t0;     /* pre-tension, N (>= 0) */
} fm_link;

/* The paper's model as a link: one segment of m->elements elements, clamped,
 * no offset, t0 = 0, axially rigid. */
fm_link fm_link_from_model(const fm_model *m);

/* Total length L, m. */
double fm_link_length(const fm_link *l);

/* 1 when the axial DOF u is part of the model: some segment has a finite EA
 * and something couples axial motion to bending (cables or an offset ey). */
int fm_link_axial(const fm_link *l);

/* Rigid-body modes of the link: 1 when the hub is free (kt = 0) and no
 * ground spring holds it (the rigid rotation about the hub), else 0. */
int fm_link_rigid_modes(const fm_link *l);
/* 1 when the hub's rotation about it is a mode of its own, found apart from
 * the others: free (kt = 0) or so nearly free (kt below 1e-8 EI/L, the
 * weakest EI) that the rest of the link sees a free hub to 1e-8, and no
 * ground spring holds it.  Its frequency is then sqrt(kt / J), J the link's
 * rotary inertia about the hub (0 when free). */
int fm_link_hub_mode(const fm_link *l);

/* Compression the pre-tension puts into the link, N (>= 0). */
double fm_link_compression(const fm_link *l);

/* Check the link is meaningful: positive finite segment data, points inside
 * (0, L] (L within 1e-12 L: a point that close to a node is lumped on it) and
 * ordered (non-decreasing), kt >= 0 (INFINITY allowed), non-negative masses, the
 * pre-tension below k l0.  FM_EINPUT with a message naming the item. */
fm_status fm_link_check(const fm_link *l, fm_error *err);

/* Tip mass matrix on (u_L, w_L, theta_L), row-major 3x3 (file comment). */
void fm_link_tip_mass(const fm_link *l, double mt[9]);

/* Linearised stiffness of the cables on (u_L, w_L, theta_0), row-major 3x3,
 * symmetric; zero without cables.  With t0 = 0, kt = INFINITY and a rigid
 * axial link only the w_L w_L entry matters: k D^2/(D^2+L^2), the paper's kc.
 * The rigid rotation (u_L, w_L, theta_0) = (0, L, 1) theta together with the
 * link's compression N is energy-free (file comment). */
void fm_link_cable_stiffness(const fm_link *l, double kc[9]);

#endif

/*
 * fm_transient.h -- the link's response to a prescribed hub rotation theta(t)
 * (paper Sect. 4): the FE model of the modal core, written in the frame that
 * turns with the hub, with tension-only cables of true length.
 *
 * Equations of motion (q: the FE DOFs of the deflection w relative to the
 * turning frame; the root clamped to the hub):
 *
 *   M q'' + C q' + (K - thd^2 M_th) q + e f_c(e^T q) = -thdd f_th
 *
 * from the kinetic energy (paper Eq. 9)
 *   T = 1/2 int rho [(w_t + thd x)^2 + thd^2 w^2] dx
 *     + 1/2 mp [(w_t(L) + thd L)^2 + thd^2 w(L)^2] + 1/2 Jp (thd + w_t'(L))^2
 *     - 1/2 thd^2 int P w'^2 dx                      (centrifugal option)
 * with Lagrange's equations: f_th = M r, r the rigid rotation field (x, 1)
 * at the nodes (root slope's mass coupling included), M_th = M_w - c G,
 * M_w the mass matrix of w without Jp (rotary inertia brings no thd^2 term),
 * G the geometric stiffness of the spin tension P(x) = int_x^L rho s ds +
 * mp L and c = 1 with the centrifugal option, else 0.  The thd^2 M_w term
 * softens the link (its sign is the one the kinetic energy gives; the
 * printed Eq. 22 carries a sign slip); the option adds the axial
 * stiffening that a rigid-axial linear model otherwise misses.  e picks the
 * tip deflection; f_c is fm_cables_eval's force.
 *
 * Integration: HHT-alpha (alpha in [-1/3, 0]; 0 = Newmark's average
 * acceleration, no numerical damping, second order), Newton iterations on
 * the cable nonlinearity at every step, a step that fails to converge is
 * halved (up to 2^-10).  In the full FE basis the Newton matrix is banded
 * (kd = 3); in a modal basis (the m lowest modes of the linearised model,
 * mass-normalised) the same equations are projected, the cable forces stay
 * nonlinear.
 */
#ifndef FM_TRANSIENT_H
#define FM_TRANSIENT_H

#include "fm_base.h"
#include "fm_cable.h"
#include "fm_identify.h"
#include "fm_model.h"
#include "fm_motion.h"

typedef struct {
  double t_end;        /* end of the run, s (> 0) */
  double dt;           /* time step, s; 0: the default, 1/20 of the period of mode
                          resolve_modes of the linearised model */
  int resolve_modes;   /* modes whose period the default step resolves (0: the model's
                          `modes`, or the basis size in a modal basis) */
  double hht_alpha;    /* HHT alpha, -1/3 <= alpha <= 0 (0: average acceleration) */
  int basis;           /* 0: full FE model; m >= 1: the m lowest modes */
  double ray_a;        /* Rayleigh mass coefficient, 1/s (C = a M + b K) */
  double ray_b;        /* Rayleigh stiffness coefficient, s */
  double zeta;         /* modal damping ratio of every basis mode (modal basis only) */
  int centrifugal;     /* 1: centrifugal stiffening of the link's axial force */
  double t0;           /* cable pre-tension at w = 0, N */
  double w0;           /* initial tip deflection, m (cantilever tip-load shape), at rest */
  int every;           /* keep every `every`-th step (and the last) in the returned
                          history (>= 1); the summary and the identification use every
                          step regardless */
  double settle_tol;   /* |d_rtp| band for the settling time, m; 0: 2 % of the peak
                          |d_rtp| after the move */
  fm_motion motion;    /* hub rotation (borrowed) */
} fm_sim_opts;

/* Defaults: 10 s after... t_end 0 (must be set), dt 0, alpha 0, full basis,
 * no damping, no centrifugal term, no pre-tension, every step, quintic
 * 0 -> 90 degrees in 1 s from t = 0 (the paper's move). */
fm_sim_opts fm_sim_opts_default(void);

/* History columns, one value per kept step. */
enum {
  FM_H_T,        /* time, s */
  FM_H_THETA,    /* hub angle, rad */
  FM_H_THD,      /* hub angular velocity, rad/s */
  FM_H_W,        /* tip deflection w(L) in the turning frame, m */
  FM_H_SLOPE,    /* tip slope w'(L), rad */
  FM_H_DRTP,     /* d_rtp: signed distance of the payload from its rigid position,
                    m (sign of w(L); includes the foreshortening -1/2 int w'^2) */
  FM_H_T1,       /* tension of the cable anchored at (0, +D), N */
  FM_H_T2,       /* tension of the cable anchored at (0, -D), N */
  FM_H_KIN,      /* kinetic energy of link and payload (inertial), J; with the
                    centrifugal option it includes -1/2 thd^2 q^T G q, the kinetic energy
                    of the spin's foreshortening (the T of the file comment) */
  FM_H_STRAIN,   /* bending strain energy, J */
  FM_H_CABLE,    /* energy stored in the cables relative to w = 0, J */
  FM_H_TOTAL,    /* kinetic + strain + cable, J */
  FM_H_WORK,     /* work done by the hub torque since t = 0, J */
  FM_H_DISS,     /* energy dissipated by damping since t = 0, J */
  FM_H_TORQUE,   /* torque the hub exerts on link and payload, N m */
  FM_H_NCOL
};
extern const char *const fm_history_names[FM_H_NCOL];
extern const char *const fm_history_units[FM_H_NCOL];

#define FM_SIM_MAX_WARN 8

typedef struct {
  /* the run */
  double dt;            /* step used, s */
  long nsteps;          /* steps of dt */
  long substeps;        /* extra steps taken by halving where Newton struggled */
  int newton_max;       /* most Newton iterations in one step */
  double newton_mean;   /* mean Newton iterations per step */
  int basis;            /* 0: full FE, else modes in the basis */
  int ndof;             /* unknowns integrated */
  double wall;          /* wall time of the integration, s */
  /* the linearised model */
  double k_lin;         /* linearised cable stiffness at the tip, N/m */
  int nmodal;
  double modal_hz[16];  /* its lowest natural frequencies, Hz */
  /* history */
  long nout;
  double *h[FM_H_NCOL]; /* [nout] each */
  /* summary */
  double t_move_end;    /* s */
  double peak_move;     /* max |d_rtp| while the hub moves, m */
  double peak_free;     /* max |d_rtp| after the move (overshoot), m */
  double overshoot_deg; /* payload's angular overshoot, atan(peak_free/L), degrees */
  double settle_tol;    /* m */
  double settle_time;   /* time after the move's end until |d_rtp| stays within
                           settle_tol, s (NAN: not settled by t_end) */
  double tmax[2];       /* peak tensions, N */
  double tmin[2];       /* least tensions, N (>= 0: tension-only) */
  long both_taut;       /* steps after the move with both cables taut */
  long both_slack;      /* ... with both slack (w = 0 exactly, or T0 < 0 gaps) */
  long alternations;    /* changes of which single cable is taut, after the move */
  double energy_drift;  /* max |(E + D) - (E + D)_ref| / E_ref after the move
                           (energy conservation check; ref: the move's end) */
  double balance_err;   /* max |E - E(0) - W + D| / max E over the run */
  int balance_ok;       /* balance_err <= FM_SIM_BALANCE_TOL (a check: callers fail on 0) */
  fm_identification *id; /* d_rtp after the move, or NULL (too short, no signal) */
  int fund;             /* index in id of mode 1: the component nearest the linearised
                           f1, within 10 % (-1: none) */
  double f_ident;       /* identified frequency of mode 1, Hz (NAN: none) */
  double zeta_ident;    /* its damping ratio (NAN: none) */
  double f_rel;         /* (f_ident - modal_hz[0]) / modal_hz[0] */
  int nwarn;
  char warn[FM_SIM_MAX_WARN][256];
} fm_sim_result;

/* Largest accepted energy-balance error, relative to the largest energy of
 * the run.  The work and dissipation integrals are trapezoidal (second order,
 * like the integrator), and HHT's numerical dissipation is not in D: resolved
 * runs of the bundled decks stay below 5e-4 (alpha = -1/3; 2e-6 at alpha = 0),
 * 7 steps per period of mode 1 (dt = 0.05 s, steel with cables) 8e-3.
 * Beyond 1 % the history does not follow its equations to the accuracy its
 * overshoot and tensions are printed with: a move too short for the step
 * (0.002 s: 1.2), spin softening beyond the model. */
#define FM_SIM_BALANCE_TOL 1e-2

/* Simulate a checked model (fm_model_check).  FM_OK with *out set when the
 * run completed (read warn and balance_ok); FM_EINPUT for bad options or a
 * smooth move shorter than the step (the message starts "motion 'duration'"),
 * FM_ENUM when Newton fails even on the smallest step or the state stops being
 * finite ("diverged at t = ... s": nothing non-finite is returned), FM_ESYS for
 * memory.  The history holds every step until the summary is made, then every
 * o->every-th. */
fm_status fm_simulate(const fm_model *m, const fm_sim_opts *o, fm_sim_result **out,
                      fm_error *err);
void fm_sim_result_free(fm_sim_result *r);

/* Check the options against the model: FM_EINPUT with a message naming the
 * option (as its deck key) on failure. */
fm_status fm_sim_opts_check(const fm_model *m, const fm_sim_opts *o, fm_error *err);

#endif

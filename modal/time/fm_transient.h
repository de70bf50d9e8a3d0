/*
 * fm_transient.h -- the link's response to a prescribed motor rotation
 * theta(t) (paper Sect. 4), or to a motor torque driving a free hub
 * (fm_drive: theta a state, a PID law or a torque table): the extended
 * link's FE model (fem/fm_linkfe.h, the one model; the paper's link is its
 * one-segment clamped case), written
 * in the frame that turns with the motor, with tension-only cables of true
 * length.
 *
 * Equations of motion (q: the FE DOFs of the deflection w relative to the
 * turning frame, theta_0 the root's turn against the hub spring when the hub
 * is compliant):
 *
 *   M q'' + C q' + (K - thd^2 M_th) q + D^T grad V_c(u, w_L, theta_0) = -thdd f_th
 *
 * from the kinetic energy (paper Eq. 9, every mass of the mesh)
 *   T = 1/2 (q' + thd r)^T M (q' + thd r) + 1/2 thd^2 q^T M_th q
 *     - 1/2 thd^2 q^T G_spin q                         (centrifugal option)
 * with r the rigid rotation (w = x, theta = 1 at every node, theta_0 = 1, the
 * clamped root's slope included), f_th = M r, M_th = M less the rotary
 * inertias (Jp, the points', jm: no thd^2 term) - c G_spin, c = 1 with the
 * centrifugal option, G_spin the geometric stiffness of the spin tension
 * P(x) = int_x^L rho s ds + the points beyond x + mp (L + ex).  K holds
 * bending, the points' ground springs (anchored to the turning frame) and kt;
 * the cables are not in K.  The thd^2 M_th term softens the link (the sign
 * the kinetic energy gives; the printed Eq. 22 carries a sign slip).
 * V_c is the cables' energy (fm_cables_eval3) with the anchors on the hub bar
 * turned by theta_0 and the tip at (L + u, w_L); D = d(u, w_L, theta_0)/dq.
 * With the compression on, u = -q^T G1 q / 2 (the foreshortening), so the
 * cables' axial pull compresses the link (-F_u G1); off, u = 0 (the paper's
 * model).
 *
 * Integration: HHT-alpha (alpha in [-1/3, 0]; 0 = Newmark's average
 * acceleration, no numerical damping, second order), Newton iterations on
 * the cable nonlinearity at every step (the band part of the Newton matrix
 * by LAPACK's dpbtrf, the cables' rank-3 Hessian by Woodbury), a step that
 * fails to converge is halved (up to 2^-10).  In a modal basis (the m lowest
 * modes of the linearised model, mass-normalised) the same equations are
 * projected, the cable forces stay nonlinear.
 */
#ifndef FM_TRANSIENT_H
#define FM_TRANSIENT_H

#include "fm_base.h"
#include "fm_cable.h"
#include "fm_identify.h"
#include "fm_link.h"
#include "fm_model.h"
#include "fm_motion.h"

/* What drives the hub (issue 15).  FM_DRIVE_MOTION: the motor angle theta(t)
 * is the [motion] profile (prescribed).  With a torque drive the hub is free
 * (fm_link kt = 0): the motor and hub angle theta is a state, the link is
 * clamped to the hub (its root slope is theta), and the angular momentum
 *   d/dt [fth^T q' + thd (irig + jm + q^T M_th q)] = tau - c thd
 * (c: fm_link friction, N m s/rad) joins the turning-frame equations; tau is
 *   FM_DRIVE_PID:   kp e + kd e' + ki int_0^t e + kw w(L) + km M_root,
 *                   e = theta_ref - theta, M_root = EI w''(0+) the root moment of the
 *                   first element (fm_plant's FM_OUT_ROOT_MOMENT),
 *                   theta_ref(t) and its rate the [motion] profile;
 *   FM_DRIVE_TABLE: the table tau(t_i) linearly interpolated, 0 after its end,
 * each clipped to +-torque_limit.  The hub starts at rest at theta = 0 (a
 * reference that starts elsewhere, a [motion] table, is a step). */
typedef enum { FM_DRIVE_MOTION = 0, FM_DRIVE_PID, FM_DRIVE_TABLE } fm_drive_kind;
typedef struct {
  fm_drive_kind kind;
  double kp;            /* N m/rad */
  double kd;            /* N m s/rad */
  double ki;            /* N m/(rad s) */
  double kw;            /* tip-deflection feedback, N m/m: + kw w(L) in tau */
  double km;            /* root-moment feedback, N m/(N m): + km M_root in tau */
  double torque_limit;  /* |tau| <= torque_limit, N m (INFINITY or 0: none) */
  int ntab;             /* FM_DRIVE_TABLE: points (>= 2) */
  const double *tab_t;  /* s, strictly increasing, from >= 0 (borrowed) */
  const double *tab_tau; /* N m (borrowed) */
} fm_drive;

typedef struct {
  double t_end;        /* end of the run, s (> 0) */
  double dt;           /* time step, s; 0: chosen to meet rtol, or (rtol 0) the default,
                          1/20 of the period of mode resolve_modes of the linearised
                          model */
  double rtol;         /* with dt 0: the relative rms error of the history to meet
                          (fm_sim_result err_rel), the step chosen for it; 0: the default
                          step, its error estimated only (FM_SIM_RTOL_DEFAULT: the CLI's) */
  int resolve_modes;   /* modes whose period the default step resolves (0: the model's
                          `modes` with fm_simulate, mode 1 with fm_simulate_link, or the
                          basis size in a modal basis) */
  double hht_alpha;    /* HHT alpha, -1/3 <= alpha <= 0 (0: average acceleration) */
  int basis;           /* 0: full FE model; m >= 1: the m lowest modes */
  double ray_a;        /* Rayleigh mass coefficient, 1/s (C = a M + b K) */
  double ray_b;        /* Rayleigh stiffness coefficient, s */
  double zeta;         /* modal damping ratio of every basis mode (modal basis only) */
  int centrifugal;     /* 1: centrifugal stiffening of the link's axial force */
  double t0;           /* cable pre-tension at w = 0, N */
  int compression;     /* the cables' pull compresses the link (they act on the tip at
                          (L + u, w), u = -q^T G1 q / 2: geometric stiffness in the force,
                          the Newton matrix and the energy): 1 on, 0 off (the paper's model:
                          the cables on (L, w)), -1 (the default) on when t0 > 0 (the
                          linearised model is then `modal`'s), off when t0 = 0 (the paper's
                          decks' figures; a warning gives the peak tension it leaves out) */
  int extrapolate;     /* 1: the history is the Richardson extrapolation of HHT runs at
                          dt/2 and dt (fm_sim_result; the CLI's default); 0 (the
                          library's): the HHT run at dt, its error estimated against
                          the run at 2 dt */
  double w0;           /* initial tip deflection, m (cantilever tip-load shape), at rest */
  int every;           /* keep every `every`-th step (and the last) in the returned
                          history (>= 1); the summary and the identification use every
                          step regardless */
  double settle_tol;   /* |d_rtp| band for the settling time, m; 0: 2 % of the peak
                          |d_rtp| after the move */
  fm_motion motion;    /* hub rotation (borrowed); with a PID drive the reference */
  fm_drive drive;      /* FM_DRIVE_MOTION (zeroed): the motion is prescribed */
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
  FM_H_DRTP,     /* d_rtp: the payload's deviation from its rigid position as an arc
                    at the link's length, m: L phi, phi = atan2(w(L), L + u) the angle
                    between the rigid position (L, 0) and the tip (L + u, w(L)) seen
                    from the hub, u = -1/2 int w'^2 the foreshortening.  Smooth and odd
                    in w(L), w(L) to first order; its magnitude is the distance
                    hypot(w, u) to within |u| (which, as a signed distance, jumped by
                    2 |u| where w(L) crossed zero) */
  FM_H_T1,       /* tension of the cable anchored at (0, +D), N */
  FM_H_T2,       /* tension of the cable anchored at (0, -D), N */
  FM_H_KIN,      /* kinetic energy of link and payload (inertial), J; with the
                    centrifugal option it includes -1/2 thd^2 q^T G q, the kinetic energy
                    of the spin's foreshortening (the T of the file comment) */
  FM_H_STRAIN,   /* strain energy: bending, ground springs, the hub spring kt, J */
  FM_H_CABLE,    /* energy stored in the cables relative to w = 0, J */
  FM_H_TOTAL,    /* kinetic + strain + cable, J */
  FM_H_WORK,     /* work done by the hub torque since t = 0, J */
  FM_H_DISS,     /* energy dissipated by damping since t = 0, J */
  FM_H_TORQUE,   /* torque the hub exerts on link and payload, N m; with a torque
                    drive the motor's torque tau (after the limit) */
  FM_H_THREF,    /* the controller's reference theta_ref, rad (the motion; torque
                    drives only, like the columns below) */
  FM_H_TAU_P,    /* kp e, N m (before the limit) */
  FM_H_TAU_D,    /* kd e', N m */
  FM_H_TAU_I,    /* ki int e, N m */
  FM_H_TAU_W,    /* kw w(L), N m */
  FM_H_TAU_M,    /* km M_root, N m (M_root = EI w''(0+), the root moment) */
  FM_H_NCOL
};
extern const char *const fm_history_names[FM_H_NCOL];
extern const char *const fm_history_units[FM_H_NCOL];

#define FM_SIM_MAX_WARN 8

typedef struct {
  /* the run */
  double dt;            /* step of the history, s */
  double dt_default;    /* the default step, 1/20 of the period of mode resolve_modes, s
                           (where an error-controlled run starts) */
  long nsteps;          /* steps of dt */
  long substeps;        /* extra steps taken by halving where Newton struggled */
  int newton_max;       /* most Newton iterations in one step */
  double newton_mean;   /* mean Newton iterations per step */
  int basis;            /* 0: full FE, else modes in the basis */
  int ndof;             /* unknowns integrated */
  double wall;          /* wall time of the integration, s */
  /* the linearised model */
  double k_lin;         /* linearised cable stiffness at the tip, N/m: d2V/dw_L^2 at
                         * equilibrium with u and the root held */
  int root_turns;       /* 1: the root turns (compliant hub): the cables' anchors
                         * turn with theta_0 and couple it to w_L (below) */
  double k_wth0;        /* d2V/dw_L dtheta_0 at equilibrium, N/rad */
  double k_th0;         /* d2V/dtheta_0^2 at equilibrium, N m/rad */
  int compression;      /* 1: the cables' pull compressed the link (fm_sim_opts) */
  int nmodal;
  double modal_hz[16];  /* its lowest natural frequencies, Hz */
  /* history */
  long nout;
  double *h[FM_H_NCOL]; /* [nout] each */
  /* summary */
  double t_move_end;    /* s */
  double peak_move;     /* max |d_rtp| while the hub moves, m */
  double peak_free;     /* max |d_rtp| after the move (overshoot), m */
  double overshoot_deg; /* payload's angular overshoot, peak_free / L (d_rtp's angle), degrees */
  double settle_tol;    /* m */
  double settle_time;   /* time after the move's end until |d_rtp| stays within
                           settle_tol, s (NAN: not settled by t_end) */
  double tmax[2];       /* peak tensions over the whole run, N */
  double t_tmax[2];     /* when each was reached, s */
  double tmax_free[2];  /* peak tensions after the move, N */
  double t_tmax_free[2]; /* when each was reached, s (NAN: no step after the move) */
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
  /* With o->extrapolate the history is the Richardson extrapolation R(dt) =
   * (4 y_dt/2 - y_dt) / 3 of HHT runs at dt/2 and dt (second order each); its
   * error is estimated as FM_SIM_ERR_FACTOR |R(2 dt) - R(dt)|, R(2 dt) from
   * the runs at dt and 2 dt, at every other history time (modal/time/transient_err.c
   * says why the factor bounds the error).  The energies are extrapolated too
   * (the runs' balances combine); d_rtp and the tensions are evaluated at the
   * extrapolated tip state.  Without, the history is the HHT run at dt and the
   * error FM_SIM_ERR_PLAIN |y_2dt - y_dt|. */
  double rtol;               /* the tolerance met (0: a fixed step) */
  int tries;                 /* histories taken to meet it (1: the first step did; each
                                next halves dt) */
  double err_rms[FM_H_NCOL]; /* estimated rms error of each column over the run, its
                                unit (0 for t, theta, theta_dot: prescribed) */
  double err_max[FM_H_NCOL]; /* estimated largest error of each column */
  double err_rel_rms[FM_H_NCOL]; /* err_rms over the rms of the column (0: a zero column) */
  double err_rel_free[FM_H_NCOL]; /* the same over the samples after the move */
  double err_rel;            /* the history's relative error: the largest err_rel_rms and
                                err_rel_free of w_tip and d_rtp (what rtol bounds) */
  long err_switches[3];      /* the cables' slack/taut switches of the runs at dt/2, dt
                                and 2 dt (extrapolated history; dt and 2 dt plain),
                                counted on the 2 dt grid (-1: no such run) */
  int err_events_ok;         /* 1 when the history's own runs (dt/2 and dt; plain: dt
                                and 2 dt) agree on that count: where they do not
                                (a cable grazing slack in episodes the step decides), the
                                history's error is no smooth function of dt and the
                                estimate no bound on it (a warning; rtol is then not met) */
  int err_ok;                /* err_rel <= rtol and err_events_ok (err_events_ok with a
                                fixed step) */
  /* torque drive (driven 0: a prescribed motion, the figures below 0) */
  int driven;                /* fm_drive_kind of the run */
  double torque_peak;        /* max |tau|, N m */
  double t_torque_peak;      /* when, s */
  double track_peak;         /* max |theta_ref - theta| while the reference moves, rad */
  double track_final;        /* theta_ref - theta at t_end, rad */
  double resid_peak;         /* max |w(L)| after the move, m */
  double resid_rms;          /* rms w(L) after the move, m */
  double sat_time;           /* time at the limit, s: the trapezoidal integral of the
                                indicator |tau| >= (1 - FM_SIM_SAT_TOL) torque_limit over
                                the history's steps (a run at the limit throughout:
                                t_end; one arc [0, t1]: t1 to dt / 2) */
  long sat_steps;            /* the history's steps at the limit */
  int nwarn;
  char warn[FM_SIM_MAX_WARN][256];
} fm_sim_result;

/* A history step is at the torque limit when |tau| >= (1 - this) torque_limit. */
#define FM_SIM_SAT_TOL 1e-9

/* The CLI's default tolerance on err_rel.  The estimate is 1.2 .. 8 times the
 * true error (FM_SIM_ERR_FACTOR); on the paper's move (p >= 2.3: at least 2.9
 * times) this keeps the history within 0.1 % rms of the converged one
 * (measured 1.7e-4 after the move; tests/test_sim_error.c asserts < 1e-3). */
#define FM_SIM_RTOL_DEFAULT 2e-3
/* A fixed step whose history's estimated error exceeds this is warned about. */
#define FM_SIM_ERR_WARN 1e-2
/* Histories tried to meet rtol (each halves dt). */
#define FM_SIM_MAX_TRIES 6
/* The error estimate of the plain history: this factor times |y_2dt - y_dt|. */
#define FM_SIM_ERR_PLAIN (2.0 / 3.0)
/* The error estimate is this factor times |R(2 dt) - R(dt)| (fm_sim_result). */
#define FM_SIM_ERR_FACTOR 0.75


/* Largest accepted energy-balance error, relative to the largest energy of
 * the run.  The work and dissipation integrals are trapezoidal (second order,
 * like the integrator), and HHT's numerical dissipation is not in D: resolved
 * runs of the bundled decks stay below 5e-4 (alpha = -1/3; 2e-6 at alpha = 0),
 * 7 steps per period of mode 1 (dt = 0.05 s, steel with cables) 8e-3.
 * Beyond 1 % the history does not follow its equations to the accuracy its
 * overshoot and tensions are printed with: a move too short for the step
 * (0.002 s: 1.2), spin softening beyond the model. */
#define FM_SIM_BALANCE_TOL 1e-2

/* Largest relative departure of the pre-tensioned cables' mean tension
 * after the move from T0 before a run warns that its free vibration is
 * beyond the linear range (the steel deck at T0 = 0.5 N: 8.8 % after the
 * paper's 90-degree move, identified f1 0.55 % above the linearised one,
 * as the reference trajectory of tests/test_trajectory.c gives too; 0.11 %
 * after a 10-degree move, 1.1e-5). */
#define FM_SIM_TENSION_TOL 1e-2

/* Simulate a link (fm_link.h, checked here by fm_link_check) whose cables
 * carry the pre-tension o->t0 (the link's own t0 is not read).  The model is
 * the extended link's FE model (fm_linkfe.h): segments, points (a ground
 * spring is anchored to the frame turning with the motor), a compliant hub
 * (0 < kt < INFINITY: the motor angle theta(t) is the motion, the root turns
 * by theta_0 more against kt, jm on theta_0; its linearised frequencies are
 * `modal`'s, which hold the motor), a payload offset ex along the tip's axis,
 * and the cables on the tip at (L + u, w), u = -q^T G1 q / 2 its
 * foreshortening, so that their pull compresses the link in the force, the
 * Newton matrix and the energy.  Refused (FM_EINPUT, the message names the
 * feature): a free hub (kt = 0: nothing holds the link to a prescribed
 * motor angle) unless o->drive drives it by a torque (then the hub must be
 * free: FM_EINPUT for a clamped or compliant one, "hub: ..."), an offset ey
 * across the tip's axis and an axially flexible link coupled to bending
 * (the turning-frame equations here are those of masses on the link's axis
 * with no axial inertia: an off-axis payload or an axial DOF brings
 * centrifugal and Coriolis terms they do not have), a pre-tension that
 * buckles the link (the message starts "pre-tension").
 * FM_OK with *out set when the run completed (read warn and balance_ok);
 * FM_EINPUT for bad options or a smooth move shorter than the step (the
 * message starts "motion 'duration'"), FM_ENUM when Newton fails even on the
 * smallest step or the state stops being finite ("diverged at t = ... s":
 * nothing non-finite is returned), FM_ESYS for memory.  The history holds
 * every step until the summary is made, then every o->every-th. */
fm_status fm_simulate_link(const fm_link *l, const fm_sim_opts *o, fm_sim_result **out,
                           fm_error *err);
/* The paper's model (fm_model_check): fm_simulate_link on fm_link_from_model. */
fm_status fm_simulate(const fm_model *m, const fm_sim_opts *o, fm_sim_result **out,
                      fm_error *err);
void fm_sim_result_free(fm_sim_result *r);

/* Check the options against the link (FM_EINPUT with a message naming the
 * option, as its deck key, or the feature simulate refuses, see
 * fm_simulate_link); fm_sim_opts_check does it for the paper's model. */
fm_status fm_sim_opts_check_link(const fm_link *l, const fm_sim_opts *o, fm_error *err);
fm_status fm_sim_opts_check(const fm_model *m, const fm_sim_opts *o, fm_error *err);

#endif

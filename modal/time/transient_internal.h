/* transient_internal.h -- what the simulation's files share; not installed. */
#ifndef FM_TRANSIENT_INTERNAL_H
#define FM_TRANSIENT_INTERNAL_H

#include "fm_transient.h"

#include <math.h>

#define FM_SIM_MAX_STEPS 1e8
#define FM_SIM_MAX_BASIS 400
/* Most samples of d_rtp the identification after the move reads (a longer
 * record is decimated, transient_post.c; the default run's 24117 are not). */
#define FM_SIM_ID_SAMPLES 32768

/* The equations of motion in the unknowns being integrated (FE DOFs, or
 * modal coordinates), every matrix as a symmetric band of the same kd. */
typedef struct {
  int n, kd;          /* unknowns, band width (modal: n - 1, a full matrix) */
  int basis;          /* 0: FE DOFs; m: modal coordinates */
  double length;      /* L, m */
  fm_band *M;         /* mass, kg */
  fm_band *K;         /* structural stiffness: bending, ground springs, hub spring kt
                         (no cables, no compression), N/m */
  fm_band *Mth;       /* M_w - c G: the theta-dot^2 term's matrix, kg */
  fm_band *G1;        /* geometric stiffness of a unit compression: u_L = -q^T G1 q / 2
                         is the tip's foreshortening, where the cables pull it, m */
  fm_band *C;         /* damping, N s/m */
  fm_band *J;         /* Newton matrix (work) */
  double *fth;        /* inertial load per unit theta-double-dot, M r, kg m */
  double irig;        /* rigid inertia r^T M r (rho L^3/3 + mp L^2 + Jp for the paper's
                         link; every mass, the hub's jm included), kg m^2 */
  double *e;          /* w(L) = e^T q */
  double *es;         /* w'(L) = es^T q */
  double *er;         /* the root moment EI w''(0+) = er^T q, N m */
  double *e0;         /* theta_0 = e0^T q, the root's turn against the hub spring; NULL
                         when the hub is clamped */
  int compression;    /* 1: the cables act on the tip at (L + u, w), u = -q^T G1 q / 2, so
                         their pull compresses the link; 0: at (L, w) (fm_sim_opts) */
  double *z;          /* Newton's work: 3 columns of n (Woodbury) */
  double *shape0;     /* unknowns of a unit tip deflection (cantilever tip-load shape) */
  double omega_res;   /* rad/s of the mode the default step resolves */
  int driven;         /* a torque drive (fm_drive): theta is a state, the link clamped to
                         the hub */
  fm_drive drive;     /* its law (a copy; the table borrowed) */
  double jm;          /* the hub's inertia, kg m^2 (driven: not in irig) */
  double friction;    /* the hub's viscous friction, N m s/rad */
  const fm_motion *motion; /* the motion or the reference (borrowed from the options) */
  fm_cables cables;
} fm_simsys;

/* The turning-frame system of a checked link (fm_link_check, fm_sim_opts_check)
 * whose pre-tension is o->t0; the linearised modes in res. */
fm_status fm_simsys_build(const fm_link *l, const fm_sim_opts *o, fm_simsys **out,
                          fm_sim_result *res, fm_error *err);
void fm_simsys_free(fm_simsys *ss);

/* The Cholesky factor U^T U of the band b in place (LAPACK dpbtf2's loops,
 * band_chol.c): 0, or the 1-based column whose pivot is not positive. */
int fm_sim_band_factor(fm_band *b);
/* Solve U^T U x = b for nrhs columns of f->n in x, f factored by
 * fm_sim_band_factor (dpbtrs's two triangular solves). */
void fm_sim_band_solve(const fm_band *f, double *x, int nrhs);

/* Record a warning in res (printf-style; silently dropped past FM_SIM_MAX_WARN). */
void fm_sim_warn(fm_sim_result *res, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* The columns of one integration run: the history's, then the tip's state
 * the cables and d_rtp are functions of (so that the extrapolated history
 * evaluates them at the extrapolated state). */
enum {
  FM_RUN_UF = FM_H_NCOL, /* the tip's foreshortening -q^T G1 q / 2, m */
  FM_RUN_UC,             /* u the cables see (the foreshortening, or 0: compression off), m */
  FM_RUN_TH0,            /* theta_0, rad (0: clamped hub) */
  FM_RUN_Z,              /* the controller's int_0^t (theta_ref - theta) dt, rad s */
  FM_RUN_MR,             /* the root moment er^T q, N m (driven runs; else 0) */
  FM_RUN_NCOL
};

/* d_rtp of a tip at (len + uf, w) in the turning frame (m; fm_transient.h
 * defines it): len atan2(w, len + uf), smooth through w = 0. */
static inline double fm_sim_drtp(double len, double w, double uf) {
  return len * atan2(w, len + uf);
}

/* The history r->h (nh + 1 rows, allocated; r->dt = t_end / nh) as the
 * Richardson extrapolation (4 y_dt/2 - y_dt) / 3 of y[0] (2 nh steps of
 * dt/2) and y[1] (nh steps of dt), and its error estimated against the same
 * extrapolation of y[1] and y[2] (nh / 2 steps of 2 dt) (transient_err.c);
 * t_move: the move's end, s. */
void fm_sim_extrapolate(const fm_simsys *ss, double *y[3][FM_RUN_NCOL], long nh,
                        double t_move, fm_sim_result *r);
/* The plain history: r->h (nh + 1 rows) is y[0] (nh steps of dt), its error
 * estimated against y[1] (nh / 2 steps of 2 dt) (transient_err.c). */
void fm_sim_step_doubling(const fm_simsys *ss, double *y[3][FM_RUN_NCOL], long nh, double t_move, fm_sim_result *r);

/* The motor torque of a driven hub at time t and hub state (th, thd), tip
 * deflection w, root moment mr and error integral z (fm_drive; integrate.c):
 * the law's terms into terms[5] (kp e, kd e', ki z, kw w, km mr; 0 with a
 * table), the reference into *ref (0 with a table); dtau[5] = d tau / d(th,
 * thd, z, w, mr), 0 at the limit; *sat = 1 at the limit. */
double fm_sim_drive_torque(const fm_simsys *ss, const fm_motion *mo, double t, double th,
                           double thd, double z, double w, double mr, double terms[5],
                           double *ref, double dtau[5], int *sat);

/* The move's end, s: the [motion] profile's, a torque table's last time. */
double fm_sim_move_end(const fm_sim_opts *o);

/* Fill the summary of a completed history (transient_post.c). */
fm_status fm_sim_summarize(const fm_link *l, const fm_sim_opts *o, fm_sim_result *r,
                           fm_error *err);

#endif

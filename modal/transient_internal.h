/* transient_internal.h -- what the simulation's files share; not installed. */
#ifndef FM_TRANSIENT_INTERNAL_H
#define FM_TRANSIENT_INTERNAL_H

#include "fm_transient.h"

#define FM_SIM_MAX_STEPS 1e8
#define FM_SIM_MAX_BASIS 400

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
  double *e0;         /* theta_0 = e0^T q, the root's turn against the hub spring; NULL
                         when the hub is clamped */
  int compression;    /* 1: the cables act on the tip at (L + u, w), u = -q^T G1 q / 2, so
                         their pull compresses the link; 0: at (L, w) (fm_sim_opts) */
  double *z;          /* Newton's work: 3 columns of n (Woodbury) */
  double *shape0;     /* unknowns of a unit tip deflection (cantilever tip-load shape) */
  double omega_res;   /* rad/s of the mode the default step resolves */
  fm_cables cables;
} fm_simsys;

/* The turning-frame system of a checked link (fm_link_check, fm_sim_opts_check)
 * whose pre-tension is o->t0; the linearised modes in res. */
fm_status fm_simsys_build(const fm_link *l, const fm_sim_opts *o, fm_simsys **out,
                          fm_sim_result *res, fm_error *err);
void fm_simsys_free(fm_simsys *ss);

/* Record a warning in res (printf-style; silently dropped past FM_SIM_MAX_WARN). */
void fm_sim_warn(fm_sim_result *res, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* The error estimate of r's history (every step, r->nout = 2 m + 1 rows)
 * from hc, the same run with m steps of 2 r->dt (transient_err.c); t_move:
 * the move's end, s. */
void fm_sim_estimate(fm_sim_result *r, double *const *hc, double t_move);

/* Fill the summary of a completed history (transient_post.c). */
fm_status fm_sim_summarize(const fm_link *l, const fm_sim_opts *o, fm_sim_result *r,
                           fm_error *err);

#endif

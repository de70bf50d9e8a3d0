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
  fm_band *K;         /* bending stiffness (no cables), N/m */
  fm_band *Mth;       /* M_w - c G: the theta-dot^2 term's matrix, kg */
  fm_band *G1;        /* geometric stiffness of a unit tension (foreshortening), m */
  fm_band *C;         /* damping, N s/m */
  fm_band *J;         /* Newton matrix (work) */
  double *fth;        /* inertial load per unit theta-double-dot, M r, kg m */
  double irig;        /* rigid inertia r^T M r = rho L^3/3 + mp L^2 + Jp, kg m^2 */
  double *e;          /* w(L) = e^T q */
  double *es;         /* w'(L) = es^T q */
  int e_idx;          /* FE: the one nonzero of e; -1 in a modal basis */
  double *shape0;     /* unknowns of a unit tip deflection (cantilever tip-load shape) */
  double omega_res;   /* rad/s of the mode the default step resolves */
  fm_cables cables;
} fm_simsys;

fm_status fm_simsys_build(const fm_model *m, const fm_sim_opts *o, fm_simsys **out,
                          fm_sim_result *res, fm_error *err);
void fm_simsys_free(fm_simsys *ss);

/* Record a warning in res (printf-style; silently dropped past FM_SIM_MAX_WARN). */
void fm_sim_warn(fm_sim_result *res, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* Fill the summary of a completed history (transient_post.c). */
fm_status fm_sim_summarize(const fm_model *m, const fm_sim_opts *o, fm_sim_result *r,
                           fm_error *err);

#endif

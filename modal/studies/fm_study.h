/*
 * fm_study.h -- the studies run after a first analysis: mesh convergence,
 * parameter sweeps, the participation of each mode in a hub rotation.  All
 * built on fm_run_modal and the frequency determinant; no printing.
 */
#ifndef FM_STUDY_H
#define FM_STUDY_H

#include "fm_base.h"
#include "fm_link.h"
#include "fm_linkmodes.h"
#include "fm_modal.h"
#include "fm_model.h"
#include "fm_run.h"

/* Called after each step of a long study (done of total); may be NULL. */
typedef void (*fm_progress_fn)(void *ctx, int done, int total);

typedef struct {
  int nmeshes, nmodes;
  long *elements;   /* meshes, doubling [nmeshes]: all segments together */
  double *exact_hz; /* the reference [nmodes] (0: a rigid-body mode) */
  double *hz;       /* FE, row per mesh [nmeshes * nmodes] */
  double *err;      /* |FE - exact| / exact [nmeshes * nmodes] */
  double *est;      /* the run's own error estimate (NAN: none) [nmeshes * nmodes] */
  double *floor;    /* the solver's round-off level for the mode [nmeshes * nmodes] */
  double *order;    /* observed order log2(err_{i-1}/err_i) (NAN for the first mesh or
                       where round-off dominates) [nmeshes * nmodes] */
  int *roundoff;    /* 1 where the error is at the round-off level [nmeshes * nmodes] */
  long recommended; /* smallest mesh of the sequence with every err <= tol (0: none) */
  long predicted;   /* smallest N the O(h^4) law predicts for tol, from the finest
                       mesh still dominated by discretization (0: none) */
  double tol;
  const char *reference; /* what exact_hz is: "frequency determinant" (the paper's
                            model) or "dynamic stiffness" (fm_exact.h) */
  int nseg;              /* segments of the link (1: the paper's model) */
  long *seg0;            /* elements of each segment on the first mesh [nseg] (NULL: one
                            segment); mesh i has seg0[s] 2^i */
} fm_converge_result;

/* Modes 1..nmodes on meshes n0, 2 n0, ... <= n1 elements of the paper's
 * model, against the frequency determinant. */
fm_status fm_converge(const fm_model *m, long n0, long n1, int nmodes, double tol,
                      fm_progress_fn progress, void *ctx, fm_converge_result **out,
                      fm_error *err);

/* The same study of an extended link (fm_link.h) through its FE pipeline
 * (fm_linkfe_new, fm_linkfe_modes) against the exact dynamic-stiffness
 * frequencies (fm_exact_modes, computed once).  The first mesh spreads about
 * n0 elements over the segments in proportion to l's own counts (at least 1
 * each; a point inside an element adds a node, not counted); every further
 * mesh doubles each segment's count, while the total stays <= n1, so h halves
 * everywhere and the observed order is meaningful.  A rigid-body mode (a free
 * hub) has exact 0, error 0, no order.  est is NAN (no Richardson estimate);
 * floor is the refinement's round-off bound, halved to frequency.  FM_EINPUT
 * for a bad range or more modes than the first mesh has DOFs; the link's
 * own failures (fm_link_check, a buckled link: FM_ENUM from fm_exact_modes)
 * as they come. */
fm_status fm_converge_link(const fm_link *l, long n0, long n1, int nmodes, double tol,
                           fm_progress_fn progress, void *ctx, fm_converge_result **out,
                           fm_error *err);

/* A zeroed result for nmeshes x nmodes (reference "frequency determinant",
 * one segment), NULL when out of memory; the study fills elements,
 * exact_hz, hz, est and floor, then calls fm_converge_finish. */
fm_converge_result *fm_converge_result_new(int nmeshes, int nmodes, double tol);
/* err, roundoff, order, recommended and predicted from the filled data
 * (every study's one rule: round-off within 2x of the floor; the O(h^4) law
 * from the finest mesh still dominated by discretization). */
void fm_converge_finish(fm_converge_result *r);
void fm_converge_result_free(fm_converge_result *r);

typedef enum {
  FM_P_MP, FM_P_GAMMA, FM_P_K,                               /* Eq. 39, non-dimensional */
  FM_P_MASS, FM_P_JP, FM_P_KCABLE, FM_P_D, FM_P_EI, FM_P_RHO, FM_P_L, /* physical, SI */
  FM_NPARAM
} fm_param;

/* "Mp", "Gamma_p", "K", "mp", "Jp", "k", "D", "EI", "rho", "L"; FM_EINPUT if
 * unknown. */
fm_status fm_param_parse(const char *name, fm_param *p, fm_error *err);
const char *fm_param_name(fm_param p);
const char *fm_param_label(fm_param p); /* axis label with unit */
/* The parameter's value in model m. */
double fm_param_get(const fm_model *m, fm_param p);
/* m with the parameter set to v (others as in m: a non-dimensional one moves
 * its physical input, K through the cable k; K = 0 or k = 0 removes the
 * cables); FM_EINPUT if v is outside the physics (or K, k, D without a
 * [cable] section to take D from). */
fm_status fm_param_set(const fm_model *m, fm_param p, double v, fm_model *out, fm_error *err);

/* FE and analytic frequencies (Hz) of modes 1..nmodes at each value:
 * fe_hz and an_hz are [nv * nmodes], row per value. */
fm_status fm_sweep(const fm_model *m, fm_param p, const double *values, int nv, int nmodes,
                   fm_progress_fn progress, void *ctx, double *fe_hz, double *an_hz,
                   fm_error *err);

/* A quantity of an extended link (fm_link.h) to sweep, named as in the deck
 * (README, "sweep"): section.key or section[I].key for the repeated
 * [point] and [segment] (I from 1), case-insensitive; link.KEY is
 * segment[1].KEY of a one-segment link.  The paper's short names (Mp,
 * Gamma_p, K, mp, Jp, k, D, EI, rho, L; case-sensitive, Mp is not mp) are
 * accepted too; those of the uniform link (Mp, Gamma_p, K, EI, rho, L) only
 * when the link has one segment, with rho L the link's mass. */
typedef enum {
  FM_LP_KT, FM_LP_JM,                                   /* [hub] */
  FM_LP_T0, FM_LP_K, FM_LP_D,                           /* [cable] */
  FM_LP_MP, FM_LP_JP, FM_LP_EX, FM_LP_EY,               /* [payload] */
  FM_LP_PT_X, FM_LP_PT_MASS, FM_LP_PT_INERTIA, FM_LP_PT_K, /* [point] I */
  FM_LP_SEG_LENGTH, FM_LP_SEG_EI, FM_LP_SEG_RHO, FM_LP_SEG_EA, /* [segment] I */
  FM_LP_MPND, FM_LP_GAMMA, FM_LP_KND,                   /* Eq. 39 */
  FM_NLPARAM
} fm_lparam_kind;

typedef struct {
  fm_lparam_kind kind;
  int index;      /* 0-based [point] or [segment] */
  char name[40];  /* canonical spelling, e.g. "point[1].mass" */
  char label[64]; /* axis label with unit */
} fm_lparam;

/* Parse name for the link l: FM_EINPUT naming every valid name on an unknown
 * one, the count on an index beyond the deck's sections, the reason on a
 * quantity l does not have (a cable quantity without [cable], hub.jm of a
 * clamped hub, Mp of a stepped link). */
fm_status fm_lparam_parse(const char *name, const fm_link *l, fm_lparam *p, fm_error *err);
/* The quantity's value in l (SI; hub.kt INFINITY when clamped). */
double fm_lparam_get(const fm_link *l, const fm_lparam *p);
/* l with the quantity set to v (cable.k = 0 or K = 0 removes the cables),
 * checked (fm_link_check); FM_EINPUT "NAME = V: why" otherwise. */
fm_status fm_lparam_set(const fm_link *l, const fm_lparam *p, double v, fm_link *out,
                        fm_error *err);

/* Row status of a link sweep. */
enum { FM_SWEEP_OK = 0, FM_SWEEP_BUCKLED = 1, FM_SWEEP_CHECK_FAILED = 2 };

/* The link l with p at each of values[nv]: every value checked first
 * (FM_EINPUT on the first bad one, nothing run), then each run by
 * fm_run_link.  fe_hz, ex_hz [nv * nmodes] (Hz, row per value: FE and exact
 * dynamic stiffness; NAN in a buckled row), status [nv] (FM_SWEEP_*:
 * buckled when the value puts the pre-tension above the critical one;
 * check failed when a count or residual check fails or FE and exact differ
 * by more than tol), t0_crit [nv] (N, the critical pre-tension; NAN without
 * cables). */
fm_status fm_sweep_link(const fm_link *l, const fm_lparam *p, const double *values, int nv,
                        int nmodes, double tol, fm_progress_fn progress, void *ctx,
                        double *fe_hz, double *ex_hz, int *status, double *t0_crit,
                        fm_error *err);

/* Participation of each returned mode in a rigid rotation of the hub (the
 * motor's motion): with r the rotation's nodal field (w = s, w' = 1, the
 * clamped root's slope included) and x_j M-normalised, gamma_j = x_j^T (M r)
 * over the free DOFs (kg^1/2 m), the load a hub acceleration puts on mode j,
 * and the effective rotary inertia gamma_j^2 (kg m^2); total = r^T M r, the
 * rigid link's and payload's inertia about the hub (rho L^3/3 + mp L^2 + Jp).
 * The effective inertias of all modes sum to total less the root element's
 * share, O(rho h^3): they converge to it as the mesh is refined. */
void fm_hub_participation(const fm_system *s, const fm_modes *md, double *gamma, double *meff,
                          double *total);

/* Node positions s_i (m) of the system, i = 0..nel (0 is the hub). */
void fm_node_positions(const fm_system *s, double *pos);

/* Mode shapes at the nodes, one representation for the paper's model and
 * the extended link (the writers take only this).  Owns every array. */
typedef struct {
  int nnodes, nmodes;
  double *pos;      /* node positions from the hub, m [nnodes] (node 0: the root) */
  double *w;        /* deflection, row per mode [nmodes * nnodes] (root 0) */
  double *slope;    /* rotation w' [nmodes * nnodes]; node 0: the hub rotation theta_0
                       (0 when clamped) */
  double *u;        /* axial displacement [nmodes * nnodes], NULL without axial DOFs */
  int hub;          /* 1: the hub turns (compliant or free), slope[., 0] is a DOF */
  int extended;     /* 1: the extended link's (exact_hz from the dynamic stiffness) */
  double *fe_hz;    /* [nmodes] */
  double *exact_hz; /* the paper's determinant, or the exact dynamic stiffness [nmodes] */
  double *lambda;   /* omega^2, rad^2/s^2, the modal stiffness (modal mass 1) [nmodes] */
  double *gamma;    /* participation in a rigid hub rotation, kg^1/2 m [nmodes] */
  double *meff;     /* effective rotary inertia gamma^2, kg m^2 [nmodes] */
  double total;     /* rigid rotary inertia about the hub r^T M r, kg m^2 */
} fm_shapes;

/* Zeroed shapes (u only when axial); NULL when out of memory. */
fm_shapes *fm_shapes_new(int nnodes, int nmodes, int axial);
void fm_shapes_free(fm_shapes *s);
/* The paper model's modes of a run (M-normalised), with fm_hub_participation;
 * NULL when out of memory. */
fm_shapes *fm_shapes_of_modal(const fm_modal_result *r);
/* The extended link's: fm_run_link (its checks, the exact frequencies, the
 * buckling refusal: res, owned by the caller) and the vectors of the same
 * solve (fm_linkfe_modes, M-orthonormal: x^T M x = 1, x^T K x = omega^2),
 * read at the nodes through the mesh's DOF maps.  Participation: gamma_j =
 * x_j^T M r with r the rigid rotation of hub and link (theta_0 = 1, w = x,
 * w' = 1, u = 0), a clamped root's coupling included; total = r^T M r, jm
 * and the payload's offset included.  Failures as fm_run_link's. */
fm_status fm_shapes_link(const fm_link *l, int nmodes, fm_shapes **out, fm_link_result **res,
                         fm_error *err);

/* M r for the rigid rotation r of the hub (theta_0 = 1, w = x, theta = 1,
 * u = 0) of an assembled link, on fe's DOFs (mr, fe->n doubles; kg m on w and
 * u rows, kg m^2 on rotations), and total = r^T M r, the rigid rotary inertia
 * about the hub (kg m^2).  A clamped fe's M is taken with the root rotation
 * added (the same link on a compliant hub), so that the first element's
 * coupling of theta_0 to the free DOFs counts: -mr is the load of a unit hub
 * angular acceleration on the link in the hub frame (Section 4's setting). */
fm_status fm_link_rigid_load(const fm_linkfe *fe, double *mr, double *total, fm_error *err);

#endif

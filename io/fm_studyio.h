/*
 * fm_studyio.h -- the studies' results as text, JSON or CSV, mode shapes as
 * VTK, and their figures (fm_plot.h).  Strings are malloc'd (caller frees),
 * NULL when out of memory.
 */
#ifndef FM_STUDYIO_H
#define FM_STUDYIO_H

#include "fm_io.h"
#include "fm_study.h"
#include "fm_validate.h"

char *fm_render_converge(const fm_converge_result *r, const char *deck, fm_format fmt);
fm_status fm_plot_converge(const fm_converge_result *r, const char *path, fm_error *err);

/* A sweep of one parameter: values [nv], frequencies row per value.  A
 * sweep of the paper's model fills the first six fields; one of an extended
 * link (fm_sweep_link) names its quantity in lp and fills status and t0_crit:
 * an_hz is then the exact dynamic stiffness ("exact_hz" in JSON and CSV,
 * with a status per value: ok, buckled, check_failed). */
typedef struct {
  fm_param param;
  int nv, nmodes;
  double *values, *fe_hz, *an_hz;
  const fm_lparam *lp; /* NULL: the paper's sweep of param */
  int *status;         /* [nv] FM_SWEEP_* (with lp) */
  double *t0_crit;     /* [nv] critical pre-tension, N (with lp; NAN: no cables) */
  int logx;            /* 1: geometric values, a log axis in the figure */
} fm_sweep_data;
char *fm_render_sweep(const fm_sweep_data *s, int ns, const char *deck, fm_format fmt);
/* One panel per swept parameter, modes 1..min(3, nmodes) (the paper's Fig. 12). */
fm_status fm_plot_sweep(const fm_sweep_data *s, int ns, const char *path, fm_error *err);

/* Mode shapes (fm_study.h): text (a summary per mode), JSON (with the
 * shapes) or CSV (the shapes: s, then w, slope and, with axial DOFs, u per
 * mode).  Extended shapes (exact dynamic stiffness beside FE) add the exact
 * frequency and, when the hub turns, its rotation to the summary. */
char *fm_render_shapes(const fm_shapes *sh, const char *deck, fm_format fmt);
/* Legacy-VTK polydata: the link's nodes as points along x, one vector
 * point-data array per mode (deflection along y) and one scalar of slopes. */
char *fm_render_vtk(const fm_shapes *sh);
fm_status fm_plot_shapes(const fm_shapes *sh, const char *path, fm_error *err);

/* Fig. 5 (chi per material and mode, bars) and Fig. 4 (frequencies by
 * material, with and without cables) from a validation run. */
fm_status fm_plot_chi(const fm_validation *v, const char *path, fm_error *err);
fm_status fm_plot_materials(const fm_validation *v, const char *path, fm_error *err);

#endif

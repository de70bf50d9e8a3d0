/*
 * fm_simio.h -- results of a transient simulation out: the summary (text or
 * JSON), the per-step history (CSV, readable by `flexmodal identify`) and
 * the figure (d_rtp, cable tensions, spectrum of d_rtp).
 */
#ifndef FM_SIMIO_H
#define FM_SIMIO_H

#include "fm_io.h"
#include "fm_transient.h"

/* Summary as text or JSON (FM_FMT_CSV gives the history).  deck describes
 * the run (model, motion, options as run).  malloc'd string or NULL. */
char *fm_render_sim(const fm_sim_result *r, const fm_deck *deck, const fm_model *m,
                    const fm_sim_opts *o, fm_format fmt);
/* History: a '#' comment line with the units, a header of column names, one
 * row per kept step.  malloc'd string or NULL. */
char *fm_render_history(const fm_sim_result *r);
/* Three panels into path (.png or .svg). */
fm_status fm_plot_sim(const fm_sim_result *r, const char *path, fm_error *err);

#endif

/*
 * fm_gapio.h -- the fit of link unknowns to measured frequencies (fm_fit.h)
 * and the experimental-gap study (fm_gap.h): their inputs, their reports as
 * text, JSON or CSV (malloc'd strings, NULL when out of memory) and the gap
 * study's figure (fm_plot.h).
 */
#ifndef FM_GAPIO_H
#define FM_GAPIO_H

#include "fm_fit.h"
#include "fm_gap.h"
#include "fm_io.h"

/* The fit's report; deck names the deck in the header (may be NULL). */
char *fm_render_fit(const fm_fit_result *r, const char *deck, fm_format fmt);

/* The gap study's inputs: the links of meshes_dir/CASE.ini for the cases of
 * FM_GAP_CASE, and the Sect. 6 measurements (kind "experiment") of ref_csv
 * (tests/data/paper_reference.csv; NAN where none).  FM_EINPUT with
 * FILE:LINE for a bad deck or reference file. */
fm_status fm_gap_inputs(const char *meshes_dir, const char *ref_csv, fm_link links[FM_GAP_CASES],
                        double measured[FM_GAP_CASES][2], fm_error *err);
char *fm_render_gap(const fm_gap_result *r, fm_format fmt);
/* One panel per case: f1 against each effect's step, the measured f1 dashed. */
fm_status fm_plot_gap(const fm_gap_result *r, const char *path, fm_error *err);

#endif

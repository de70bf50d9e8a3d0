/*
 * fm_identio.h -- `identify` results as text, JSON or CSV, and its figure
 * (fm_plot.h): the signal with the fitted model, and the spectrum with the
 * identified frequencies.  Strings are malloc'd (caller frees), NULL when
 * out of memory.
 */
#ifndef FM_IDENTIO_H
#define FM_IDENTIO_H

#include "fm_identify.h"
#include "fm_io.h"

/* One identification and where its signal came from. */
typedef struct {
  const char *file;        /* the table's name as given */
  const char *column;      /* signal column */
  const char *time_column; /* time column */
  double t0, t1;           /* s, time of the first and last sample used */
  const double *t, *y;     /* the samples used [id->nsamples]: s, signal units (channel 0) */
  const fm_identification *id;
  int ncol;                   /* channels (id->nch) */
  const char *const *columns; /* their names [ncol] */
  const double *const *ys;    /* their samples [ncol][id->nsamples] */
} fm_ident_report;

char *fm_render_identify(const fm_ident_report *r, fm_format fmt);
/* Two panels, one above the other, 1000 x 900 pixels (.png or .svg). */
fm_status fm_plot_identify(const fm_ident_report *r, const char *path, fm_error *err);

#endif

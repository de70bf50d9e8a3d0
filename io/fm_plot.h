/*
 * fm_plot.h -- figures for the studies, drawn with PLplot's cairo driver
 * (PNG or SVG, chosen by the file's extension).  PLplot because it is a C
 * library packaged in Debian with a cairo backend for both formats, it draws
 * log axes, legends and sub-panels itself, and it needs no X server.
 *
 * A figure is one or more panels; a panel has axes labelled with quantities
 * and units, and line series (or grouped bars).  The file is written under a
 * temporary name and renamed into place.
 */
#ifndef FM_PLOT_H
#define FM_PLOT_H

#include "fm_base.h"

typedef struct {
  const char *label; /* legend text */
  int n;             /* points */
  const double *x, *y;
  int dashed;        /* 1: dashed line (guides), 0: solid with markers; FM_SCATTER_DOT,
                        _RING, _DISC, _CROSS: no line, that glyph at every point (a
                        scatter) */
} fm_series;

enum { FM_SCATTER_DOT = 2, FM_SCATTER_RING = 3, FM_SCATTER_DISC = 4, FM_SCATTER_CROSS = 5 };

typedef struct {
  const char *title, *xlabel, *ylabel;
  int logx, logy;    /* log10 axes */
  int bars;          /* 1: grouped bars; series = groups, x = category index 1..n */
  const char *const *categories; /* bar category names (n of them), or NULL */
  int nseries;
  const fm_series *series;
} fm_panel;

/* Draw npanels panels in a grid of ncols columns into path (.png or .svg),
 * width x height pixels.  FM_EINPUT for an unknown extension, FM_ESYS if the
 * file cannot be written. */
fm_status fm_plot(const char *path, const fm_panel *panels, int npanels, int ncols, int width,
                  int height, fm_error *err);

#endif

/* plot_plplot.c -- the figures drawn with PLplot (fm_plot.h): built as a
 * plugin, libflexmodal-plot.so, that fm_plot loads only when a figure is
 * asked for, so PLplot and its dozen libraries do not slow every start. */
#include "fm_plot.h"

#include <float.h>
#include <math.h>
#include <plplot.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A colour-blind-safe palette (Okabe-Ito), indices 2..9 of cmap0. */
static const int PALETTE[8][3] = {{0, 114, 178}, {213, 94, 0},   {0, 158, 115}, {204, 121, 167},
                                  {230, 159, 0}, {86, 180, 233}, {0, 0, 0},     {240, 228, 66}};

static void range(const fm_panel *p, double *x0, double *x1, double *y0, double *y1) {
  *x0 = *y0 = INFINITY;
  *x1 = *y1 = -INFINITY;
  for (int s = 0; s < p->nseries; s++)
    for (int i = 0; i < p->series[s].n; i++) {
      double x = p->series[s].x[i], y = p->series[s].y[i];
      if (!isfinite(x) || !isfinite(y) || (p->logx && x <= 0) || (p->logy && y <= 0))
        continue;
      x = p->logx ? log10(x) : x;
      y = p->logy ? log10(y) : y;
      *x0 = fmin(*x0, x);
      *x1 = fmax(*x1, x);
      *y0 = fmin(*y0, y);
      *y1 = fmax(*y1, y);
    }
  if (p->bars) {
    *x0 = 0.5;
    *x1 = p->series[0].n + 0.5;
    if (!p->logy)
      *y0 = fmin(*y0, 0.0);
  }
  if (!(*x1 > *x0)) {
    *x0 -= 1;
    *x1 += 1;
  }
  if (!(*y1 > *y0)) {
    *y0 -= 1;
    *y1 += 1;
  }
  int scatter = 0; /* glyphs at the frame's edge would be cut: pad x too */
  for (int s = 0; s < p->nseries; s++)
    scatter |= p->series[s].dashed >= FM_SCATTER_DOT;
  if (scatter && !p->logx && !p->bars) {
    double dx = *x1 - *x0;
    *x0 -= 0.05 * dx;
    *x1 += 0.05 * dx;
  }
  double dy = *y1 - *y0;
  *y1 += 0.06 * dy;
  if (!p->logy && !p->bars)
    *y0 -= 0.04 * dy;
  if (p->logy) { /* whole decades read better */
    *y0 = floor(*y0);
    *y1 = ceil(*y1);
  }
}

static void panel(const fm_panel *p) {
  double x0, x1, y0, y1;
  range(p, &x0, &x1, &y0, &y1);
  pladv(0);
  plvpor(0.15, 0.74, 0.17, 0.9); /* room for the labels, and the legend at the right */
  plwind(x0, x1, y0, y1);
  plcol0(1);
  plwidth(1.0);
  const char *xo = p->logx ? "bcnstl" : "bcnst", *yo = p->logy ? "bcnstlv" : "bcnstv";
  if (p->bars)
    xo = "bc";
  /* on a log axis over many decades, label every second or third one */
  int ystep = p->logy ? (int)ceil((y1 - y0) / 8.0) : 0;
  if (ystep > 1)
    yo = "bcstl";
  plbox(xo, 0.0, 0, yo, 0.0, 0);
  for (int d = (int)y0; ystep > 1 && d <= (int)y1; d++)
    if (d % ystep == 0) {
      char lab[32];
      snprintf(lab, sizeof lab, "10#u%d#d", d);
      plmtex("lv", 0.5, (d - y0) / (y1 - y0), 1.0, lab);
    }
  if (!p->logy && y0 < 0 && y1 > 0) { /* the zero line */
    double zx[2] = {x0, x1}, zy[2] = {0, 0};
    pllsty(2);
    plline(2, zx, zy);
    pllsty(1);
  }
  pllab(p->xlabel, "", p->title);
  /* pllab's offset falls off a sub-page; wider tick labels (-100) need more room */
  plmtex("l", p->logy || y0 <= -99.5 ? 5.2 : 4.0, 0.5, 0.5, p->ylabel);
  int nl = p->nseries;
  PLINT *opt = calloc((size_t)nl, sizeof *opt), *col = calloc((size_t)nl, sizeof *col);
  PLINT *sty = calloc((size_t)nl, sizeof *sty), *pat = calloc((size_t)nl, sizeof *pat);
  PLINT *sym_n = calloc((size_t)nl, sizeof *sym_n);
  PLFLT *wid = calloc((size_t)nl, sizeof *wid), *scl = calloc((size_t)nl, sizeof *scl);
  const char **text = calloc((size_t)nl, sizeof *text), **sym = calloc((size_t)nl, sizeof *sym);
  if (!opt || !col || !sty || !pat || !sym_n || !wid || !scl || !text || !sym)
    goto done;
  for (int s = 0; s < nl; s++) {
    const fm_series *se = &p->series[s];
    col[s] = 2 + s % 8;
    plcol0(col[s]);
    text[s] = se->label ? se->label : "";
    sym[s] = "#(728)";
    scl[s] = 1.0;
    sym_n[s] = 1;
    wid[s] = se->dashed ? 1.5 : 2.0;
    sty[s] = se->dashed ? 2 : 1;
    if (p->bars) {
      int ng = nl;
      double w = 0.8 / ng;
      for (int i = 0; i < se->n; i++) {
        double xl = (i + 1) - 0.4 + s * w, y = p->logy ? log10(se->y[i]) : se->y[i];
        double base = p->logy ? y0 : 0.0;
        double bx[4] = {xl, xl, xl + w, xl + w}, by[4] = {base, y, y, base};
        plfill(4, bx, by);
      }
      opt[s] = PL_LEGEND_COLOR_BOX;
      pat[s] = 0;
      continue;
    }
    double *xs = malloc((size_t)se->n * sizeof *xs), *ys = malloc((size_t)se->n * sizeof *ys);
    int m = 0;
    if (!xs || !ys) {
      free(xs);
      free(ys);
      continue;
    }
    for (int i = 0; i < se->n; i++) {
      double x = se->x[i], y = se->y[i];
      if (!isfinite(x) || !isfinite(y) || (p->logx && x <= 0) || (p->logy && y <= 0))
        continue;
      xs[m] = p->logx ? log10(x) : x;
      ys[m] = p->logy ? log10(y) : y;
      m++;
    }
    if (se->dashed >= FM_SCATTER_DOT && se->dashed <= FM_SCATTER_CROSS) {
      /* a scatter: the glyph at every point, and in the legend */
      static const char *const glyph[4] = {"\u00b7", "\u25cb", "\u25cf",
                                           "\u00d7"}; /* dot, ring, disc, cross */
      sym[s] = glyph[se->dashed - FM_SCATTER_DOT];
      sty[s] = 1;
      wid[s] = 1.0;
      plstring(m, xs, ys, sym[s]);
      opt[s] = PL_LEGEND_SYMBOL;
      free(xs);
      free(ys);
      continue;
    }
    pllsty(sty[s]);
    plwidth(wid[s]);
    plline(m, xs, ys);
    pllsty(1);
    if (!se->dashed && m <= 40)
      plpoin(m, xs, ys, 17);
    opt[s] = PL_LEGEND_LINE;
    free(xs);
    free(ys);
  }
  if (p->bars && p->categories) { /* category names under the bars */
    plcol0(1);
    for (int i = 0; i < p->series[0].n; i++)
      plmtex("b", 1.5, ((i + 1) - x0) / (x1 - x0), 0.5, p->categories[i]);
  }
  plwidth(1.0);
  PLFLT lw, lh;
  pllegend(&lw, &lh, PL_LEGEND_BACKGROUND, PL_POSITION_OUTSIDE | PL_POSITION_RIGHT, 0.02, 0.0, 0.05,
           0, 1, 1, 0, 0, nl, opt, 0.6, 0.7, 2.0, 0.0, col, text, col, pat, scl, wid, col, sty, wid,
           col, scl, sym_n, sym);
done:
  free(opt);
  free(col);
  free(sty);
  free(pat);
  free(sym_n);
  free(wid);
  free(scl);
  free(text);
  free(sym);
}

/* The plugin's one entry: draw into file (a name with the device's
 * extension) with PLplot device dev.  0 on success. */
int fm_plplot_draw(const char *file, const char *dev, const fm_panel *panels, int npanels,
                   int ncols, int width, int height);

int fm_plplot_draw(const char *file, const char *dev, const fm_panel *panels, int npanels,
                   int ncols, int width, int height) {
  int nrows = (npanels + ncols - 1) / ncols;
  plsdev(dev);
  plsfnam(file);
  plspage(0, 0, width, height, 0, 0);
  plscolbg(255, 255, 255);
  plscol0(1, 40, 40, 40);
  for (int i = 0; i < 8; i++)
    plscol0(2 + i, PALETTE[i][0], PALETTE[i][1], PALETTE[i][2]);
  plstar(ncols, nrows);
  plfont(1);
  plschr(0.0, npanels > 1 ? 0.9 : 1.0);
  for (int i = 0; i < npanels; i++)
    panel(&panels[i]);
  plend();
  return 0;
}

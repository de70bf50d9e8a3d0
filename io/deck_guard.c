/* deck_guard.c -- refuse decks beyond the paper's model in a command that
 * handles only that model (fm_io.h, fm_deck_paper_only; today `simulate`:
 * `converge`, `sweep` and `shapes` take every deck), and put a library
 * error about the model at its deck line (fm_deck_locate). */
#include "fm_io.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

fm_status fm_deck_paper_only(const fm_deck *d, const char *cmd, int allow_pretension,
                             fm_error *err) {
  const fm_link *l = &d->link;
  int line = 0;
  const char *what = NULL;
  if (l->nseg > 1)
    line = d->line_segment[1], what = "several [segment]s";
  else if (l->npts > 0)
    line = d->line_point[0], what = "a [point]";
  else if (!isinf(l->kt))
    line = d->line_hub, what = "a compliant or free [hub]";
  else if (l->ex != 0.0 || l->ey != 0.0)
    line = d->line_offset, what = "a payload offset";
  else if (!isinf(l->seg[0].ea) && fm_link_axial(l))
    line = d->line_axial, what = "an axially flexible link";
  else if (!allow_pretension && l->has_cable && l->t0 > 0.0)
    line = d->line_pretension, what = "a cable pre-tension";
  if (!what)
    return FM_OK;
  return fm_fail(err, FM_EINPUT,
                 "%s:%d: `flexmodal %s` handles the paper's model only, and this deck has %s; "
                 "`flexmodal modal` analyses it (FE beside the exact dynamic-stiffness "
                 "solution), `flexmodal fit` fits it",
                 d->path, line > 0 ? line : 1, cmd, what);
}

fm_status fm_deck_locate(const fm_deck *d, fm_error *err) {
  if (err->status != FM_EINPUT)
    return err->status;
  size_t lp = strlen(d->path);
  if (!strncmp(err->msg, d->path, lp) && err->msg[lp] == ':')
    return err->status; /* already located */
  int i = 0, line = 0;
  if (!strncmp(err->msg, "pre-tension", 11))
    line = d->line_pretension;
  else if (sscanf(err->msg, "segment %d", &i) == 1 && i >= 1 && i <= d->link.nseg)
    line = d->line_segment[i - 1];
  else if (sscanf(err->msg, "point %d", &i) == 1 && i >= 1 && i <= d->link.npts)
    line = d->line_point[i - 1];
  else if (!strncmp(err->msg, "hub", 3))
    line = d->line_hub;
  if (line <= 0)
    return err->status;
  fm_error located = {0};
  fm_fail(&located, FM_EINPUT, "%s:%d: %s", d->path, line, err->msg);
  *err = located;
  return err->status;
}

/* deck_guard.c -- refuse decks beyond the paper's model in the commands that
 * handle only that model (fm_io.h, fm_deck_paper_only). */
#include "fm_io.h"

#include <math.h>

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

/*
 * fm_linkio.h -- the modal result of an extended link (fm_linkmodes.h) as
 * text, JSON or CSV, with the model it describes.
 */
#ifndef FM_LINKIO_H
#define FM_LINKIO_H

#include "fm_io.h"
#include "fm_linkmodes.h"

/* rigid_hz: the exact frequencies of the same link with every segment axially
 * rigid (NULL when the link is rigid already), for the reported difference.
 * tol: the accepted |FE - exact|/exact.  malloc'd string or NULL. */
char *fm_render_link(const fm_link_result *r, const fm_link *l, const char *deck_path,
                     const double *rigid_hz, double tol, fm_format fmt);

#endif

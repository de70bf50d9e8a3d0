/* plant_opts.c -- the one place where statespace and response turn a deck
 * and their options into the link and the fm_plant_opts they build the
 * plant from (fm_cli.h), and report a plant that could not be built. */
#include "fm_cli.h"

#include <stdio.h>
#include <string.h>

fm_link fm_cli_plant_setup(const char *cmd, const fm_deck *deck, const fm_cli_common *co,
                           long elements, int zeta_given, int apply_damping, fm_plant_opts *po) {
  fm_link l = deck->link;
  if (elements)
    for (int i = 0; i < l.nseg; i++)
      l.seg[i].elements = elements;
  po->modes = co->modes ? (int)co->modes : deck->model.modes;
  po->tol = deck->model.tol;
  const fm_sim_opts *d = &deck->sim;
  const int deck_damped = d->zeta > 0.0 || d->ray_a > 0.0 || d->ray_b > 0.0;
  if (!apply_damping) {
    if (deck_damped)
      fprintf(stderr,
              "flexmodal %s: the deck's [damping] is not applied: the exact "
              "response is undamped (or hysteretic with --eta), and --zeta (default 0) damps "
              "the reduced one\n",
              cmd);
  } else if (!zeta_given) { /* an option overrides the deck, as everywhere */
    po->zeta[0] = d->zeta;
    po->ray_a = d->ray_a;
    po->ray_b = d->ray_b;
  } else if (deck_damped)
    fprintf(stderr, "flexmodal %s: --zeta replaces the deck's [damping]\n", cmd);
  return l;
}

void fm_cli_plant_fail(const fm_deck *deck, fm_error *err) {
  if (err->status == FM_EINPUT && !strncmp(err->msg, "--input", 7) && deck->line_hub)
    fprintf(stderr, "flexmodal: %s:%d: [hub] is here\n", deck->path, deck->line_hub);
  if (strncmp(err->msg, "--", 2))
    fm_deck_locate(deck, err);
}

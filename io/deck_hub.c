/* deck_hub.c -- the rules of what the link is held by and carries
 * (deck_internal.h): the [payload] at the tip, the [cable]s and their
 * pre-tension, the [hub] at the root. */
#include "deck_internal.h"

#include <math.h>
#include <string.h>

fm_status fm_deck_payload(parser *p, fm_deck *d) {
  fm_model *m = &d->model;
  fm_link *l = &d->link;
  m->mp = l->mp = p->val[K_MASS];
  m->jp = l->jp = p->val[K_INERTIA];
  l->ex = p->val[K_OFFX];
  l->ey = p->val[K_OFFY];
  int ol = p->key_line[K_OFFX], oyl = p->key_line[K_OFFY];
  d->line_offset = ol && (!oyl || ol < oyl) ? ol : oyl;
  return FM_OK;
}

fm_status fm_deck_cable(parser *p, fm_deck *d) {
  fm_model *m = &d->model;
  fm_link *l = &d->link;
  if (p->sec_line[SEC_CABLE]) {
    if (!p->key_line[K_K])
      return fm_deck_fail(p, p->sec_line[SEC_CABLE], "[cable] needs 'k' (N/m, each cable)");
    if (!p->key_line[K_D])
      return fm_deck_fail(p, p->sec_line[SEC_CABLE],
                          "[cable] needs 'D' (m, half-length of the hub bar)");
    m->has_cable = l->has_cable = 1;
    m->k = l->k = p->val[K_K];
    m->d = l->d = p->val[K_D];
  }
  fm_sim_opts *o = &d->sim;
  if (p->key_line[K_PRETENSION]) {
    if (!p->sec_line[SEC_CABLE] || !p->key_line[K_K])
      return fm_deck_fail(p, p->key_line[K_PRETENSION], "'pretension' needs the cable's k and D");
    o->t0 = p->val[K_PRETENSION];
    double l0 = hypot(d->model.length, p->val[K_D]);
    if (p->key_line[K_D] && o->t0 >= p->val[K_K] * l0)
      return fm_deck_fail(p, p->key_line[K_PRETENSION],
                          "'pretension' = %s N stretches each cable by more than its own length "
                          "(k l0 = %s N)",
                          G(o->t0), G(p->val[K_K] * l0));
  }
  d->line_pretension = p->key_line[K_PRETENSION];
  l->t0 = o->t0;
  return FM_OK;
}

/* [hub]: clamped (no section, or type = clamped), compliant (kt) or free. */
fm_status fm_deck_hub(parser *p, fm_deck *d) {
  fm_link *l = &d->link;
  l->kt = INFINITY;
  int hl = p->sec_line[SEC_HUB], ktl = p->key_line[K_HUB_KT], jml = p->key_line[K_HUB_JM];
  int frl = p->key_line[K_HUB_FRICTION];
  if (!hl)
    return FM_OK;
  d->line_hub = hl;
  const char *type = p->word[K_HUB_TYPE];
  if (!strcmp(type, "clamped")) {
    if (ktl || jml || frl) {
      int bl = ktl ? ktl : jml ? jml : frl;
      const char *key = ktl ? "kt" : jml ? "jm" : "friction";
      return fm_deck_fail(
          p, bl, "'%s' does not apply to type = clamped (the link's root does not turn)", key);
    }
    return FM_OK;
  }
  if (!strcmp(type, "free")) {
    if (ktl)
      return fm_deck_fail(p, ktl, "'kt' does not apply to type = free (a free hub has kt = 0)");
    l->kt = 0.0;
  } else if (ktl)
    l->kt = p->val[K_HUB_KT];
  else if (!strcmp(type, "compliant"))
    return fm_deck_fail(p, hl, "[hub] type = compliant needs 'kt' (N m/rad)");
  else if (jml)
    return fm_deck_fail(p, jml, "'jm' needs a hub that turns: give 'kt' (N m/rad) or type = free");
  else if (frl)
    return fm_deck_fail(p, frl,
                        "'friction' needs a hub that turns: give 'kt' (N m/rad) or type = free");
  l->jm = p->val[K_HUB_JM];
  l->friction = p->val[K_HUB_FRICTION];
  return FM_OK;
}

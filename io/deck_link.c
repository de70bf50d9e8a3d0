/* deck_link.c -- the rules of the link itself (deck_internal.h): [mesh] and
 * [analysis], the beam as one [link] (the paper's form) or as [segment]s
 * from the root (each in EI and rho or in the material form, axially rigid
 * or flexible), and the [point]s along it. */
#include "deck_internal.h"

#include <math.h>
#include <string.h>

/* One beam's properties, from [link] (k0 = K_LENGTH, kl and val the
 * parser's) or from one [segment] (k0 = K_SEG_LENGTH, its instance's): the
 * length and one of the two property forms.  what names the section in
 * messages, hl is its header line; *mat = 1 for the material form. */
static fm_status beam_props(parser *p, const int *kl, const double *val, int k0, const char *what,
                            int hl, fm_segment *s, int *mat) {
  if (!kl[k0])
    return fm_deck_fail(p, hl, "%s needs 'length' (m)", what);
  int ei = k0 + (K_EI - K_LENGTH), rho = k0 + (K_RHO - K_LENGTH), mat_line = 0;
  int direct = kl[ei] || kl[rho];
  for (int i = K_E; i <= K_THICK && !mat_line; i++)
    mat_line = kl[k0 + (i - K_LENGTH)];
  if (direct && mat_line)
    return fm_deck_fail(p, mat_line,
                        "give either EI and rho, or E, density, width and thickness, not both");
  if (!direct && !mat_line)
    return fm_deck_fail(p, hl, "%s needs EI and rho, or E, density, width and thickness", what);
  s->length = val[k0];
  *mat = !direct;
  if (direct) {
    if (!kl[ei])
      return fm_deck_fail(p, hl, "%s has 'rho' but not 'EI' (N m^2)", what);
    if (!kl[rho])
      return fm_deck_fail(p, hl, "%s has 'EI' but not 'rho' (kg/m)", what);
    s->ei = val[ei];
    s->rho = val[rho];
    return FM_OK;
  }
  for (int i = K_E; i <= K_THICK; i++)
    if (!kl[k0 + (i - K_LENGTH)])
      return fm_deck_fail(p, hl, "%s material form needs '%s' (%s) too", what, fm_deck_keys[i].name,
                          fm_deck_keys[i].unit);
  double e = val[k0 + (K_E - K_LENGTH)], w = val[k0 + (K_WIDTH - K_LENGTH)];
  double t = val[k0 + (K_THICK - K_LENGTH)];
  s->ei = e * w * pow(t, 3) / 12.0;
  s->rho = val[k0 + (K_DENSITY - K_LENGTH)] * w * t;
  return FM_OK;
}

/* The beam's axial stiffness, N, into s->ea: ea given on line ea_line (its
 * own 'EA', or the [link]'s for a single segment), else E width thickness
 * under [link] axial = flexible (material form, val/k0 as for beam_props),
 * else INFINITY (axially rigid, the paper). */
static fm_status beam_axial(parser *p, int ea_line, double ea, const double *val, int k0, int mat,
                            const char *what, int hl, fm_segment *s) {
  const char *axial = p->word[K_AXIAL];
  int al = p->key_line[K_AXIAL];
  if (ea_line) {
    if (!strcmp(axial, "rigid"))
      return fm_deck_fail(
          p, ea_line,
          "'EA' makes the link axially flexible, but [link] has axial = rigid (line %d)", al);
    s->ea = ea;
    return FM_OK;
  }
  s->ea = INFINITY;
  if (strcmp(axial, "flexible") != 0)
    return FM_OK;
  if (!mat) {
    if (k0 == K_LENGTH)
      return fm_deck_fail(
          p, al,
          "axial = flexible needs [link] 'EA' (N) or the material form (E, density, "
          "width, thickness)");
    return fm_deck_fail(
        p, hl,
        "%s needs 'EA' (N) or the material form (E, density, width, thickness): [link] "
        "axial = flexible (line %d)",
        what, al);
  }
  s->ea =
      val[k0 + (K_E - K_LENGTH)] * val[k0 + (K_WIDTH - K_LENGTH)] * val[k0 + (K_THICK - K_LENGTH)];
  if (!(isfinite(s->ea) && s->ea > 0.0))
    return fm_deck_fail(p, hl,
                        "%s: EA = E width thickness = %s N is outside the range this tool "
                        "computes with",
                        what, G(s->ea));
  return FM_OK;
}

/* The paper's form: the whole link in [link]. */
static fm_status link_beam(parser *p, fm_deck *d, int last) {
  int ls = p->sec_line[SEC_LINK], mat;
  if (!ls)
    return fm_deck_fail(p, last, "missing required section [link] (or [segment] sections)");
  fm_segment *s = &d->link.seg[0];
  fm_status st = beam_props(p, p->key_line, p->val, K_LENGTH, "[link]", ls, s, &mat);
  if (!st)
    st = beam_axial(p, p->key_line[K_EA], p->val[K_EA], p->val, K_LENGTH, mat, "[link]", ls, s);
  if (st)
    return st;
  if (mat) {
    d->from_material = 1;
    d->e = p->val[K_E];
    d->density = p->val[K_DENSITY];
    d->width = p->val[K_WIDTH];
    d->thickness = p->val[K_THICK];
  }
  s->elements = d->model.elements;
  d->link.nseg = 1;
  d->line_segment[0] = ls;
  d->model.length = s->length;
  d->model.ei = s->ei;
  d->model.rho = s->rho;
  return FM_OK;
}

/* The link as [segment]s from the root; [link] may then hold only axial
 * (and EA for a single segment). */
static fm_status segments(parser *p, fm_deck *d) {
  int bad = -1; /* the first beam key the [link] gives */
  for (int i = K_LENGTH; i <= K_THICK; i++)
    if (p->key_line[i] && (bad < 0 || p->key_line[i] < p->key_line[bad]))
      bad = i;
  if (bad >= 0)
    return fm_deck_fail(
        p, p->key_line[bad],
        "'%s' in [link] and [segment] sections: describe the link either in [link] or "
        "in [segment]s (then [link] may hold only 'axial')",
        fm_deck_keys[bad].name);
  if (p->key_line[K_EA] && p->nseg > 1)
    return fm_deck_fail(
        p, p->key_line[K_EA],
        "[link] 'EA' applies to a link of one segment; with %d [segment]s give 'EA' in "
        "each",
        p->nseg);
  long total = 0;
  for (int i = 0; i < p->nseg; i++) {
    const instance *in = &p->seg[i];
    fm_segment *s = &d->link.seg[i];
    char what[48];
    snprintf(what, sizeof what, "[segment] at line %d", in->line);
    int mat, eal = in->key_line[K_SEG_EA];
    double ea = in->val[K_SEG_EA];
    fm_status st = beam_props(p, in->key_line, in->val, K_SEG_LENGTH, what, in->line, s, &mat);
    if (st)
      return st;
    if (p->key_line[K_EA]) {
      if (eal)
        return fm_deck_fail(p, eal, "'EA' is given both here and in [link] (line %d)",
                            p->key_line[K_EA]);
      eal = p->key_line[K_EA];
      ea = p->val[K_EA];
    }
    if ((st = beam_axial(p, eal, ea, in->val, K_SEG_LENGTH, mat, what, in->line, s)))
      return st;
    int el = in->key_line[K_SEG_ELEMENTS];
    s->elements = el ? (long)in->val[K_SEG_ELEMENTS] : d->model.elements;
    total += s->elements;
    if (total > FM_MAX_ELEMENTS)
      return fm_deck_fail(p, el ? el : in->line,
                          "the segments up to this one have %ld elements in all: at most %ld",
                          total, FM_MAX_ELEMENTS);
    d->line_segment[i] = in->line;
  }
  d->link.nseg = p->nseg;
  d->model.length = fm_link_length(&d->link);
  d->model.ei = d->link.seg[0].ei;
  d->model.rho = d->link.seg[0].rho;
  d->model.elements = total;
  return FM_OK;
}

fm_status fm_deck_link(parser *p, fm_deck *d, int last) {
  fm_model *m = &d->model;
  if (p->key_line[K_ELEMENTS])
    m->elements = (long)p->val[K_ELEMENTS];
  if (p->key_line[K_MODES])
    m->modes = (int)p->val[K_MODES];
  if (p->key_line[K_TOL])
    m->tol = p->val[K_TOL];
  snprintf(d->solver, sizeof d->solver, "%s", p->word[K_SOLVER]);
  fm_status st = p->nseg ? segments(p, d) : link_beam(p, d, last);
  if (st)
    return st;
  d->line_axial = p->key_line[K_AXIAL] ? p->key_line[K_AXIAL] : p->key_line[K_EA];
  for (int i = 0; i < p->nseg && !d->line_axial; i++)
    d->line_axial = p->seg[i].key_line[K_SEG_EA];
  return FM_OK;
}

/* [point]s, after the segments (x is checked against the length), stored in
 * order of x (stable: points at one place keep the deck's order). */
fm_status fm_deck_points(parser *p, fm_deck *d) {
  fm_link *l = &d->link;
  double len = fm_link_length(l);
  for (int i = 0; i < p->npt; i++) {
    const instance *in = &p->pt[i];
    const int *kl = in->key_line;
    if (!kl[K_PT_X])
      return fm_deck_fail(p, in->line, "[point] at line %d needs 'x' (m, from the root)", in->line);
    fm_point q = {in->val[K_PT_X], in->val[K_PT_MASS], in->val[K_PT_INERTIA], in->val[K_PT_K]};
    if (q.x > len * (1.0 + 1e-12))
      return fm_deck_fail(p, kl[K_PT_X], "'x' = %s m lies beyond the tip: the link is %s m long",
                          G(q.x), G(len));
    if (!(q.mass > 0.0 || q.inertia > 0.0 || q.k > 0.0))
      return fm_deck_fail(
          p, in->line, "[point] at line %d needs 'mass' (kg), 'inertia' (kg m^2) or 'k' (N/m) > 0",
          in->line);
    int j = l->npts++;
    for (; j > 0 && l->pts[j - 1].x > q.x; j--) {
      l->pts[j] = l->pts[j - 1];
      d->line_point[j] = d->line_point[j - 1];
    }
    l->pts[j] = q;
    d->line_point[j] = in->line;
  }
  return FM_OK;
}

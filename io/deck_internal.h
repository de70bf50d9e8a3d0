/*
 * deck_internal.h -- what the deck reader (deck.c) and its per-section rules
 * share; not installed.
 *
 * The reader looks every "key = value" up in the key table (deck_keys.c),
 * checks the value by the key's rule and records it with its line in the
 * parser.  At the end of the file the rules that need more than one key run
 * in a fixed order (deck.c, finish): the link and its mesh (deck_link.c),
 * the payload, the cables and the hub (deck_hub.c), the transient sections
 * (deck_sim.c).  Every refusal goes through one path, fm_deck_fail, which
 * writes "FILE:LINE: message" into the parser's error.
 */
#ifndef FM_DECK_INTERNAL_H
#define FM_DECK_INTERNAL_H

#include "fm_io.h"

#include <stdio.h>

/* clang-format off */
enum {
  SEC_LINK, SEC_PAYLOAD, SEC_CABLE, SEC_MESH, SEC_ANALYSIS, SEC_MOTION, SEC_DAMPING,
  SEC_SIMULATE, SEC_SEGMENT, SEC_POINT, SEC_HUB, SEC_CONTROL, SEC_MOTOR, NSEC
};
/* clang-format on */
extern const char *const fm_deck_sections[NSEC]; /* the names, as written in a deck */

/* POS: > 0; NONNEG: >= 0; ANY: any finite number; COUNT: whole >= 1; WORD:
 * one of the words listed in the key's unit field ("a|b|c"); PATH: a file name */
typedef enum { POS, NONNEG, COUNT, WORD, ANY, PATH } rule;
/* The beam keys of [link] (K_LENGTH ..) and of [segment] (K_SEG_LENGTH ..)
 * are in the same order, so one routine reads either (beam_props). */
/* clang-format off */
enum {
  K_LENGTH, K_EI, K_RHO, K_E, K_DENSITY, K_WIDTH, K_THICK, K_EA, K_AXIAL, K_MASS, K_INERTIA,
  K_OFFX, K_OFFY, K_K, K_D, K_ELEMENTS, K_MODES, K_TOL, K_SOLVER, K_PRETENSION, K_PROFILE,
  K_ANGLE, K_START, K_DURATION, K_TABLE, K_ALPHA_M, K_BETA_K, K_RATIO, K_T_END, K_DT, K_HHT,
  K_BASIS, K_RESOLVE, K_CENTRIFUGAL, K_W0, K_EVERY, K_SETTLE, K_COMPRESSION, K_RTOL,
  K_SEG_LENGTH, K_SEG_EI, K_SEG_RHO, K_SEG_E, K_SEG_DENSITY, K_SEG_WIDTH, K_SEG_THICK, K_SEG_EA,
  K_SEG_ELEMENTS, K_PT_X, K_PT_MASS, K_PT_INERTIA, K_PT_K, K_HUB_TYPE, K_HUB_KT, K_HUB_JM,
  K_HUB_FRICTION, K_CTL_KP, K_CTL_KD, K_CTL_KI, K_CTL_KW, K_CTL_KM, K_MOT_LIMIT, K_MOT_TORQUE, NKEYS
};
/* clang-format on */
/* One key of the deck: its section, its name, its rule and its unit (for
 * WORD keys, the words it takes). */
typedef struct {
  int sec;
  const char *name;
  rule r;
  const char *unit;
} deck_key;
extern const deck_key fm_deck_keys[NKEYS];
#define MAX_MODES 100000L

/* The keys of one [segment] or [point] (only that section's entries used). */
typedef struct {
  int line;            /* its header line */
  int key_line[NKEYS]; /* line each key was set on, 0 if absent */
  double val[NKEYS];
} instance;

typedef struct {
  FILE *f;
  const char *path;
  fm_error *err;
  int line;            /* line most recently handed to libinih */
  int sec_line[NSEC];  /* header line of each section, 0 if absent */
  int key_line[NKEYS]; /* line each key was set on, 0 if absent */
  double val[NKEYS];
  char word[NKEYS][16]; /* WORD keys' values */
  char table[4096];     /* [motion] table as written */
  char torque[4096];    /* [motor] torque as written */
  long bytes;           /* bytes read so far */
  int nonblank;         /* any non-comment content seen */
  int nseg, npt;        /* [segment] and [point] sections so far */
  instance seg[FM_MAX_SEGMENTS], pt[FM_MAX_POINTS];
} parser;

/* The one error path: "FILE:LINE: message" (or "FILE: message" for line <=
 * 0) into p->err with FM_EINPUT; returns FM_EINPUT. */
fm_status fm_deck_fail(parser *p, int line, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* A user's text in a message (fm_quote): control bytes and invalid UTF-8
 * escaped, long text cut.  A compound literal: valid to the end of the
 * enclosing block, so use it as an fm_deck_fail argument. */
#define Q(s) fm_quote((char[FM_QUOTE_SIZE]){0}, FM_QUOTE_SIZE, (s))
/* A number in the fewest digits that tell it apart (fm_shortest), likewise. */
#define G(x) fm_shortest((char[32]){0}, 32, (x))

/* A table named in the deck (value as written) relative to the deck's
 * directory (absolute names and decks read from standard input as they
 * are) into out (size bytes); 0, or -1 when the path does not fit. */
int fm_deck_near(const fm_deck *d, const char *value, char *out, size_t size);

/* The rules that need the whole deck, run by finish in this order (each
 * returns FM_OK or the first refusal through fm_deck_fail). */
/* [mesh] and [analysis] into d->model and d->solver, then the link's beam:
 * the [link] (the paper's form; last is the deck's last line, for a missing
 * [link]) or the [segment]s (deck_link.c). */
fm_status fm_deck_link(parser *p, fm_deck *d, int last);
/* [payload]: mass, inertia and offset into d->model and d->link (deck_hub.c). */
fm_status fm_deck_payload(parser *p, fm_deck *d);
/* [cable]: k, D and the pre-tension into d->model, d->link and d->sim.t0;
 * after fm_deck_link (the pre-tension is checked against the length) and
 * with d->sim already at its defaults (deck_hub.c). */
fm_status fm_deck_cable(parser *p, fm_deck *d);
/* [motion], [damping] and [simulate] into d->sim (deck_sim.c). */
fm_status fm_deck_sim(parser *p, fm_deck *d);
/* [point]s, sorted by x and checked against the link's length (deck_link.c). */
fm_status fm_deck_points(parser *p, fm_deck *d);
/* [hub]: clamped, compliant or free into d->link (deck_hub.c). */
fm_status fm_deck_hub(parser *p, fm_deck *d);
/* [control] and [motor] into d->sim.drive; after fm_deck_hub (deck_sim.c). */
fm_status fm_deck_drive(parser *p, fm_deck *d);

#endif

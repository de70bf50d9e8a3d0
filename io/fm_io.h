/*
 * fm_io.h -- decks in, results out.
 *
 * Deck: INI (libinih), '#' and ';' comments, SI units; the keys are
 * documented in README.md ("Deck reference").  Every problem is reported as
 * "FILE:LINE: what is wrong" with status FM_EINPUT; nothing is partially
 * accepted.
 *
 * Results: text table, JSON (cJSON) or CSV, rendered to a string first and
 * written in one piece, to stdout or atomically to a file (temporary name in
 * the same directory, then rename), so a failure never leaves a partial file.
 */
#ifndef FM_IO_H
#define FM_IO_H

#include "fm_base.h"
#include "fm_link.h"
#include "fm_model.h"
#include "fm_run.h"
#include "fm_transient.h"

/* A deck is refused beyond this size (README, "Deck reference": limits);
 * lines are at most 199 characters (libinih's INI_MAX_LINE). */
#define FM_DECK_MAX_BYTES (1 << 20)

typedef struct {
  fm_model model;       /* the model, ready for fm_model_check */
  char path[4096];      /* the deck's name as given */
  int from_material;    /* 1: EI and rho came from E, density, width, thickness */
  double e, density, width, thickness; /* the material form, when given (SI) */
  char solver[16];      /* [analysis] solver, "" if absent */
  fm_sim_opts sim;      /* [motion], [damping], [simulate], [cable] pretension; t_end 0
                           when the deck gives none.  sim.motion of a table profile has
                           no points until fm_deck_motion loads them. */
  char motion_table[4096]; /* [motion] table, relative to the deck's directory ("" none) */
  int line_table;       /* deck line of 'table' (0: none) */
  int line_pretension;  /* deck line of 'pretension' (0: none) */
  fm_link link;         /* the full model (fm_link.h), always filled: for a paper deck it is
                           fm_link_from_model(&model) */
  int extended;         /* 1: the deck goes beyond the paper's model ([segment], [point],
                           [hub], a payload offset, EA or axial = flexible, pretension > 0):
                           model then holds only the total length, the first segment's EI
                           and rho, payload, cables, total elements, modes and tolerance, so
                           that old paths do not crash; use link */
  int line_segment[FM_MAX_SEGMENTS]; /* header of each link.seg ([link] for a paper deck) */
  int line_point[FM_MAX_POINTS];     /* header of each link.pts (sorted by x as there) */
  int line_hub;         /* [hub] header (0: none) */
  int line_offset;      /* first of offset_x / offset_y (0: none) */
  int line_axial;       /* [link] axial, else the first EA (0: none) */
} fm_deck;

/* Read a deck.  path "-" reads standard input.  On failure FM_EINPUT (or
 * FM_ESYS) and err->msg = "FILE:LINE: ..." (FILE alone when there is no line,
 * e.g. a file that cannot be opened). */
fm_status fm_deck_read(const char *path, fm_deck *deck, fm_error *err);

/* The same, from len bytes at buf (need not be NUL-terminated); name is used
 * in messages in place of the file name. */
fm_status fm_deck_read_mem(const char *name, const char *buf, size_t len, fm_deck *deck,
                           fm_error *err);

/* FM_OK when the deck stays within the paper's model (one uniform segment,
 * no points, clamped hub, no offset, axially rigid; a cable pre-tension only
 * when allow_pretension), else FM_EINPUT with "FILE:LINE: `flexmodal CMD`
 * handles the paper's model only ..." at the first feature beyond it. */
fm_status fm_deck_paper_only(const fm_deck *d, const char *cmd, int allow_pretension,
                             fm_error *err);

/* A library failure about the deck's model (err: FM_EINPUT, e.g. "pre-tension
 * T0 = ... buckles the link", "segment 2 ...", "point 1 ...", "hub ...")
 * given the deck's "FILE:LINE: " of the key or section it is about; other
 * failures, and messages that have a FILE already, are left as they are.
 * Returns err->status. */
fm_status fm_deck_locate(const fm_deck *d, fm_error *err);

/* Load the motion table of a table profile into deck->sim.motion (columns t
 * in s and theta in degrees, any order, other columns ignored); nothing to do
 * for other profiles.  Errors name the table's FILE:LINE.  Release with
 * fm_motion_clear(&deck->sim.motion). */
fm_status fm_deck_motion(fm_deck *deck, fm_error *err);

typedef enum { FM_FMT_TEXT = 0, FM_FMT_JSON, FM_FMT_CSV } fm_format;

/* Render a modal result; returns a malloc'd NUL-terminated string (caller
 * frees) or NULL when out of memory. deck may be NULL (library use).  The
 * deck is named by deck->path as it stands.  The result's warnings are in the
 * JSON's "warnings" only, not in the text or CSV: the command prints each once
 * on stderr.  The other renderers (link, sim, fit) do the same. */
char *fm_render_modal(const fm_modal_result *r, const fm_deck *deck, fm_format fmt);

/* Write text to path atomically ("-" or NULL: standard output).  Refuses a
 * path that names the same file as any of the inputs (NULL-terminated). */
fm_status fm_write_atomic(const char *path, const char *text, const char *const *inputs,
                          fm_error *err);

#endif

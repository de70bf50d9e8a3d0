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
 * the same directory, then rename), so a failure never leaves a partial file;
 * a command's outputs form one output set (fm_outset) that lands together.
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
  int line_duration;    /* deck line of [motion] 'duration' (0: none) */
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
  /* the motor (fm_transient.h, fm_drive; sim.drive): [control] (a PID on the [motion]
     reference) or [motor] torque = FILE.csv (open loop), [motor] torque_limit */
  char torque_table[4096]; /* [motor] torque, relative to the deck's directory ("" none) */
  int line_torque;      /* its deck line (0: none) */
  int line_control;     /* [control] header (0: none) */
  int line_motor;       /* [motor] header (0: none) */
  double *torque_t, *torque_tau; /* the table once fm_deck_torque loaded it (its own) */
} fm_deck;

/* Load the [motor] torque table (columns t [s], torque [N m]; times >= 0,
 * strictly increasing, at least 2 rows) into deck->sim.drive; bad rows
 * "TABLE:LINE: ..." (FM_EINPUT).  A deck without one: FM_OK, nothing done.
 * Free with fm_deck_torque_clear. */
fm_status fm_deck_torque(fm_deck *deck, fm_error *err);
void fm_deck_torque_clear(fm_deck *deck);

/* Read a deck.  path "-" reads standard input.  On failure FM_EINPUT (or
 * FM_ESYS) and err->msg = "FILE:LINE: ..." (FILE alone when there is no line,
 * e.g. a file that cannot be opened). */
fm_status fm_deck_read(const char *path, fm_deck *deck, fm_error *err);

/* The same, from len bytes at buf (need not be NUL-terminated); name is used
 * in messages in place of the file name. */
fm_status fm_deck_read_mem(const char *name, const char *buf, size_t len, fm_deck *deck,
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

/* Write text to path ("-" or NULL: standard output) as a one-output set
 * (fm_outset below) whose inputs are the NULL-terminated list: refused with
 * FM_EINPUT when path names an input; a regular file is replaced
 * atomically (mode and owner kept, a symlink written through), a device or
 * FIFO written into. */
fm_status fm_write_atomic(const char *path, const char *text, const char *const *inputs,
                          fm_error *err);

/* Output sets: the outputs of one command, landed together or not at all.
 *
 *   fm_outset *s = fm_outset_new();
 *   fm_outset_input(s, deck, "deck");          every file the command reads
 *   int o = fm_outset_output(s, path, "-o");    every file it writes (NULL: stdout)
 *   fm_outset_check(s, err);                    before any work: collisions
 *   fm_outset_text(s, o, text, err);            or fm_outset_file for a figure
 *   fm_outset_commit(s, err);                   all land, or none (see outset.c)
 *   fm_outset_free(s);                          removes whatever was not committed
 *
 * Identity is by file, not by spelling: symlinks are followed, an existing
 * file is compared by st_dev/st_ino (so hard links collide), a new one by
 * its canonical directory and name.  role ("-o", "--plot", "deck", ...) and
 * the paths appear in messages; role must outlive the set. */
typedef struct fm_outset fm_outset;

/* A new, empty set; NULL when out of memory.  Reads the umask (by setting it
 * back at once, which is not thread-safe). */
fm_outset *fm_outset_new(void);
/* Remove every temporary not committed, and free; NULL is accepted. */
void fm_outset_free(fm_outset *s);
/* Register a file the command reads (NULL, "" and "-" are ignored).  Out of
 * memory is reported by fm_outset_check. */
void fm_outset_input(fm_outset *s, const char *path, const char *role);
/* Register a file the command writes (NULL or "-": standard output); its id
 * for staging, -1 when out of memory (reported by fm_outset_check). */
int fm_outset_output(fm_outset *s, const char *path, const char *role);
/* Before the work: FM_EINPUT when an output names an input or another
 * output (standard output counts when redirected to a regular file), or is a
 * block device or socket; FM_ESYS when an output's directory is missing or
 * not writable, or the output is a directory.  Nothing is created. */
fm_status fm_outset_check(fm_outset *s, fm_error *err);
/* Stage text as output id's result (a temporary beside a regular target,
 * memory for standard output, a device or a FIFO). */
fm_status fm_outset_text(fm_outset *s, int id, const char *text, fm_error *err);
/* A temporary file name, with the output's extension, for a renderer that
 * writes a file itself (a figure); NULL with err filled on failure.  Valid
 * until the set is committed or freed. */
const char *fm_outset_file(fm_outset *s, int id, fm_error *err);
/* Land every staged output: devices, FIFOs and standard output written
 * first, then the regular files renamed, with a roll-back of the renames if
 * one fails (the guarantees are stated in outset.c).  Every output must
 * have been staged. */
fm_status fm_outset_commit(fm_outset *s, fm_error *err);
/* Install handlers for SIGHUP, SIGINT, SIGQUIT, SIGTERM, SIGPIPE and SIGXFSZ
 * (those not ignored or handled already) that remove the live temporaries
 * and re-raise the signal, and an atexit cleanup.  For a program's main. */
void fm_outset_signals(void);

#endif

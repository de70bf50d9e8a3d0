/*
 * fm_cli.h -- the flexmodal command: argument parsing shared by the
 * subcommands, and the subcommands themselves.  cli/ prints and picks exit
 * codes; it does no numerics.
 */
#ifndef FM_CLI_H
#define FM_CLI_H

#include "fm_base.h"
#include "fm_io.h"
#include "fm_plant.h"

/* Parse a whole number in [lo, hi] from an option value; on failure print
 * "flexmodal CMD: OPT expects ..." to stderr and return 0. */
int fm_cli_long(const char *cmd, const char *opt, const char *v, long lo, long hi, long *out);
/* Parse a finite number > 0. */
int fm_cli_pos(const char *cmd, const char *opt, const char *v, double *out);
/* Parse a finite number in [lo, hi] (use +-INFINITY for no bound); on
 * failure print "flexmodal CMD: OPT expects EXPECTS, got '...'" and return 0. */
int fm_cli_number(const char *cmd, const char *opt, const char *v, double lo, double hi,
                  const char *expects, double *out);
/* Defaults for validate and gap: the bundled decks' directory (in buf, len
 * bytes) and the paper's reference data, where *meshes / *ref are NULL. */
void fm_cli_data_paths(char *buf, size_t len, const char **meshes, const char **ref);
/* The bundled default deck (installed copy, else the source tree's). */
const char *fm_cli_default_deck(void);
/* After fm_deck_read of the bundled default (bundled != 0), name the deck in
 * deck->path as the user sees it, "steel_cable.ini (bundled)", instead of the
 * machine's absolute path; a deck named on the command line keeps its name as
 * given ("<stdin>" for "-").  Call it once the deck's own errors are past. */
void fm_cli_deck_label(fm_deck *deck, int bundled);
/* Print "flexmodal: MSG" for a library error; return its status as exit code. */
int fm_cli_report(const fm_error *err);

/* Options every study shares. */
typedef struct {
  const char *deck;   /* DECK argument or the bundled default */
  int format;         /* fm_format */
  const char *output; /* -o FILE or NULL (stdout) */
  const char *plot;   /* --plot FILE.png|FILE.svg or NULL */
  long modes;         /* --modes, 0 if not given */
  int bundled;        /* 1: no DECK given, deck is the bundled default */
  fm_outset *os;      /* the command's outputs (fm_cli_outset), freed by the command */
  int id_out, id_plot; /* -o (or stdout) and --plot in os */
} fm_cli_common;

/* statespace and response (cli/plant_opts.c): the deck's link with every
 * segment meshed by `elements` (0: as the deck says), and in *po (its input,
 * outputs, --zeta and --no-static-correction already set by the command)
 * the kept modes (--modes, else [analysis] modes) and the deck's tolerance.
 * apply_damping 1 (statespace): the deck's [damping] (zeta, alpha_m,
 * beta_k) unless --zeta was given (zeta_given; a note on stderr that it
 * replaces a damped deck's); 0 (response, whose exact side is undamped): a
 * note that a damped deck's [damping] is not applied. */
fm_link fm_cli_plant_setup(const char *cmd, const fm_deck *deck, const fm_cli_common *co,
                           long elements, int zeta_given, int apply_damping, fm_plant_opts *po);
/* After fm_plant_new or fm_response_new failed with *err: the deck's [hub]
 * line for a bad --input, and the deck's line for a message not about an
 * option (fm_deck_locate). */
void fm_cli_plant_fail(const fm_deck *deck, fm_error *err);

/* Handle one of the shared options (c from getopt_long: 'f' --format, 'p'
 * --plot, 'o' --output, 'm' --modes); 1 if handled, 0 if not c's, -1 on a bad
 * value (message printed). */
int fm_cli_common_opt(const char *cmd, int c, const char *arg, fm_cli_common *co);
/* The end of every command's option switch: 'h' prints help (returns FM_OK),
 * ':' (missing value) and anything else (unknown option) print a message and
 * return FM_EINPUT. */
int fm_cli_opt_tail(const char *cmd, int c, char **argv, int optind_, void (*help)(void));
/* The DECK operand (at most one). 0 on a bad command line (message printed). */
int fm_cli_deck_arg(const char *cmd, int argc, char **argv, int optind_, fm_cli_common *co);
/* The command's output set, in co->os: co->deck registered as an input.
 * The command adds its other inputs and outputs, then calls
 * fm_cli_outputs_check before any work, and fm_outset_free(co->os) at the
 * end.  NULL when out of memory (fm_cli_outputs_check then says so). */
fm_outset *fm_cli_outset(fm_cli_common *co);
/* Register --plot (if given) and -o (stdout when absent) and check the whole
 * set for collisions (fm_outset_check). */
fm_status fm_cli_outputs_check(fm_cli_common *co, fm_error *err);
/* Where the --plot figure is to be drawn (a temporary of the set). */
const char *fm_cli_plot_file(fm_cli_common *co, fm_error *err);
/* Stage text for -o (or stdout) and commit every output of the set; 0 or
 * the exit status (message printed). */
int fm_cli_emit(fm_cli_common *co, const char *text);

/* A progress line on stderr for a long study, only when stderr is a terminal
 * and the work has run for more than a second (fm_progress_fn). */
typedef struct {
  const char *what;
  double t0;
  int shown;
} fm_cli_progress;
void fm_cli_progress_init(fm_cli_progress *p, const char *what);
void fm_cli_progress_cb(void *ctx, int done, int total);
/* Ends the progress line (if one was shown) so that what follows on stderr
 * starts its own line; safe to call twice, and before init only on a zeroed p. */
void fm_cli_progress_end(fm_cli_progress *p);

int fm_cmd_modal(int argc, char **argv);
int fm_cmd_converge(int argc, char **argv);
int fm_cmd_sweep(int argc, char **argv);
int fm_cmd_shapes(int argc, char **argv);
int fm_cmd_validate(int argc, char **argv);
int fm_cmd_identify(int argc, char **argv);
int fm_cmd_simulate(int argc, char **argv);
int fm_cmd_fit(int argc, char **argv);
int fm_cmd_gap(int argc, char **argv);
int fm_cmd_statespace(int argc, char **argv);
int fm_cmd_response(int argc, char **argv);

#endif

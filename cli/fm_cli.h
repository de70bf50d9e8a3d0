/*
 * fm_cli.h -- the flexmodal command: argument parsing shared by the
 * subcommands, and the subcommands themselves.  cli/ prints and picks exit
 * codes; it does no numerics.
 */
#ifndef FM_CLI_H
#define FM_CLI_H

#include "fm_base.h"

/* Parse a whole number in [lo, hi] from an option value; on failure print
 * "flexmodal CMD: OPT expects ..." to stderr and return 0. */
int fm_cli_long(const char *cmd, const char *opt, const char *v, long lo, long hi, long *out);
/* Parse a finite number > 0. */
int fm_cli_pos(const char *cmd, const char *opt, const char *v, double *out);
/* The bundled default deck (installed copy, else the source tree's). */
const char *fm_cli_default_deck(void);
/* Print "flexmodal: MSG" for a library error; return its status as exit code. */
int fm_cli_report(const fm_error *err);

int fm_cmd_modal(int argc, char **argv);

#endif

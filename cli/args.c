/* args.c -- option-value parsing and error reporting for the subcommands. */
#include "fm_cli.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

int fm_cli_long(const char *cmd, const char *opt, const char *v, long lo, long hi, long *out) {
  char *end;
  errno = 0;
  double x = v ? strtod(v, &end) : 0.0;
  if (!v || end == v || *end || errno == ERANGE || x != floor(x) || x < (double)lo ||
      x > (double)hi) {
    fprintf(stderr, "flexmodal %s: %s expects a whole number in %ld..%ld, got '%s'\n", cmd, opt,
            lo, hi, v ? v : "");
    return 0;
  }
  *out = (long)x;
  return 1;
}

int fm_cli_pos(const char *cmd, const char *opt, const char *v, double *out) {
  char *end;
  errno = 0;
  double x = v ? strtod(v, &end) : 0.0;
  if (!v || end == v || *end || !isfinite(x) || !(x > 0.0)) {
    fprintf(stderr, "flexmodal %s: %s expects a finite number > 0, got '%s'\n", cmd, opt,
            v ? v : "");
    return 0;
  }
  *out = x;
  return 1;
}

const char *fm_cli_default_deck(void) {
  if (access(FM_DEFAULT_DECK, R_OK) == 0)
    return FM_DEFAULT_DECK;
  return FM_SOURCE_DECK;
}

int fm_cli_report(const fm_error *err) {
  fprintf(stderr, "flexmodal: %s\n", err->msg[0] ? err->msg : "unknown error");
  return err->status ? (int)err->status : FM_ESYS;
}

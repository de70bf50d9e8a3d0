/*
 * fm_base.h -- what every flexmodal module shares: status codes, the error
 * record that carries a message (with the deck's FILE:LINE where there is one)
 * from where a failure is detected to the one place (cli/) that prints it,
 * and the symmetric band matrix used for K and M.
 *
 * Library functions never print and never exit: they return an fm_status and,
 * on failure, fill an fm_error.  The status values are the process exit codes
 * the command line uses (README, "Exit codes").
 */
#ifndef FM_BASE_H
#define FM_BASE_H

#include <stddef.h>

#define FM_VERSION "0.1.0"
#define FM_PI 3.14159265358979323846

typedef enum {
  FM_OK = 0,     /* success */
  FM_ESYS = 1,   /* out of memory, I/O failure, internal error */
  FM_EINPUT = 2, /* bad input: deck, table or command line */
  FM_ENUM = 3    /* a numerical check failed (convergence, residual, tolerance) */
} fm_status;

typedef struct {
  fm_status status;
  char msg[1024];
} fm_error;

/* Record a failure (printf-style) in err (err may be NULL) and return code.
 * The first failure recorded wins: later calls do not overwrite it. */
fm_status fm_fail(fm_error *err, fm_status code, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* The one number grammar of every reader (decks, tables, the reference
 * data, command-line options): optional sign, decimal digits with an optional
 * point, an optional exponent (1, -2.5, .5, 3., 1e-3, 2E+6); nothing before
 * or after (callers trim blanks).  No hex floats, inf, nan, thousands
 * separators or units.  FM_NUM_OK and *out set; FM_NUM_SYNTAX when s is not
 * such a number; FM_NUM_RANGE when it is not finite: it overflows a double,
 * or is inf, infinity or nan (a value below the smallest subnormal reads as
 * 0). */
typedef enum { FM_NUM_OK = 0, FM_NUM_SYNTAX, FM_NUM_RANGE } fm_numstatus;
fm_numstatus fm_parse_number(const char *s, double *out);

/* A user's text as it may be echoed in a message or a JSON warning: printable
 * ASCII and valid UTF-8 as they are, every other byte (control characters
 * such as ESC, invalid UTF-8, C1 controls) as \xNN; cut after FM_QUOTE_MAX
 * characters with "...".  Writes at most min(size, FM_QUOTE_SIZE) bytes to
 * buf (size >= 8), always NUL-terminated; returns buf, for use as a printf
 * argument: char q[FM_QUOTE_SIZE]; ... "got '%s'", fm_quote(q, sizeof q, v). */
#define FM_QUOTE_MAX 80
#define FM_QUOTE_SIZE 88
char *fm_quote(char *buf, size_t size, const char *s);
/* 1 when fm_quote leaves s as it is (short of cutting it): no control bytes,
 * valid UTF-8 only. */
int fm_printable(const char *s);

/* x as %g, with more digits (%.17g at most) until it reads back as x, so
 * that a message telling a value from its limit shows the difference:
 * 0.6000000001, not 0.6; 3000 stays 3000.  buf of 32 bytes is enough;
 * returns buf. */
char *fm_shortest(char *buf, size_t size, double x);

/* Refuse, before allocating, a task that needs about need bytes when this
 * process cannot have that much: FM_EINPUT with "WHAT need about X GB; this
 * machine has Y GB" when need is over 80 % of the smaller of the physical
 * memory and the process's address-space and data limits (ulimit -v, -d).
 * what names the task ("2000000 elements and 5 modes"). */
fm_status fm_memory_check(double need, const char *what, fm_error *err);

/* Allocation for large arrays (vectors over all DOFs, bases): aligned to
 * 2 MB and marked for transparent huge pages, which cuts the page faults of a
 * 10^6-element solve by ~500x.  Uninitialised; NULL on failure; release with
 * free().  Small requests fall back to malloc. */
void *fm_alloc(size_t bytes);
/* As fm_alloc, zero-filled. */
void *fm_calloc(size_t count, size_t size);

/* Symmetric band matrix, upper band storage in LAPACK's 'U' layout:
 * entry (i, j), j-kd <= i <= j, lives at ab[(kd + i - j) + j * (kd + 1)].
 * Columns are 0-based.  n and kd are fixed at creation. */
typedef struct {
  int n;      /* order */
  int kd;     /* number of super-diagonals */
  double *ab; /* (kd + 1) * n entries, column-major */
} fm_band;

/* New zero band matrix; NULL when out of memory or n < 1, kd < 0. */
fm_band *fm_band_new(int n, int kd);
/* Free; accepts NULL. */
void fm_band_free(fm_band *b);
/* Reference to entry (i, j), i <= j <= i + kd (caller guarantees the range). */
static inline double *fm_band_at(fm_band *b, int i, int j) {
  return &b->ab[(size_t)(b->kd + i - j) + (size_t)j * (size_t)(b->kd + 1)];
}
/* y = B x (full symmetric product from the upper band). */
void fm_band_mv(const fm_band *b, const double *x, double *y);
/* One-norm (= infinity-norm) of the symmetric matrix. */
double fm_band_norm1(const fm_band *b);

#endif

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

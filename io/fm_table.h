/*
 * fm_table.h -- numeric CSV tables: the hub's time/angle table of `simulate`
 * and the signals `identify` reads (a laser-sensor record, or simulate's own
 * history).
 *
 * Format: UTF-8/ASCII text; an optional byte-order mark; lines starting with
 * '#' and blank lines are ignored; the first other line is a header of column
 * names separated by commas (a name may be in double quotes; names compare
 * case-insensitively); every following line has exactly as many
 * comma-separated decimal numbers (blanks around fields allowed; CRLF
 * accepted; no inf, nan, hex or thousands separators).
 * Every problem is reported as "FILE:LINE: what is wrong" with FM_EINPUT and
 * nothing is returned: non-numeric, non-finite or missing fields, extra
 * fields, empty, duplicate, non-printable or over-long column names, a first
 * line of numbers (no header), NUL bytes, lines over FM_TABLE_MAX_LINE
 * characters, more than FM_TABLE_MAX_COLS columns, FM_TABLE_MAX_ROWS rows,
 * FM_TABLE_MAX_VALUES numbers or FM_TABLE_MAX_BYTES bytes, no header, no data
 * rows.  Reading stops at the first problem (a NUL byte, an over-long line):
 * a device like /dev/zero is refused at once.
 */
#ifndef FM_TABLE_H
#define FM_TABLE_H

#include "fm_base.h"

/* Limits (README, "Tables"): characters a line, columns, characters a
 * column name, data rows, numbers in all (rows x columns: 160 MB of
 * doubles) and bytes in the file. */
#define FM_TABLE_MAX_LINE 4096
#define FM_TABLE_MAX_COLS 64
#define FM_TABLE_MAX_NAME 64
#define FM_TABLE_MAX_ROWS 10000000L
#define FM_TABLE_MAX_VALUES 20000000L
#define FM_TABLE_MAX_BYTES (256 << 20)

typedef struct {
  int ncols;     /* columns */
  long nrows;    /* data rows (>= 1) */
  char **names;  /* column names [ncols], as in the header, blanks trimmed */
  double *data;  /* row-major values, nrows x ncols */
  int *line;     /* source line of each row [nrows], for messages */
  char path[4096]; /* file name used in messages */
} fm_table;

/* Read path ("-": standard input).  On success *out owns the table (free
 * with fm_table_free); on failure *out is NULL and err holds FILE:LINE: ... */
fm_status fm_table_read(const char *path, fm_table **out, fm_error *err);
/* The same from len bytes at buf; name stands for the file in messages. */
fm_status fm_table_read_mem(const char *name, const char *buf, size_t len, fm_table **out,
                            fm_error *err);
void fm_table_free(fm_table *t);

/* Index of the column called name (case-insensitive), or -1. */
int fm_table_column(const fm_table *t, const char *name);
/* Value at row r, column c. */
static inline double fm_table_at(const fm_table *t, long r, int c) {
  return t->data[(size_t)r * (size_t)t->ncols + (size_t)c];
}

#endif

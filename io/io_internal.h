/* io_internal.h -- helpers the io/ writers share; not installed. */
#ifndef FM_IO_INTERNAL_H
#define FM_IO_INTERNAL_H

#include "fm_base.h"

#include <cjson/cJSON.h>
#include <stdio.h>

/* Print root (then free it) as malloc'd text ending in a newline; NULL when
 * out of memory (root is freed either way). */
char *fm_json_finish(cJSON *root);
/* Close an open_memstream stream and return its buffer (NULL on failure,
 * the buffer freed): the buffer is final only after fclose. */
char *fm_memstream_finish(FILE *f, char **buf);

/* The registry of live temporaries (outset.c) that a signal or exit removes:
 * track a name (0; EMFILE when the registry is full, ENOMEM when out of
 * memory), untrack it once it is renamed or removed. */
int fm_tmp_track(const char *path);
void fm_tmp_untrack(const char *path);

/* Read one line of f into buf (size bytes, the newline and a CR before it
 * dropped) and count it in *lineno: 1; 0 at the end of the file; -1 with
 * "NAME:LINE: ..." in err for a NUL byte or a line of size - 1 characters or
 * more (size - 2 is the longest accepted), where reading stops. */
int fm_text_line(FILE *f, char *buf, size_t size, const char *name, int *lineno, fm_error *err);

/* One table of a result (out_table.c): named columns, each with its kind
 * and its CSV cell format, rendered as a JSON array of row objects and as
 * CSV from the same cells.  A column shown in one format only says so
 * (where); its cells are filled all the same. */
typedef enum { FM_COL_NUM, FM_COL_INT, FM_COL_BOOL, FM_COL_STR } fm_col_kind;
enum { FM_COL_BOTH, FM_COL_CSV, FM_COL_JSON }; /* fm_col.where */
typedef struct {
  const char *name; /* the JSON key and the CSV header */
  fm_col_kind kind;
  const char *csv; /* printf format of one CSV cell: of a double (NUM), an int
                      (INT, BOOL as 0/1) or a string (STR) */
  int where;       /* FM_COL_BOTH, FM_COL_CSV or FM_COL_JSON */
} fm_col;
typedef struct {
  double x;      /* NUM, INT, BOOL (non-zero: true) */
  const char *s; /* STR: borrowed, must outlive the rendering */
} fm_cell;
typedef struct {
  int ncol, nrow;
  const fm_col *col; /* borrowed */
  fm_cell *cell;     /* nrow x ncol, row-major, zeroed */
} fm_out_table;
/* A table of nrow rows of the ncol columns col (borrowed); NULL when out of
 * memory.  Free with fm_out_table_free (NULL accepted). */
fm_out_table *fm_out_table_new(const fm_col *col, int ncol, int nrow);
void fm_out_table_free(fm_out_table *t);
/* Row i's ncol cells, to fill. */
fm_cell *fm_out_row(fm_out_table *t, int i);
/* Rows r0 .. r1-1 as a JSON array of objects (the columns not CSV-only, in
 * order; a non-finite number prints as null); NULL when out of memory. */
cJSON *fm_out_table_json(const fm_out_table *t, int r0, int r1);
/* The header line, then one line per row (the columns not JSON-only). */
void fm_out_table_csv(FILE *f, const fm_out_table *t);

#endif

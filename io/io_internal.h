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

/* One table of a result (out_table.c): named columns, each with its kind,
 * its CSV cell format and (optionally) its text cell format, rendered as a
 * JSON array of row objects, as CSV and as an aligned text table from the
 * same cells.  A column shown in some formats only says so (where, txt);
 * its cells are filled all the same. */
typedef enum { FM_COL_NUM, FM_COL_INT, FM_COL_BOOL, FM_COL_STR } fm_col_kind;
enum { FM_COL_BOTH, FM_COL_CSV, FM_COL_JSON, FM_COL_TEXT }; /* fm_col.where */
typedef struct {
  const char *name; /* the JSON key and the CSV header */
  fm_col_kind kind;
  const char *csv; /* printf format of one CSV cell: of a double (NUM), an int
                      (INT, BOOL as 0/1) or a string (STR) */
  int where;       /* FM_COL_BOTH (CSV and JSON), FM_COL_CSV, FM_COL_JSON or
                      FM_COL_TEXT (text only) */
  int blank;       /* NUM: a non-finite cell is an empty CSV field (as JSON's
                      null); 0: csv prints it ("nan") */
  const char *txt; /* printf format of the text cell, its width included;
                      NULL: not in the text table */
  const char *head; /* the text table's header (NULL: name) */
  int width;        /* the header's width, right-aligned (negative: left) */
} fm_col;
typedef struct {
  double x;      /* NUM, INT, BOOL (non-zero: true) */
  const char *s; /* STR: borrowed, must outlive the rendering; NUM, INT, BOOL:
                    NULL, or the text table's word for x ("rigid (0)", "-") at
                    the column's width (CSV and JSON show x) */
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
/* Rows r0 .. r1-1 as a JSON array of objects (the CSV-and-JSON and
 * JSON-only columns, in order; a non-finite number prints as null); NULL
 * when out of memory. */
cJSON *fm_out_table_json(const fm_out_table *t, int r0, int r1);
/* One row's JSON object (as an element of fm_out_table_json), the cells row
 * of the ncol columns col; NULL when out of memory. */
cJSON *fm_out_row_json(const fm_col *col, int ncol, const fm_cell *row);
/* The same cells added to the object o, after its members: 0; -1 when out of
 * memory. */
int fm_out_row_json_into(cJSON *o, const fm_col *col, int ncol, const fm_cell *row);
/* The header line, then one line per row (the CSV-and-JSON and CSV-only
 * columns). */
void fm_out_table_csv(FILE *f, const fm_out_table *t);
/* The CSV header line of the ncol columns col, and one CSV line of the cells
 * row: for a table written a row at a time (a long history). */
void fm_out_csv_head(FILE *f, const fm_col *col, int ncol);
void fm_out_csv_row(FILE *f, const fm_col *col, int ncol, const fm_cell *row);
/* The text table: the columns with a txt format, each preceded by sep but the
 * first, which follows lead; a header line (head or name at width), then one
 * line per row. */
void fm_out_table_text(FILE *f, const fm_out_table *t, const char *lead, const char *sep);
/* The text table's header line, and one row's line, for a table written a
 * row at a time. */
void fm_out_text_head(FILE *f, const fm_col *col, int ncol, const char *lead, const char *sep);
void fm_out_text_row(FILE *f, const fm_col *col, int ncol, const fm_cell *row, const char *lead,
                     const char *sep);

#endif

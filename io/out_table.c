/* out_table.c -- one table of a result as JSON rows, as CSV and as aligned
 * text, from one list of columns (io_internal.h, fm_out_table).  A writer
 * fills the cells once; the back ends read the same cells under the same
 * column list, so the formats cannot disagree on a value, and each column's
 * formats are decided here, in one place. */
#include "io_internal.h"

#include <math.h>
#include <stdlib.h>

fm_out_table *fm_out_table_new(const fm_col *col, int ncol, int nrow) {
  if (ncol < 1 || nrow < 0)
    return NULL;
  fm_out_table *t = malloc(sizeof *t);
  fm_cell *cell = calloc((size_t)ncol * (size_t)(nrow ? nrow : 1), sizeof *cell);
  if (!t || !cell) {
    free(t);
    free(cell);
    return NULL;
  }
  *t = (fm_out_table){ncol, nrow, col, cell};
  return t;
}

void fm_out_table_free(fm_out_table *t) {
  if (!t)
    return;
  free(t->cell);
  free(t);
}

fm_cell *fm_out_row(fm_out_table *t, int i) {
  return t->cell + (size_t)i * (size_t)t->ncol;
}

static int in_json(const fm_col *c) { return c->where == FM_COL_BOTH || c->where == FM_COL_JSON; }
static int in_csv(const fm_col *c) { return c->where == FM_COL_BOTH || c->where == FM_COL_CSV; }

static cJSON *cell_json(const fm_col *c, const fm_cell *v) {
  switch (c->kind) {
  case FM_COL_BOOL:
    return cJSON_CreateBool(v->x != 0.0);
  case FM_COL_STR:
    return cJSON_CreateString(v->s ? v->s : "");
  case FM_COL_INT:
  case FM_COL_NUM:
    break;
  }
  return cJSON_CreateNumber(v->x); /* cJSON prints a non-finite number as null */
}

int fm_out_row_json_into(cJSON *o, const fm_col *col, int ncol, const fm_cell *row) {
  for (int j = 0; j < ncol; j++) {
    if (!in_json(&col[j]))
      continue;
    cJSON *v = cell_json(&col[j], &row[j]);
    if (!v || !cJSON_AddItemToObject(o, col[j].name, v)) {
      cJSON_Delete(v);
      return -1;
    }
  }
  return 0;
}

cJSON *fm_out_row_json(const fm_col *col, int ncol, const fm_cell *row) {
  cJSON *o = cJSON_CreateObject();
  if (o && fm_out_row_json_into(o, col, ncol, row)) {
    cJSON_Delete(o);
    return NULL;
  }
  return o;
}

cJSON *fm_out_table_json(const fm_out_table *t, int r0, int r1) {
  cJSON *a = cJSON_CreateArray();
  for (int i = r0; a && i < r1; i++) {
    cJSON *o = fm_out_row_json(t->col, t->ncol, t->cell + (size_t)i * (size_t)t->ncol);
    if (!o || !cJSON_AddItemToArray(a, o)) {
      cJSON_Delete(o);
      cJSON_Delete(a);
      return NULL;
    }
  }
  return a;
}

/* One cell by format fmt: a string, an int (INT, BOOL) or a double. */
static void cell_print(FILE *f, const fm_col *c, const char *fmt, const fm_cell *v) {
  if (c->kind == FM_COL_STR)
    fprintf(f, fmt, v->s ? v->s : "");
  else if (c->kind == FM_COL_NUM)
    fprintf(f, fmt, v->x);
  else
    fprintf(f, fmt, (int)v->x);
}

void fm_out_csv_head(FILE *f, const fm_col *col, int ncol) {
  const char *sep = "";
  for (int j = 0; j < ncol; j++)
    if (in_csv(&col[j])) {
      fprintf(f, "%s%s", sep, col[j].name);
      sep = ",";
    }
  fputc('\n', f);
}

void fm_out_csv_row(FILE *f, const fm_col *col, int ncol, const fm_cell *row) {
  const char *sep = "";
  for (int j = 0; j < ncol; j++) {
    const fm_col *c = &col[j];
    if (!in_csv(c))
      continue;
    fputs(sep, f);
    sep = ",";
    if (!(c->blank && c->kind == FM_COL_NUM && !isfinite(row[j].x)))
      cell_print(f, c, c->csv, &row[j]);
  }
  fputc('\n', f);
}

void fm_out_table_csv(FILE *f, const fm_out_table *t) {
  fm_out_csv_head(f, t->col, t->ncol);
  for (int i = 0; i < t->nrow; i++)
    fm_out_csv_row(f, t->col, t->ncol, t->cell + (size_t)i * (size_t)t->ncol);
}

void fm_out_text_head(FILE *f, const fm_col *col, int ncol, const char *lead, const char *sep) {
  const char *s = lead;
  for (int j = 0; j < ncol; j++)
    if (col[j].txt) {
      fprintf(f, "%s%*s", s, col[j].width, col[j].head ? col[j].head : col[j].name);
      s = sep;
    }
  fputc('\n', f);
}

void fm_out_text_row(FILE *f, const fm_col *col, int ncol, const fm_cell *row, const char *lead,
                     const char *sep) {
  const char *s = lead;
  for (int j = 0; j < ncol; j++)
    if (col[j].txt) {
      fputs(s, f);
      if (col[j].kind != FM_COL_STR && row[j].s) /* the text's word for the number */
        fprintf(f, "%*s", col[j].width, row[j].s);
      else
        cell_print(f, &col[j], col[j].txt, &row[j]);
      s = sep;
    }
  fputc('\n', f);
}

void fm_out_table_text(FILE *f, const fm_out_table *t, const char *lead, const char *sep) {
  fm_out_text_head(f, t->col, t->ncol, lead, sep);
  for (int i = 0; i < t->nrow; i++)
    fm_out_text_row(f, t->col, t->ncol, t->cell + (size_t)i * (size_t)t->ncol, lead, sep);
}

/* out_table.c -- one table of a result as JSON rows and as CSV, from one
 * list of columns (io_internal.h, fm_out_table).  A writer fills the cells
 * once; the JSON back end and the CSV back end read the same cells under the
 * same column names, so the two formats cannot disagree on a value. */
#include "io_internal.h"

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

cJSON *fm_out_table_json(const fm_out_table *t, int r0, int r1) {
  cJSON *a = cJSON_CreateArray();
  for (int i = r0; a && i < r1; i++) {
    cJSON *o = cJSON_CreateObject();
    if (!o || !cJSON_AddItemToArray(a, o)) {
      cJSON_Delete(o);
      cJSON_Delete(a);
      return NULL;
    }
    const fm_cell *row = t->cell + (size_t)i * (size_t)t->ncol;
    for (int j = 0; j < t->ncol; j++) {
      if (t->col[j].where == FM_COL_CSV)
        continue;
      cJSON *v = cell_json(&t->col[j], &row[j]);
      if (!v || !cJSON_AddItemToObject(o, t->col[j].name, v)) {
        cJSON_Delete(v);
        cJSON_Delete(a);
        return NULL;
      }
    }
  }
  return a;
}

void fm_out_table_csv(FILE *f, const fm_out_table *t) {
  const char *sep = "";
  for (int j = 0; j < t->ncol; j++)
    if (t->col[j].where != FM_COL_JSON) {
      fprintf(f, "%s%s", sep, t->col[j].name);
      sep = ",";
    }
  fputc('\n', f);
  for (int i = 0; i < t->nrow; i++) {
    const fm_cell *row = t->cell + (size_t)i * (size_t)t->ncol;
    sep = "";
    for (int j = 0; j < t->ncol; j++) {
      const fm_col *c = &t->col[j];
      if (c->where == FM_COL_JSON)
        continue;
      fputs(sep, f);
      sep = ",";
      if (c->kind == FM_COL_STR)
        fprintf(f, c->csv, row[j].s ? row[j].s : "");
      else if (c->kind == FM_COL_NUM)
        fprintf(f, c->csv, row[j].x);
      else
        fprintf(f, c->csv, (int)row[j].x);
    }
    fputc('\n', f);
  }
}

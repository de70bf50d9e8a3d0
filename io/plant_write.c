/* plant_write.c -- render and write the reduced plant (fm_plantio.h). */
#include "fm_plantio.h"
#include "io_internal.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <matio.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static cJSON *num(double x) {
  return isfinite(x) ? cJSON_CreateNumber(x) : cJSON_CreateNull();
}

/* Name of state s (0-based) into buf. */
static const char *state_name(const fm_plant *p, int s, char *buf, size_t len) {
  int i = s / 2;
  if (i < p->nrigid)
    snprintf(buf, len, s % 2 ? "eta%d_dot" : "eta%d", i + 1);
  else
    snprintf(buf, len, s % 2 ? "eta%d_dot" : "omega%d_eta%d", i + 1, i + 1);
  return buf;
}

static const char *state_unit(const fm_plant *p, int s) {
  return s / 2 < p->nrigid && s % 2 == 0 ? "sqrt(kg) m" : "sqrt(kg) m/s";
}

static cJSON *matrix(const double *a, int rows, int cols) {
  cJSON *m = cJSON_CreateArray();
  for (int r = 0; m && r < rows; r++) {
    cJSON *row = cJSON_CreateArray();
    for (int c = 0; row && c < cols; c++)
      cJSON_AddItemToArray(row, num(a[(size_t)r * (size_t)cols + (size_t)c]));
    cJSON_AddItemToArray(m, row);
  }
  return m;
}

static cJSON *named(const char *name, const char *unit) {
  cJSON *o = cJSON_CreateObject();
  cJSON_AddStringToObject(o, "name", name);
  cJSON_AddStringToObject(o, "unit", unit);
  return o;
}

static char *render_json(const fm_plant *p, const char *deck) {
  cJSON *root = cJSON_CreateObject();
  char nm[64];
  if (!root)
    return NULL;
  cJSON_AddStringToObject(root, "flexmodal", FM_VERSION);
  cJSON_AddStringToObject(root, "command", "statespace");
  if (deck)
    cJSON_AddStringToObject(root, "deck", deck);
  cJSON_AddStringToObject(root, "status", p->checks_ok ? "ok" : "check_failed");
  cJSON_AddStringToObject(root, "form",
                          "x' = A x + B u, y = C x + D u; per elastic mode i the states "
                          "(omega_i eta_i, eta_i'), per rigid mode (eta_i, eta_i'), eta_i the "
                          "coordinate of the mass-normalised mode i");
  cJSON_AddItemToObject(root, "A", matrix(p->a, p->nx, p->nx));
  cJSON_AddItemToObject(root, "B", matrix(p->b, p->nx, 1));
  cJSON_AddItemToObject(root, "C", matrix(p->c, p->ny, p->nx));
  cJSON_AddItemToObject(root, "D", matrix(p->d, p->ny, 1));
  cJSON *st = cJSON_AddArrayToObject(root, "states");
  for (int s = 0; st && s < p->nx; s++)
    cJSON_AddItemToArray(st, named(state_name(p, s, nm, sizeof nm), state_unit(p, s)));
  cJSON *in = cJSON_AddArrayToObject(root, "inputs");
  if (in)
    cJSON_AddItemToArray(
        in, named(fm_plant_input_name(p->opts.input), fm_plant_input_unit(p->opts.input)));
  cJSON *out = cJSON_AddArrayToObject(root, "outputs");
  for (int k = 0; out && k < p->ny; k++)
    cJSON_AddItemToArray(out, named(fm_plant_output_name(&p->opts.out[k], nm, sizeof nm),
                                    fm_plant_output_unit(&p->opts.out[k])));
  cJSON *md = cJSON_AddArrayToObject(root, "modes");
  for (int i = 0; md && i < p->nmodes; i++) {
    cJSON *o = cJSON_CreateObject();
    cJSON_AddNumberToObject(o, "mode", i + 1);
    cJSON_AddBoolToObject(o, "rigid", i < p->nrigid);
    cJSON_AddItemToObject(o, "hz", num(p->hz[i]));
    cJSON_AddItemToObject(o, "exact_hz", num(p->run->ex_hz[i]));
    cJSON_AddItemToObject(o, "zeta", num(p->zeta[i]));
    cJSON_AddItemToArray(md, o);
  }
  /* the viscous hub friction, N m s/rad: a full damping block in A */
  cJSON_AddItemToObject(root, "hub_friction", num(p->friction));
  cJSON *ry = cJSON_AddObjectToObject(root, "rayleigh");
  if (ry) { /* C = alpha_m M + beta_k K, in the zeta above; a rigid mode's rate by alpha_m */
    cJSON_AddItemToObject(ry, "alpha_m", num(p->opts.ray_a));
    cJSON_AddItemToObject(ry, "beta_k", num(p->opts.ray_b));
  }
  cJSON *dc = cJSON_AddObjectToObject(root, "static_gain");
  if (dc) {
    cJSON_AddBoolToObject(dc, "static_correction", p->opts.static_correction);
    cJSON_AddStringToObject(dc, "meaning",
                            p->nrigid ? "elastic static compliance with inertia relief "
                                        "(the rigid mode left out)"
                                      : "DC gain");
    cJSON *a = cJSON_AddArrayToObject(dc, "full"), *b = cJSON_AddArrayToObject(dc, "reduced"),
          *c = cJSON_AddArrayToObject(dc, "uncorrected");
    for (int k = 0; a && b && c && k < p->ny; k++) {
      cJSON_AddItemToArray(a, num(p->dc_full[k]));
      cJSON_AddItemToArray(b, num(p->dc_reduced[k]));
      cJSON_AddItemToArray(c, num(p->dc_uncorr[k]));
    }
    cJSON_AddItemToObject(dc, "max_rel_error", num(p->dc_err));
    cJSON_AddItemToObject(dc, "max_rel_error_uncorrected", num(p->dc_err_uncorr));
  }
  cJSON *ck = cJSON_AddObjectToObject(root, "checks");
  if (ck) {
    cJSON_AddBoolToObject(ck, "ok", p->checks_ok);
    cJSON_AddItemToObject(ck, "max_rel_diff_exact", num(p->run->max_rel_diff));
    cJSON_AddNumberToObject(ck, "elements", p->run->nel);
    cJSON_AddNumberToObject(ck, "dofs", p->run->n);
  }
  cJSON *w = cJSON_AddArrayToObject(root, "warnings");
  for (int i = 0; w && i < p->run->nwarn; i++)
    cJSON_AddItemToArray(w, cJSON_CreateString(p->run->warn[i]));
  return fm_json_finish(root);
}

/* The CSV's long form: one row a matrix entry or a number, named. */
static const fm_col PLANT_COLS[] = {
    {"matrix", FM_COL_STR, "%s", FM_COL_CSV, 0, NULL, NULL, 0},
    {"row", FM_COL_INT, "%d", FM_COL_CSV, 0, NULL, NULL, 0},
    {"column", FM_COL_INT, "%d", FM_COL_CSV, 0, NULL, NULL, 0},
    {"row_name", FM_COL_STR, "%s", FM_COL_CSV, 0, NULL, NULL, 0},
    {"column_name", FM_COL_STR, "%s", FM_COL_CSV, 0, NULL, NULL, 0},
    {"value", FM_COL_NUM, "%.17g", FM_COL_CSV, 0, NULL, NULL, 0},
};
enum { NPLANT_COLS = sizeof PLANT_COLS / sizeof PLANT_COLS[0] };

static void csv_row(FILE *f, const char *m, int r, int c, const char *rs, const char *cs,
                    double v) {
  const fm_cell row[NPLANT_COLS] = {{0, m}, {r, NULL}, {c, NULL}, {0, rs}, {0, cs}, {v, NULL}};
  fm_out_csv_row(f, PLANT_COLS, NPLANT_COLS, row);
}

static void csv_matrix(FILE *f, const fm_plant *p, const char *m, const double *a, int rows,
                       int cols) {
  char rn[64], cn[64];
  for (int r = 0; r < rows; r++)
    for (int c = 0; c < cols; c++) {
      const char *rs = m[0] == 'A' || m[0] == 'B'
                           ? state_name(p, r, rn, sizeof rn)
                           : fm_plant_output_name(&p->opts.out[r], rn, sizeof rn);
      const char *cs = m[0] == 'A' || m[0] == 'C' ? state_name(p, c, cn, sizeof cn)
                                                  : fm_plant_input_name(p->opts.input);
      csv_row(f, m, r + 1, c + 1, rs, cs, a[(size_t)r * (size_t)cols + (size_t)c]);
    }
}

static char *render_csv(const fm_plant *p) {
  char *buf = NULL, nm[64];
  size_t len = 0;
  FILE *f = open_memstream(&buf, &len);
  if (!f)
    return NULL;
  fm_out_csv_head(f, PLANT_COLS, NPLANT_COLS);
  csv_matrix(f, p, "A", p->a, p->nx, p->nx);
  csv_matrix(f, p, "B", p->b, p->nx, 1);
  csv_matrix(f, p, "C", p->c, p->ny, p->nx);
  csv_matrix(f, p, "D", p->d, p->ny, 1);
  for (int i = 0; i < p->nmodes; i++) {
    snprintf(nm, sizeof nm, "mode%d", i + 1);
    csv_row(f, "hz", i + 1, 1, nm, "", p->hz[i]);
    csv_row(f, "zeta", i + 1, 1, nm, "", p->zeta[i]);
  }
  for (int k = 0; k < p->ny; k++) {
    fm_plant_output_name(&p->opts.out[k], nm, sizeof nm);
    const char *in = fm_plant_input_name(p->opts.input);
    csv_row(f, "dc_gain_full", k + 1, 1, nm, in, p->dc_full[k]);
    csv_row(f, "dc_gain_reduced", k + 1, 1, nm, in, p->dc_reduced[k]);
    csv_row(f, "dc_gain_uncorrected", k + 1, 1, nm, in, p->dc_uncorr[k]);
  }
  return fm_memstream_finish(f, &buf);
}

char *fm_render_plant(const fm_plant *p, const char *deck, fm_format fmt) {
  return fmt == FM_FMT_CSV ? render_csv(p) : render_json(p, deck);
}

/* One double matrix (row-major rows x cols) as a MAT variable (column-major). */
static int put_matrix(mat_t *mat, const char *name, const double *a, int rows, int cols) {
  size_t dims[2] = {(size_t)rows, (size_t)cols}, n = dims[0] * dims[1];
  double *cm = malloc((n ? n : 1) * sizeof *cm);
  if (!cm)
    return -1;
  for (int r = 0; r < rows; r++)
    for (int c = 0; c < cols; c++)
      cm[(size_t)c * dims[0] + (size_t)r] = a[(size_t)r * dims[1] + (size_t)c];
  matvar_t *v = Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, cm, 0);
  int rc = v ? Mat_VarWrite(mat, v, MAT_COMPRESSION_NONE) : -1;
  Mat_VarFree(v);
  free(cm);
  return rc;
}

/* Names as a char matrix, one a row padded with blanks (MATLAB's char array;
 * cellstr() trims it). */
static int put_names(mat_t *mat, const char *name, const char *const *s, size_t n) {
  size_t w = 1;
  for (size_t i = 0; i < n; i++)
    w = strlen(s[i]) > w ? strlen(s[i]) : w;
  size_t dims[2] = {n, w};
  char *cm = malloc(n * w + 1);
  if (!cm)
    return -1;
  memset(cm, ' ', n * w);
  for (size_t i = 0; i < n; i++)
    for (size_t j = 0; s[i][j]; j++)
      cm[j * n + i] = s[i][j];
  matvar_t *v = Mat_VarCreate(name, MAT_C_CHAR, MAT_T_UINT8, 2, dims, cm, 0);
  int rc = v ? Mat_VarWrite(mat, v, MAT_COMPRESSION_NONE) : -1;
  Mat_VarFree(v);
  free(cm);
  return rc;
}

fm_status fm_plant_write_mat(const fm_plant *p, const char *path, fm_error *err) {
  mat_t *mat = Mat_CreateVer(path, NULL, MAT_FT_MAT5);
  if (!mat)
    return fm_fail(err, FM_ESYS, "%s: cannot create the MAT-file", path);
  char(*sn)[64] = malloc((size_t)p->nx * sizeof *sn), on[FM_PLANT_MAX_OUT][64];
  const char **sp = malloc((size_t)p->nx * sizeof *sp), *op[FM_PLANT_MAX_OUT];
  const char *in = fm_plant_input_name(p->opts.input);
  int rc = !sn || !sp;
  for (int s = 0; !rc && s < p->nx; s++)
    sp[s] = state_name(p, s, sn[s], sizeof sn[s]);
  for (int k = 0; k < p->ny; k++)
    op[k] = fm_plant_output_name(&p->opts.out[k], on[k], sizeof on[k]);
  rc = rc || put_matrix(mat, "A", p->a, p->nx, p->nx) || put_matrix(mat, "B", p->b, p->nx, 1) ||
       put_matrix(mat, "C", p->c, p->ny, p->nx) || put_matrix(mat, "D", p->d, p->ny, 1) ||
       put_matrix(mat, "hz", p->hz, p->nmodes, 1) ||
       put_matrix(mat, "zeta", p->zeta, p->nmodes, 1) ||
       put_matrix(mat, "dc_gain", p->dc_full, p->ny, 1) ||
       put_names(mat, "state_names", sp, (size_t)p->nx) ||
       put_names(mat, "output_names", op, (size_t)p->ny) || put_names(mat, "input_name", &in, 1);
  free(sn);
  free(sp);
  if (Mat_Close(mat) || rc)
    return fm_fail(err, FM_ESYS, "%s: writing the MAT-file failed", path);
  return FM_OK;
}

/* validate.c -- the paper's comparisons (fm_validate.h). */
#include "fm_validate.h"
#include "io_internal.h"

#include <cjson/cJSON.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const char *const FM_CASES[6] = {"steel_nocable",  "steel_cable",       "copper_nocable",
                                 "copper_cable",   "aluminium_nocable", "aluminium_cable"};
const char *const FM_MATERIALS[3] = {"steel", "copper", "aluminium"};

void fm_validation_free(fm_validation *v) {
  if (!v)
    return;
  free(v->rows);
  free(v);
}

static fm_vrow *add(fm_validation *v, const char *section, double ours, double paper,
                    fm_vstatus st, const char *fmt, ...) __attribute__((format(printf, 6, 7)));
static fm_vrow *add(fm_validation *v, const char *section, double ours, double paper,
                    fm_vstatus st, const char *fmt, ...) {
  if (v->n == v->cap) {
    int cap = v->cap ? 2 * v->cap : 64;
    fm_vrow *r = realloc(v->rows, (size_t)cap * sizeof *r);
    if (!r) {
      v->oom = 1;
      return NULL;
    }
    v->rows = r;
    v->cap = cap;
  }
  fm_vrow *r = &v->rows[v->n++];
  memset(r, 0, sizeof *r);
  snprintf(r->section, sizeof r->section, "%s", section);
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(r->what, sizeof r->what, fmt, ap);
  va_end(ap);
  r->ours = ours;
  r->paper = paper;
  r->rel = isfinite(paper) && paper != 0.0 ? (ours - paper) / paper : NAN;
  r->status = st;
  v->failures += st == FM_V_OFF;
  return r;
}

/* Does ours round to the printed value?  Half a unit of the last printed digit
 * plus 1 % of a unit (the paper rounded values computed to a few digits:
 * steel with cables, mode 5, 60.284988 printed 60.29). */
static fm_vstatus precision(double ours, const char *printed) {
  const char *dot = strchr(printed, '.');
  int decimals = dot ? (int)strlen(dot + 1) : 0;
  double half = 0.5 * pow(10.0, -decimals);
  return fabs(ours - atof(printed)) <= 1.02 * half ? FM_V_OK : FM_V_OFF;
}

static int case_index(const char *name) {
  for (int i = 0; i < 6; i++)
    if (!strcmp(name, FM_CASES[i]))
      return i;
  return -1;
}

static const char *case_words(int c) {
  static const char *const W[6] = {"steel, no cable",     "steel, cables",
                                   "copper, no cable",    "copper, cables",
                                   "aluminium, no cable", "aluminium, cables"};
  return W[c];
}

/* A user's text in a message (fm_quote), as a printf argument. */
#define Q(s) fm_quote((char[FM_QUOTE_SIZE]){0}, FM_QUOTE_SIZE, (s))

/* One data line of the reference file. */
typedef struct {
  char kind[32], name[64], val[32], src[64], note[160];
  int mode, line, cas;
} refrow;

static const char *const KINDS[] = {"table",           "ansys_modal", "empirical",   "adams_fft",
                                    "ansys_transient", "experiment",  "stated_error"};

/* Parse the reference data (kind,case,mode,value,source,note lines, '#'
 * comments, the column-name line) from f; name is for messages. */
static fm_status ref_parse(FILE *f, const char *name, refrow **rows, int *nrows, fm_error *err) {
  char line[512];
  int lineno = 0, cap = 0;
  *rows = NULL;
  *nrows = 0;
  int got;
  while ((got = fm_text_line(f, line, sizeof line, name, &lineno, err)) > 0) {
    if (line[0] == '#' || line[0] == '\0' || !strncmp(line, "kind,", 5))
      continue;
    refrow r = {0};
    if (sscanf(line, "%31[^,],%63[^,],%d,%31[^,],%63[^,],%159[^\n]", r.kind, r.name, &r.mode,
               r.val, r.src, r.note) < 5)
      return fm_fail(err, FM_EINPUT, "%s:%d: expected kind,case,mode,value,source,note", name,
                     lineno);
    r.line = lineno;
    r.cas = case_index(r.name);
    if (r.cas < 0 || r.mode < 1 || r.mode > 5)
      return fm_fail(err, FM_EINPUT, "%s:%d: unknown case '%s' or mode %d", name, lineno, Q(r.name),
                     r.mode);
    int known = 0;
    for (size_t k = 0; k < sizeof KINDS / sizeof *KINDS; k++)
      known |= !strcmp(r.kind, KINDS[k]);
    if (!known)
      return fm_fail(err, FM_EINPUT, "%s:%d: unknown kind '%s'", name, lineno, Q(r.kind));
    double x;
    if (fm_parse_number(r.val, &x))
      return fm_fail(err, FM_EINPUT, "%s:%d: '%s' is not a number", name, lineno,
                     Q(r.val));
    if (*nrows == cap) {
      cap = cap ? 2 * cap : 64;
      refrow *grown = realloc(*rows, (size_t)cap * sizeof *grown);
      if (!grown)
        return fm_fail(err, FM_ESYS, "out of memory reading %s", name);
      *rows = grown;
    }
    (*rows)[(*nrows)++] = r;
  }
  if (got < 0)
    return err->status;
  if (ferror(f))
    return fm_fail(err, FM_EINPUT, "%s: read error", name);
  /* nothing to compare is not a comparison that passed */
  if (!*nrows)
    return fm_fail(err, FM_EINPUT,
                   "%s:%d: no reference data (%s): expected lines "
                   "kind,case,mode,value,source,note",
                   name, lineno ? lineno : 1, lineno ? "only comments and headers" : "empty file");
  return FM_OK;
}

fm_status fm_refdata_check_mem(const char *name, const char *buf, size_t len, int *nrows,
                               fm_error *err) {
  FILE *f = len ? fmemopen((void *)buf, len, "r") : fopen("/dev/null", "r");
  if (!f)
    return fm_fail(err, FM_ESYS, "%s: cannot open the buffer", name);
  refrow *rows = NULL;
  fm_status st = ref_parse(f, name, &rows, nrows, err);
  fclose(f);
  free(rows);
  return st;
}

fm_status fm_validate(const char *meshes_dir, const char *ref_csv, fm_validation **out,
                      fm_error *err) {
  *out = NULL;
  fm_validation *v = calloc(1, sizeof *v);
  fm_deck *deck = malloc(sizeof *deck);
  FILE *f = NULL;
  refrow *rows = NULL;
  int nrows = 0;
  fm_status st = FM_OK;
  if (!v || !deck) {
    st = fm_fail(err, FM_ESYS, "out of memory");
    goto fail;
  }
  /* the reference first: a file that cannot be used is refused before 30 solves */
  f = fopen(ref_csv, "r");
  if (!f) {
    st = fm_fail(err, FM_EINPUT, "%s: cannot read the paper's reference data: %s", ref_csv,
                 strerror(errno));
    goto fail;
  }
  if ((st = ref_parse(f, ref_csv, &rows, &nrows, err)))
    goto fail;
  fm_model models[6];
  for (int c = 0; c < 6; c++) {
    char path[4200];
    snprintf(path, sizeof path, "%s/%s.ini", meshes_dir, FM_CASES[c]);
    if ((st = fm_deck_read(path, deck, err)))
      goto fail;
    models[c] = deck->model;
    models[c].modes = 5;
    fm_solve_opts o = fm_solve_opts_default(5);
    fm_modal_result *r = NULL;
    if ((st = fm_run_modal(&models[c], &o, &r, err)))
      goto fail;
    for (int j = 0; j < 5; j++)
      v->fe[c][j] = r->fe_hz[j];
    fm_modal_result_free(r);
  }
  for (int m = 0; m < 3; m++)
    for (int j = 0; j < 5; j++)
      v->chi[m][j] = (v->fe[2 * m + 1][j] - v->fe[2 * m][j]) / v->fe[2 * m][j];

  /* Eq. 36 for the steel link without cables */
  const fm_model *s0 = &models[0];
  double l = s0->length;
  double w36 = sqrt(3.0 * s0->ei / ((s0->mp + 33.0 / 140.0 * s0->rho * l) * l * l * l));
  double f36 = w36 / (2.0 * FM_PI), ansys = NAN, adams = NAN, exper[6] = {NAN, NAN, NAN, NAN, NAN, NAN};
  double printed_steel1 = NAN, printed_copper1 = NAN, printed_cable1 = NAN;
  for (int ri = 0; ri < nrows; ri++) {
    const refrow *rr = &rows[ri];
    const char *kind = rr->kind, *val = rr->val, *src = rr->src, *note = rr->note;
    int c = rr->cas, mode = rr->mode;
    double x = atof(val);
    if (!strcmp(kind, "table")) {
      int known = strstr(note, "misprint") != NULL;
      fm_vstatus s = precision(v->fe[c][mode - 1], val);
      fm_vrow *r = add(v, src, v->fe[c][mode - 1], x, known && s == FM_V_OFF ? FM_V_KNOWN : s,
                       "%s, mode %d [Hz]", case_words(c), mode);
      if (r && known)
        snprintf(r->note, sizeof r->note, "%s", note);
      if (c == 0 && mode == 1)
        printed_steel1 = x;
      if (c == 2 && mode == 1)
        printed_copper1 = x;
      if (c == 1 && mode == 1)
        printed_cable1 = x;
    } else if (!strcmp(kind, "empirical")) {
      fm_vrow *r = add(v, src, f36, x, precision(f36, val),
                       "Eq. 36, %s, mode 1 [Hz] (%.3f rad/s)", case_words(c), w36);
      if (r)
        snprintf(r->note, sizeof r->note, "%s", note);
    } else if (!strcmp(kind, "ansys_modal") || !strcmp(kind, "adams_fft") ||
               !strcmp(kind, "ansys_transient") || !strcmp(kind, "experiment")) {
      const char *who = !strcmp(kind, "ansys_modal")       ? "ANSYS modal"
                        : !strcmp(kind, "adams_fft")       ? "ADAMS FFT"
                        : !strcmp(kind, "ansys_transient") ? "ANSYS transient"
                                                           : "experiment";
      fm_vrow *r = add(v, src, v->fe[c][mode - 1], x, FM_V_INFO, "%s, mode %d [Hz]: ours vs %s",
                       case_words(c), mode, who);
      if (r)
        snprintf(r->note, sizeof r->note, "%s", note);
      if (!strcmp(kind, "ansys_modal"))
        ansys = x;
      if (!strcmp(kind, "adams_fft"))
        adams = x;
      if (!strcmp(kind, "experiment") && mode == 1)
        exper[c] = x;
    } else if (!strcmp(kind, "stated_error")) {
      /* recompute from our values; the note says what is compared */
      double ours = NAN, theirs = NAN;
      if (strstr(note, "empirical vs ANSYS"))
        ours = theirs = 100.0 * (f36 - ansys) / ansys;
      else if (strstr(note, "vs ANSYS"))
        ours = 100.0 * (v->fe[0][0] - ansys) / ansys, theirs = 100.0 * (printed_steel1 - ansys) / ansys;
      else if (strstr(note, "vs ADAMS"))
        ours = 100.0 * (v->fe[1][0] - adams) / adams, theirs = 100.0 * (printed_cable1 - adams) / adams;
      else if (strstr(note, "vs experiment")) {
        double pr = c == 0 ? printed_steel1 : printed_copper1;
        ours = 100.0 * (exper[c] - v->fe[c][0]) / exper[c];
        theirs = 100.0 * (exper[c] - pr) / exper[c];
      }
      fm_vrow *r = add(v, src, ours, x, FM_V_INFO, "error [%%], %s: %s", case_words(c), note);
      if (r)
        snprintf(r->note, sizeof r->note, "from the paper's own printed values: %.2f %%%s",
                 theirs, fabs(theirs - x) > 0.051 ? " (does not reproduce the stated value)" : "");
    }
  }
  for (int m = 0; m < 3; m++)
    for (int j = 0; j < 5; j++)
      add(v, "Eq. 37 (Fig. 5)", v->chi[m][j], NAN, FM_V_INFO, "chi, %s, mode %d",
          FM_MATERIALS[m], j + 1);
  if (v->oom) {
    st = fm_fail(err, FM_ESYS, "out of memory building the validation report");
    goto fail;
  }
  fclose(f);
  free(deck);
  free(rows);
  *out = v;
  return FM_OK;
fail:
  if (f)
    fclose(f);
  free(deck);
  free(rows);
  fm_validation_free(v);
  return st;
}

static const char *status_word(fm_vstatus s) {
  return s == FM_V_OK ? "ok" : s == FM_V_OFF ? "OFF" : s == FM_V_KNOWN ? "known" : "";
}

char *fm_render_validation(const fm_validation *v, fm_format fmt) {
  if (fmt == FM_FMT_JSON) {
    cJSON *root = cJSON_CreateObject(), *rows = cJSON_AddArrayToObject(root, "comparisons");
    cJSON_AddStringToObject(root, "flexmodal", FM_VERSION);
    cJSON_AddStringToObject(root, "command", "validate");
    cJSON_AddNumberToObject(root, "failures", v->failures);
    for (int i = 0; i < v->n; i++) {
      const fm_vrow *r = &v->rows[i];
      cJSON *o = cJSON_CreateObject();
      cJSON_AddStringToObject(o, "source", r->section);
      cJSON_AddStringToObject(o, "quantity", r->what);
      cJSON_AddNumberToObject(o, "ours", r->ours);
      if (isfinite(r->paper)) {
        cJSON_AddNumberToObject(o, "paper", r->paper);
        cJSON_AddNumberToObject(o, "rel_diff", r->rel);
      } else {
        cJSON_AddNullToObject(o, "paper");
        cJSON_AddNullToObject(o, "rel_diff");
      }
      cJSON_AddStringToObject(o, "status", r->status == FM_V_INFO ? "info" : status_word(r->status));
      cJSON_AddStringToObject(o, "note", r->note);
      cJSON_AddItemToArray(rows, o);
    }
    return fm_json_finish(root);
  }
  char *buf = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&buf, &len);
  if (!f)
    return NULL;
  if (fmt == FM_FMT_CSV) {
    fprintf(f, "source,quantity,ours,paper,rel_diff,status,note\n");
    for (int i = 0; i < v->n; i++) {
      const fm_vrow *r = &v->rows[i];
      fprintf(f, "\"%s\",\"%s\",%.10g,%.10g,%.4e,%s,\"%s\"\n", r->section, r->what, r->ours,
              r->paper, r->rel, r->status == FM_V_INFO ? "info" : status_word(r->status), r->note);
    }
  } else {
    fprintf(f, "flexmodal %s validation against the paper\n", FM_VERSION);
    const char *last = "";
    for (int i = 0; i < v->n; i++) {
      const fm_vrow *r = &v->rows[i];
      if (strcmp(r->section, last)) {
        fprintf(f, "\n%s\n", r->section);
        last = r->section;
      }
      if (isfinite(r->paper))
        fprintf(f, "  %-58s ours %11.6g  paper %9.6g  %+8.3f %%  %s%s%s\n", r->what, r->ours,
                r->paper, 100.0 * r->rel, status_word(r->status), r->note[0] ? "  " : "", r->note);
      else
        fprintf(f, "  %-58s ours %11.6g\n", r->what, r->ours);
    }
    fprintf(f, "\n%d value%s outside the paper's printed precision%s\n", v->failures,
            v->failures == 1 ? "" : "s",
            v->failures ? "" : " (copper with cables, mode 1, is the misprint REFERENCE.md notes)");
  }
  return fm_memstream_finish(f, &buf);
}

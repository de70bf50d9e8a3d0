/*
 * table.c -- the strict numeric CSV reader (fm_table.h).
 *
 * The file is read whole into memory and parsed from there (fm_table_read
 * is fm_table_read_mem on the file's bytes), one line at a time: each line
 * is checked for NUL bytes and length, comments and blank lines skipped, the
 * first other line taken as the header and every later one as a data row of
 * exactly ncols finite decimal numbers.  The first problem ends the parse
 * with "FILE:LINE: what is wrong, what was expected" and nothing is kept.
 */
#include "fm_table.h"

#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

void fm_table_free(fm_table *t) {
  if (!t)
    return;
  if (t->names)
    for (int c = 0; c < t->ncols; c++)
      free(t->names[c]);
  free(t->names);
  free(t->data);
  free(t->line);
  free(t);
}

int fm_table_column(const fm_table *t, const char *name) {
  for (int c = 0; c < t->ncols; c++)
    if (strcasecmp(t->names[c], name) == 0)
      return c;
  return -1;
}

/* Blanks (space, tab) off both ends of s, in place. */
static char *trim(char *s) {
  while (*s == ' ' || *s == '\t')
    s++;
  for (char *e = s + strlen(s); e > s && (e[-1] == ' ' || e[-1] == '\t');)
    *--e = '\0';
  return s;
}

/* Split line at commas into at most max fields (trimmed); the count, or
 * max + 1 when there are more. */
static int split(char *line, char **field, int max) {
  int n = 0;
  for (char *s = line;;) {
    char *comma = strchr(s, ',');
    if (comma)
      *comma = '\0';
    if (n == max)
      return max + 1;
    field[n++] = trim(s);
    if (!comma)
      return n;
    s = comma + 1;
  }
}

/* A finite decimal number filling all of s (fm_parse_number, the grammar of
 * every reader): 1 and *x, else 0 (*nonfinite: a number out of range). */
static int number(const char *s, double *x, int *nonfinite) {
  fm_numstatus ns = fm_parse_number(s, x);
  *nonfinite = ns == FM_NUM_RANGE;
  return ns == FM_NUM_OK;
}

/* A user's text in a message (fm_quote), as a printf argument. */
#define Q(s) fm_quote((char[FM_QUOTE_SIZE]){0}, FM_QUOTE_SIZE, (s))

/* The header's names, as "t, theta, ..." (truncated), for messages. */
static void name_list(const fm_table *t, char *buf, size_t size) {
  buf[0] = '\0';
  for (int c = 0; c < t->ncols; c++) {
    size_t used = strlen(buf);
    if (used + strlen(t->names[c]) + 8 > size) {
      snprintf(buf + used, size - used, "%s...", c ? ", " : "");
      return;
    }
    snprintf(buf + used, size - used, "%s%s", c ? ", " : "", t->names[c]);
  }
}

/* Parse the header line (already trimmed, non-empty) into t. */
static fm_status header(fm_table *t, char *s, const char *name, long ln, fm_error *err) {
  char *field[FM_TABLE_MAX_COLS + 1];
  int n = split(s, field, FM_TABLE_MAX_COLS);
  if (n > FM_TABLE_MAX_COLS)
    return fm_fail(err, FM_EINPUT, "%s:%ld: more than %d columns in the header", name, ln,
                   FM_TABLE_MAX_COLS);
  int numeric = 1;
  for (int c = 0; c < n; c++) {
    double x;
    int nf;
    numeric &= number(field[c], &x, &nf);
  }
  if (numeric)
    return fm_fail(err, FM_EINPUT,
                   "%s:%ld: the first line is numbers, expected a header of column names "
                   "(e.g. 't,d_rtp')",
                   name, ln);
  t->names = calloc((size_t)n, sizeof *t->names);
  if (!t->names)
    return fm_fail(err, FM_ESYS, "out of memory reading %s", name);
  for (int c = 0; c < n; c++) {
    char *f = field[c];
    size_t len = strlen(f);
    if (len >= 2 && f[0] == '"' && f[len - 1] == '"') { /* "t","y" from spreadsheets */
      f[len - 1] = '\0';
      f = trim(f + 1);
    }
    if (!*f)
      return fm_fail(err, FM_EINPUT, "%s:%ld: column %d has an empty name, expected a name", name,
                     ln, c + 1);
    /* names are echoed in messages and outputs: printable, and short */
    if (!fm_printable(f) || strlen(f) > FM_TABLE_MAX_NAME)
      return fm_fail(err, FM_EINPUT,
                     "%s:%ld: column %d's name '%s' has %s, expected a name of at most %d "
                     "printable characters",
                     name, ln, c + 1, Q(f),
                     fm_printable(f) ? "more characters" : "control characters or invalid UTF-8",
                     FM_TABLE_MAX_NAME);
    for (int d = 0; d < t->ncols; d++)
      if (strcasecmp(t->names[d], f) == 0)
        return fm_fail(err, FM_EINPUT,
                       "%s:%ld: duplicate column name '%s' (columns %d and %d), expected "
                       "distinct names",
                       name, ln, f, d + 1, c + 1);
    t->names[c] = strdup(f);
    if (!t->names[c])
      return fm_fail(err, FM_ESYS, "out of memory reading %s", name);
    t->ncols = c + 1;
  }
  return FM_OK;
}

/* Room for one more row (line ln). */
static fm_status grow(fm_table *t, long *cap, const char *name, long ln, fm_error *err) {
  if (t->nrows < *cap)
    return FM_OK;
  long most = FM_TABLE_MAX_VALUES / t->ncols; /* rows */
  if (most > FM_TABLE_MAX_ROWS)
    most = FM_TABLE_MAX_ROWS;
  if (t->nrows >= most)
    return fm_fail(err, FM_EINPUT,
                   "%s:%ld: more than %ld data rows of %d columns: a table holds at most %ld "
                   "rows and %ld numbers",
                   name, ln, most, t->ncols, FM_TABLE_MAX_ROWS, FM_TABLE_MAX_VALUES);
  long nc = *cap ? 2 * *cap : 1024;
  if (nc > most)
    nc = most;
  double *d = realloc(t->data, (size_t)nc * (size_t)t->ncols * sizeof *d);
  if (!d)
    return fm_fail(err, FM_ESYS, "out of memory reading %s (%ld rows)", name, t->nrows);
  t->data = d;
  int *l = realloc(t->line, (size_t)nc * sizeof *l);
  if (!l)
    return fm_fail(err, FM_ESYS, "out of memory reading %s (%ld rows)", name, t->nrows);
  t->line = l;
  *cap = nc;
  return FM_OK;
}

/* One data line (trimmed, non-empty) into row t->nrows. */
static fm_status row(fm_table *t, char *s, const char *name, long ln, fm_error *err) {
  char *field[FM_TABLE_MAX_COLS + 1];
  int n = split(s, field, t->ncols);
  if (n != t->ncols) {
    char names[256];
    name_list(t, names, sizeof names);
    if (n > t->ncols)
      return fm_fail(err, FM_EINPUT, "%s:%ld: more than %d fields, expected %d (%s)", name, ln,
                     t->ncols, t->ncols, names);
    return fm_fail(err, FM_EINPUT, "%s:%ld: %d field%s, expected %d (%s)", name, ln, n,
                   n == 1 ? "" : "s", t->ncols, names);
  }
  double *out = t->data + (size_t)t->nrows * (size_t)t->ncols;
  for (int c = 0; c < n; c++) {
    int nonfinite;
    if (!field[c][0])
      return fm_fail(err, FM_EINPUT, "%s:%ld: field %d ('%s') is empty, expected a number", name,
                     ln, c + 1, t->names[c]);
    if (!number(field[c], &out[c], &nonfinite))
      return fm_fail(err, FM_EINPUT, "%s:%ld: field %d ('%s') is %s: '%s'", name, ln, c + 1,
                     t->names[c], nonfinite ? "not a finite number" : "not a number",
                     Q(field[c]));
  }
  t->line[t->nrows++] = (int)ln;
  return FM_OK;
}

static fm_status parse(fm_table *t, const char *name, const char *buf, size_t len, fm_error *err) {
  char line[FM_TABLE_MAX_LINE + 1];
  long ln = 0, cap = 0;
  size_t pos = 0;
  while (pos < len) {
    const char *start = buf + pos;
    const char *nl = memchr(start, '\n', len - pos);
    size_t n = nl ? (size_t)(nl - start) : len - pos;
    pos += n + (nl ? 1 : 0);
    if (++ln > INT_MAX)
      return fm_fail(err, FM_EINPUT, "%s: more than %d lines", name, INT_MAX);
    if (n && start[n - 1] == '\r')
      n--; /* CRLF */
    if (memchr(start, '\0', n))
      return fm_fail(err, FM_EINPUT,
                     "%s:%ld: binary data (NUL byte), expected a text table of numbers", name, ln);
    if (n > FM_TABLE_MAX_LINE)
      return fm_fail(err, FM_EINPUT, "%s:%ld: line longer than %d characters", name, ln,
                     FM_TABLE_MAX_LINE);
    memcpy(line, start, n);
    line[n] = '\0';
    char *s = line;
    if (ln == 1 && n >= 3 && !memcmp(s, "\xEF\xBB\xBF", 3))
      s += 3; /* UTF-8 byte-order mark */
    s = trim(s);
    if (!*s || *s == '#')
      continue;
    fm_status st = t->names ? grow(t, &cap, name, ln, err) : FM_OK;
    if (!st)
      st = t->names ? row(t, s, name, ln, err) : header(t, s, name, ln, err);
    if (st)
      return st;
  }
  long last = ln > 0 ? ln : 1;
  if (!t->names)
    return fm_fail(err, FM_EINPUT,
                   "%s:%ld: empty table, expected a header of column names and rows of numbers",
                   name, last);
  if (t->nrows == 0)
    return fm_fail(err, FM_EINPUT, "%s:%ld: header but no data rows, expected rows of %d numbers",
                   name, last, t->ncols);
  return FM_OK;
}

fm_status fm_table_read_mem(const char *name, const char *buf, size_t len, fm_table **out,
                            fm_error *err) {
  *out = NULL;
  fm_table *t = calloc(1, sizeof *t);
  if (!t)
    return fm_fail(err, FM_ESYS, "out of memory reading %s", name);
  snprintf(t->path, sizeof t->path, "%s", name);
  fm_status st = parse(t, t->path, buf, len, err);
  if (st) {
    fm_table_free(t);
    return st;
  }
  *out = t;
  return FM_OK;
}

/* All of f into a malloc'd buffer, or as much of it as shows the first
 * error: reading stops after a NUL byte or once the last line is over
 * FM_TABLE_MAX_LINE (the parse then refuses that line, at its number), so
 * /dev/zero is refused at once; a file over FM_TABLE_MAX_BYTES is refused. */
static fm_status slurp(FILE *f, const char *name, char **buf, size_t *len, fm_error *err) {
  size_t cap = 1 << 16, n = 0, line_start = 0;
  long lines = 1;
  char *b = malloc(cap);
  if (!b)
    return fm_fail(err, FM_ESYS, "out of memory reading %s", name);
  for (;;) {
    if (n == cap) {
      char *g = realloc(b, 2 * cap);
      if (!g) {
        free(b);
        return fm_fail(err, FM_ESYS, "out of memory reading %s (%zu MB)", name, n >> 20);
      }
      b = g;
      cap *= 2;
    }
    size_t got = fread(b + n, 1, cap - n, f);
    if (!got)
      break;
    int nul = memchr(b + n, '\0', got) != NULL;
    for (char *c = b + n, *e = b + n + got; (c = memchr(c, '\n', (size_t)(e - c))); c++) {
      line_start = (size_t)(c - b) + 1;
      lines++;
    }
    n += got;
    if (nul || n - line_start > FM_TABLE_MAX_LINE + 2)
      break;
    if (n > FM_TABLE_MAX_BYTES) {
      free(b);
      return fm_fail(err, FM_EINPUT, "%s:%ld: the table is larger than %d MB (%d bytes)", name,
                     lines, FM_TABLE_MAX_BYTES >> 20, FM_TABLE_MAX_BYTES);
    }
  }
  if (ferror(f)) {
    free(b);
    return fm_fail(err, FM_EINPUT, "%s: read error: %s", name, strerror(errno));
  }
  *buf = b;
  *len = n;
  return FM_OK;
}

fm_status fm_table_read(const char *path, fm_table **out, fm_error *err) {
  *out = NULL;
  const char *name = strcmp(path, "-") ? path : "<stdin>";
  FILE *f = stdin;
  if (strcmp(path, "-")) {
    struct stat sb;
    if (stat(path, &sb) != 0)
      return fm_fail(err, FM_EINPUT, "%s: cannot read table: %s", path, strerror(errno));
    if (S_ISDIR(sb.st_mode))
      return fm_fail(err, FM_EINPUT, "%s: is a directory, expected a CSV file", path);
    f = fopen(path, "r");
    if (!f)
      return fm_fail(err, FM_EINPUT, "%s: cannot read table: %s", path, strerror(errno));
  }
  char *buf = NULL;
  size_t len = 0;
  fm_status st = slurp(f, name, &buf, &len, err);
  if (f != stdin)
    fclose(f);
  if (!st)
    st = fm_table_read_mem(name, buf, len, out, err);
  free(buf);
  return st;
}

/*
 * deck.c -- read an INI deck into an fm_deck (fm_io.h): the reader.
 *
 * libinih does the INI grammar; we feed it through our own line reader
 * (ini_parse_stream), which gives us what the library does not: the current
 * line number for every message, comments after '#' or ';' anywhere on a line,
 * no continuation lines (leading blanks are dropped), refusal of NUL bytes and
 * over-long lines, and section headers as they appear (duplicate or unknown
 * sections, even empty ones).  Values are checked as they are read, by their
 * key's rule in the key table (deck_keys.c); what needs the whole deck
 * (required keys, the two property forms, points against the length, the
 * hub's type) is checked at the end by the per-section rules: deck_link.c
 * ([link], [segment], [point], [mesh], [analysis]), deck_hub.c ([payload],
 * [cable], [hub]) and deck_sim.c ([motion], [damping], [simulate], [control],
 * [motor]).  [segment] and [point] repeat: each keeps its own keys
 * (instance); every other section appears once.  The result is both the
 * paper's fm_model and the extended fm_link (fm_link.h).
 */
#include "deck_internal.h"

#include <ctype.h>
#include <stdarg.h>
#include <errno.h>
#include <ini.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

/* [segment] and [point] may repeat: each one is an instance (parser.seg, .pt). */
static int repeatable(int sec) {
  return sec == SEC_SEGMENT || sec == SEC_POINT;
}

fm_status fm_deck_fail(parser *p, int line, const char *fmt, ...) {
  char msg[768];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  if (line > 0)
    return fm_fail(p->err, FM_EINPUT, "%s:%d: %s", p->path, line, msg);
  return fm_fail(p->err, FM_EINPUT, "%s: %s", p->path, msg);
}

int fm_deck_near(const fm_deck *d, const char *value, char *out, size_t size) {
  const char *slash = strrchr(d->path, '/');
  if (value[0] == '/' || !slash || !strcmp(d->path, "<stdin>"))
    snprintf(out, size, "%s", value);
  else if (snprintf(out, size, "%.*s/%s", (int)(slash - d->path), d->path, value) >= (int)size)
    return -1;
  return 0;
}

/* Case-insensitive edit distance, for "did you mean". */
static size_t distance(const char *a, const char *b) {
  size_t la = strlen(a), lb = strlen(b), row[64];
  if (la >= 63 || lb >= 63)
    return 99;
  for (size_t j = 0; j <= lb; j++)
    row[j] = j;
  for (size_t i = 1; i <= la; i++) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= lb; j++) {
      size_t up = row[j];
      int same = tolower((unsigned char)a[i - 1]) == tolower((unsigned char)b[j - 1]);
      size_t best = diag + (same ? 0 : 1);
      if (up + 1 < best)
        best = up + 1;
      if (row[j - 1] + 1 < best)
        best = row[j - 1] + 1;
      diag = up;
      row[j] = best;
    }
  }
  return row[lb];
}

static int close_enough(const char *got, const char *known) {
  size_t d = distance(got, known), l = strlen(known);
  return d <= (l <= 3 ? 1 : 2);
}

static int find_section(const char *name) {
  for (int i = 0; i < NSEC; i++)
    if (strcasecmp(name, fm_deck_sections[i]) == 0)
      return i;
  return -1;
}

static void known_sections(char *buf, size_t n) {
  buf[0] = '\0';
  for (int i = 0; i < NSEC; i++) {
    strncat(buf, i ? ", [" : "[", n - strlen(buf) - 1);
    strncat(buf, fm_deck_sections[i], n - strlen(buf) - 1);
    strncat(buf, "]", n - strlen(buf) - 1);
  }
}

static void unknown_section(parser *p, const char *name) {
  char list[256];
  known_sections(list, sizeof list);
  for (int i = 0; i < NSEC; i++)
    if (close_enough(name, fm_deck_sections[i])) {
      fm_deck_fail(p, p->line, "unknown section [%s]; did you mean [%s]?", Q(name),
                   fm_deck_sections[i]);
      return;
    }
  fm_deck_fail(p, p->line, "unknown section [%s]; expected one of %s", Q(name), list);
}

/* A section header line, already stripped: record it, refuse repeats. */
static void header(parser *p, char *s) {
  char *end = strchr(s, ']');
  if (!end) {
    fm_deck_fail(p, p->line, "section header without closing ']'");
    return;
  }
  *end = '\0';
  for (char *t = end + 1; *t; t++)
    if (!isspace((unsigned char)*t)) {
      fm_deck_fail(p, p->line, "unexpected text after section header [%s]", Q(s + 1));
      return;
    }
  char *name = s + 1;
  while (isspace((unsigned char)*name))
    name++;
  for (char *t = name + strlen(name); t > name && isspace((unsigned char)t[-1]);)
    *--t = '\0';
  int sec = find_section(name);
  if (sec < 0)
    unknown_section(p, name);
  else if (repeatable(sec)) {
    int *n = sec == SEC_SEGMENT ? &p->nseg : &p->npt;
    int max = sec == SEC_SEGMENT ? FM_MAX_SEGMENTS : FM_MAX_POINTS;
    if (*n == max)
      fm_deck_fail(p, p->line, "more than %d [%s] sections", max, fm_deck_sections[sec]);
    else
      (sec == SEC_SEGMENT ? p->seg : p->pt)[(*n)++].line = p->line;
    if (!p->sec_line[sec])
      p->sec_line[sec] = p->line;
  } else if (p->sec_line[sec])
    fm_deck_fail(p, p->line, "duplicate section [%s] (first at line %d)", fm_deck_sections[sec],
                 p->sec_line[sec]);
  else
    p->sec_line[sec] = p->line;
  /* libinih sees the name trimmed: [ link ] is [link] (the INI convention) */
  size_t ln = strlen(name);
  memmove(s + 1, name, ln);
  s[ln + 1] = ']';
  s[ln + 2] = '\0';
}

/* ini_reader: one line per call, comments and leading blanks removed.  The
 * first error ends the read (NULL, as at the end of the file): nothing after
 * it is read, so a NUL byte, an over-long line or a deck over
 * FM_DECK_MAX_BYTES is refused at once, however much follows (/dev/zero). */
static char *reader(char *str, int num, void *stream) {
  parser *p = stream;
  if (p->err->status)
    return NULL;
  int c, n = 0;
  while ((c = getc(p->f)) != EOF) {
    if (++p->bytes > FM_DECK_MAX_BYTES) {
      fm_deck_fail(p, p->line + 1, "the deck is larger than %d bytes: this is not a deck",
                   FM_DECK_MAX_BYTES);
      return NULL;
    }
    if (c == '\n')
      break;
    if (c == '\0') {
      fm_deck_fail(p, p->line + 1, "binary data (NUL byte): this is not a text deck");
      return NULL;
    }
    if (n == num - 1) {
      fm_deck_fail(p, p->line + 1, "line longer than %d characters", num - 1);
      return NULL;
    }
    str[n++] = (char)c;
  }
  if (c == EOF && n == 0)
    return NULL;
  p->line++;
  str[n] = '\0';
  char *s = str;
  if (p->line == 1 && (unsigned char)s[0] == 0xEF && (unsigned char)s[1] == 0xBB &&
      (unsigned char)s[2] == 0xBF)
    s += 3; /* UTF-8 byte-order mark */
  char *cut = strpbrk(s, "#;");
  if (cut)
    *cut = '\0';
  while (isspace((unsigned char)*s))
    s++;
  for (char *t = s + strlen(s); t > s && isspace((unsigned char)t[-1]);)
    *--t = '\0';
  if (*s)
    p->nonblank = 1;
  if (*s == '[')
    header(p, s);
  else if (*s && !strchr(s, '='))
    fm_deck_fail(p, p->line, "expected 'key = value', a [section] header or a comment, got '%s'",
                 Q(s));
  memmove(str, s, strlen(s) + 1);
  return str;
}

/* Parse v as the value of key into *out, by the key's rule. */
static int parse_number(parser *p, int key, const char *v, double *out) {
  const char *name = fm_deck_keys[key].name;
  double x = 0.0;
  fm_numstatus ns = fm_parse_number(v, &x);
  if (ns == FM_NUM_SYNTAX) {
    fm_deck_fail(p, p->line, "'%s' expects a number%s%s, got '%s'", name,
                 fm_deck_keys[key].unit[0] ? " in " : "", fm_deck_keys[key].unit, Q(v));
    return 0;
  }
  if (ns == FM_NUM_RANGE) {
    fm_deck_fail(p, p->line, "'%s' must be a finite number, got '%s'", name, Q(v));
    return 0;
  }
  switch (fm_deck_keys[key].r) {
  case POS:
    if (!(x > 0.0)) {
      fm_deck_fail(p, p->line, "'%s' must be > 0, got %s", name, v);
      return 0;
    }
    if (x < 1e-100 || x > 1e100) {
      fm_deck_fail(p, p->line,
                   "'%s' = %s is outside the range this tool computes with (1e-100 .. 1e100)", name,
                   v);
      return 0;
    }
    break;
  case NONNEG:
    if (!(x >= 0.0)) {
      fm_deck_fail(p, p->line, "'%s' must be >= 0, got %s", name, v);
      return 0;
    }
    if (x > 1e100 || (x > 0.0 && x < 1e-100)) {
      fm_deck_fail(p, p->line,
                   "'%s' = %s is outside the range this tool computes with (0, 1e-100 .. 1e100)",
                   name, v);
      return 0;
    }
    break;
  case COUNT: {
    int mesh = key == K_ELEMENTS || key == K_SEG_ELEMENTS;
    long max = mesh ? FM_MAX_ELEMENTS : MAX_MODES;
    if (x != floor(x) || x < 1.0) {
      fm_deck_fail(p, p->line, "'%s' must be a whole number >= 1, got %s", name, v);
      return 0;
    }
    if (x > (double)max) {
      if (mesh)
        fm_deck_fail(p, p->line,
                     "'elements' = %s is too large: at most %ld (that mesh would need %.3g GB)", v,
                     max, fm_system_bytes(x) / 1e9);
      else
        fm_deck_fail(p, p->line, "'%s' = %s is too large: at most %ld", name, v, max);
      return 0;
    }
    break;
  }
  case ANY:
    if (fabs(x) > 1e100) {
      fm_deck_fail(p, p->line, "'%s' = %s is outside the range this tool computes with", name, v);
      return 0;
    }
    break;
  case WORD:
  case PATH:
    break;
  }
  *out = x;
  return 1;
}

static int handler(void *user, const char *section, const char *name, const char *value) {
  parser *p = user;
  if (p->err->status)
    return 0;
  if (!section[0]) {
    fm_deck_fail(p, p->line, "'%s' appears before any [section] header", Q(name));
    return 0;
  }
  int sec = find_section(section);
  if (sec < 0)
    return 0; /* already reported by the reader */
  int key = -1;
  for (int i = 0; i < NKEYS; i++)
    if (fm_deck_keys[i].sec == sec && strcasecmp(name, fm_deck_keys[i].name) == 0)
      key = i;
  if (key < 0) {
    char where[128] = ""; /* "[a]", "[a] or [b]", "[a], [b] or [c]" */
    int nwhere = 0, last = -1;
    for (int i = 0; i < NKEYS; i++)
      if (strcasecmp(name, fm_deck_keys[i].name) == 0) {
        if (last >= 0) {
          size_t used = strlen(where);
          snprintf(where + used, sizeof where - used, "%s[%s]", nwhere ? ", " : "",
                   fm_deck_sections[fm_deck_keys[last].sec]);
          nwhere++;
        }
        last = i;
      }
    if (last >= 0) {
      fm_deck_fail(p, p->line, "'%s' belongs in %s%s[%s], not [%s]", Q(name), where,
                   nwhere ? " or " : "", fm_deck_sections[fm_deck_keys[last].sec],
                   fm_deck_sections[sec]);
      return 0;
    }
    const char *best = NULL;
    size_t bd = 99;
    for (int i = 0; i < NKEYS; i++)
      if (fm_deck_keys[i].sec == sec && close_enough(name, fm_deck_keys[i].name) &&
          distance(name, fm_deck_keys[i].name) < bd) {
        bd = distance(name, fm_deck_keys[i].name);
        best = fm_deck_keys[i].name;
      }
    if (best)
      fm_deck_fail(p, p->line, "unknown key '%s' in [%s]; did you mean '%s'?", Q(name),
                   fm_deck_sections[sec], best);
    else {
      char list[256] = "";
      for (int i = 0; i < NKEYS; i++)
        if (fm_deck_keys[i].sec == sec) {
          strncat(list, list[0] ? ", " : "", sizeof list - strlen(list) - 1);
          strncat(list, fm_deck_keys[i].name, sizeof list - strlen(list) - 1);
        }
      fm_deck_fail(p, p->line, "unknown key '%s' in [%s]; known keys: %s", Q(name),
                   fm_deck_sections[sec], list);
    }
    return 0;
  }
  int *key_line = p->key_line; /* where this section's keys go */
  double *val = p->val;
  if (repeatable(sec)) {
    int n = sec == SEC_SEGMENT ? p->nseg : p->npt;
    if (n < 1)
      return 0; /* its header was refused */
    instance *in = &(sec == SEC_SEGMENT ? p->seg : p->pt)[n - 1];
    key_line = in->key_line;
    val = in->val;
  }
  if (key_line[key]) {
    fm_deck_fail(p, p->line, "duplicate key '%s' in [%s] (first set at line %d)",
                 fm_deck_keys[key].name, fm_deck_sections[sec], key_line[key]);
    return 0;
  }
  key_line[key] = p->line;
  if (!value[0]) {
    fm_deck_fail(p, p->line, "'%s' has no value", fm_deck_keys[key].name);
    return 0;
  }
  if (fm_deck_keys[key].r == WORD) {
    const char *w = fm_deck_keys[key].unit;
    size_t lv = strlen(value);
    for (const char *q = w; *q;) {
      size_t l = strcspn(q, "|");
      if (l == lv && strncasecmp(q, value, l) == 0) {
        snprintf(p->word[key], sizeof p->word[key], "%s", value);
        for (char *c = p->word[key]; *c; c++)
          *c = (char)tolower((unsigned char)*c);
        return 1;
      }
      q += l + (q[l] == '|');
    }
    char list[128] = ""; /* "a, b or c" */
    for (const char *q = w; *q;) {
      size_t l = strcspn(q, "|");
      const char *sep = list[0] ? (q[l] ? ", " : " or ") : "";
      size_t used = strlen(list);
      snprintf(list + used, sizeof list - used, "%s%.*s", sep, (int)l, q);
      q += l + (q[l] == '|');
    }
    fm_deck_fail(p, p->line, "'%s' must be %s, got '%s'", fm_deck_keys[key].name, list, Q(value));
    return 0;
  }
  if (fm_deck_keys[key].r == PATH) {
    if (!fm_printable(value)) { /* it is named in the table's messages */
      fm_deck_fail(p, p->line,
                   "'%s' = '%s' has control characters or invalid UTF-8: not a file name "
                   "this tool accepts",
                   fm_deck_keys[key].name, Q(value));
      return 0;
    }
    char *dst = key == K_MOT_TORQUE ? p->torque : p->table;
    if (strlen(value) >= sizeof p->table) {
      fm_deck_fail(p, p->line, "'%s' is longer than %zu characters", fm_deck_keys[key].name,
                   sizeof p->table - 1);
      return 0;
    }
    snprintf(dst, sizeof p->table, "%s", value);
    return 1;
  }
  return parse_number(p, key, value, &val[key]);
}

/* The deck line fm_link_check's message is about: it names "segment N",
 * "point N", the hub, the payload or the cable (fm_link.h). */
static int link_item_line(const parser *p, const fm_deck *d, const char *msg) {
  int i, line = 0;
  if (sscanf(msg, "segment %d", &i) == 1 && i >= 1 && i <= d->link.nseg)
    line = d->line_segment[i - 1];
  else if (sscanf(msg, "point %d", &i) == 1 && i >= 1 && i <= d->link.npts)
    line = d->line_point[i - 1];
  else if (!strncmp(msg, "hub", 3))
    line = p->sec_line[SEC_HUB];
  else if (!strncmp(msg, "payload", 7))
    line = p->sec_line[SEC_PAYLOAD];
  else if (!strncmp(msg, "cable", 5))
    line = p->sec_line[SEC_CABLE];
  return line ? line : d->line_segment[0];
}

/* Whole-deck rules, in order: the link, its payload and cables, the transient
 * sections, the points, the hub, the drive; then the checks of the model. */
static fm_status finish(parser *p, fm_deck *d, int last) {
  if (!p->nonblank)
    return fm_deck_fail(p, last > 0 ? last : 1,
                        "empty deck: expected a [link] section with length, "
                        "EI and rho (see README, \"Deck reference\")");
  fm_model *m = &d->model;
  fm_link *l = &d->link;
  d->sim = fm_sim_opts_default();
  fm_status st;
  if ((st = fm_deck_link(p, d, last)) || (st = fm_deck_payload(p, d)) ||
      (st = fm_deck_cable(p, d)) || (st = fm_deck_sim(p, d)) || (st = fm_deck_points(p, d)) ||
      (st = fm_deck_hub(p, d)) || (st = fm_deck_drive(p, d)))
    return st;
  int ls = d->line_segment[0];
  int flexible = 0;
  for (int i = 0; i < l->nseg; i++)
    flexible |= isfinite(l->seg[i].ea);
  d->extended =
      p->nseg > 0 || p->npt > 0 || d->line_hub || d->line_offset || flexible || l->t0 > 0.0;
  if (m->modes > 2 * m->elements) {
    int ml = p->key_line[K_MODES] ? p->key_line[K_MODES] : p->key_line[K_ELEMENTS];
    return fm_deck_fail(p, ml ? ml : ls, "%d modes asked of %ld elements, which have only %ld DOFs",
                        m->modes, m->elements, 2 * m->elements);
  }
  /* derived values, e.g. EI underflowing to 0: a paper deck in the paper's words */
  fm_error e2 = {0};
  if (!d->extended && fm_model_check(m, &e2))
    return fm_deck_fail(p, ls, "%s", e2.msg);
  if (fm_link_check(l, &e2))
    return fm_deck_fail(p, link_item_line(p, d, e2.msg), "%s", e2.msg);
  if (fm_model_check(m, &e2))
    return fm_deck_fail(p, ls, "%s", e2.msg);
  return FM_OK;
}

/* Parse an open stream named name (for messages) into deck. */
static fm_status parse_stream(FILE *f, const char *name, fm_deck *deck, fm_error *err) {
  parser p = {0};
  snprintf(deck->path, sizeof deck->path, "%s", name);
  p.path = deck->path;
  p.err = err;
  p.f = f;
  int rc = ini_parse_stream(reader, &p, handler, &p);
  if (err->status)
    return err->status;
  if (ferror(f))
    return fm_fail(err, FM_EINPUT, "%s: read error", deck->path);
  if (rc == -2)
    return fm_fail(err, FM_ESYS, "%s: out of memory reading the deck", deck->path);
  if (rc != 0)
    return fm_deck_fail(&p, rc, "expected 'key = value', a [section] header or a comment");
  return finish(&p, deck, p.line);
}

static void deck_init(fm_deck *deck) {
  memset(deck, 0, sizeof *deck);
  deck->model = fm_model_default();
}

fm_status fm_deck_read(const char *path, fm_deck *deck, fm_error *err) {
  deck_init(deck);
  if (strcmp(path, "-") == 0)
    return parse_stream(stdin, "<stdin>", deck, err);
  struct stat sb;
  if (stat(path, &sb) != 0)
    return fm_fail(err, FM_EINPUT, "%s: cannot read deck: %s", path, strerror(errno));
  if (S_ISDIR(sb.st_mode))
    return fm_fail(err, FM_EINPUT, "%s: is a directory, expected a deck file", path);
  FILE *f = fopen(path, "r");
  if (!f)
    return fm_fail(err, FM_EINPUT, "%s: cannot read deck: %s", path, strerror(errno));
  fm_status st = parse_stream(f, path, deck, err);
  fclose(f);
  return st;
}

fm_status fm_deck_read_mem(const char *name, const char *buf, size_t len, fm_deck *deck,
                           fm_error *err) {
  deck_init(deck);
  /* fmemopen refuses an empty buffer: read an empty stream instead */
  FILE *f = len ? fmemopen((void *)buf, len, "r") : fopen("/dev/null", "r");
  if (!f)
    return fm_fail(err, FM_ESYS, "%s: cannot open the deck buffer: %s", name, strerror(errno));
  fm_status st = parse_stream(f, name, deck, err);
  fclose(f);
  return st;
}

/*
 * deck.c -- read an INI deck into an fm_deck (fm_io.h).
 *
 * libinih does the INI grammar; we feed it through our own line reader
 * (ini_parse_stream), which gives us what the library does not: the current
 * line number for every message, comments after '#' or ';' anywhere on a line,
 * no continuation lines (leading blanks are dropped), refusal of NUL bytes and
 * over-long lines, and section headers as they appear (duplicate or unknown
 * sections, even empty ones).  Values are checked as they are read; what needs
 * the whole deck (required keys, the two property forms, points against the
 * length, the hub's type) is checked at the end.  [segment] and [point] repeat:
 * each keeps its own keys (instance); every other section appears once.  The
 * result is both the paper's fm_model and the extended fm_link (fm_link.h).
 */
#include "fm_io.h"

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

enum {
  SEC_LINK, SEC_PAYLOAD, SEC_CABLE, SEC_MESH, SEC_ANALYSIS, SEC_MOTION, SEC_DAMPING,
  SEC_SIMULATE, SEC_SEGMENT, SEC_POINT, SEC_HUB, SEC_CONTROL, SEC_MOTOR, NSEC
};
static const char *const SECTIONS[NSEC] = {"link",     "payload", "cable",   "mesh",
                                           "analysis", "motion",  "damping", "simulate",
                                           "segment",  "point",   "hub",     "control",
                                           "motor"};
/* [segment] and [point] may repeat: each one is an instance (parser.seg, .pt). */
static int repeatable(int sec) {
  return sec == SEC_SEGMENT || sec == SEC_POINT;
}

/* POS: > 0; NONNEG: >= 0; ANY: any finite number; COUNT: whole >= 1; WORD:
 * one of the words listed in the key's unit field ("a|b|c"); PATH: a file name */
typedef enum { POS, NONNEG, COUNT, WORD, ANY, PATH } rule;
/* The beam keys of [link] (K_LENGTH ..) and of [segment] (K_SEG_LENGTH ..)
 * are in the same order, so one routine reads either (beam_props). */
enum {
  K_LENGTH, K_EI, K_RHO, K_E, K_DENSITY, K_WIDTH, K_THICK, K_EA, K_AXIAL, K_MASS, K_INERTIA,
  K_OFFX, K_OFFY, K_K, K_D, K_ELEMENTS, K_MODES, K_TOL, K_SOLVER, K_PRETENSION, K_PROFILE,
  K_ANGLE, K_START, K_DURATION, K_TABLE, K_ALPHA_M, K_BETA_K, K_RATIO, K_T_END, K_DT, K_HHT,
  K_BASIS, K_RESOLVE, K_CENTRIFUGAL, K_W0, K_EVERY, K_SETTLE, K_COMPRESSION, K_RTOL,
  K_SEG_LENGTH, K_SEG_EI, K_SEG_RHO, K_SEG_E, K_SEG_DENSITY, K_SEG_WIDTH, K_SEG_THICK, K_SEG_EA,
  K_SEG_ELEMENTS, K_PT_X, K_PT_MASS, K_PT_INERTIA, K_PT_K, K_HUB_TYPE, K_HUB_KT, K_HUB_JM,
  K_HUB_FRICTION, K_CTL_KP, K_CTL_KD, K_CTL_KI, K_CTL_KW, K_MOT_LIMIT, K_MOT_TORQUE, NKEYS
};
static const struct {
  int sec;
  const char *name;
  rule r;
  const char *unit;
} KEYS[NKEYS] = {
    [K_LENGTH] = {SEC_LINK, "length", POS, "m"},
    [K_EI] = {SEC_LINK, "EI", POS, "N m^2"},
    [K_RHO] = {SEC_LINK, "rho", POS, "kg/m"},
    [K_E] = {SEC_LINK, "E", POS, "Pa"},
    [K_DENSITY] = {SEC_LINK, "density", POS, "kg/m^3"},
    [K_WIDTH] = {SEC_LINK, "width", POS, "m"},
    [K_THICK] = {SEC_LINK, "thickness", POS, "m"},
    [K_EA] = {SEC_LINK, "EA", POS, "N"},
    [K_AXIAL] = {SEC_LINK, "axial", WORD, "rigid|flexible"},
    [K_MASS] = {SEC_PAYLOAD, "mass", NONNEG, "kg"},
    [K_INERTIA] = {SEC_PAYLOAD, "inertia", NONNEG, "kg m^2"},
    [K_OFFX] = {SEC_PAYLOAD, "offset_x", ANY, "m"},
    [K_OFFY] = {SEC_PAYLOAD, "offset_y", ANY, "m"},
    [K_K] = {SEC_CABLE, "k", POS, "N/m"},
    [K_D] = {SEC_CABLE, "D", POS, "m"},
    [K_ELEMENTS] = {SEC_MESH, "elements", COUNT, ""},
    [K_MODES] = {SEC_ANALYSIS, "modes", COUNT, ""},
    [K_TOL] = {SEC_ANALYSIS, "tolerance", POS, ""},
    [K_SOLVER] = {SEC_ANALYSIS, "solver", WORD, "auto|dense|sparse"},
    [K_PRETENSION] = {SEC_CABLE, "pretension", NONNEG, "N"},
    [K_PROFILE] = {SEC_MOTION, "profile", WORD, "quintic|cycloidal|table|hold"},
    [K_ANGLE] = {SEC_MOTION, "angle", ANY, "degrees"},
    [K_START] = {SEC_MOTION, "start", NONNEG, "s"},
    [K_DURATION] = {SEC_MOTION, "duration", POS, "s"},
    [K_TABLE] = {SEC_MOTION, "table", PATH, ""},
    [K_ALPHA_M] = {SEC_DAMPING, "alpha_m", NONNEG, "1/s"},
    [K_BETA_K] = {SEC_DAMPING, "beta_k", NONNEG, "s"},
    [K_RATIO] = {SEC_DAMPING, "ratio", NONNEG, ""},
    [K_T_END] = {SEC_SIMULATE, "t_end", POS, "s"},
    [K_DT] = {SEC_SIMULATE, "dt", POS, "s"},
    [K_HHT] = {SEC_SIMULATE, "alpha", ANY, ""},
    [K_BASIS] = {SEC_SIMULATE, "basis", COUNT, "modes"},
    [K_RESOLVE] = {SEC_SIMULATE, "resolve_modes", COUNT, "modes"},
    [K_CENTRIFUGAL] = {SEC_SIMULATE, "centrifugal", WORD, "yes|no"},
    [K_W0] = {SEC_SIMULATE, "initial_tip", ANY, "m"},
    [K_EVERY] = {SEC_SIMULATE, "every", COUNT, "steps"},
    [K_SETTLE] = {SEC_SIMULATE, "settle_tol", POS, "m"},
    [K_COMPRESSION] = {SEC_SIMULATE, "compression", WORD, "on|off"},
    [K_RTOL] = {SEC_SIMULATE, "rtol", POS, ""},
    [K_SEG_LENGTH] = {SEC_SEGMENT, "length", POS, "m"},
    [K_SEG_EI] = {SEC_SEGMENT, "EI", POS, "N m^2"},
    [K_SEG_RHO] = {SEC_SEGMENT, "rho", POS, "kg/m"},
    [K_SEG_E] = {SEC_SEGMENT, "E", POS, "Pa"},
    [K_SEG_DENSITY] = {SEC_SEGMENT, "density", POS, "kg/m^3"},
    [K_SEG_WIDTH] = {SEC_SEGMENT, "width", POS, "m"},
    [K_SEG_THICK] = {SEC_SEGMENT, "thickness", POS, "m"},
    [K_SEG_EA] = {SEC_SEGMENT, "EA", POS, "N"},
    [K_SEG_ELEMENTS] = {SEC_SEGMENT, "elements", COUNT, ""},
    [K_PT_X] = {SEC_POINT, "x", POS, "m"},
    [K_PT_MASS] = {SEC_POINT, "mass", NONNEG, "kg"},
    [K_PT_INERTIA] = {SEC_POINT, "inertia", NONNEG, "kg m^2"},
    [K_PT_K] = {SEC_POINT, "k", NONNEG, "N/m"},
    [K_HUB_TYPE] = {SEC_HUB, "type", WORD, "clamped|compliant|free"},
    [K_HUB_KT] = {SEC_HUB, "kt", POS, "N m/rad"},
    [K_HUB_JM] = {SEC_HUB, "jm", NONNEG, "kg m^2"},
    [K_HUB_FRICTION] = {SEC_HUB, "friction", NONNEG, "N m s/rad"},
    [K_CTL_KP] = {SEC_CONTROL, "kp", POS, "N m/rad"},
    [K_CTL_KD] = {SEC_CONTROL, "kd", NONNEG, "N m s/rad"},
    [K_CTL_KI] = {SEC_CONTROL, "ki", NONNEG, "N m/(rad s)"},
    [K_CTL_KW] = {SEC_CONTROL, "tip_gain", ANY, "N m/m"},
    [K_MOT_LIMIT] = {SEC_MOTOR, "torque_limit", POS, "N m"},
    [K_MOT_TORQUE] = {SEC_MOTOR, "torque", PATH, ""},
};
#define MAX_MODES 100000L

/* The keys of one [segment] or [point] (only that section's entries used). */
typedef struct {
  int line;            /* its header line */
  int key_line[NKEYS]; /* line each key was set on, 0 if absent */
  double val[NKEYS];
} instance;

typedef struct {
  FILE *f;
  const char *path;
  fm_error *err;
  int line;                /* line most recently handed to libinih */
  int sec_line[NSEC];      /* header line of each section, 0 if absent */
  int key_line[NKEYS];     /* line each key was set on, 0 if absent */
  double val[NKEYS];
  char word[NKEYS][16];     /* WORD keys' values */
  char table[4096];         /* [motion] table as written */
  char torque[4096];        /* [motor] torque as written */
  long bytes;              /* bytes read so far */
  int nonblank;            /* any non-comment content seen */
  int nseg, npt;           /* [segment] and [point] sections so far */
  instance seg[FM_MAX_SEGMENTS], pt[FM_MAX_POINTS];
} parser;

static fm_status perr(parser *p, int line, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static fm_status perr(parser *p, int line, const char *fmt, ...) {
  char msg[768];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  if (line > 0)
    return fm_fail(p->err, FM_EINPUT, "%s:%d: %s", p->path, line, msg);
  return fm_fail(p->err, FM_EINPUT, "%s: %s", p->path, msg);
}

/* A user's text in a message (fm_quote): control bytes and invalid UTF-8
 * escaped, long text cut.  A compound literal: valid to the end of the
 * enclosing block, so use it as a perr argument. */
#define Q(s) fm_quote((char[FM_QUOTE_SIZE]){0}, FM_QUOTE_SIZE, (s))
/* A number in the fewest digits that tell it apart (fm_shortest), likewise. */
#define G(x) fm_shortest((char[32]){0}, 32, (x))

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
    if (strcasecmp(name, SECTIONS[i]) == 0)
      return i;
  return -1;
}

static void known_sections(char *buf, size_t n) {
  buf[0] = '\0';
  for (int i = 0; i < NSEC; i++) {
    strncat(buf, i ? ", [" : "[", n - strlen(buf) - 1);
    strncat(buf, SECTIONS[i], n - strlen(buf) - 1);
    strncat(buf, "]", n - strlen(buf) - 1);
  }
}

static void unknown_section(parser *p, const char *name) {
  char list[256];
  known_sections(list, sizeof list);
  for (int i = 0; i < NSEC; i++)
    if (close_enough(name, SECTIONS[i])) {
      perr(p, p->line, "unknown section [%s]; did you mean [%s]?", Q(name), SECTIONS[i]);
      return;
    }
  perr(p, p->line, "unknown section [%s]; expected one of %s", Q(name), list);
}

/* A section header line, already stripped: record it, refuse repeats. */
static void header(parser *p, char *s) {
  char *end = strchr(s, ']');
  if (!end) {
    perr(p, p->line, "section header without closing ']'");
    return;
  }
  *end = '\0';
  for (char *t = end + 1; *t; t++)
    if (!isspace((unsigned char)*t)) {
      perr(p, p->line, "unexpected text after section header [%s]", Q(s + 1));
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
      perr(p, p->line, "more than %d [%s] sections", max, SECTIONS[sec]);
    else
      (sec == SEC_SEGMENT ? p->seg : p->pt)[(*n)++].line = p->line;
    if (!p->sec_line[sec])
      p->sec_line[sec] = p->line;
  } else if (p->sec_line[sec])
    perr(p, p->line, "duplicate section [%s] (first at line %d)", SECTIONS[sec],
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
      perr(p, p->line + 1, "the deck is larger than %d bytes: this is not a deck",
           FM_DECK_MAX_BYTES);
      return NULL;
    }
    if (c == '\n')
      break;
    if (c == '\0') {
      perr(p, p->line + 1, "binary data (NUL byte): this is not a text deck");
      return NULL;
    }
    if (n == num - 1) {
      perr(p, p->line + 1, "line longer than %d characters", num - 1);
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
    perr(p, p->line, "expected 'key = value', a [section] header or a comment, got '%s'", Q(s));
  memmove(str, s, strlen(s) + 1);
  return str;
}

/* Parse v as the value of key into *out, by the key's rule. */
static int parse_number(parser *p, int key, const char *v, double *out) {
  const char *name = KEYS[key].name;
  double x = 0.0;
  fm_numstatus ns = fm_parse_number(v, &x);
  if (ns == FM_NUM_SYNTAX) {
    perr(p, p->line, "'%s' expects a number%s%s, got '%s'", name,
         KEYS[key].unit[0] ? " in " : "", KEYS[key].unit, Q(v));
    return 0;
  }
  if (ns == FM_NUM_RANGE) {
    perr(p, p->line, "'%s' must be a finite number, got '%s'", name, Q(v));
    return 0;
  }
  switch (KEYS[key].r) {
  case POS:
    if (!(x > 0.0)) {
      perr(p, p->line, "'%s' must be > 0, got %s", name, v);
      return 0;
    }
    if (x < 1e-100 || x > 1e100) {
      perr(p, p->line, "'%s' = %s is outside the range this tool computes with (1e-100 .. 1e100)",
           name, v);
      return 0;
    }
    break;
  case NONNEG:
    if (!(x >= 0.0)) {
      perr(p, p->line, "'%s' must be >= 0, got %s", name, v);
      return 0;
    }
    if (x > 1e100 || (x > 0.0 && x < 1e-100)) {
      perr(p, p->line, "'%s' = %s is outside the range this tool computes with (0, 1e-100 .. 1e100)",
           name, v);
      return 0;
    }
    break;
  case COUNT: {
    int mesh = key == K_ELEMENTS || key == K_SEG_ELEMENTS;
    long max = mesh ? FM_MAX_ELEMENTS : MAX_MODES;
    if (x != floor(x) || x < 1.0) {
      perr(p, p->line, "'%s' must be a whole number >= 1, got %s", name, v);
      return 0;
    }
    if (x > (double)max) {
      if (mesh)
        perr(p, p->line, "'elements' = %s is too large: at most %ld (that mesh would need %.3g GB)",
             v, max, fm_system_bytes(x) / 1e9);
      else
        perr(p, p->line, "'%s' = %s is too large: at most %ld", name, v, max);
      return 0;
    }
    break;
  }
  case ANY:
    if (fabs(x) > 1e100) {
      perr(p, p->line, "'%s' = %s is outside the range this tool computes with", name, v);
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
    perr(p, p->line, "'%s' appears before any [section] header", Q(name));
    return 0;
  }
  int sec = find_section(section);
  if (sec < 0)
    return 0; /* already reported by the reader */
  int key = -1;
  for (int i = 0; i < NKEYS; i++)
    if (KEYS[i].sec == sec && strcasecmp(name, KEYS[i].name) == 0)
      key = i;
  if (key < 0) {
    char where[128] = ""; /* "[a]", "[a] or [b]", "[a], [b] or [c]" */
    int nwhere = 0, last = -1;
    for (int i = 0; i < NKEYS; i++)
      if (strcasecmp(name, KEYS[i].name) == 0) {
        if (last >= 0) {
          size_t used = strlen(where);
          snprintf(where + used, sizeof where - used, "%s[%s]", nwhere ? ", " : "",
                   SECTIONS[KEYS[last].sec]);
          nwhere++;
        }
        last = i;
      }
    if (last >= 0) {
      perr(p, p->line, "'%s' belongs in %s%s[%s], not [%s]", Q(name), where, nwhere ? " or " : "",
           SECTIONS[KEYS[last].sec], SECTIONS[sec]);
      return 0;
    }
    const char *best = NULL;
    size_t bd = 99;
    for (int i = 0; i < NKEYS; i++)
      if (KEYS[i].sec == sec && close_enough(name, KEYS[i].name) &&
          distance(name, KEYS[i].name) < bd) {
        bd = distance(name, KEYS[i].name);
        best = KEYS[i].name;
      }
    if (best)
      perr(p, p->line, "unknown key '%s' in [%s]; did you mean '%s'?", Q(name), SECTIONS[sec],
           best);
    else {
      char list[256] = "";
      for (int i = 0; i < NKEYS; i++)
        if (KEYS[i].sec == sec) {
          strncat(list, list[0] ? ", " : "", sizeof list - strlen(list) - 1);
          strncat(list, KEYS[i].name, sizeof list - strlen(list) - 1);
        }
      perr(p, p->line, "unknown key '%s' in [%s]; known keys: %s", Q(name), SECTIONS[sec], list);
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
    perr(p, p->line, "duplicate key '%s' in [%s] (first set at line %d)", KEYS[key].name,
         SECTIONS[sec], key_line[key]);
    return 0;
  }
  key_line[key] = p->line;
  if (!value[0]) {
    perr(p, p->line, "'%s' has no value", KEYS[key].name);
    return 0;
  }
  if (KEYS[key].r == WORD) {
    const char *w = KEYS[key].unit;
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
    perr(p, p->line, "'%s' must be %s, got '%s'", KEYS[key].name, list, Q(value));
    return 0;
  }
  if (KEYS[key].r == PATH) {
    if (!fm_printable(value)) { /* it is named in the table's messages */
      perr(p, p->line, "'%s' = '%s' has control characters or invalid UTF-8: not a file name "
           "this tool accepts", KEYS[key].name, Q(value));
      return 0;
    }
    char *dst = key == K_MOT_TORQUE ? p->torque : p->table;
    if (strlen(value) >= sizeof p->table) {
      perr(p, p->line, "'%s' is longer than %zu characters", KEYS[key].name,
           sizeof p->table - 1);
      return 0;
    }
    snprintf(dst, sizeof p->table, "%s", value);
    return 1;
  }
  return parse_number(p, key, value, &val[key]);
}

/* The transient sections: fill d->sim, check what one key alone cannot. */
static fm_status finish_sim(parser *p, fm_deck *d) {
  fm_sim_opts *o = &d->sim;
  *o = fm_sim_opts_default();
  o->t_end = p->key_line[K_T_END] ? p->val[K_T_END] : 0.0;
  if (p->key_line[K_PRETENSION]) {
    if (!p->sec_line[SEC_CABLE] || !p->key_line[K_K])
      return perr(p, p->key_line[K_PRETENSION], "'pretension' needs the cable's k and D");
    o->t0 = p->val[K_PRETENSION];
    double l0 = hypot(d->model.length, p->val[K_D]);
    if (p->key_line[K_D] && o->t0 >= p->val[K_K] * l0)
      return perr(p, p->key_line[K_PRETENSION],
                  "'pretension' = %s N stretches each cable by more than its own length "
                  "(k l0 = %s N)",
                  G(o->t0), G(p->val[K_K] * l0));
  }
  d->line_pretension = p->key_line[K_PRETENSION];
  const char *prof = p->word[K_PROFILE];
  fm_motion *mo = &o->motion;
  if (!strcmp(prof, "cycloidal"))
    mo->profile = FM_PROFILE_CYCLOIDAL;
  else if (!strcmp(prof, "table"))
    mo->profile = FM_PROFILE_TABLE;
  else if (!strcmp(prof, "hold"))
    mo->profile = FM_PROFILE_HOLD;
  if (p->key_line[K_ANGLE])
    mo->angle = p->val[K_ANGLE] * FM_PI / 180.0;
  if (p->key_line[K_START])
    mo->start = p->val[K_START];
  if (p->key_line[K_DURATION])
    mo->duration = p->val[K_DURATION];
  d->line_duration = p->key_line[K_DURATION];
  if (mo->profile == FM_PROFILE_TABLE) {
    if (!p->key_line[K_TABLE])
      return perr(p, p->key_line[K_PROFILE], "profile = table needs 'table = FILE.csv' "
                                             "(columns t in s, theta in degrees)");
    for (int k = K_ANGLE; k <= K_DURATION; k++)
      if (p->key_line[k])
        return perr(p, p->key_line[k], "'%s' does not apply to profile = table (the table "
                                       "gives the motion)", KEYS[k].name);
    /* relative to the deck's directory */
    const char *slash = strrchr(d->path, '/');
    if (p->table[0] == '/' || !slash || !strcmp(d->path, "<stdin>"))
      snprintf(d->motion_table, sizeof d->motion_table, "%s", p->table);
    else if (snprintf(d->motion_table, sizeof d->motion_table, "%.*s/%s",
                      (int)(slash - d->path), d->path, p->table) >= (int)sizeof d->motion_table)
      return perr(p, p->key_line[K_TABLE], "the table's path is too long");
    d->line_table = p->key_line[K_TABLE];
  } else if (p->key_line[K_TABLE])
    return perr(p, p->key_line[K_TABLE], "'table' needs profile = table");
  if (mo->profile == FM_PROFILE_HOLD)
    for (int k = K_ANGLE; k <= K_DURATION; k++)
      if (p->key_line[k])
        return perr(p, p->key_line[k], "'%s' does not apply to profile = hold", KEYS[k].name);
  o->ray_a = p->val[K_ALPHA_M];
  o->ray_b = p->val[K_BETA_K];
  if (p->key_line[K_RATIO]) {
    if (p->val[K_RATIO] >= 1.0)
      return perr(p, p->key_line[K_RATIO], "'ratio' is a damping ratio: it must be < 1, got %s",
                  G(p->val[K_RATIO]));
    o->zeta = p->val[K_RATIO];
  }
  if (p->key_line[K_DT])
    o->dt = p->val[K_DT];
  if (p->key_line[K_RTOL]) {
    if (!(p->val[K_RTOL] < 1.0))
      return perr(p, p->key_line[K_RTOL],
                  "'rtol' is a relative rms error of the history: it must lie in (0, 1), got %s",
                  G(p->val[K_RTOL]));
    if (p->key_line[K_DT])
      return perr(p, p->key_line[K_RTOL],
                  "'rtol' chooses the time step, 'dt' (line %d) fixes it: give one of them",
                  p->key_line[K_DT]);
    o->rtol = p->val[K_RTOL];
  }
  if (p->key_line[K_HHT]) {
    double a = p->val[K_HHT];
    if (!(a >= -1.0 / 3.0 && a <= 0.0))
      return perr(p, p->key_line[K_HHT], "'alpha' (HHT) must lie in [-1/3, 0], got %s", G(a));
    o->hht_alpha = a;
  }
  if (p->key_line[K_BASIS]) {
    o->basis = (int)p->val[K_BASIS];
    long nd = 2 * d->model.elements;
    if (o->basis > 400 || o->basis > nd)
      return perr(p, p->key_line[K_BASIS], "'basis' = %d modes: at most %ld (and 400)",
                  o->basis, nd);
  }
  if (o->zeta > 0.0 && !o->basis)
    return perr(p, p->key_line[K_RATIO],
                "modal damping 'ratio' needs a modal basis ([simulate] basis = number of "
                "modes); the full FE model takes Rayleigh damping (alpha_m, beta_k)");
  if (p->key_line[K_RESOLVE]) {
    o->resolve_modes = (int)p->val[K_RESOLVE];
    if (o->resolve_modes > 400)
      return perr(p, p->key_line[K_RESOLVE], "'resolve_modes' must be at most 400");
  }
  o->centrifugal = !strcmp(p->word[K_CENTRIFUGAL], "yes");
  if (p->key_line[K_W0]) {
    o->w0 = p->val[K_W0];
    if (fabs(o->w0) > 0.1 * d->model.length)
      return perr(p, p->key_line[K_W0],
                  "'initial_tip' = %s m is beyond 10 %% of the link length (%s m): this is a "
                  "small-deflection model",
                  G(o->w0), G(0.1 * d->model.length));
  }
  if (p->key_line[K_EVERY]) {
    if (p->val[K_EVERY] > 1e9)
      return perr(p, p->key_line[K_EVERY], "'every' is too large");
    o->every = (int)p->val[K_EVERY];
  }
  if (p->key_line[K_SETTLE])
    o->settle_tol = p->val[K_SETTLE];
  /* the cables' compression of the link (--compression overrides); absent: on
   * with a pre-tension, off without (fm_sim_opts) */
  if (p->key_line[K_COMPRESSION])
    o->compression = !strcmp(p->word[K_COMPRESSION], "on");
  return FM_OK;
}

/* One beam's properties, from [link] (k0 = K_LENGTH, kl and val the
 * parser's) or from one [segment] (k0 = K_SEG_LENGTH, its instance's): the
 * length and one of the two property forms.  what names the section in
 * messages, hl is its header line; *mat = 1 for the material form. */
static fm_status beam_props(parser *p, const int *kl, const double *val, int k0, const char *what,
                            int hl, fm_segment *s, int *mat) {
  if (!kl[k0])
    return perr(p, hl, "%s needs 'length' (m)", what);
  int ei = k0 + (K_EI - K_LENGTH), rho = k0 + (K_RHO - K_LENGTH), mat_line = 0;
  int direct = kl[ei] || kl[rho];
  for (int i = K_E; i <= K_THICK && !mat_line; i++)
    mat_line = kl[k0 + (i - K_LENGTH)];
  if (direct && mat_line)
    return perr(p, mat_line,
                "give either EI and rho, or E, density, width and thickness, not both");
  if (!direct && !mat_line)
    return perr(p, hl, "%s needs EI and rho, or E, density, width and thickness", what);
  s->length = val[k0];
  *mat = !direct;
  if (direct) {
    if (!kl[ei])
      return perr(p, hl, "%s has 'rho' but not 'EI' (N m^2)", what);
    if (!kl[rho])
      return perr(p, hl, "%s has 'EI' but not 'rho' (kg/m)", what);
    s->ei = val[ei];
    s->rho = val[rho];
    return FM_OK;
  }
  for (int i = K_E; i <= K_THICK; i++)
    if (!kl[k0 + (i - K_LENGTH)])
      return perr(p, hl, "%s material form needs '%s' (%s) too", what, KEYS[i].name, KEYS[i].unit);
  double e = val[k0 + (K_E - K_LENGTH)], w = val[k0 + (K_WIDTH - K_LENGTH)];
  double t = val[k0 + (K_THICK - K_LENGTH)];
  s->ei = e * w * pow(t, 3) / 12.0;
  s->rho = val[k0 + (K_DENSITY - K_LENGTH)] * w * t;
  return FM_OK;
}

/* The beam's axial stiffness, N, into s->ea: ea given on line ea_line (its
 * own 'EA', or the [link]'s for a single segment), else E width thickness
 * under [link] axial = flexible (material form, val/k0 as for beam_props),
 * else INFINITY (axially rigid, the paper). */
static fm_status beam_axial(parser *p, int ea_line, double ea, const double *val, int k0, int mat,
                            const char *what, int hl, fm_segment *s) {
  const char *axial = p->word[K_AXIAL];
  int al = p->key_line[K_AXIAL];
  if (ea_line) {
    if (!strcmp(axial, "rigid"))
      return perr(p, ea_line,
                  "'EA' makes the link axially flexible, but [link] has axial = rigid (line %d)",
                  al);
    s->ea = ea;
    return FM_OK;
  }
  s->ea = INFINITY;
  if (strcmp(axial, "flexible") != 0)
    return FM_OK;
  if (!mat) {
    if (k0 == K_LENGTH)
      return perr(p, al,
                  "axial = flexible needs [link] 'EA' (N) or the material form (E, density, "
                  "width, thickness)");
    return perr(p, hl,
                "%s needs 'EA' (N) or the material form (E, density, width, thickness): [link] "
                "axial = flexible (line %d)",
                what, al);
  }
  s->ea =
      val[k0 + (K_E - K_LENGTH)] * val[k0 + (K_WIDTH - K_LENGTH)] * val[k0 + (K_THICK - K_LENGTH)];
  if (!(isfinite(s->ea) && s->ea > 0.0))
    return perr(p, hl,
                "%s: EA = E width thickness = %s N is outside the range this tool "
                "computes with",
                what, G(s->ea));
  return FM_OK;
}

/* The paper's form: the whole link in [link]. */
static fm_status finish_link_beam(parser *p, fm_deck *d, int last) {
  int ls = p->sec_line[SEC_LINK], mat;
  if (!ls)
    return perr(p, last, "missing required section [link] (or [segment] sections)");
  fm_segment *s = &d->link.seg[0];
  fm_status st = beam_props(p, p->key_line, p->val, K_LENGTH, "[link]", ls, s, &mat);
  if (!st)
    st = beam_axial(p, p->key_line[K_EA], p->val[K_EA], p->val, K_LENGTH, mat, "[link]", ls, s);
  if (st)
    return st;
  if (mat) {
    d->from_material = 1;
    d->e = p->val[K_E];
    d->density = p->val[K_DENSITY];
    d->width = p->val[K_WIDTH];
    d->thickness = p->val[K_THICK];
  }
  s->elements = d->model.elements;
  d->link.nseg = 1;
  d->line_segment[0] = ls;
  d->model.length = s->length;
  d->model.ei = s->ei;
  d->model.rho = s->rho;
  return FM_OK;
}

/* The link as [segment]s from the root; [link] may then hold only axial
 * (and EA for a single segment). */
static fm_status finish_segments(parser *p, fm_deck *d) {
  int bad = -1; /* the first beam key the [link] gives */
  for (int i = K_LENGTH; i <= K_THICK; i++)
    if (p->key_line[i] && (bad < 0 || p->key_line[i] < p->key_line[bad]))
      bad = i;
  if (bad >= 0)
    return perr(p, p->key_line[bad],
                "'%s' in [link] and [segment] sections: describe the link either in [link] or "
                "in [segment]s (then [link] may hold only 'axial')",
                KEYS[bad].name);
  if (p->key_line[K_EA] && p->nseg > 1)
    return perr(p, p->key_line[K_EA],
                "[link] 'EA' applies to a link of one segment; with %d [segment]s give 'EA' in "
                "each",
                p->nseg);
  long total = 0;
  for (int i = 0; i < p->nseg; i++) {
    const instance *in = &p->seg[i];
    fm_segment *s = &d->link.seg[i];
    char what[48];
    snprintf(what, sizeof what, "[segment] at line %d", in->line);
    int mat, eal = in->key_line[K_SEG_EA];
    double ea = in->val[K_SEG_EA];
    fm_status st = beam_props(p, in->key_line, in->val, K_SEG_LENGTH, what, in->line, s, &mat);
    if (st)
      return st;
    if (p->key_line[K_EA]) {
      if (eal)
        return perr(p, eal, "'EA' is given both here and in [link] (line %d)", p->key_line[K_EA]);
      eal = p->key_line[K_EA];
      ea = p->val[K_EA];
    }
    if ((st = beam_axial(p, eal, ea, in->val, K_SEG_LENGTH, mat, what, in->line, s)))
      return st;
    int el = in->key_line[K_SEG_ELEMENTS];
    s->elements = el ? (long)in->val[K_SEG_ELEMENTS] : d->model.elements;
    total += s->elements;
    if (total > FM_MAX_ELEMENTS)
      return perr(p, el ? el : in->line,
                  "the segments up to this one have %ld elements in all: at most %ld", total,
                  FM_MAX_ELEMENTS);
    d->line_segment[i] = in->line;
  }
  d->link.nseg = p->nseg;
  d->model.length = fm_link_length(&d->link);
  d->model.ei = d->link.seg[0].ei;
  d->model.rho = d->link.seg[0].rho;
  d->model.elements = total;
  return FM_OK;
}

/* [point]s, after the segments (x is checked against the length), stored in
 * order of x (stable: points at one place keep the deck's order). */
static fm_status finish_points(parser *p, fm_deck *d) {
  fm_link *l = &d->link;
  double len = fm_link_length(l);
  for (int i = 0; i < p->npt; i++) {
    const instance *in = &p->pt[i];
    const int *kl = in->key_line;
    if (!kl[K_PT_X])
      return perr(p, in->line, "[point] at line %d needs 'x' (m, from the root)", in->line);
    fm_point q = {in->val[K_PT_X], in->val[K_PT_MASS], in->val[K_PT_INERTIA], in->val[K_PT_K]};
    if (q.x > len * (1.0 + 1e-12))
      return perr(p, kl[K_PT_X], "'x' = %s m lies beyond the tip: the link is %s m long", G(q.x),
                  G(len));
    if (!(q.mass > 0.0 || q.inertia > 0.0 || q.k > 0.0))
      return perr(p, in->line,
                  "[point] at line %d needs 'mass' (kg), 'inertia' (kg m^2) or 'k' (N/m) > 0",
                  in->line);
    int j = l->npts++;
    for (; j > 0 && l->pts[j - 1].x > q.x; j--) {
      l->pts[j] = l->pts[j - 1];
      d->line_point[j] = d->line_point[j - 1];
    }
    l->pts[j] = q;
    d->line_point[j] = in->line;
  }
  return FM_OK;
}

/* [hub]: clamped (no section, or type = clamped), compliant (kt) or free. */
static fm_status finish_hub(parser *p, fm_deck *d) {
  fm_link *l = &d->link;
  l->kt = INFINITY;
  int hl = p->sec_line[SEC_HUB], ktl = p->key_line[K_HUB_KT], jml = p->key_line[K_HUB_JM];
  int frl = p->key_line[K_HUB_FRICTION];
  if (!hl)
    return FM_OK;
  d->line_hub = hl;
  const char *type = p->word[K_HUB_TYPE];
  if (!strcmp(type, "clamped")) {
    if (ktl || jml || frl)
      return perr(p, ktl ? ktl : jml ? jml : frl,
                  "'%s' does not apply to type = clamped (the link's root does not turn)",
                  ktl ? "kt" : jml ? "jm" : "friction");
    return FM_OK;
  }
  if (!strcmp(type, "free")) {
    if (ktl)
      return perr(p, ktl, "'kt' does not apply to type = free (a free hub has kt = 0)");
    l->kt = 0.0;
  } else if (ktl)
    l->kt = p->val[K_HUB_KT];
  else if (!strcmp(type, "compliant"))
    return perr(p, hl, "[hub] type = compliant needs 'kt' (N m/rad)");
  else if (jml)
    return perr(p, jml, "'jm' needs a hub that turns: give 'kt' (N m/rad) or type = free");
  else if (frl)
    return perr(p, frl, "'friction' needs a hub that turns: give 'kt' (N m/rad) or type = free");
  l->jm = p->val[K_HUB_JM];
  l->friction = p->val[K_HUB_FRICTION];
  return FM_OK;
}

/* [control] and [motor]: the motor's torque (fm_drive) into d->sim.drive;
 * after finish_hub (a torque drives a free hub). */
static fm_status finish_drive(parser *p, fm_deck *d) {
  fm_drive *dr = &d->sim.drive;
  int cl = p->sec_line[SEC_CONTROL], ml = p->sec_line[SEC_MOTOR], tl = p->key_line[K_MOT_TORQUE];
  int ll = p->key_line[K_MOT_LIMIT];
  memset(dr, 0, sizeof *dr);
  d->line_control = cl;
  d->line_motor = ml;
  d->line_torque = tl;
  d->torque_table[0] = '\0';
  if (!cl && !ml)
    return FM_OK;
  if (cl && tl)
    return perr(p, tl,
                "'torque' (an open-loop torque table) and [control] (line %d) both drive the "
                "motor: give one of them",
                cl);
  if (!cl && !tl)
    return perr(p, ll ? ll : ml,
                "[motor] needs 'torque = FILE.csv' (open loop) or a [control] section: "
                "'torque_limit' alone drives nothing");
  int head = cl ? cl : tl;
  if (d->link.kt != 0.0)
    return perr(p, head,
                "%s drives the hub with a motor torque: it needs [hub] type = free (the hub "
                "here is %s)",
                cl ? "[control]" : "[motor] torque",
                isinf(d->link.kt) ? "clamped" : "compliant, held by kt");
  dr->torque_limit = ll ? p->val[K_MOT_LIMIT] : 0.0;
  if (cl) {
    if (!p->key_line[K_CTL_KP])
      return perr(p, cl, "[control] needs 'kp' (N m/rad)");
    dr->kind = FM_DRIVE_PID;
    dr->kp = p->val[K_CTL_KP];
    dr->kd = p->val[K_CTL_KD];
    dr->ki = p->val[K_CTL_KI];
    dr->kw = p->val[K_CTL_KW];
    return FM_OK;
  }
  dr->kind = FM_DRIVE_TABLE;
  if (p->sec_line[SEC_MOTION])
    return perr(p, p->sec_line[SEC_MOTION],
                "[motion] does not apply to an open-loop torque table ([motor] torque, line "
                "%d): the hub's angle is the response",
                tl);
  const char *slash = strrchr(d->path, '/');
  if (p->torque[0] == '/' || !slash || !strcmp(d->path, "<stdin>"))
    snprintf(d->torque_table, sizeof d->torque_table, "%s", p->torque);
  else if (snprintf(d->torque_table, sizeof d->torque_table, "%.*s/%s", (int)(slash - d->path),
                    d->path, p->torque) >= (int)sizeof d->torque_table)
    return perr(p, tl, "the torque table's path is too long");
  return FM_OK;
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

/* Whole-deck rules: required keys, the property forms, the extended link. */
static fm_status finish(parser *p, fm_deck *d, int last) {
  if (!p->nonblank)
    return perr(p, last > 0 ? last : 1,
                "empty deck: expected a [link] section with length, "
                "EI and rho (see README, \"Deck reference\")");
  fm_model *m = &d->model;
  fm_link *l = &d->link;
  if (p->key_line[K_ELEMENTS])
    m->elements = (long)p->val[K_ELEMENTS];
  if (p->key_line[K_MODES])
    m->modes = (int)p->val[K_MODES];
  if (p->key_line[K_TOL])
    m->tol = p->val[K_TOL];
  fm_status st = p->nseg ? finish_segments(p, d) : finish_link_beam(p, d, last);
  if (st)
    return st;
  int ls = d->line_segment[0];
  m->mp = l->mp = p->val[K_MASS];
  m->jp = l->jp = p->val[K_INERTIA];
  l->ex = p->val[K_OFFX];
  l->ey = p->val[K_OFFY];
  if (p->sec_line[SEC_CABLE]) {
    if (!p->key_line[K_K])
      return perr(p, p->sec_line[SEC_CABLE], "[cable] needs 'k' (N/m, each cable)");
    if (!p->key_line[K_D])
      return perr(p, p->sec_line[SEC_CABLE], "[cable] needs 'D' (m, half-length of the hub bar)");
    m->has_cable = l->has_cable = 1;
    m->k = l->k = p->val[K_K];
    m->d = l->d = p->val[K_D];
  }
  snprintf(d->solver, sizeof d->solver, "%s", p->word[K_SOLVER]);
  if ((st = finish_sim(p, d)))
    return st;
  l->t0 = d->sim.t0;
  if ((st = finish_points(p, d)) || (st = finish_hub(p, d)) || (st = finish_drive(p, d)))
    return st;
  int ol = p->key_line[K_OFFX], oyl = p->key_line[K_OFFY];
  d->line_offset = ol && (!oyl || ol < oyl) ? ol : oyl;
  d->line_axial = p->key_line[K_AXIAL] ? p->key_line[K_AXIAL] : p->key_line[K_EA];
  for (int i = 0; i < p->nseg && !d->line_axial; i++)
    d->line_axial = p->seg[i].key_line[K_SEG_EA];
  int flexible = 0;
  for (int i = 0; i < l->nseg; i++)
    flexible |= isfinite(l->seg[i].ea);
  d->extended =
      p->nseg > 0 || p->npt > 0 || d->line_hub || d->line_offset || flexible || l->t0 > 0.0;
  if (m->modes > 2 * m->elements) {
    int ml = p->key_line[K_MODES] ? p->key_line[K_MODES] : p->key_line[K_ELEMENTS];
    return perr(p, ml ? ml : ls, "%d modes asked of %ld elements, which have only %ld DOFs",
                m->modes, m->elements, 2 * m->elements);
  }
  /* derived values, e.g. EI underflowing to 0: a paper deck in the paper's words */
  fm_error e2 = {0};
  if (!d->extended && fm_model_check(m, &e2))
    return perr(p, ls, "%s", e2.msg);
  if (fm_link_check(l, &e2))
    return perr(p, link_item_line(p, d, e2.msg), "%s", e2.msg);
  if (fm_model_check(m, &e2))
    return perr(p, ls, "%s", e2.msg);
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
    return perr(&p, rc, "expected 'key = value', a [section] header or a comment");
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

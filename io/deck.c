/*
 * deck.c -- read an INI deck into an fm_deck (fm_io.h).
 *
 * libinih does the INI grammar; we feed it through our own line reader
 * (ini_parse_stream), which gives us what the library does not: the current
 * line number for every message, comments after '#' or ';' anywhere on a line,
 * no continuation lines (leading blanks are dropped), refusal of NUL bytes and
 * over-long lines, and section headers as they appear (duplicate or unknown
 * sections, even empty ones).  Values are checked as they are read; what needs
 * the whole deck (required keys, the two property forms) is checked at the end.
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
  SEC_SIMULATE, NSEC
};
static const char *const SECTIONS[NSEC] = {"link",   "payload", "cable",   "mesh",
                                           "analysis", "motion", "damping", "simulate"};

/* POS: > 0; NONNEG: >= 0; ANY: any finite number; COUNT: whole >= 1; WORD:
 * one of the words listed in the key's unit field ("a|b|c"); PATH: a file name */
typedef enum { POS, NONNEG, COUNT, WORD, ANY, PATH } rule;
enum {
  K_LENGTH, K_EI, K_RHO, K_E, K_DENSITY, K_WIDTH, K_THICK, K_MASS, K_INERTIA, K_K, K_D,
  K_ELEMENTS, K_MODES, K_TOL, K_SOLVER, K_PRETENSION, K_PROFILE, K_ANGLE, K_START,
  K_DURATION, K_TABLE, K_ALPHA_M, K_BETA_K, K_RATIO, K_T_END, K_DT, K_HHT, K_BASIS,
  K_RESOLVE, K_CENTRIFUGAL, K_W0, K_EVERY, K_SETTLE, NKEYS
};
static const struct {
  int sec;
  const char *name;
  rule r;
  const char *unit;
} KEYS[NKEYS] = {
    {SEC_LINK, "length", POS, "m"},           {SEC_LINK, "EI", POS, "N m^2"},
    {SEC_LINK, "rho", POS, "kg/m"},           {SEC_LINK, "E", POS, "Pa"},
    {SEC_LINK, "density", POS, "kg/m^3"},     {SEC_LINK, "width", POS, "m"},
    {SEC_LINK, "thickness", POS, "m"},        {SEC_PAYLOAD, "mass", NONNEG, "kg"},
    {SEC_PAYLOAD, "inertia", NONNEG, "kg m^2"}, {SEC_CABLE, "k", POS, "N/m"},
    {SEC_CABLE, "D", POS, "m"},               {SEC_MESH, "elements", COUNT, ""},
    {SEC_ANALYSIS, "modes", COUNT, ""},       {SEC_ANALYSIS, "tolerance", POS, ""},
    {SEC_ANALYSIS, "solver", WORD, "auto|dense|sparse"},
    {SEC_CABLE, "pretension", NONNEG, "N"},
    {SEC_MOTION, "profile", WORD, "quintic|cycloidal|table|hold"},
    {SEC_MOTION, "angle", ANY, "degrees"},   {SEC_MOTION, "start", NONNEG, "s"},
    {SEC_MOTION, "duration", POS, "s"},      {SEC_MOTION, "table", PATH, ""},
    {SEC_DAMPING, "alpha_m", NONNEG, "1/s"}, {SEC_DAMPING, "beta_k", NONNEG, "s"},
    {SEC_DAMPING, "ratio", NONNEG, ""},      {SEC_SIMULATE, "t_end", POS, "s"},
    {SEC_SIMULATE, "dt", POS, "s"},          {SEC_SIMULATE, "alpha", ANY, ""},
    {SEC_SIMULATE, "basis", COUNT, "modes"}, {SEC_SIMULATE, "resolve_modes", COUNT, "modes"},
    {SEC_SIMULATE, "centrifugal", WORD, "yes|no"},
    {SEC_SIMULATE, "initial_tip", ANY, "m"}, {SEC_SIMULATE, "every", COUNT, "steps"},
    {SEC_SIMULATE, "settle_tol", POS, "m"},
};
#define MAX_MODES 100000L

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
  int nonblank;            /* any non-comment content seen */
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
  char list[128];
  known_sections(list, sizeof list);
  for (int i = 0; i < NSEC; i++)
    if (close_enough(name, SECTIONS[i])) {
      perr(p, p->line, "unknown section [%s]; did you mean [%s]?", name, SECTIONS[i]);
      return;
    }
  perr(p, p->line, "unknown section [%s]; expected one of %s", name, list);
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
      perr(p, p->line, "unexpected text after section header [%s]", s + 1);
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
  else if (p->sec_line[sec])
    perr(p, p->line, "duplicate section [%s] (first at line %d)", SECTIONS[sec],
         p->sec_line[sec]);
  else
    p->sec_line[sec] = p->line;
  *end = ']';
}

/* ini_reader: one line per call, comments and leading blanks removed. */
static char *reader(char *str, int num, void *stream) {
  parser *p = stream;
  int c, n = 0, overflow = 0, nul = 0;
  while ((c = getc(p->f)) != EOF && c != '\n') {
    if (c == '\0')
      nul = 1;
    else if (n < num - 1)
      str[n++] = (char)c;
    else
      overflow = 1;
  }
  if (c == EOF && n == 0 && !overflow && !nul)
    return NULL;
  p->line++;
  str[n] = '\0';
  if (nul) {
    perr(p, p->line, "binary data (NUL byte): this is not a text deck");
    str[0] = '\0';
    return str;
  }
  if (overflow) {
    perr(p, p->line, "line longer than %d characters", num - 1);
    str[0] = '\0';
    return str;
  }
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
    perr(p, p->line, "expected 'key = value', a [section] header or a comment, got '%.40s'", s);
  memmove(str, s, strlen(s) + 1);
  return str;
}

static int parse_number(parser *p, int key, const char *v) {
  const char *name = KEYS[key].name;
  char *end;
  errno = 0;
  double x = strtod(v, &end);
  if (end == v || *end != '\0') {
    perr(p, p->line, "'%s' expects a number%s%s, got '%s'", name,
         KEYS[key].unit[0] ? " in " : "", KEYS[key].unit, v);
    return 0;
  }
  if (!isfinite(x) || (errno == ERANGE && fabs(x) > 1.0)) {
    perr(p, p->line, "'%s' must be a finite number, got '%s'", name, v);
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
    long max = key == K_ELEMENTS ? FM_MAX_ELEMENTS : MAX_MODES;
    if (x != floor(x) || x < 1.0) {
      perr(p, p->line, "'%s' must be a whole number >= 1, got %s", name, v);
      return 0;
    }
    if (x > (double)max) {
      if (key == K_ELEMENTS)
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
  p->val[key] = x;
  return 1;
}

static int handler(void *user, const char *section, const char *name, const char *value) {
  parser *p = user;
  if (p->err->status)
    return 0;
  if (!section[0]) {
    perr(p, p->line, "'%s' appears before any [section] header", name);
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
    for (int i = 0; i < NKEYS; i++)
      if (strcasecmp(name, KEYS[i].name) == 0) {
        perr(p, p->line, "'%s' belongs in [%s], not [%s]", name, SECTIONS[KEYS[i].sec],
             SECTIONS[sec]);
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
      perr(p, p->line, "unknown key '%s' in [%s]; did you mean '%s'?", name, SECTIONS[sec], best);
    else {
      char list[256] = "";
      for (int i = 0; i < NKEYS; i++)
        if (KEYS[i].sec == sec) {
          strncat(list, list[0] ? ", " : "", sizeof list - strlen(list) - 1);
          strncat(list, KEYS[i].name, sizeof list - strlen(list) - 1);
        }
      perr(p, p->line, "unknown key '%s' in [%s]; known keys: %s", name, SECTIONS[sec], list);
    }
    return 0;
  }
  if (p->key_line[key]) {
    perr(p, p->line, "duplicate key '%s' in [%s] (first set at line %d)", KEYS[key].name,
         SECTIONS[sec], p->key_line[key]);
    return 0;
  }
  p->key_line[key] = p->line;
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
    perr(p, p->line, "'%s' must be %s, got '%s'", KEYS[key].name, list, value);
    return 0;
  }
  if (KEYS[key].r == PATH) {
    if (strlen(value) >= sizeof p->table) {
      perr(p, p->line, "'%s' is longer than %zu characters", KEYS[key].name,
           sizeof p->table - 1);
      return 0;
    }
    snprintf(p->table, sizeof p->table, "%s", value);
    return 1;
  }
  return parse_number(p, key, value);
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
    double l0 = hypot(p->val[K_LENGTH], p->val[K_D]);
    if (p->key_line[K_D] && o->t0 >= p->val[K_K] * l0)
      return perr(p, p->key_line[K_PRETENSION],
                  "'pretension' = %g N stretches each cable by more than its own length "
                  "(k l0 = %g N)",
                  o->t0, p->val[K_K] * l0);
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
  int ms = p->sec_line[SEC_MOTION];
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
  (void)ms;
  o->ray_a = p->val[K_ALPHA_M];
  o->ray_b = p->val[K_BETA_K];
  if (p->key_line[K_RATIO]) {
    if (p->val[K_RATIO] >= 1.0)
      return perr(p, p->key_line[K_RATIO], "'ratio' is a damping ratio: it must be < 1, got %g",
                  p->val[K_RATIO]);
    o->zeta = p->val[K_RATIO];
  }
  if (p->key_line[K_DT])
    o->dt = p->val[K_DT];
  if (p->key_line[K_HHT]) {
    double a = p->val[K_HHT];
    if (!(a >= -1.0 / 3.0 && a <= 0.0))
      return perr(p, p->key_line[K_HHT], "'alpha' (HHT) must lie in [-1/3, 0], got %g", a);
    o->hht_alpha = a;
  }
  if (p->key_line[K_BASIS]) {
    o->basis = (int)p->val[K_BASIS];
    long nd = 2 * (p->key_line[K_ELEMENTS] ? (long)p->val[K_ELEMENTS] : d->model.elements);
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
    if (fabs(o->w0) > 0.1 * p->val[K_LENGTH])
      return perr(p, p->key_line[K_W0],
                  "'initial_tip' = %g m is beyond 10 %% of the link length: this is a small-"
                  "deflection model",
                  o->w0);
  }
  if (p->key_line[K_EVERY]) {
    if (p->val[K_EVERY] > 1e9)
      return perr(p, p->key_line[K_EVERY], "'every' is too large");
    o->every = (int)p->val[K_EVERY];
  }
  if (p->key_line[K_SETTLE])
    o->settle_tol = p->val[K_SETTLE];
  return FM_OK;
}

/* Whole-deck rules: required keys and the two property forms. */
static fm_status finish(parser *p, fm_deck *d, int last) {
  if (!p->nonblank)
    return perr(p, last > 0 ? last : 1, "empty deck: expected a [link] section with length, "
                                        "EI and rho (see README, \"Deck reference\")");
  if (!p->sec_line[SEC_LINK])
    return perr(p, last, "missing required section [link]");
  int ls = p->sec_line[SEC_LINK];
  if (!p->key_line[K_LENGTH])
    return perr(p, ls, "[link] needs 'length' (m)");
  int direct = p->key_line[K_EI] || p->key_line[K_RHO];
  int mat_keys[4] = {K_E, K_DENSITY, K_WIDTH, K_THICK}, mat = 0, mat_line = 0;
  for (int i = 0; i < 4; i++)
    if (p->key_line[mat_keys[i]]) {
      mat = 1;
      mat_line = mat_line ? mat_line : p->key_line[mat_keys[i]];
    }
  if (direct && mat)
    return perr(p, mat_line,
                "give either EI and rho, or E, density, width and thickness, not both");
  if (!direct && !mat)
    return perr(p, ls, "[link] needs EI and rho, or E, density, width and thickness");
  if (direct) {
    if (!p->key_line[K_EI])
      return perr(p, ls, "[link] has 'rho' but not 'EI' (N m^2)");
    if (!p->key_line[K_RHO])
      return perr(p, ls, "[link] has 'EI' but not 'rho' (kg/m)");
    d->model.ei = p->val[K_EI];
    d->model.rho = p->val[K_RHO];
  } else {
    for (int i = 0; i < 4; i++)
      if (!p->key_line[mat_keys[i]])
        return perr(p, ls, "[link] material form needs '%s' (%s) too", KEYS[mat_keys[i]].name,
                    KEYS[mat_keys[i]].unit);
    d->from_material = 1;
    d->e = p->val[K_E];
    d->density = p->val[K_DENSITY];
    d->width = p->val[K_WIDTH];
    d->thickness = p->val[K_THICK];
    d->model.ei = d->e * d->width * pow(d->thickness, 3) / 12.0;
    d->model.rho = d->density * d->width * d->thickness;
  }
  d->model.length = p->val[K_LENGTH];
  if (p->key_line[K_MASS])
    d->model.mp = p->val[K_MASS];
  if (p->key_line[K_INERTIA])
    d->model.jp = p->val[K_INERTIA];
  if (p->sec_line[SEC_CABLE]) {
    if (!p->key_line[K_K])
      return perr(p, p->sec_line[SEC_CABLE], "[cable] needs 'k' (N/m, each cable)");
    if (!p->key_line[K_D])
      return perr(p, p->sec_line[SEC_CABLE], "[cable] needs 'D' (m, half-length of the hub bar)");
    d->model.has_cable = 1;
    d->model.k = p->val[K_K];
    d->model.d = p->val[K_D];
  }
  if (p->key_line[K_ELEMENTS])
    d->model.elements = (long)p->val[K_ELEMENTS];
  if (p->key_line[K_MODES])
    d->model.modes = (int)p->val[K_MODES];
  if (p->key_line[K_TOL])
    d->model.tol = p->val[K_TOL];
  snprintf(d->solver, sizeof d->solver, "%s", p->word[K_SOLVER]);
  fm_status st = finish_sim(p, d);
  if (st)
    return st;
  if (d->model.modes > 2 * d->model.elements)
    return perr(p, p->key_line[K_MODES] ? p->key_line[K_MODES] : p->key_line[K_ELEMENTS],
                "%d modes asked of %ld elements, which have only %ld DOFs", d->model.modes,
                d->model.elements, 2 * d->model.elements);
  fm_error e2 = {0};
  if (fm_model_check(&d->model, &e2)) /* derived values, e.g. EI underflowing to 0 */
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

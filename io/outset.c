/*
 * outset.c -- one command's outputs as a set (fm_io.h, "Output sets"):
 * every output and every input is registered before the work, collisions
 * are refused before anything is computed, each result is rendered to a
 * temporary, and the set is committed together at the end.
 *
 * Where a result goes:
 *   - a regular file, new or existing: a temporary "TARGET.tmp.XXXXXX" in the
 *     target's directory, renamed over it at commit.  A symlink is followed
 *     (to any depth, dangling or not) and its final target is replaced, never
 *     the link.  An existing target's mode and owner are given to the
 *     replacement (owner where the process may; the set-id bits only when
 *     the owner could be kept).
 *   - standard output, a character device or a FIFO: written into directly
 *     at commit (open, write, no O_CREAT, no rename); text is held in memory,
 *     a figure in a temporary under $TMPDIR that is copied in.
 *   - a block device or a socket: refused (FM_EINPUT).
 *
 * Temporaries live in a small registry that a signal handler empties with
 * unlink(2) alone (async-signal-safe) before re-raising the signal, and that
 * an atexit handler empties on any exit (PLplot exits on some failures).
 */
#define _GNU_SOURCE
#include "fm_io.h"

#include "io_internal.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* ------------------------------------------------------------ registry */

#define FM_TMP_SLOTS 64
static char *volatile live[FM_TMP_SLOTS]; /* names of live temporaries */
static const int SIGS[] = {SIGHUP, SIGINT, SIGQUIT, SIGTERM, SIGPIPE, SIGXFSZ};
#define NSIGS ((int)(sizeof SIGS / sizeof SIGS[0]))

static void block_sigs(sigset_t *old) {
  sigset_t s;
  sigemptyset(&s);
  for (int i = 0; i < NSIGS; i++)
    sigaddset(&s, SIGS[i]);
  sigprocmask(SIG_BLOCK, &s, old);
}

static void restore_sigs(const sigset_t *old) {
  sigprocmask(SIG_SETMASK, old, NULL);
}

int fm_tmp_track(const char *path) {
  char *p = strdup(path);
  if (!p)
    return ENOMEM;
  sigset_t old;
  block_sigs(&old);
  int slot = -1;
  for (int i = 0; i < FM_TMP_SLOTS && slot < 0; i++)
    if (!live[i])
      slot = i;
  if (slot >= 0)
    live[slot] = p;
  restore_sigs(&old);
  if (slot < 0)
    free(p);
  return slot < 0 ? EMFILE : 0;
}

void fm_tmp_untrack(const char *path) {
  sigset_t old;
  char *p = NULL;
  block_sigs(&old);
  for (int i = 0; i < FM_TMP_SLOTS && !p; i++)
    if (live[i] && !strcmp(live[i], path)) {
      p = live[i];
      live[i] = NULL;
    }
  restore_sigs(&old);
  free(p);
}

static void unlink_live(void) {
  for (int i = 0; i < FM_TMP_SLOTS; i++)
    if (live[i])
      unlink(live[i]);
}

static void on_signal(int sig) {
  int e = errno;
  unlink_live();
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = SIG_DFL;
  sigemptyset(&sa.sa_mask);
  sigaction(sig, &sa, NULL);
  /* the signal is blocked while its handler runs: it is delivered, with its
   * default action (termination), as soon as the handler returns */
  raise(sig);
  errno = e;
}

static void at_exit(void) {
  sigset_t old;
  block_sigs(&old);
  unlink_live();
  restore_sigs(&old);
}

void fm_outset_signals(void) {
  static int done;
  if (done)
    return;
  done = 1;
  atexit(at_exit);
  for (int i = 0; i < NSIGS; i++) {
    struct sigaction sa, prev;
    if (sigaction(SIGS[i], NULL, &prev) != 0 || prev.sa_handler != SIG_DFL)
      continue; /* ignored (nohup, a background job) or handled by the caller: leave it */
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    for (int j = 0; j < NSIGS; j++)
      sigaddset(&sa.sa_mask, SIGS[j]);
    sigaction(SIGS[i], &sa, NULL);
  }
}

/* ------------------------------------------------------------ the set */

enum { K_STDOUT, K_REGULAR, K_DIRECT };

typedef struct {
  char *path;       /* as given; NULL: standard output */
  const char *role; /* "-o", "--plot", "deck", ... */
  int output;
  /* filled by fm_outset_check */
  char *canon; /* the final name (symlinks followed, directory made absolute) */
  int exists;  /* canon exists */
  struct stat st;
  int kind;   /* K_*, outputs only */
  char *tmp;  /* temporary holding the result (registered), or NULL */
  char *text; /* a direct output's text, or NULL */
  int staged; /* a result is in tmp or text */
} entry;

struct fm_outset {
  entry *e;
  int n, cap;
  int oom; /* a registration ran out of memory: fm_outset_check reports it */
  int checked;
  mode_t umask_; /* for new files: 0666 & ~umask */
};

fm_outset *fm_outset_new(void) {
  fm_outset *s = calloc(1, sizeof *s);
  if (!s)
    return NULL;
  /* umask can only be read by setting it: not thread-safe, as umask is not */
  s->umask_ = umask(022);
  umask(s->umask_);
  return s;
}

static void drop_tmp(entry *x) {
  if (!x->tmp)
    return;
  unlink(x->tmp);
  fm_tmp_untrack(x->tmp);
  free(x->tmp);
  x->tmp = NULL;
}

void fm_outset_free(fm_outset *s) {
  if (!s)
    return;
  for (int i = 0; i < s->n; i++) {
    drop_tmp(&s->e[i]);
    free(s->e[i].path);
    free(s->e[i].canon);
    free(s->e[i].text);
  }
  free(s->e);
  free(s);
}

static int add(fm_outset *s, const char *path, const char *role, int output) {
  if (!s)
    return -1;
  if (s->n == s->cap) {
    int cap = s->cap ? 2 * s->cap : 8;
    entry *e = realloc(s->e, (size_t)cap * sizeof *e);
    if (!e) {
      s->oom = 1;
      return -1;
    }
    s->e = e;
    s->cap = cap;
  }
  entry *x = &s->e[s->n];
  memset(x, 0, sizeof *x);
  x->role = role;
  x->output = output;
  if (path && !(x->path = strdup(path))) {
    s->oom = 1;
    return -1;
  }
  return s->n++;
}

void fm_outset_input(fm_outset *s, const char *path, const char *role) {
  if (path && path[0] && strcmp(path, "-"))
    add(s, path, role, 0);
}

int fm_outset_output(fm_outset *s, const char *path, const char *role) {
  return add(s, path && strcmp(path, "-") ? path : NULL, role, 1);
}

/* "DIR/NAME" of p's final name: symlinks followed (relative ones from the
 * link's directory), DIR made canonical by realpath.  0, or an errno. */
static int resolve(const char *path, char **canon, int *exists, struct stat *st) {
  char *cur = strdup(path), *link = NULL;
  int rc = 0, hops = 0;
  *exists = 0;
  *canon = NULL;
  if (!cur)
    return ENOMEM;
  /* a device, FIFO or socket, possibly behind a link only the kernel can
   * follow (/dev/stdout -> /proc/self/fd/1 -> "pipe:[N]"): opened by its name */
  if (stat(path, st) == 0 && !S_ISREG(st->st_mode) && !S_ISDIR(st->st_mode)) {
    *exists = 1;
    *canon = cur;
    return 0;
  }
  for (;;) {
    if (lstat(cur, st) != 0) {
      if (errno != ENOENT) {
        rc = errno;
        goto done;
      }
      break;
    }
    if (!S_ISLNK(st->st_mode)) {
      *exists = 1;
      break;
    }
    if (++hops > 40) {
      rc = ELOOP;
      goto done;
    }
    size_t cap = (size_t)st->st_size + 2;
    if (cap < 256)
      cap = 256;
    free(link);
    if (!(link = malloc(cap))) {
      rc = ENOMEM;
      goto done;
    }
    ssize_t k = readlink(cur, link, cap - 1);
    if (k < 0) {
      rc = errno;
      goto done;
    }
    link[k] = '\0';
    char *slash = strrchr(cur, '/');
    char *next;
    if (link[0] == '/' || !slash)
      next = strdup(link);
    else if (asprintf(&next, "%.*s/%s", (int)(slash - cur), cur, link) < 0)
      next = NULL;
    if (!next) {
      rc = ENOMEM;
      goto done;
    }
    free(cur);
    cur = next;
  }
  {
    char *slash = strrchr(cur, '/');
    const char *base = slash ? slash + 1 : cur;
    if (!base[0]) { /* "dir/" that does not exist */
      rc = EISDIR;
      goto done;
    }
    char *dir = slash ? strndup(cur, (size_t)(slash - cur)) : strdup(".");
    if (dir && !dir[0]) { /* "/name" */
      free(dir);
      dir = strdup("/");
    }
    char *rdir = dir ? realpath(dir, NULL) : NULL;
    if (!rdir)
      rc = dir ? errno : ENOMEM;
    else if (asprintf(canon, "%s/%s", strcmp(rdir, "/") ? rdir : "", base) < 0) {
      *canon = NULL;
      rc = ENOMEM;
    }
    free(rdir);
    free(dir);
  }
done:
  free(cur);
  free(link);
  return rc;
}

static int same(const entry *a, const entry *b) {
  if (!a->canon || !b->canon)
    return 0;
  if (a->exists && b->exists)
    return a->st.st_dev == b->st.st_dev && a->st.st_ino == b->st.st_ino;
  return !strcmp(a->canon, b->canon);
}

/* Output a against b (an input or another output): the same file, by
 * identity; standard output is compared through out, the regular file it
 * is redirected to (NULL: a terminal, pipe or device, never a collision
 * except with a second standard output). */
static int collide(const entry *a, const entry *b, const entry *out) {
  int sa = !a->path, sb = !b->path;
  if (sa && sb)
    return b->output;
  if (sa)
    return out && same(out, b);
  if (sb)
    return out && same(a, out);
  return same(a, b);
}

static const char *shown(const entry *x) {
  return x->path ? x->path : "standard output";
}

fm_status fm_outset_check(fm_outset *s, fm_error *err) {
  if (!s || s->oom)
    return fm_fail(err, FM_ESYS, "out of memory");
  entry stdout_file = {0}; /* standard output, when it is a regular file */
  char none[1] = "";
  struct stat so;
  if (fstat(STDOUT_FILENO, &so) == 0 && S_ISREG(so.st_mode)) {
    stdout_file.canon = none;
    stdout_file.exists = 1;
    stdout_file.st = so;
  }
  for (int i = 0; i < s->n; i++) {
    entry *x = &s->e[i];
    if (!x->path) {
      x->kind = K_STDOUT;
      continue;
    }
    int rc = resolve(x->path, &x->canon, &x->exists, &x->st);
    if (!x->output) {
      if (rc == ENOMEM)
        return fm_fail(err, FM_ESYS, "out of memory");
      continue; /* an input that cannot be resolved cannot be overwritten either */
    }
    if (rc == ENOMEM)
      return fm_fail(err, FM_ESYS, "out of memory");
    if (rc)
      return fm_fail(err, FM_ESYS, "%s: cannot create output: %s", x->path, strerror(rc));
    if (!x->exists || S_ISREG(x->st.st_mode)) {
      /* the directory must take a new name (EROFS shows here even for root) */
      char *slash = strrchr(x->canon, '/');
      char *dir = strndup(x->canon, slash > x->canon ? (size_t)(slash - x->canon) : 1);
      if (!dir)
        return fm_fail(err, FM_ESYS, "out of memory");
      int ok = access(dir, W_OK | X_OK) == 0;
      int e = errno;
      free(dir);
      if (!ok)
        return fm_fail(err, FM_ESYS, "%s: cannot create output: %s", x->path, strerror(e));
      x->kind = K_REGULAR;
    } else if (S_ISDIR(x->st.st_mode))
      return fm_fail(err, FM_ESYS, "%s: cannot write output: %s", x->path, strerror(EISDIR));
    else if (S_ISCHR(x->st.st_mode) || S_ISFIFO(x->st.st_mode)) {
      if (access(x->canon, W_OK) != 0)
        return fm_fail(err, FM_ESYS, "%s: cannot write output: %s", x->path, strerror(errno));
      x->kind = K_DIRECT;
    } else
      return fm_fail(err, FM_EINPUT, "%s (%s): refusing to write into a %s", x->path, x->role,
                     S_ISBLK(x->st.st_mode) ? "block device" : "socket");
  }
  const entry *so_file = stdout_file.canon ? &stdout_file : NULL;
  for (int i = 0; i < s->n; i++)
    for (int j = i + 1; j < s->n; j++) {
      entry *a = &s->e[i], *b = &s->e[j];
      if (!a->output) { /* the output first */
        entry *t = a;
        a = b;
        b = t;
      }
      if (!a->output || !collide(a, b, so_file))
        continue;
      if (b->output)
        return fm_fail(err, FM_EINPUT, "%s (%s) and %s (%s) name the same file", shown(a), a->role,
                       shown(b), b->role);
      return fm_fail(err, FM_EINPUT,
                     "%s (%s): refusing to overwrite an input file with output (%s %s)", shown(a),
                     a->role, b->role, b->path);
    }
  s->checked = 1;
  return FM_OK;
}

/* A registered temporary named PREFIX.XXXXXX then suffix; its descriptor. */
static int make_tmp(const char *prefix, const char *suffix, char **name, fm_error *err) {
  if (asprintf(name, "%s.XXXXXX%s", prefix, suffix) < 0) {
    *name = NULL;
    return fm_fail(err, FM_ESYS, "out of memory"), -1;
  }
  int fd = mkostemps(*name, (int)strlen(suffix), O_CLOEXEC);
  if (fd < 0) {
    fm_fail(err, FM_ESYS, "%s: cannot create a temporary: %s", *name, strerror(errno));
    free(*name);
    *name = NULL;
    return -1;
  }
  int rc = fm_tmp_track(*name);
  if (rc != 0) {
    if (rc == ENOMEM)
      fm_fail(err, FM_ESYS, "out of memory");
    else
      fm_fail(err, FM_ESYS, "too many temporaries (at most %d)", FM_TMP_SLOTS);
    close(fd);
    unlink(*name);
    free(*name);
    *name = NULL;
    return -1;
  }
  return fd;
}

static entry *staging(fm_outset *s, int id, fm_error *err) {
  if (!s || !s->checked || id < 0 || id >= s->n || !s->e[id].output) {
    fm_fail(err, FM_ESYS, "output set: output %d staged before fm_outset_check", id);
    return NULL;
  }
  entry *x = &s->e[id];
  drop_tmp(x);
  free(x->text);
  x->text = NULL;
  x->staged = 0;
  return x;
}

static int write_all(int fd, const char *p, size_t n) {
  while (n > 0) {
    ssize_t w = write(fd, p, n);
    if (w < 0) {
      if (errno == EINTR)
        continue;
      return -1;
    }
    p += w;
    n -= (size_t)w;
  }
  return 0;
}

fm_status fm_outset_text(fm_outset *s, int id, const char *text, fm_error *err) {
  entry *x = staging(s, id, err);
  if (!x)
    return err->status;
  if (x->kind != K_REGULAR) {
    if (!(x->text = strdup(text)))
      return fm_fail(err, FM_ESYS, "out of memory");
    x->staged = 1;
    return FM_OK;
  }
  char *prefix;
  if (asprintf(&prefix, "%s.tmp", x->canon) < 0)
    return fm_fail(err, FM_ESYS, "out of memory");
  int fd = make_tmp(prefix, "", &x->tmp, err);
  free(prefix);
  if (fd < 0)
    return err->status;
  int bad = write_all(fd, text, strlen(text)) != 0 || fsync(fd) != 0;
  int e = errno;
  if (close(fd) != 0 && !bad) {
    bad = 1;
    e = errno;
  }
  if (bad) {
    drop_tmp(x);
    return fm_fail(err, FM_ESYS, "%s: cannot write output: %s", x->path, strerror(e));
  }
  x->staged = 1;
  return FM_OK;
}

const char *fm_outset_file(fm_outset *s, int id, fm_error *err) {
  entry *x = staging(s, id, err);
  if (!x)
    return NULL;
  if (x->kind == K_STDOUT) {
    fm_fail(err, FM_EINPUT, "%s: a figure cannot go to standard output", x->role);
    return NULL;
  }
  const char *dot = strrchr(x->path, '.'), *sl = strrchr(x->path, '/');
  const char *ext = dot && (!sl || dot > sl) ? dot : "";
  char *prefix;
  int r;
  if (x->kind == K_REGULAR)
    r = asprintf(&prefix, "%s.tmp", x->canon);
  else {
    const char *td = getenv("TMPDIR");
    r = asprintf(&prefix, "%s/flexmodal-fig", td && td[0] == '/' ? td : "/tmp");
  }
  if (r < 0) {
    fm_fail(err, FM_ESYS, "out of memory");
    return NULL;
  }
  int fd = make_tmp(prefix, ext, &x->tmp, err);
  free(prefix);
  if (fd < 0)
    return NULL;
  close(fd);
  x->staged = 1;
  return x->tmp;
}

/* Write x's result into its device, FIFO or standard output. */
static fm_status put_direct(entry *x, fm_error *err) {
  int fd = STDOUT_FILENO, e = 0;
  char *buf = NULL;
  const char *p = x->text;
  size_t n = x->text ? strlen(x->text) : 0;
  if (x->tmp) { /* a figure: its bytes */
    FILE *f = fopen(x->tmp, "rb");
    size_t cap = 0;
    FILE *m = f ? open_memstream(&buf, &cap) : NULL;
    char chunk[65536];
    size_t k;
    while (m && (k = fread(chunk, 1, sizeof chunk, f)) > 0)
      fwrite(chunk, 1, k, m);
    int bad = !f || !m || ferror(f);
    if (f)
      fclose(f);
    if (m && fclose(m) != 0)
      bad = 1;
    if (bad) {
      free(buf);
      return fm_fail(err, FM_ESYS, "%s: cannot read back the figure", x->path);
    }
    p = buf;
    n = cap;
  }
  if (x->kind == K_DIRECT) {
    struct stat st;
    fd = open(x->canon, O_WRONLY | O_NOCTTY | O_CLOEXEC); /* a FIFO waits for its reader */
    if (fd < 0 || fstat(fd, &st) != 0 || !(S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode))) {
      e = fd < 0 ? errno : EEXIST;
      if (fd >= 0)
        close(fd);
      free(buf);
      return fm_fail(err, FM_ESYS, "%s: cannot write output: %s", x->path,
                     e == EEXIST ? "no longer a device or FIFO" : strerror(e));
    }
  }
  int bad = write_all(fd, p, n) != 0;
  e = errno;
  if (x->kind == K_DIRECT && close(fd) != 0 && !bad) {
    bad = 1;
    e = errno;
  }
  free(buf);
  if (bad && x->kind == K_STDOUT)
    return fm_fail(err, FM_ESYS, "cannot write to standard output: %s", strerror(e));
  if (bad)
    return fm_fail(err, FM_ESYS, "%s: cannot write output: %s", x->path, strerror(e));
  return FM_OK;
}

/* Give the replacement the mode (and owner) of what it replaces. */
static void take_attrs(const fm_outset *s, const entry *x) {
  if (!x->exists) {
    chmod(x->tmp, 0666 & ~s->umask_);
    return;
  }
  int owned = x->st.st_uid == geteuid() && x->st.st_gid == getegid();
  if (!owned)
    owned = chown(x->tmp, x->st.st_uid, x->st.st_gid) == 0;
  if (!owned && chown(x->tmp, (uid_t)-1, x->st.st_gid) != 0) {
    /* the group stays the process's: nothing more to do */
  }
  chmod(x->tmp, x->st.st_mode & (owned ? 07777u : 0777u));
}

/*
 * Commit.  Guarantees, in order:
 *  1. Direct outputs (standard output, devices, FIFOs) are written first, in
 *     registration order; if one fails, no regular file is touched (their
 *     temporaries are removed), but the direct outputs written before it
 *     cannot be taken back.
 *  2. Regular files are then renamed into place with the handled signals
 *     blocked.  Before an existing target is replaced, a hard link to it is
 *     kept; if a later rename fails, the targets already replaced are put
 *     back (from the link) or removed (those that did not exist), so the
 *     regular files are all new or all as before.  Where a hard link cannot
 *     be made (a file system without them) that one target cannot be put
 *     back, and the error says so.  Not covered: a crash or SIGKILL inside
 *     this loop, which leaves the renames done so far.
 */
fm_status fm_outset_commit(fm_outset *s, fm_error *err) {
  if (!s || !s->checked)
    return fm_fail(err, FM_ESYS, "output set: commit before fm_outset_check");
  for (int i = 0; i < s->n; i++) {
    entry *x = &s->e[i];
    if (x->output && !x->staged)
      return fm_fail(err, FM_ESYS, "%s (%s): no result was staged", shown(x), x->role);
  }
  for (int i = 0; i < s->n; i++) {
    entry *x = &s->e[i];
    if (x->output && x->kind != K_REGULAR && put_direct(x, err))
      return err->status;
  }
  int nreg = 0;
  for (int i = 0; i < s->n; i++)
    nreg += s->e[i].output && s->e[i].kind == K_REGULAR;
  char **keep = calloc((size_t)s->n + 1, sizeof *keep);
  if (!keep)
    return fm_fail(err, FM_ESYS, "out of memory");
  sigset_t old;
  block_sigs(&old);
  int failed = -1, e = 0, lost = 0;
  for (int i = 0; i < s->n && failed < 0; i++) {
    entry *x = &s->e[i];
    if (!x->output || x->kind != K_REGULAR)
      continue;
    take_attrs(s, x);
    if (x->exists && nreg > 1) {
      if (asprintf(&keep[i], "%s.old", x->tmp) < 0)
        keep[i] = NULL;
      else if (link(x->canon, keep[i]) != 0) {
        free(keep[i]);
        keep[i] = NULL;
      }
    }
    if (rename(x->tmp, x->canon) != 0) {
      failed = i;
      e = errno;
    } else {
      fm_tmp_untrack(x->tmp);
      free(x->tmp);
      x->tmp = NULL;
    }
  }
  for (int i = 0; i < s->n; i++) {
    entry *x = &s->e[i];
    if (failed >= 0 && i < failed && x->output && x->kind == K_REGULAR) {
      if (keep[i]) {
        if (rename(keep[i], x->canon) != 0)
          lost = 1;
      } else if (!x->exists)
        unlink(x->canon);
      else
        lost = 1;
    }
    if (keep[i]) {
      unlink(keep[i]);
      free(keep[i]);
    }
  }
  free(keep);
  restore_sigs(&old);
  if (failed >= 0)
    return fm_fail(err, FM_ESYS, "%s: cannot write output: %s%s", s->e[failed].path, strerror(e),
                   lost ? " (an output already replaced could not be put back)"
                        : " (no output was changed)");
  return FM_OK;
}

/* atomic.c -- write a result in one piece: stdout, or a file by temporary
 * name and rename, never leaving a partial file behind (fm_io.h). */
#include "fm_io.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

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

static int same_file(const char *a, const char *b) {
  struct stat sa, sb;
  return stat(a, &sa) == 0 && stat(b, &sb) == 0 && sa.st_dev == sb.st_dev &&
         sa.st_ino == sb.st_ino;
}

fm_status fm_write_atomic(const char *path, const char *text, const char *const *inputs,
                          fm_error *err) {
  size_t n = strlen(text);
  if (!path || strcmp(path, "-") == 0) {
    if (write_all(STDOUT_FILENO, text, n) != 0)
      return fm_fail(err, FM_ESYS, "cannot write to standard output: %s", strerror(errno));
    return FM_OK;
  }
  for (const char *const *in = inputs; in && *in; in++)
    if (strcmp(*in, path) == 0 || same_file(*in, path))
      return fm_fail(err, FM_EINPUT, "%s: refusing to overwrite an input file with output",
                     path);
  size_t len = strlen(path) + 32;
  char *tmp = malloc(len);
  if (!tmp)
    return fm_fail(err, FM_ESYS, "out of memory");
  snprintf(tmp, len, "%s.tmp.XXXXXX", path);
  int fd = mkstemp(tmp);
  if (fd < 0) {
    fm_status st = fm_fail(err, FM_ESYS, "%s: cannot create output: %s", path, strerror(errno));
    free(tmp);
    return st;
  }
  fchmod(fd, 0644);
  int bad = write_all(fd, text, n) != 0 || fsync(fd) != 0;
  int e = errno;
  if (close(fd) != 0 && !bad) {
    bad = 1;
    e = errno;
  }
  if (!bad && rename(tmp, path) != 0) {
    bad = 1;
    e = errno;
  }
  if (bad) {
    unlink(tmp);
    free(tmp);
    return fm_fail(err, FM_ESYS, "%s: cannot write output: %s", path, strerror(e));
  }
  free(tmp);
  return FM_OK;
}

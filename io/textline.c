/* textline.c -- one line of a small text file, for the readers that go line
 * by line (the reference data): NUL bytes and over-long lines are errors at
 * their line, and reading stops there (io_internal.h). */
#include "io_internal.h"

int fm_text_line(FILE *f, char *buf, size_t size, const char *name, int *lineno, fm_error *err) {
  size_t n = 0;
  int c;
  while ((c = getc(f)) != EOF && c != '\n') {
    if (c == '\0') {
      fm_fail(err, FM_EINPUT, "%s:%d: binary data (NUL byte), expected text", name, *lineno + 1);
      return -1;
    }
    if (n + 1 == size) {
      fm_fail(err, FM_EINPUT, "%s:%d: line longer than %zu characters", name, *lineno + 1,
              size - 2);
      return -1;
    }
    buf[n++] = (char)c;
  }
  if (c == EOF && n == 0)
    return 0;
  if (n && buf[n - 1] == '\r')
    n--;
  buf[n] = '\0';
  ++*lineno;
  return 1;
}

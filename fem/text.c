/*
 * text.c -- the text every reader shares (fm_base.h): one number grammar for
 * decks, tables, reference data and command-line options; one way to echo a
 * user's text in a message (control bytes and invalid UTF-8 escaped, long
 * text cut), so that no deck or table can send escape sequences to the
 * terminal of whoever reads the message; and numbers printed with as many
 * digits as it takes to tell them apart.
 */
#include "fm_base.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

static int digit(char c) {
  return c >= '0' && c <= '9';
}

fm_numstatus fm_parse_number(const char *s, double *out) {
  const char *q = s;
  if (*q == '+' || *q == '-')
    q++;
  int mant = 0;
  while (digit(*q))
    q++, mant++;
  if (*q == '.')
    for (q++; digit(*q); q++)
      mant++;
  if (!mant) {
    /* inf, infinity, nan (any case, signed): a number, but not a finite one */
    static const char *const WORDS[] = {"inf", "infinity", "nan"};
    for (int i = 0; i < 3; i++)
      if (!strcasecmp(q, WORDS[i]))
        return FM_NUM_RANGE;
    return FM_NUM_SYNTAX;
  }
  if (*q == 'e' || *q == 'E') {
    q++;
    if (*q == '+' || *q == '-')
      q++;
    if (!digit(*q))
      return FM_NUM_SYNTAX;
    while (digit(*q))
      q++;
  }
  if (*q)
    return FM_NUM_SYNTAX;
  /* decimal only from here: strtod rounds it correctly; overflow is the one
   * way to a non-finite value (underflow gives 0 or a subnormal) */
  char *end;
  errno = 0;
  double x = strtod(s, &end);
  if (end != q)
    return FM_NUM_SYNTAX;
  if (!isfinite(x))
    return FM_NUM_RANGE;
  *out = x;
  return FM_NUM_OK;
}

/* Length of the valid UTF-8 sequence at s (2..4), 0 when it is not one or
 * encodes a C1 control (U+0080..U+009F), a surrogate or an overlong form. */
static size_t utf8_len(const unsigned char *s) {
  unsigned c = s[0];
  size_t n = c >= 0xF0 && c <= 0xF4 ? 4 : c >= 0xE0 ? 3 : c >= 0xC2 && c <= 0xDF ? 2 : 0;
  if (c >= 0xF5 || !n)
    return 0;
  for (size_t i = 1; i < n; i++)
    if ((s[i] & 0xC0) != 0x80)
      return 0;
  unsigned c1 = s[1];
  if (n == 2 && c == 0xC2 && c1 < 0xA0)
    return 0; /* C1 control */
  if (n == 3 && ((c == 0xE0 && c1 < 0xA0) || (c == 0xED && c1 >= 0xA0)))
    return 0; /* overlong, surrogate */
  if (n == 4 && ((c == 0xF0 && c1 < 0x90) || (c == 0xF4 && c1 >= 0x90)))
    return 0; /* overlong, beyond U+10FFFF */
  return n;
}

char *fm_quote(char *buf, size_t size, const char *s) {
  static const char HEX[] = "0123456789abcdef";
  const unsigned char *p = (const unsigned char *)s;
  size_t n = 0, room = size > FM_QUOTE_SIZE ? FM_QUOTE_SIZE : size;
  /* room - 4 keeps space for "..." and the NUL */
  while (*p) {
    size_t u = *p >= 0x80 ? utf8_len(p) : 0;
    size_t need = *p >= 0x20 && *p < 0x7F ? 1 : u ? u : 4;
    if (n + need > FM_QUOTE_MAX || n + need + 4 > room) {
      memcpy(buf + n, "...", 4);
      return buf;
    }
    if (need == 4 && !u) {
      buf[n++] = '\\';
      buf[n++] = 'x';
      buf[n++] = HEX[*p >> 4];
      buf[n++] = HEX[*p & 15];
      p++;
    } else
      for (size_t i = 0; i < need; i++)
        buf[n++] = (char)*p++;
  }
  buf[n] = '\0';
  return buf;
}

int fm_printable(const char *s) {
  for (const unsigned char *p = (const unsigned char *)s; *p;) {
    size_t u = *p >= 0x80 ? utf8_len(p) : 0;
    if (!u && (*p < 0x20 || *p >= 0x7F))
      return 0;
    p += u ? u : 1;
  }
  return 1;
}

char *fm_shortest(char *buf, size_t size, double x) {
  for (int prec = 6; prec <= 17; prec++) {
    snprintf(buf, size, "%.*g", prec, x);
    if (strtod(buf, NULL) == x)
      break;
  }
  return buf;
}

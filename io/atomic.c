/* atomic.c -- fm_write_atomic (fm_io.h): one result written as a one-output
 * set, so it follows the rules of every command's outputs (outset.c). */
#include "fm_io.h"

fm_status fm_write_atomic(const char *path, const char *text, const char *const *inputs,
                          fm_error *err) {
  fm_outset *s = fm_outset_new();
  for (const char *const *in = inputs; s && in && *in; in++)
    fm_outset_input(s, *in, "input");
  int id = fm_outset_output(s, path, "output");
  fm_status st = fm_outset_check(s, err);
  if (!st)
    st = fm_outset_text(s, id, text, err);
  if (!st)
    st = fm_outset_commit(s, err);
  fm_outset_free(s);
  return st;
}

/*
 * fuzz_table.c -- libFuzzer harness for the strict CSV reader (fm_table.h,
 * `flexmodal identify FILE.csv`): every input is parsed into a consistent
 * table or refused with a "FILE:LINE:" message, nothing else.
 *
 * Run: build-fuzz/fuzz_table -max_total_time=600 tests/fuzz/corpus_table
 */
#include "fm_table.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  fm_error err = {0};
  fm_table *t = NULL;
  fm_status st = fm_table_read_mem("sig.csv", (const char *)data, size, &t, &err);
  if (st == FM_OK) {
    if (!t || t->nrows < 1 || t->ncols < 1 || t->ncols > FM_TABLE_MAX_COLS)
      abort();
    for (long r = 0; r < t->nrows; r++)
      for (int c = 0; c < t->ncols; c++)
        if (!isfinite(fm_table_at(t, r, c)))
          abort();
    fm_table_free(t);
  } else if (t || st != FM_EINPUT || strncmp(err.msg, "sig.csv:", 8) != 0)
    abort();
  return 0;
}

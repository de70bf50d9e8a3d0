/*
 * fuzz_refdata.c -- libFuzzer harness for the reader of the paper's reference
 * data (`flexmodal validate --reference FILE`): every input is parsed or
 * refused with a "FILE:LINE:" message, nothing else.
 *
 * Run: build-fuzz/fuzz_refdata -max_total_time=600 tests/fuzz/corpus_refdata
 */
#include "fm_validate.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  fm_error err = {0};
  int n = -1;
  fm_status st = fm_refdata_check_mem("ref.csv", (const char *)data, size, &n, &err);
  if (st == FM_OK ? n < 0 : (st != FM_EINPUT || strncmp(err.msg, "ref.csv:", 8) != 0))
    abort();
  return 0;
}

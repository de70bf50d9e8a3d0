/*
 * fuzz_deck.c -- libFuzzer harness for the deck reader, the one reader of
 * user files the tool has.  Every input must either be refused with a
 * FILE:LINE message (FM_EINPUT) or give a model that passes fm_model_check;
 * small accepted models are also solved and rendered, so the whole path from
 * bytes to JSON runs under ASan/UBSan.
 *
 * Build (clang): cmake -S . -B build-fuzz -DCMAKE_C_COMPILER=clang -DFM_FUZZ=ON
 *                cmake --build build-fuzz --target fuzz_deck
 * Run:           build-fuzz/fuzz_deck -max_total_time=600 tests/fuzz/corpus_deck
 */
#include "fm_io.h"
#include "fm_run.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* l is fm_link_from_model(m), field by field. */
static int same_link(const fm_link *l, const fm_model *m) {
  fm_link w = fm_link_from_model(m);
  const fm_segment *a = &l->seg[0], *b = &w.seg[0];
  return l->nseg == 1 && l->npts == 0 && a->length == b->length && a->ei == b->ei &&
         a->rho == b->rho && a->ea == b->ea && a->elements == b->elements && l->kt == w.kt &&
         l->jm == w.jm && l->mp == w.mp && l->jp == w.jp && l->ex == w.ex && l->ey == w.ey &&
         l->has_cable == w.has_cable && l->k == w.k && l->d == w.d && l->t0 == w.t0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  fm_deck deck;
  fm_error err = {0};
  fm_status st = fm_deck_read_mem("fuzz.ini", (const char *)data, size, &deck, &err);
  if (st != FM_OK) {
    if (st != FM_EINPUT || strncmp(err.msg, "fuzz.ini:", 9) != 0)
      abort(); /* a refusal must be a bad-input status naming the deck */
    return 0;
  }
  fm_error e2 = {0};
  if (fm_model_check(&deck.model, &e2) != FM_OK || fm_link_check(&deck.link, &e2) != FM_OK)
    abort(); /* the reader accepted a model the library refuses */
  if (deck.extended)
    return 0;
  if (!same_link(&deck.link, &deck.model))
    abort(); /* a paper deck's link is not the paper's model */
  if (deck.model.elements <= 40 && deck.model.modes <= 8 &&
      deck.model.modes <= 2 * deck.model.elements) {
    fm_solve_opts o = fm_solve_opts_default(deck.model.modes);
    fm_modal_result *r = NULL;
    if (fm_run_modal(&deck.model, &o, &r, &e2) == FM_OK) {
      char *text = fm_render_modal(r, &deck, FM_FMT_JSON);
      free(text);
      fm_modal_result_free(r);
    }
  }
  return 0;
}

/*
 * fm_test_response.h -- the one-output frequency response the response and
 * zeros tests build: `in` -> `out` with `modes` modes kept, hysteretic loss
 * factor eta (0: undamped), n points from `from` to `to` Hz; the link is
 * checked first; any failure fails the test with the library's message.
 */
#ifndef FM_TEST_RESPONSE_H
#define FM_TEST_RESPONSE_H

#include <check.h>

#include "fm_link.h"
#include "fm_plant.h"
#include "fm_response.h"

static inline fm_response *fm_test_respond(const fm_link *l, fm_plant_input in, fm_plant_kind out,
                                           int modes, double eta, double from, double to, int n) {
  fm_plant_opts o;
  fm_plant_opts_init(&o, in, modes);
  o.nout = 1;
  o.out[0] = (fm_plant_output){out, 0};
  fm_response *r = NULL;
  fm_error e = {0};
  ck_assert_msg(fm_link_check(l, &e) == FM_OK, "%s", e.msg);
  ck_assert_msg(fm_response_new_damped(l, &o, eta, from, to, n, &r, &e) == FM_OK, "%s", e.msg);
  return r;
}

#endif

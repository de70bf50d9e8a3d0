/* test_study_link.c -- converge, sweep and shapes on extended decks, through
 * the extended link's one pipeline, against independent references: the
 * exact dynamic-stiffness frequencies of the same link (fm_exact_modes) and of
 * its limit links, the paper's determinant (fm_analytic.h), fm_run_link. */
#include "fm_exact.h"
#include "fm_io.h"
#include "fm_linkmodes.h"
#include "fm_study.h"
#include "fm_test.h"

#include <string.h>

static fm_deck read_deck(const char *name) {
  char path[4096];
  snprintf(path, sizeof path, "%s/%s", FM_MESHES, name);
  fm_deck d;
  fm_error e = {0};
  ck_assert_msg(fm_deck_read(path, &d, &e) == FM_OK, "%s: %s", path, e.msg);
  return d;
}

/* meshes/stepped_link.ini: every mode reaches the exact dynamic stiffness to
 * < 1e-10, and the observed order is 4 (cubic Hermite elements) where the
 * discretization dominates. */
START_TEST(converge_stepped_link) {
  fm_deck d = read_deck("stepped_link.ini");
  ck_assert(d.extended);
  fm_converge_result *r = NULL;
  fm_error e = {0};
  ck_assert_msg(fm_converge_link(&d.link, 4, 4096, 5, 1e-6, NULL, NULL, &r, &e) == FM_OK, "%s",
                e.msg);
  ck_assert_int_eq(r->nseg, 3);
  ck_assert_int_eq(r->nmeshes, 11); /* 3, 6, ..., 3072 */
  ck_assert_int_eq(r->elements[0], 3);
  double om[5];
  int nr = -1;
  ck_assert_int_eq(fm_exact_modes(&d.link, 5, om, &nr, &e), FM_OK);
  ck_assert_int_eq(nr, 0);
  int orders = 0;
  for (int j = 0; j < 5; j++) {
    double ex = om[j] / (2.0 * FM_PI), best = INFINITY;
    for (int i = 0; i < r->nmeshes; i++) {
      size_t q = (size_t)i * 5 + (size_t)j;
      double rel = fabs(r->hz[q] - ex) / ex;
      ck_assert_msg(fabs(rel - r->err[q]) <= 1e-15 + 1e-9 * rel,
                    "mode %d, %ld elements: reported error %.3e, recomputed %.3e", j + 1,
                    r->elements[i], r->err[q], rel);
      best = fmin(best, rel);
      if (i >= 2 && isfinite(r->order[q])) {
        ck_assert_msg(r->order[q] > 3.8 && r->order[q] < 4.2,
                      "mode %d, %ld elements: observed order %.3f not in [3.8, 4.2]", j + 1,
                      r->elements[i], r->order[q]);
        orders++;
      }
    }
    ck_assert_msg(best < 1e-10, "mode %d: best FE vs exact %.3e, not < 1e-10", j + 1, best);
  }
  ck_assert_msg(orders >= 30, "only %d orders in the discretization range", orders);
  ck_assert_msg(r->recommended == 96, "recommended %ld elements, want 96 (tol 1e-6)",
                r->recommended);
  fm_converge_result_free(r);
}
END_TEST

/* A free hub: mode 1 is rigid on every mesh (exact 0, no order), mode 2
 * still converges at order 4. */
START_TEST(converge_free_hub) {
  fm_model m = fm_test_table1(1, 100);
  fm_link l = fm_link_from_model(&m);
  l.kt = 0.0;
  l.jm = 1e-4;
  fm_converge_result *r = NULL;
  fm_error e = {0};
  ck_assert_msg(fm_converge_link(&l, 8, 256, 3, 1e-6, NULL, NULL, &r, &e) == FM_OK, "%s", e.msg);
  ck_assert_int_eq(r->nmeshes, 6);
  ck_assert(r->exact_hz[0] == 0.0);
  for (int i = 0; i < r->nmeshes; i++) {
    size_t q = (size_t)i * 3;
    ck_assert_msg(r->hz[q] == 0.0 && r->err[q] == 0.0 && !isfinite(r->order[q]),
                  "%ld elements: the rigid mode has f %g, error %g", r->elements[i], r->hz[q],
                  r->err[q]);
    if (i >= 1)
      ck_assert_msg(fabs(r->order[q + 1] - 4.0) < 0.1, "mode 2 order %.3f at %ld elements",
                    r->order[q + 1], r->elements[i]);
  }
  ck_assert_msg(r->predicted > 0, "no O(h^4) prediction with a rigid mode");
  fm_converge_result_free(r);
}
END_TEST

static Suite *make(void) {
  Suite *s = suite_create("study_link");
  TCase *c = tcase_create("converge");
  tcase_add_test(c, converge_stepped_link);
  tcase_add_test(c, converge_free_hub);
  suite_add_tcase(s, c);
  return s;
}

FM_RUN_SUITE(make)

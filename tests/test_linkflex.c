/* test_linkflex.c -- the extended link's statics operator (fm_linkflex.h)
 * against an independent solve: LAPACK's Cholesky (dposv) of the assembled K
 * on meshes small enough for K's conditioning not to matter, feature by
 * feature and all at once; a free hub by the defining property (K u = f for
 * a balanced f, theta_0 = 0). */
#include "fm_linkflex.h"
#include "fm_test.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Table 1 steel link with cables: 0.6 m, EI 0.1775, rho 0.164. */
static fm_link base_link(long el) {
  fm_model m = fm_test_table1(1, el);
  return fm_link_from_model(&m);
}

/* Dense K (upper, column-major) of fe. */
static double *dense_k(const fm_linkfe *fe) {
  int n = fe->n;
  double *k = calloc((size_t)n * (size_t)n, sizeof *k);
  for (long q = 0; q < fe->nz; q++)
    k[(size_t)fe->ri[q] + (size_t)fe->ci[q] * (size_t)n] += fe->kv[q];
  return k;
}

/* max |u_flex - u_lapack| / max |u_lapack| for a load on every DOF. */
static double compare(const fm_link *l) {
  fm_error e = {0};
  ck_assert_msg(fm_link_check(l, &e) == FM_OK, "%s", e.msg);
  fm_linkfe *fe = fm_linkfe_new(l, &e);
  ck_assert_msg(fe != NULL, "%s", e.msg);
  fm_linkflex *f = fm_linkflex_new(fe, &e);
  ck_assert_msg(f != NULL, "%s", e.msg);
  int n = fe->n;
  double *k = dense_k(fe), *b = malloc((size_t)n * sizeof *b), *x = malloc((size_t)n * sizeof *x);
  double *w = malloc(fm_linkflex_work(f) * sizeof *w);
  for (int i = 0; i < n; i++)
    b[i] = x[i] = sin(1.0 + 0.7 * i) * (i % 3 == 1 ? 0.05 : 1.0);
  ck_assert_int_eq(LAPACKE_dposv(LAPACK_COL_MAJOR, 'U', n, 1, k, n, b, n), 0);
  fm_linkflex_solve(f, x, w);
  double dmax = 0.0, bmax = 0.0;
  for (int i = 0; i < n; i++) {
    dmax = fmax(dmax, fabs(x[i] - b[i]));
    bmax = fmax(bmax, fabs(b[i]));
  }
  free(k);
  free(b);
  free(x);
  free(w);
  fm_linkflex_free(f);
  fm_linkfe_free(fe);
  return dmax / bmax;
}

#define TOL 1e-11 /* dposv on <= 100 DOFs: cond(K) ~ 1e6..1e8, eps cond ~ 1e-9 at worst */

START_TEST(paper_link) {
  fm_link l = base_link(20);
  double d = compare(&l);
  ck_assert_msg(d < TOL, "paper link with cable: %.3g", d);
  l.has_cable = 0;
  d = compare(&l);
  ck_assert_msg(d < TOL, "paper link without cable: %.3g", d);
}
END_TEST

START_TEST(each_feature) {
  const char *what[] = {"segments",
                        "point mass+spring",
                        "point at the tip with spring",
                        "compliant hub",
                        "compliant hub + cable",
                        "offset payload + EA",
                        "pre-tension (compression)",
                        "pre-tension + compliant hub",
                        "ground spring, free hub"};
  for (int c = 0; c < 9; c++) {
    fm_link l = base_link(12);
    switch (c) {
    case 0:
      l.nseg = 3;
      for (int s = 0; s < 3; s++) {
        l.seg[s] = l.seg[0];
        l.seg[s].length = 0.2;
        l.seg[s].ei = 0.1775 * (1 + s);
        l.seg[s].elements = 5;
      }
      break;
    case 1:
      l.npts = 2;
      l.pts[0] = (fm_point){0.17, 0.01, 1e-5, 400.0};
      l.pts[1] = (fm_point){0.41, 0.0, 0.0, 2e3};
      break;
    case 2:
      l.npts = 1;
      l.pts[0] = (fm_point){0.6, 0.0, 0.0, 800.0};
      break;
    case 3:
      l.has_cable = 0;
      l.kt = 20.0;
      l.jm = 1e-4;
      break;
    case 4:
      l.kt = 20.0;
      l.jm = 1e-4;
      break;
    case 5:
      l.seg[0].ea = 4.3e6;
      l.ey = 0.005;
      l.ex = 0.01;
      break;
    case 6:
      l.t0 = 0.5;
      break;
    case 7:
      l.t0 = 0.3;
      l.kt = 50.0;
      break;
    case 8:
      l.has_cable = 0;
      l.kt = 0.0;
      l.jm = 1e-4;
      l.npts = 1;
      l.pts[0] = (fm_point){0.45, 0.0, 0.0, 300.0};
      break;
    }
    double d = compare(&l);
    ck_assert_msg(d < TOL, "%s: %.3g", what[c], d);
  }
}
END_TEST

START_TEST(all_at_once) {
  fm_link l = fm_test_all_features(10);
  double d = compare(&l);
  ck_assert_msg(d < TOL, "all features: %.3g", d);
}
END_TEST

/* Free hub (kt = 0, with and without cables, with pre-tension): for a
 * balanced load, u solves K u = f and has theta_0 = 0. */
START_TEST(free_hub) {
  for (int c = 0; c < 3; c++) {
    fm_link l = base_link(16);
    l.kt = 0.0;
    l.jm = 1e-4;
    l.has_cable = c > 0;
    l.t0 = c == 2 ? 0.3 : 0.0;
    fm_error e = {0};
    fm_linkfe *fe = fm_linkfe_new(&l, &e);
    fm_linkflex *f = fm_linkflex_new(fe, &e);
    ck_assert_msg(f != NULL, "%s", e.msg);
    const double *r = fm_linkflex_rigid(f);
    ck_assert_ptr_nonnull(r);
    int n = fe->n;
    double *k = dense_k(fe), *x = malloc((size_t)n * sizeof *x),
           *ku = calloc((size_t)n, sizeof *ku);
    double *w = malloc(fm_linkflex_work(f) * sizeof *w), rf = 0.0, rr = 0.0;
    for (int i = 0; i < n; i++) {
      x[i] = cos(0.3 + 1.1 * i);
      rf += r[i] * x[i];
      rr += r[i] * r[i];
    }
    for (int i = 0; i < n; i++) /* balance: r^T f = 0 */
      x[i] -= rf / rr * r[i];
    double *f0 = malloc((size_t)n * sizeof *f0), fmaxv = 0.0;
    memcpy(f0, x, (size_t)n * sizeof *f0);
    fm_linkflex_solve(f, x, w);
    for (int j = 0; j < n; j++) /* K u from the upper triangle */
      for (int i = 0; i <= j; i++) {
        double a = k[(size_t)i + (size_t)j * (size_t)n];
        ku[i] += a * x[j];
        if (i != j)
          ku[j] += a * x[i];
      }
    double dmax = 0.0;
    for (int i = 0; i < n; i++) {
      dmax = fmax(dmax, fabs(ku[i] - f0[i]));
      fmaxv = fmax(fmaxv, fabs(f0[i]));
    }
    ck_assert_msg(dmax < 1e-9 * fmaxv, "free hub case %d: |K u - f| = %.3g of %.3g", c, dmax,
                  fmaxv);
    ck_assert_msg(fabs(x[fe->dof_t[0]]) < 1e-12, "free hub case %d: theta_0 = %.3g", c,
                  x[fe->dof_t[0]]);
    free(k);
    free(x);
    free(ku);
    free(w);
    free(f0);
    fm_linkflex_free(f);
    fm_linkfe_free(fe);
  }
}
END_TEST

static Suite *suite(void) {
  Suite *s = suite_create("linkflex");
  TCase *tc = tcase_create("core");
  tcase_add_test(tc, paper_link);
  tcase_add_test(tc, each_feature);
  tcase_add_test(tc, all_at_once);
  tcase_add_test(tc, free_hub);
  suite_add_tcase(s, tc);
  return s;
}

FM_RUN_SUITE(suite)

/* test_linkflex.c -- the extended link's statics operator (fm_linkflex.h)
 * against an independent solve: LAPACK's Cholesky (dposv) of the assembled K
 * on meshes small enough for K's conditioning not to matter, feature by
 * feature and all at once; a free hub by the defining property (K u = f for
 * a balanced f, theta_0 = 0). */
#include "fm_linkflex.h"
#include "fm_linkmodes.h"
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

/* max |M X - reference| / max |reference| over p = 3 columns, whole and by
 * row blocks of 7 (the larger), M X from the upper-triangle lists. */
static double mass_check(const fm_link *l) {
  fm_error e = {0};
  fm_linkfe *fe = fm_linkfe_new(l, &e);
  ck_assert_msg(fe != NULL, "%s", e.msg);
  fm_linkflex *f = fm_linkflex_new(fe, &e);
  ck_assert_msg(f != NULL, "%s", e.msg);
  const int n = fe->n, p = 3;
  const size_t un = (size_t)n, np = un * (size_t)p;
  double *x = malloc(np * sizeof *x), *y = malloc(np * sizeof *y);
  double *yb = malloc(np * sizeof *yb), *ref = calloc(np, sizeof *ref);
  for (size_t i = 0; i < np; i++)
    x[i] = sin(0.4 + 0.9 * (double)i);
  for (int c = 0; c < p; c++)
    for (long q = 0; q < fe->nz; q++) {
      int i = fe->ri[q], j = fe->ci[q];
      ref[(size_t)c * un + (size_t)i] += fe->mv[q] * x[(size_t)c * un + (size_t)j];
      if (i != j)
        ref[(size_t)c * un + (size_t)j] += fe->mv[q] * x[(size_t)c * un + (size_t)i];
    }
  fm_linkflex_mass_rows(f, x, n, p, 0, n, y, n);
  for (int r0 = 0; r0 < n; r0 += 7)
    fm_linkflex_mass_rows(f, x, n, p, r0, r0 + 7 < n ? r0 + 7 : n, yb + (size_t)r0, n);
  double d = 0.0, rm = 0.0;
  for (size_t i = 0; i < np; i++) {
    d = fmax(d, fmax(fabs(y[i] - ref[i]), fabs(yb[i] - ref[i])));
    rm = fmax(rm, fabs(ref[i]));
  }
  free(x);
  free(y);
  free(yb);
  free(ref);
  fm_linkflex_free(f);
  fm_linkfe_free(fe);
  return d / rm;
}

/* The cascade's products against independent ones: fm_linkflex_mass_rows
 * (whole, and by row blocks as the refinement's Gram step takes it) against
 * M X from the assembled lists, on the all-features link (two segments of
 * different h and rho, a point, EA, a compliant hub) and on it with h = 1/32
 * in both segments (the same h bit for bit, different rho: the element
 * matrix kept from one element to the next must still follow rho); fm_linkfe_interp_cols
 * against the exact fields it must reproduce (w cubic and its slope, u
 * linear) from the 10-element mesh onto a 3x finer one. */
START_TEST(mass_and_interp) {
  fm_link l = fm_test_all_features(10), le = fm_test_all_features(8);
  le.seg[0].length = le.seg[1].length = 0.25; /* h = 1/32 exactly in both */
  le.pts[0].x = 0.125;
  double d0 = mass_check(&l), d1 = mass_check(&le);
  ck_assert_msg(d0 < 1e-14 && d1 < 1e-14, "M X off by %.3g, %.3g (equal h)", d0, d1);
  fm_error e = {0};
  fm_linkfe *fe = fm_linkfe_new(&l, &e);
  ck_assert_msg(fe != NULL, "%s", e.msg);
  const int n = fe->n, p = 3;
  const size_t un = (size_t)n;
  double *x = malloc(un * (size_t)p * sizeof *x);
  /* interpolation from the 10-element mesh onto a 3x finer one */
  fm_link lf = l;
  for (int s = 0; s < lf.nseg; s++)
    lf.seg[s].elements *= 3;
  fm_linkfe *ff = fm_linkfe_new(&lf, &e);
  ck_assert_msg(ff != NULL, "%s", e.msg);
  const int nf = ff->n;
  double *xf = malloc((size_t)nf * (size_t)p * sizeof *xf);
  for (int c = 0; c < p; c++) { /* w = a x + b x^2 + d x^3, u = g x */
    const double a = 1.0 + c, b = -2.0 + 0.5 * c, d = 3.0 - c, g = 0.01 * (c + 1);
    double *xc = x + (size_t)c * un;
    if (fe->dof_t[0] >= 0)
      xc[fe->dof_t[0]] = a;
    for (int j = 1; j < fe->nnodes; j++) {
      double s = fe->x[j];
      xc[fe->dof_w[j]] = a * s + b * s * s + d * s * s * s;
      xc[fe->dof_t[j]] = a + 2 * b * s + 3 * d * s * s;
      if (fe->dof_u[j] >= 0)
        xc[fe->dof_u[j]] = g * s;
    }
  }
  fm_linkfe_interp_cols(fe, x, (size_t)n, p, ff, xf, (size_t)nf);
  double di = 0.0;
  for (int c = 0; c < p; c++) {
    const double a = 1.0 + c, b = -2.0 + 0.5 * c, d = 3.0 - c, g = 0.01 * (c + 1);
    const double *xq = xf + (size_t)c * (size_t)nf;
    for (int j = 1; j < ff->nnodes; j++) {
      double s = ff->x[j];
      di = fmax(di, fabs(xq[ff->dof_w[j]] - (a * s + b * s * s + d * s * s * s)));
      di = fmax(di, fabs(xq[ff->dof_t[j]] - (a + 2 * b * s + 3 * d * s * s)));
      if (ff->dof_u[j] >= 0)
        di = fmax(di, fabs(xq[ff->dof_u[j]] - g * s));
    }
    if (ff->dof_t[0] >= 0)
      di = fmax(di, fabs(xq[ff->dof_t[0]] - a));
  }
  ck_assert_msg(di < 1e-13, "Hermite interpolation of a cubic: off by %.3g", di);
  free(x);
  free(xf);
  fm_linkfe_free(ff);
  fm_linkfe_free(fe);
}
END_TEST

/* The Sturm count (fm_linkfe_count) against LAPACK's eigenvalues of the
 * assembled pencil (dsygv): between every two consecutive eigenvalues the
 * count is the number below.  The link has both segments with the same h
 * (1/32 exactly) and rho but different EA, so that an element matrix kept
 * from one element to the next must still follow EA; a point, a compliant
 * hub, the cables and the compression as in the all-features deck. */
START_TEST(sturm_between_eigenvalues) {
  fm_link l = fm_test_all_features(8);
  l.seg[0].length = l.seg[1].length = 0.25;
  l.seg[1].rho = l.seg[0].rho;
  l.pts[0].x = 0.125;
  fm_error e = {0};
  fm_linkfe *fe = fm_linkfe_new(&l, &e);
  ck_assert_msg(fe != NULL, "%s", e.msg);
  const int n = fe->n;
  double *k = dense_k(fe), *m = calloc((size_t)n * (size_t)n, sizeof *m);
  double *w = malloc((size_t)n * sizeof *w);
  for (long q = 0; q < fe->nz; q++)
    m[(size_t)fe->ri[q] + (size_t)fe->ci[q] * (size_t)n] += fe->mv[q];
  ck_assert_int_eq(LAPACKE_dsygv(LAPACK_COL_MAJOR, 1, 'N', 'U', n, k, n, m, n, w), 0);
  int checked = 0;
  for (int i = 0; i + 1 < n; i++) {
    if (!(w[i + 1] - w[i] > 1e-6 * fabs(w[i + 1])))
      continue;
    long c = -1;
    ck_assert_int_eq(fm_linkfe_count(fe, 0.5 * (w[i] + w[i + 1]), &c, &e), FM_OK);
    ck_assert_msg(c == i + 1, "count %ld between eigenvalues %d and %d (%.6g, %.6g)", c, i + 1,
                  i + 2, w[i], w[i + 1]);
    checked++;
  }
  ck_assert_int_ge(checked, n - 2);
  free(k);
  free(m);
  free(w);
  fm_linkfe_free(fe);
}
END_TEST

static Suite *suite(void) {
  Suite *s = suite_create("linkflex");
  TCase *tc = tcase_create("core");
  tcase_add_test(tc, paper_link);
  tcase_add_test(tc, each_feature);
  tcase_add_test(tc, all_at_once);
  tcase_add_test(tc, free_hub);
  tcase_add_test(tc, mass_and_interp);
  tcase_add_test(tc, sturm_between_eigenvalues);
  suite_add_tcase(s, tc);
  return s;
}

FM_RUN_SUITE(suite)

/* test_element.c -- Hermite element matrices, assembly, the statics solve and
 * the element-wise energy form against their defining properties. */
#include "fm_fem.h"
#include "fm_test.h"

#include <string.h>

static double quad(const double a[16], const double x[4], const double y[4]) {
  double s = 0.0;
  for (int i = 0; i < 4; i++)
    for (int j = 0; j < 4; j++)
      s += x[i] * a[4 * i + j] * y[j];
  return s;
}

START_TEST(symmetric) {
  double ke[16], me[16];
  fm_element_stiffness(0.013, 0.1775, ke);
  fm_element_mass(0.013, 0.164, me);
  for (int i = 0; i < 4; i++)
    for (int j = 0; j < 4; j++) {
      ck_assert_msg(ke[4 * i + j] == ke[4 * j + i], "K_e(%d,%d) != K_e(%d,%d)", i, j, j, i);
      ck_assert_msg(me[4 * i + j] == me[4 * j + i], "M_e(%d,%d) != M_e(%d,%d)", i, j, j, i);
    }
}
END_TEST

START_TEST(rigid_body_null_space) {
  const double h = 0.037, ei = 2.5;
  double ke[16], f[4];
  fm_element_stiffness(h, ei, ke);
  /* translation w = 1 and rotation about node 1: w = s, w' = 1 */
  const double modes[2][4] = {{1, 0, 1, 0}, {0, 1, h, 1}};
  for (int r = 0; r < 2; r++)
    for (int i = 0; i < 4; i++) {
      f[i] = 0.0;
      for (int j = 0; j < 4; j++)
        f[i] += ke[4 * i + j] * modes[r][j];
      double scale = 12.0 * ei / (h * h * h);
      ck_assert_msg(fabs(f[i]) <= 1e-13 * scale, "rigid mode %d: (K_e u)_%d = %g, want 0 (tol %g)",
                    r, i, f[i], 1e-13 * scale);
    }
}
END_TEST

START_TEST(element_mass_sums_to_rho_h) {
  const double h = 0.021, rho = 0.164;
  double me[16];
  fm_element_mass(h, rho, me);
  const double u[4] = {1, 0, 1, 0};
  double m = quad(me, u, u);
  ck_assert_msg(fabs(m - rho * h) <= 1e-15 * rho * h, "u^T M_e u = %.17g, want rho h = %.17g", m,
                rho * h);
  /* rotary inertia of the element about node 1 under rigid rotation: rho h^3/3 */
  const double r[4] = {0, 1, h, 1};
  double j = quad(me, r, r), want = rho * h * h * h / 3.0;
  ck_assert_msg(fabs(j - want) <= 1e-14 * want, "rotation: %.17g, want rho h^3/3 = %.17g", j, want);
}
END_TEST

/* Static tip deflection of the cantilever: P L^3 / (3 EI) (exact for Hermite). */
START_TEST(flex_solve_cantilever_tip_load) {
  fm_model m = fm_test_table1(0, 7);
  fm_error e = {0};
  fm_system *s = fm_system_new(&m, &e);
  ck_assert_ptr_nonnull(s);
  double *x = calloc((size_t)s->n, sizeof *x), *w = calloc((size_t)s->n, sizeof *w);
  x[s->n - 2] = 2.0; /* N */
  fm_flex_solve(s, x, w);
  double want = 2.0 * pow(m.length, 3) / (3.0 * m.ei), got = x[s->n - 2];
  ck_assert_msg(fabs(got - want) <= 1e-14 * want, "tip deflection %.17g, want PL^3/3EI = %.17g",
                got, want);
  double want_t = 2.0 * m.length * m.length / (2.0 * m.ei);
  ck_assert_msg(fabs(x[s->n - 1] - want_t) <= 1e-14 * want_t, "tip slope %.17g, want %.17g",
                x[s->n - 1], want_t);
  free(x);
  free(w);
  fm_system_free(s);
}
END_TEST

/* K (flex_solve f) = f for arbitrary loads, with the cable spring. */
START_TEST(flex_solve_inverts_assembled_k) {
  fm_model m = fm_test_table1(1, 50);
  fm_error e = {0};
  fm_system *s = fm_system_new(&m, &e);
  ck_assert_ptr_nonnull(s);
  size_t n = (size_t)s->n;
  double *f = malloc(n * sizeof *f), *u = malloc(n * sizeof *u), *ku = malloc(n * sizeof *ku);
  double *w = malloc(n * sizeof *w), fmax_ = 0.0;
  srand(7);
  for (size_t i = 0; i < n; i++) {
    f[i] = (double)rand() / RAND_MAX - 0.5;
    fmax_ = fmax(fmax_, fabs(f[i]));
  }
  memcpy(u, f, n * sizeof *u);
  fm_flex_solve(s, u, w);
  fm_matrix_mv(s, FM_STIFFNESS, u, ku);
  double worst = 0.0;
  for (size_t i = 0; i < n; i++)
    worst = fmax(worst, fabs(ku[i] - f[i]));
  /* normwise: ||K u - f|| <= c eps ||K|| ||u|| */
  double un = 0.0;
  for (size_t i = 0; i < n; i++)
    un = fmax(un, fabs(u[i]));
  double tol = 1e3 * 2.2e-16 * fm_matrix_norm1(s, FM_STIFFNESS) * un;
  ck_assert_msg(worst <= tol, "||K u - f||_inf = %g > %g", worst, tol);
  /* the energy form equals u^T K u from the band */
  double quadk = 0.0;
  for (size_t i = 0; i < n; i++)
    quadk += u[i] * ku[i];
  double en = fm_energy(s, u, u);
  ck_assert_msg(fabs(en - quadk) <= 1e-10 * fabs(quadk), "energy %.17g vs u^T K u %.17g", en,
                quadk);
  free(f);
  free(u);
  free(ku);
  free(w);
  fm_system_free(s);
}
END_TEST

/* Diagonal entry (i, i) of K or M from the band fill. */
static double diag(const fm_system *s, fm_matrix which, int i) {
  fm_band *b = fm_band_new(s->n, FM_KD);
  fm_matrix_band(s, which, b->ab);
  double d = *fm_band_at(b, i, i);
  fm_band_free(b);
  return d;
}

START_TEST(tip_terms_lumped) {
  fm_model m = fm_test_table1(1, 3);
  fm_model bare = m;
  bare.mp = bare.jp = 0.0;
  bare.has_cable = 0;
  fm_error e = {0};
  fm_system *s = fm_system_new(&m, &e), *b = fm_system_new(&bare, &e);
  int n = s->n;
  double dm = diag(s, FM_MASS, n - 2) - diag(b, FM_MASS, n - 2);
  double dj = diag(s, FM_MASS, n - 1) - diag(b, FM_MASS, n - 1);
  double dk = diag(s, FM_STIFFNESS, n - 2) - diag(b, FM_STIFFNESS, n - 2);
  double kc = 3700.0 * 0.01 / (0.01 + 0.36); /* k D^2/(D^2+L^2), Eq. 6 */
  ck_assert_msg(fabs(dm - 0.01) < 1e-15, "tip mass added %.17g, want 0.01", dm);
  ck_assert_msg(fabs(dj - 3.537e-3) < 1e-15, "tip inertia added %.17g, want 3.537e-3", dj);
  ck_assert_msg(fabs(dk - kc) < 1e-12 * kc, "tip spring added %.17g, want kc %.17g", dk, kc);
  ck_assert_msg(fabs(kc - 100.0) < 1e-12, "kc for Table 1 = %.17g, want 100 N/m", kc);
  fm_system_free(s);
  fm_system_free(b);
}
END_TEST

/* The element-by-element products and norms equal those of the assembled band. */
START_TEST(matrix_free_equals_band) {
  fm_model m = fm_test_table1(1, 9);
  fm_error e = {0};
  fm_system *s = fm_system_new(&m, &e);
  const fm_matrix which[2] = {FM_STIFFNESS, FM_MASS};
  size_t n = (size_t)s->n;
  double *x = malloc(n * sizeof *x), *y1 = malloc(n * sizeof *y1), *y2 = malloc(n * sizeof *y2);
  for (size_t i = 0; i < n; i++)
    x[i] = sin(1.0 + (double)i);
  for (int w = 0; w < 2; w++) {
    fm_band *b = fm_band_new(s->n, FM_KD);
    fm_matrix_band(s, which[w], b->ab);
    fm_band_mv(b, x, y1);
    fm_matrix_mv(s, which[w], x, y2);
    double scale = fm_band_norm1(b), nf = fm_matrix_norm1(s, which[w]);
    for (size_t i = 0; i < n; i++)
      ck_assert_msg(fabs(y1[i] - y2[i]) <= 1e-14 * scale, "%s row %zu: band %.17g, element-wise %.17g",
                    w ? "M" : "K", i, y1[i], y2[i]);
    ck_assert_msg(fabs(scale - nf) <= 1e-14 * scale, "%s norm: band %.17g, element-wise %.17g",
                  w ? "M" : "K", scale, nf);
    fm_band_free(b);
  }
  free(x);
  free(y1);
  free(y2);
  fm_system_free(s);
}
END_TEST

static Suite *suite(void) {
  Suite *s = suite_create("element");
  TCase *t = tcase_create("core");
  tcase_add_test(t, symmetric);
  tcase_add_test(t, rigid_body_null_space);
  tcase_add_test(t, element_mass_sums_to_rho_h);
  tcase_add_test(t, flex_solve_cantilever_tip_load);
  tcase_add_test(t, flex_solve_inverts_assembled_k);
  tcase_add_test(t, tip_terms_lumped);
  tcase_add_test(t, matrix_free_equals_band);
  suite_add_tcase(s, t);
  return s;
}
FM_RUN_SUITE(suite)

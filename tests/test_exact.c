/* test_exact.c -- the exact dynamic-stiffness solver of the extended link
 * (fm_exact.h) and the link's cable stiffness (fm_link.h), each against an
 * independent reference: the paper's determinant (fm_analytic.h), classical
 * beam and rod frequency equations solved here by bisection, and
 * finite differences of the cable potential. */
#include "fm_analytic.h"
#include "fm_exact.h"
#include "fm_test.h"

#include <float.h>
#include <string.h>

#define PI 3.14159265358979323846

/* One uniform segment, clamped, axially rigid, nothing attached. */
static fm_link plain(double len, double ei, double rho) {
  fm_link l;
  memset(&l, 0, sizeof l);
  l.nseg = 1;
  l.seg[0] = (fm_segment){len, ei, rho, INFINITY, 10};
  l.kt = INFINITY;
  return l;
}

static double rel(double a, double b) {
  return fabs(a - b) / fabs(b);
}

/* Roots of f on (a, b) by a scan of step dx and bisection to full precision. */
typedef double (*fn)(double x, const double *p);
static int scan_roots(fn f, const double *p, double a, double b, double dx, double *x, int nmax) {
  int n = 0;
  double xl = a, fl = f(a, p);
  while (xl < b && n < nmax) {
    double xr = xl + dx, fr = f(xr, p);
    if ((fl < 0) != (fr < 0)) {
      double lo = xl, hi = xr, flo = fl;
      for (int it = 0; it < 200 && hi - lo > 2 * DBL_EPSILON * hi; it++) {
        double m = 0.5 * (lo + hi), fm = f(m, p);
        if ((fm < 0) == (flo < 0)) {
          lo = m;
          flo = fm;
        } else {
          hi = m;
        }
      }
      x[n++] = 0.5 * (lo + hi);
    }
    xl = xr;
    fl = fr;
  }
  return n;
}

static void modes_ok(const fm_link *l, int n, double *w, int *nr) {
  fm_error e = {0};
  fm_status st = fm_exact_modes(l, n, w, nr, &e);
  ck_assert_msg(st == FM_OK, "fm_exact_modes: %s", e.msg);
}

/* (a) The paper's six cases through fm_link_from_model against the
 * determinant (1e-10) and REFERENCE.md's recomputed digits. */
START_TEST(paper_cases) {
  const double scale[3] = {1.0, 110.0 / 207.0, 69.0 / 207.0}; /* steel, copper, alu (Table 3) */
  const double ref[6][5] = {{1.044648, 3.124261, 13.10975, 32.16572, 60.13369},
                            {2.724224, 6.935316, 14.37799, 32.53828, 60.28499},
                            {0.761520, 2.277500, 9.556646, 23.44793, 43.83581},
                            {2.003453, 6.130329, 11.51424, 23.99145, 44.04842},
                            {0.603128, 1.803793, 7.568916, 18.57089, 34.71820},
                            {1.592301, 5.349325, 10.17504, 19.31187, 34.99508}};
  for (int c = 0; c < 6; c++) {
    fm_model m = fm_test_table1(c % 2, 100);
    m.ei *= scale[c / 2];
    fm_det_params p = fm_det_params_of(&m);
    double x[5], w[5];
    int nr = -1;
    fm_error e = {0};
    ck_assert_int_eq(fm_det_roots(&p, 5, x, &e), FM_OK);
    fm_link l = fm_link_from_model(&m);
    modes_ok(&l, 5, w, &nr);
    ck_assert_int_eq(nr, 0);
    for (int i = 0; i < 5; i++) {
      double f = w[i] / (2 * PI), fa = fm_det_hz(&m, x[i]);
      ck_assert_msg(rel(f, fa) <= 1e-10,
                    "case %d mode %d: exact %.12f Hz vs determinant %.12f, "
                    "rel %.2e > tol 1e-10",
                    c, i + 1, f, fa, rel(f, fa));
      ck_assert_msg(fabs(f - ref[c][i]) <= 6e-7 * ref[c][i] + 5e-7,
                    "case %d mode %d: exact %.7f Hz vs REFERENCE %.7g", c, i + 1, f, ref[c][i]);
    }
  }
}
END_TEST

/* (b) The same steel link with cables, described redundantly: three equal
 * segments, a near-rigid hub spring, an explicit zero offset and massless
 * points (one inside a segment, one on a segment end): unchanged to 1e-9. */
START_TEST(redundant_descriptions) {
  fm_model m = fm_test_table1(1, 100);
  fm_det_params p = fm_det_params_of(&m);
  double x[5], w[5];
  fm_error e = {0};
  ck_assert_int_eq(fm_det_roots(&p, 5, x, &e), FM_OK);
  fm_link l = fm_link_from_model(&m);
  l.nseg = 3;
  for (int i = 0; i < 3; i++)
    l.seg[i] = (fm_segment){0.2, m.ei, m.rho, INFINITY, 10};
  l.kt = 1e14;
  l.jm = 1e-4;
  l.ex = 0.0;
  l.ey = 0.0;
  l.npts = 2;
  l.pts[0] = (fm_point){0.3, 0.0, 0.0, 0.0};
  l.pts[1] = (fm_point){0.4, 0.0, 0.0, 0.0};
  int nr = -1;
  modes_ok(&l, 5, w, &nr);
  ck_assert_int_eq(nr, 0);
  for (int i = 0; i < 5; i++) {
    double f = w[i] / (2 * PI), fa = fm_det_hz(&m, x[i]);
    ck_assert_msg(rel(f, fa) <= 1e-9,
                  "mode %d: split link %.12f Hz vs determinant %.12f, rel "
                  "%.2e > tol 1e-9",
                  i + 1, f, fa, rel(f, fa));
  }
}
END_TEST

/* (c) Clamped-free beam: 1 + cos x cosh x = 0 (Blevins, Table 8-1). */
START_TEST(cantilever) {
  const double want[3] = {1.8751040687, 4.6940911330, 7.8547574382};
  fm_link l = plain(1.0, 1.0, 1.0); /* omega = x^2 */
  double w[3];
  int nr = -1;
  modes_ok(&l, 3, w, &nr);
  ck_assert_int_eq(nr, 0);
  for (int i = 0; i < 3; i++)
    ck_assert_msg(rel(w[i], want[i] * want[i]) <= 1e-10,
                  "cantilever mode %d: omega %.12f vs x^2 %.12f, rel %.2e > tol 1e-10", i + 1, w[i],
                  want[i] * want[i], rel(w[i], want[i] * want[i]));
}
END_TEST

/* The uniform cantilever's 300 lowest modes (omega = x^2 at L = EI = rho = 1)
 * against the roots of 1 + cos x cosh x = 0, written cos x + 1/cosh x = 0
 * (no overflow) and bisected to an ulp near (2i - 1) pi / 2: 1e-12.  At mode
 * 300 the count assembles some 500 DOFs, so the banded LDL^T of
 * fm_inertia.h is the one counting (dense below 64 DOFs). */
static double cantilever_root(int i) {
  double lo = (2.0 * i - 1.0) * FM_PI / 2.0 - 0.5, hi = lo + 1.0;
  double glo = cos(lo) + 1.0 / cosh(lo);
  for (int it = 0; it < 200 && hi - lo > 2.0 * DBL_EPSILON * hi; it++) {
    double mid = 0.5 * (lo + hi), g = cos(mid) + 1.0 / cosh(mid);
    if ((g > 0.0) == (glo > 0.0)) {
      lo = mid;
      glo = g;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

START_TEST(cantilever_many_modes) {
  enum { N = 300 };
  fm_link l = plain(1.0, 1.0, 1.0);
  static double w[N];
  int nr = -1;
  modes_ok(&l, N, w, &nr);
  double worst = 0.0;
  for (int i = 0; i < N; i++) {
    double x = cantilever_root(i + 1), r = rel(w[i], x * x);
    worst = fmax(worst, r);
    ck_assert_msg(r <= 1e-12, "cantilever mode %d: omega %.17g vs x^2 %.17g, rel %.2e > 1e-12",
                  i + 1, w[i], x * x, r);
  }
  printf("cantilever, 300 modes: worst rel. difference %.2e\n", worst);
}
END_TEST

/* Pinned-free beam whose hinge carries the rotary inertia J, G = J/(rho L^3),
 * x = bL (derived from EI w''(0) + omega^2 J w'(0) = 0, w(0) = 0 and the free
 * end): (cos x sinh x - sin x cosh x) - G x^3 (1 + cos x cosh x) = 0,
 * divided here by cosh x. */
static double pinned_inertia(double x, const double *g) {
  return cos(x) * tanh(x) - sin(x) - g[0] * x * x * x * (1.0 / cosh(x) + cos(x));
}

START_TEST(pinned_free_hub_inertia) {
  const double cf[3] = {1.8751040687, 4.6940911330, 7.8547574382};
  const double pf[2] = {3.9266023120, 7.0685827456}; /* tan x = tanh x, Blevins Table 8-1 */
  double x[3];
  /* the equation's limits */
  double g0 = 0.0, ginf = 1e12;
  ck_assert_int_eq(scan_roots(pinned_inertia, &g0, 0.5, 8.0, 1e-3, x, 2), 2);
  for (int i = 0; i < 2; i++)
    ck_assert_msg(rel(x[i], pf[i]) <= 1e-10, "G = 0 root %d: %.12f vs tan = tanh %.12f", i + 1,
                  x[i], pf[i]);
  ck_assert_int_eq(scan_roots(pinned_inertia, &ginf, 0.5, 8.0, 1e-3, x, 3), 3);
  for (int i = 0; i < 3; i++)
    ck_assert_msg(rel(x[i], cf[i]) <= 1e-10, "G = 1e12 root %d: %.12f vs clamped-free %.12f", i + 1,
                  x[i], cf[i]);
  /* the exact solver: one rigid mode, then the equation's roots */
  const double gs[4] = {0.0, 0.1, 1.0, 10.0};
  for (int c = 0; c < 4; c++) {
    fm_link l = plain(1.0, 1.0, 1.0);
    l.kt = 0.0;
    l.jm = gs[c];
    double w[4];
    int nr = -1;
    modes_ok(&l, 4, w, &nr);
    ck_assert_int_eq(nr, 1);
    ck_assert(w[0] == 0.0);
    ck_assert_int_eq(scan_roots(pinned_inertia, &gs[c], 0.5, 12.0, 1e-3, x, 3), 3);
    for (int i = 0; i < 3; i++)
      ck_assert_msg(rel(w[i + 1], x[i] * x[i]) <= 1e-10,
                    "pinned-free G = %g mode %d: omega %.12f vs equation %.12f, rel %.2e > 1e-10",
                    gs[c], i + 2, w[i + 1], x[i] * x[i], rel(w[i + 1], x[i] * x[i]));
    if (c == 0) /* jm = 0: pinned-free, tan x = tanh x */
      for (int i = 0; i < 2; i++)
        ck_assert_msg(rel(sqrt(w[i + 1]), pf[i]) <= 1e-10,
                      "jm = 0 mode %d: x %.12f vs tan = tanh %.10f, tol 1e-10", i + 2,
                      sqrt(w[i + 1]), pf[i]);
    long cnt = -1;
    fm_error e = {0};
    ck_assert_int_eq(fm_exact_count(&l, 0.5 * w[1], &cnt, &e), FM_OK);
    ck_assert_msg(cnt == 1, "G = %g: count below mode 2 is %ld, want 1 (the rigid mode)", gs[c],
                  cnt);
  }
  /* a ground spring removes the rigid mode */
  fm_link l = plain(1.0, 1.0, 1.0);
  l.kt = 0.0;
  l.npts = 1;
  l.pts[0] = (fm_point){1.0, 0.0, 0.0, 1.0};
  ck_assert_int_eq(fm_exact_nrigid(&l), 0);
}
END_TEST

/* Clamped-free beam-column under the dead compression N (EI = rho = L = 1):
 * Delta/cosh(aL) = 2 a^2 b^2 sech(aL) + (a^4 + b^4) cos(bL)
 *                  - a b (b^2 - a^2) tanh(aL) sin(bL),
 * a^2, -b^2 the roots of s^2 + N s - omega^2 = 0 (free end: w'' = 0,
 * w''' + N w' = 0). */
static double column(double w, const double *n) {
  double r = sqrt(n[0] * n[0] + 4.0 * w * w), a = sqrt(0.5 * (r - n[0])),
         b = sqrt(0.5 * (r + n[0]));
  double a2 = a * a, b2 = b * b;
  return 2 * a2 * b2 / cosh(a) + (a2 * a2 + b2 * b2) * cos(b) -
         a * b * (b2 - a2) * tanh(a) * sin(b);
}

/* (d) Axial force: compression lowers mode 1 toward 0 at the Euler load, tension raises it. */
START_TEST(beam_column) {
  const double pcr = PI * PI / 4.0;
  const double ns[4] = {0.0, 0.5 * pcr, 0.99 * pcr, -2.0 * pcr};
  double w[4][3];
  fm_link l = plain(1.0, 1.0, 1.0);
  for (int c = 0; c < 4; c++) {
    double x[3];
    int nr = -1;
    fm_error e = {0};
    ck_assert_msg(fm_exact_modes_force(&l, ns[c], 3, w[c], &nr, &e) == FM_OK, "%s", e.msg);
    ck_assert_int_eq(scan_roots(column, &ns[c], 1e-3, 80.0, 1e-3, x, 3), 3);
    for (int i = 0; i < 3; i++)
      ck_assert_msg(rel(w[c][i], x[i]) <= 1e-10,
                    "N = %g mode %d: exact %.12f vs column determinant %.12f, rel %.2e > 1e-10",
                    ns[c], i + 1, w[c][i], x[i], rel(w[c][i], x[i]));
  }
  double ratio = w[2][0] * w[2][0] / (w[0][0] * w[0][0]);
  /* omega_1^2(N) ~ omega_1^2(0) (1 - N/Pcr) is approximate: 10 % on the 1 % left */
  ck_assert_msg(fabs(ratio / 0.01 - 1.0) < 0.1,
                "N = 0.99 Pcr: omega1^2 ratio %.5f, want 0.01 +- 10%%", ratio);
  for (int i = 0; i < 3; i++)
    ck_assert_msg(w[3][i] > w[0][i], "tension mode %d: %.6f not above %.6f", i + 1, w[3][i],
                  w[0][i]);
  /* beyond the Euler load the column is unstable: refused */
  double wb[1];
  fm_error e = {0};
  ck_assert_int_eq(fm_exact_modes_force(&l, 1.01 * pcr, 1, wb, NULL, &e), FM_ENUM);
}
END_TEST

static double rod(double x, const double *r) {
  return x * sin(x) - r[0] * cos(x);
}

/* (e) Clamped-free rod with a tip mass M: (gamma L) tan(gamma L) = rho L / M.
 * The axial DOF is switched on by a vanishing offset ey, so the bending modes
 * of the cantilever with tip mass M (fm_det, Mp = M/(rho L)) interleave,
 * uncoupled: the spectrum is the union of both. */
START_TEST(axial_rod) {
  fm_link l = plain(1.0, 1.0, 1.0);
  l.seg[0].ea = 1.0; /* omega = gamma */
  l.mp = 0.5;
  l.ey = 1e-200;
  ck_assert(fm_link_axial(&l));
  const double r = 1.0 / l.mp;
  double ax[6], be[4], ref[8];
  ck_assert_int_eq(scan_roots(rod, &r, 1e-3, 20.0, 1e-3, ax, 6), 6);
  fm_det_params p = {l.mp, 0.0, 0.0};
  fm_error e = {0};
  ck_assert_int_eq(fm_det_roots(&p, 4, be, &e), FM_OK);
  int na = 0, nb = 0;
  for (int i = 0; i < 6; i++) { /* merge, bending omega = (bL)^2 */
    if (na < 6 && (nb >= 4 || ax[na] < be[nb] * be[nb])) {
      ref[i] = ax[na++];
    } else {
      ref[i] = be[nb] * be[nb];
      nb++;
    }
  }
  double w[6];
  int nr = -1;
  modes_ok(&l, 6, w, &nr);
  for (int i = 0; i < 6; i++) {
    ck_assert_msg(rel(w[i], ref[i]) <= 1e-10,
                  "mode %d: exact %.12f vs rod/beam equation %.12f, "
                  "rel %.2e > 1e-10",
                  i + 1, w[i], ref[i], rel(w[i], ref[i]));
    long below = -1, above = -1;
    ck_assert_int_eq(fm_exact_count(&l, w[i] * (1 - 1e-9), &below, &e), FM_OK);
    ck_assert_int_eq(fm_exact_count(&l, w[i] * (1 + 1e-9), &above, &e), FM_OK);
    ck_assert_msg(below == i && above == i + 1, "mode %d: count %ld below, %ld above", i + 1, below,
                  above);
  }
  ck_assert_msg(na >= 3, "only %d axial modes among the first 6", na);
}
END_TEST

/* Cable potential V = sum_j k/2 (l_j - l_n)^2 at q = (u_L, w_L, theta_0). */
static double cable_v(const fm_link *l, const double q[3]) {
  double len = fm_link_length(l), l0 = hypot(len, l->d), ln = l0 - l->t0 / l->k, v = 0.0;
  for (int j = 0; j < (l->t0 > 0 ? 2 : 1); j++) {
    double y = j ? -l->d : l->d;
    double dx = len + q[0] + y * sin(q[2]), dy = q[1] - y * cos(q[2]);
    double s = hypot(dx, dy) - ln;
    v += 0.5 * l->k * s * s;
  }
  return v;
}

/* (f) The cable stiffness: a central-difference Hessian of V, the paper's kc
 * and the rigid-rotation identity v^T K v = N L. */
START_TEST(cable_stiffness) {
  fm_model m = fm_test_table1(1, 100);
  const double t0s[2] = {0.0, 25.0};
  for (int c = 0; c < 2; c++) {
    fm_link l = fm_link_from_model(&m);
    l.t0 = t0s[c];
    double kc[9], h = 1e-4, kmax = 0.0;
    fm_link_cable_stiffness(&l, kc);
    for (int i = 0; i < 9; i++)
      kmax = fmax(kmax, fabs(kc[i]));
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) {
        double f[4];
        for (int s = 0; s < 4; s++) {
          double q[3] = {0, 0, 0};
          q[i] += (s & 1) ? -h : h;
          q[j] += (s & 2) ? -h : h;
          f[s] = cable_v(&l, q);
        }
        double fd = (f[0] - f[1] - f[2] + f[3]) / (4 * h * h);
        ck_assert_msg(fabs(fd - kc[3 * i + j]) <= 1e-6 * kmax,
                      "t0 = %g: K[%d][%d] %.9g vs finite difference %.9g (tol 1e-6 max|K|)", l.t0,
                      i, j, kc[3 * i + j], fd);
        ck_assert(kc[3 * i + j] == kc[3 * j + i]);
      }
    double v[3] = {0.0, 0.6, 1.0}, vkv = 0.0, nl = fm_link_compression(&l) * 0.6;
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++)
        vkv += v[i] * kc[3 * i + j] * v[j];
    ck_assert_msg(fabs(vkv - nl) <= 1e-12 * kmax, "t0 = %g: v^T K v = %.15g vs N L = %.15g", l.t0,
                  vkv, nl);
    if (c == 0)
      ck_assert_msg(fabs(kc[4] - 100.0) <= 1e-12 * 100.0, "kc = %.15g, paper 100 N/m", kc[4]);
  }
}
END_TEST

/* The assembled pre-tensioned link on a free hub keeps its rigid mode: the
 * cables' N L on the rigid rotation cancels the geometric -N L (else K(0)
 * with a tiny hub spring would be indefinite and the call refused).  t0 =
 * 1 N: N = 1.97 N, below the pinned-pinned Euler load pi^2 EI/L^2 = 4.87 N
 * (t0 = 25 N, N = 49 N, buckles the link and is refused). */
START_TEST(pretension_rigid_mode) {
  fm_model m = fm_test_table1(1, 100);
  fm_link l = fm_link_from_model(&m);
  l.kt = 0.0;
  l.jm = 1e-4;
  l.t0 = 1.0;
  l.seg[0].ea = 2e6; /* N */
  ck_assert(fm_link_axial(&l));
  double w[4];
  int nr = -1;
  modes_ok(&l, 4, w, &nr);
  ck_assert_int_eq(nr, 1);
  for (int i = 1; i < 4; i++)
    ck_assert_msg(w[i] > w[i - 1], "modes %d, %d not increasing", i, i + 1);
  long cnt = -1;
  fm_error e = {0};
  ck_assert_int_eq(fm_exact_count(&l, 1e-3 * w[1], &cnt, &e), FM_OK);
  ck_assert_int_eq(cnt, 1);
  l.t0 = 25.0;
  fm_error e2 = {0};
  ck_assert_int_eq(fm_exact_modes(&l, 4, w, &nr, &e2), FM_ENUM);
}
END_TEST

/* The member at omega = 0, N = 0 is the cubic Hermite static stiffness. */
START_TEST(member_static) {
  double k[16], h = 0.3, ei = 2.0;
  fm_exact_beam_member(ei, 1.0, 0.0, h, 0.0, k);
  const double c = ei / (h * h * h);
  const double want[16] = {12 * c,    6 * h * c,     -12 * c,    6 * h * c,
                           6 * h * c, 4 * h * h * c, -6 * h * c, 2 * h * h * c,
                           -12 * c,   -6 * h * c,    12 * c,     -6 * h * c,
                           6 * h * c, 2 * h * h * c, -6 * h * c, 4 * h * h * c};
  for (int i = 0; i < 16; i++)
    ck_assert_msg(fabs(k[i] - want[i]) <= 1e-12 * 12 * c, "entry %d: %.15g vs Hermite %.15g", i,
                  k[i], want[i]);
}
END_TEST

/* Solve the 4x4 system a x = r (Gaussian elimination, partial pivoting). */
static void solve4(double a[4][4], double r[4], double x[4]) {
  for (int k = 0; k < 4; k++) {
    int p = k;
    for (int i = k + 1; i < 4; i++)
      if (fabs(a[i][k]) > fabs(a[p][k]))
        p = i;
    for (int j = 0; j < 4; j++) {
      double t = a[k][j];
      a[k][j] = a[p][j];
      a[p][j] = t;
    }
    double t = r[k];
    r[k] = r[p];
    r[p] = t;
    for (int i = k + 1; i < 4; i++) {
      double f = a[i][k] / a[k][k];
      for (int j = k; j < 4; j++)
        a[i][j] -= f * a[k][j];
      r[i] -= f * r[k];
    }
  }
  for (int k = 3; k >= 0; k--) {
    double s = r[k];
    for (int j = k + 1; j < 4; j++)
      s -= a[k][j] * x[j];
    x[k] = s / a[k][k];
  }
}

/* w = c0 sin bx + c1 cos bx + c2 sinh bx + c3 cosh bx: the d-th derivative's
 * basis at x. */
static void basis(double b, double x, int d, double row[4]) {
  double s = sin(b * x), c = cos(b * x), sh = sinh(b * x), ch = cosh(b * x), f = pow(b, d);
  const double tr[4][4] = {{s, c, sh, ch}, {c, -s, ch, sh}, {-s, -c, sh, ch}, {-c, s, ch, sh}};
  for (int j = 0; j < 4; j++)
    row[j] = f * tr[d][j];
}

static double wsum(const double row[4], const double c[4]) {
  return row[0] * c[0] + row[1] * c[1] + row[2] * c[2] + row[3] * c[3];
}

static void harmonic_ok(const fm_link *l, double omega, double t, double f, fm_exact_state *s) {
  fm_error e = {0};
  fm_status st = fm_exact_harmonic(l, omega, t, f, s, &e);
  ck_assert_msg(st == FM_OK, "fm_exact_harmonic(omega %g): %s", omega, e.msg);
}

/* A uniform cantilever with a tip force: the receptance w(L)/F in closed
 * form, (sin bL cosh bL - cos bL sinh bL) / (EI b^3 (1 + cos bL cosh bL)),
 * b^4 = rho omega^2 / EI, across its first four modes; the tip slope, a
 * point's w and the root moment from the Euler-Bernoulli solution with its
 * four end conditions solved here; at omega = 0 the statics L^3/(3 EI),
 * L^2/(2 EI), F L. */
START_TEST(harmonic_cantilever) {
  const double len = 1.3, ei = 2.7, rho = 0.9, xp = 0.55;
  fm_link l = plain(len, ei, rho);
  l.npts = 1;
  l.pts[0] = (fm_point){xp, 0.0, 0.0, 0.0};
  const double om[] = {0.37, 2.0, 5.5, 9.0, 17.0, 33.0, 61.0, 120.0};
  for (size_t i = 0; i < sizeof om / sizeof *om; i++) {
    fm_exact_state s;
    harmonic_ok(&l, om[i], 0.0, 1.0, &s);
    double b = pow(rho * om[i] * om[i] / ei, 0.25), x = b * len;
    double want = (sin(x) * cosh(x) - cos(x) * sinh(x)) / (ei * b * b * b * (1 + cos(x) * cosh(x)));
    ck_assert_msg(rel(s.w_tip, want) <= 1e-10,
                  "omega %g: w(L)/F %.15g vs closed form %.15g (rel %.2e > 1e-10)", om[i], s.w_tip,
                  want, rel(s.w_tip, want));
    double a[4][4], r[4] = {0, 0, 0, -1.0 / ei}, c[4];
    basis(b, 0.0, 0, a[0]);
    basis(b, 0.0, 1, a[1]);
    basis(b, len, 2, a[2]);
    basis(b, len, 3, a[3]);
    solve4(a, r, c);
    double row[4];
    basis(b, len, 1, row);
    ck_assert_msg(rel(s.theta_tip, wsum(row, c)) <= 1e-9, "omega %g: tip slope %.15g vs %.15g",
                  om[i], s.theta_tip, wsum(row, c));
    basis(b, xp, 0, row);
    ck_assert_msg(rel(s.w_pt[0], wsum(row, c)) <= 1e-9, "omega %g: w(x_p) %.15g vs %.15g", om[i],
                  s.w_pt[0], wsum(row, c));
    basis(b, 0.0, 2, row);
    ck_assert_msg(rel(s.root_moment, ei * wsum(row, c)) <= 1e-8,
                  "omega %g: root moment %.15g vs %.15g", om[i], s.root_moment, ei * wsum(row, c));
    ck_assert(s.theta0 == 0.0);
  }
  fm_exact_state s;
  harmonic_ok(&l, 0.0, 0.0, 2.0, &s);
  ck_assert_msg(rel(s.w_tip, 2.0 * len * len * len / (3 * ei)) <= 1e-12, "static w(L) %.15g",
                s.w_tip);
  ck_assert_msg(rel(s.theta_tip, 2.0 * len * len / (2 * ei)) <= 1e-12, "static slope %.15g",
                s.theta_tip);
  ck_assert_msg(rel(s.w_pt[0], 2.0 * xp * xp * (3 * len - xp) / (6 * ei)) <= 1e-12,
                "static w(x_p) %.15g", s.w_pt[0]);
  ck_assert_msg(rel(s.root_moment, 2.0 * len) <= 1e-10, "static root moment %.15g vs F L",
                s.root_moment);
  fm_error e = {0};
  ck_assert_int_eq(fm_exact_harmonic(&l, 0.0, 1.0, 0.0, &s, &e), FM_EINPUT); /* torque, clamped */
  ck_assert_int_eq(fm_exact_harmonic(&l, NAN, 0.0, 1.0, &s, &e), FM_EINPUT);
}
END_TEST

/* A uniform link on a free hub of inertia J driven by a hub torque T: the
 * Euler-Bernoulli solution with w(0) = 0, EI w''(0) + omega^2 J w'(0) = -T
 * (the hub's balance), a free tip; hub angle w'(0), tip w(L), root moment
 * EI w''(0).  Maxwell's reciprocity: theta_0 per tip force = w(L) per hub
 * torque. */
START_TEST(harmonic_free_hub) {
  const double len = 0.8, ei = 1.9, rho = 1.4, jm = 0.07;
  fm_link l = plain(len, ei, rho);
  l.kt = 0.0;
  l.jm = jm;
  const double om[] = {0.5, 3.0, 8.0, 20.0, 45.0, 90.0};
  for (size_t i = 0; i < sizeof om / sizeof *om; i++) {
    fm_exact_state s, sf;
    harmonic_ok(&l, om[i], 1.0, 0.0, &s);
    harmonic_ok(&l, om[i], 0.0, 1.0, &sf);
    double b = pow(rho * om[i] * om[i] / ei, 0.25), a[4][4], r[4] = {0, -1.0, 0, 0}, c[4], r1[4];
    basis(b, 0.0, 0, a[0]);
    basis(b, 0.0, 2, a[1]);
    basis(b, 0.0, 1, r1);
    for (int j = 0; j < 4; j++)
      a[1][j] = ei * a[1][j] + om[i] * om[i] * jm * r1[j];
    basis(b, len, 2, a[2]);
    basis(b, len, 3, a[3]);
    solve4(a, r, c);
    double row[4];
    basis(b, 0.0, 1, row);
    double th = wsum(row, c);
    basis(b, len, 0, row);
    double wl = wsum(row, c);
    basis(b, 0.0, 2, row);
    double m0 = ei * wsum(row, c);
    ck_assert_msg(rel(s.theta0, th) <= 1e-9, "omega %g: hub angle %.15g vs %.15g", om[i], s.theta0,
                  th);
    ck_assert_msg(rel(s.w_tip, wl) <= 1e-9, "omega %g: w(L) %.15g vs %.15g", om[i], s.w_tip, wl);
    ck_assert_msg(rel(s.root_moment, m0) <= 1e-8, "omega %g: root moment %.15g vs %.15g", om[i],
                  s.root_moment, m0);
    ck_assert_msg(rel(sf.theta0, s.w_tip) <= 1e-10, "omega %g: reciprocity %.15g vs %.15g", om[i],
                  sf.theta0, s.w_tip);
  }
}
END_TEST

static Suite *suite(void) {
  Suite *s = suite_create("exact");
  TCase *t = tcase_create("core");
  tcase_add_test(t, member_static);
  tcase_add_test(t, paper_cases);
  tcase_add_test(t, redundant_descriptions);
  tcase_add_test(t, cantilever);
  tcase_add_test(t, cantilever_many_modes);
  tcase_add_test(t, pinned_free_hub_inertia);
  tcase_add_test(t, beam_column);
  tcase_add_test(t, axial_rod);
  tcase_add_test(t, cable_stiffness);
  tcase_add_test(t, pretension_rigid_mode);
  tcase_add_test(t, harmonic_cantilever);
  tcase_add_test(t, harmonic_free_hub);
  suite_add_tcase(s, t);
  return s;
}
FM_RUN_SUITE(suite)

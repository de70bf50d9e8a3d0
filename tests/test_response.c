/*
 * test_response.c -- hysteretic (structural) damping in `response --eta`
 * (fm_exact_harmonic_damped, fm_response_new_damped) against independent
 * references:
 *   - the uniform cantilever's receptance in closed form with the complex
 *     wavenumber beta^4 = rho omega^2 / (EI (1 + i eta)) (csin, ccosh);
 *   - the full FE model (fm_linkfe's M and K at fine meshes) solved as a
 *     dense complex system (K_b (1 + i eta) + K_rest - omega^2 M) x = b, K_b
 *     the Hermite bending stiffness built here element by element and
 *     K_rest = K - K_b (cables, point spring, hub spring, rods, geometric
 *     stiffness: undamped), on the all-features link, at and between natural
 *     frequencies, its convergence with the mesh shown;
 *   - the reduced model with every mode kept against the same FE system on
 *     a link whose stiffness is bending alone (K_rest = 0, asserted), and
 *     with three modes and the static correction at a low frequency;
 *   - eta = 0: bit for bit the undamped solver's and response's figures.
 */
#include "fm_exact.h"
#include "fm_linkfe.h"
#include "fm_response.h"
#include "fm_study.h"
#include "fm_test.h"
#include "fm_test_response.h"

#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

static fm_link table1(int cable, long el) {
  fm_model m = fm_test_table1(cable, el);
  return fm_link_from_model(&m);
}

/* The FE model's K and M (dense, n x n, both triangles) and K_b, the bending
 * part: EI/h^3 [12 6h -12 6h; 6h 4h^2 -6h 2h^2; ...] of each element on
 * (w_a, theta_a, w_b, theta_b). */
typedef struct {
  fm_linkfe *fe;
  int n;
  double *k, *m, *kb;
} fe_dense;

static fe_dense fe_build(const fm_link *l) {
  fe_dense d;
  fm_error e = {0};
  d.fe = fm_linkfe_new(l, &e);
  ck_assert_msg(d.fe != NULL, "%s", e.msg);
  const fm_linkfe *fe = d.fe;
  const int n = fe->n;
  const size_t nn = (size_t)n;
  d.n = n;
  d.k = calloc(nn * nn, sizeof *d.k);
  d.m = calloc(nn * nn, sizeof *d.m);
  d.kb = calloc(nn * nn, sizeof *d.kb);
  ck_assert(d.k && d.m && d.kb);
  for (long q = 0; q < fe->nz; q++) {
    size_t i = (size_t)fe->ri[q], j = (size_t)fe->ci[q];
    d.k[i + j * nn] += fe->kv[q];
    d.m[i + j * nn] += fe->mv[q];
    if (i != j) {
      d.k[j + i * nn] += fe->kv[q];
      d.m[j + i * nn] += fe->mv[q];
    }
  }
  ck_assert_int_eq(fe->nel, fe->nnodes - 1);
  for (int el = 0; el < fe->nel; el++) {
    const double h = fe->x[el + 1] - fe->x[el], s = fe->el_ei[el] / (h * h * h), h2 = h * h;
    const double ke[16] = {12,  6 * h,  -12, 6 * h,  6 * h, 4 * h2, -6 * h, 2 * h2,
                           -12, -6 * h, 12,  -6 * h, 6 * h, 2 * h2, -6 * h, 4 * h2};
    const int dof[4] = {fe->dof_w[el], fe->dof_t[el], fe->dof_w[el + 1], fe->dof_t[el + 1]};
    for (int r = 0; r < 4; r++)
      for (int c = 0; c < 4; c++)
        if (dof[r] >= 0 && dof[c] >= 0)
          d.kb[(size_t)dof[r] + (size_t)dof[c] * nn] += s * ke[4 * r + c];
  }
  return d;
}

static void fe_free(fe_dense *d) {
  fm_linkfe_free(d->fe);
  free(d->k);
  free(d->m);
  free(d->kb);
}

/* max |K - K_b| / max |K_b|: the stiffness that is not bending */
static double rest_share(const fe_dense *d) {
  double a = 0.0, b = 0.0;
  for (size_t i = 0; i < (size_t)d->n * (size_t)d->n; i++) {
    a = fmax(a, fabs(d->k[i] - d->kb[i]));
    b = fmax(b, fabs(d->kb[i]));
  }
  return a / b;
}

/* x = (K + i eta_b K_b + i eta_r (K - K_b) - omega^2 M)^{-1} b (x: n) */
static void fe_solve(const fe_dense *d, double omega, double eta_b, double eta_r,
                     const double complex *b, double complex *x) {
  const size_t nn = (size_t)d->n;
  double complex *a = malloc(nn * nn * sizeof *a);
  lapack_int *piv = malloc(nn * sizeof *piv);
  ck_assert(a && piv);
  for (size_t i = 0; i < nn * nn; i++)
    a[i] =
        d->k[i] + I * (eta_b * d->kb[i] + eta_r * (d->k[i] - d->kb[i])) - omega * omega * d->m[i];
  memcpy(x, b, nn * sizeof *x);
  ck_assert_int_eq(LAPACKE_zgesv(LAPACK_COL_MAJOR, d->n, 1, (lapack_complex_double *)a, d->n, piv,
                                 (lapack_complex_double *)x, d->n),
                   0);
  free(a);
  free(piv);
}

static void damped_ok(const fm_link *l, double omega, double eta, const fm_exact_load *q,
                      double complex *theta0, double complex *wl) {
  fm_exact_state re, im;
  fm_error e = {0};
  fm_status st = fm_exact_harmonic_damped(l, omega, eta, q, &re, &im, &e);
  ck_assert_msg(st == FM_OK, "fm_exact_harmonic_damped(omega %g, eta %g): %s", omega, eta, e.msg);
  *theta0 = re.theta0 + I * im.theta0;
  *wl = re.w_tip + I * im.w_tip;
}

/* Row d (derivative order) at x of (sin bx, cos bx, sinh bx, cosh bx),
 * complex b. */
static void zbasis(double complex b, double x, int d, double complex row[4]) {
  const double complex s = csin(b * x), c = ccos(b * x), sh = csinh(b * x), ch = ccosh(b * x);
  const double complex tr[4][4] = {
      {s, c, sh, ch}, {c, -s, ch, sh}, {-s, -c, sh, ch}, {-c, s, ch, sh}};
  for (int j = 0; j < 4; j++)
    row[j] = cpow(b, d) * tr[d][j];
}

/* a x = r, 4x4 complex, Gauss with partial pivoting (a, r overwritten) */
static void zsolve4(double complex a[4][4], double complex r[4], double complex x[4]) {
  for (int k = 0; k < 4; k++) {
    int p = k;
    for (int i = k + 1; i < 4; i++)
      if (cabs(a[i][k]) > cabs(a[p][k]))
        p = i;
    for (int j = 0; j < 4; j++) {
      double complex t = a[k][j];
      a[k][j] = a[p][j];
      a[p][j] = t;
    }
    double complex t = r[k];
    r[k] = r[p];
    r[p] = t;
    for (int i = k + 1; i < 4; i++) {
      double complex f = a[i][k] / a[k][k];
      for (int j = k; j < 4; j++)
        a[i][j] -= f * a[k][j];
      r[i] -= f * r[k];
    }
  }
  for (int i = 3; i >= 0; i--) {
    double complex v = r[i];
    for (int j = i + 1; j < 4; j++)
      v -= a[i][j] * x[j];
    x[i] = v / a[i][i];
  }
}

static double complex zsum(const double complex row[4], const double complex c[4]) {
  return row[0] * c[0] + row[1] * c[1] + row[2] * c[2] + row[3] * c[3];
}

/* The uniform cantilever with a tip force: w(L)/F = (sin x cosh x - cos x
 * sinh x) / (EI* b^3 (1 + cos x cosh x)), x = b L, with the complex EI* = EI
 * (1 + i eta) and b^4 = rho omega^2 / EI* (the principal fourth root; the
 * expression is even in b -> i b), at and between the undamped natural
 * frequencies, 1e-10; the tip slope, a point's w and the root moment EI
 * w''(0+) (the nominal EI: a strain gauge's reading) from the complex
 * Euler-Bernoulli solution with its four end conditions (w(0) = w'(0) = 0,
 * EI* w''(L) = 0, EI* w'''(L) = -F) solved here, 1e-9; and eta = 1e-9
 * against the undamped solver between modes, to 1e-8 (the first-order
 * change). */
START_TEST(cantilever_closed_form) {
  const double len = 1.3, ei = 2.7, rho = 0.9, eta = 0.03;
  fm_link l;
  memset(&l, 0, sizeof l);
  l.nseg = 1;
  l.seg[0] = (fm_segment){len, ei, rho, INFINITY, 10};
  l.kt = INFINITY;
  l.npts = 2; /* the second, massless, cuts a 1e-4 m piece at the tip: the exact
                 solver's short-member (relative DOF) branch, damped too */
  l.pts[0] = (fm_point){0.55, 0.0, 0.0, 0.0};
  l.pts[1] = (fm_point){len - 1e-4, 0.0, 0.0, 0.0};
  fm_error e = {0};
  ck_assert_int_eq(fm_link_check(&l, &e), FM_OK);
  double wn[3];
  ck_assert_int_eq(fm_exact_modes(&l, 3, wn, NULL, &e), FM_OK);
  const double om[] = {0.37, wn[0], sqrt(wn[0] * wn[1]), wn[1], 40.0, wn[2], 120.0};
  const fm_exact_load q = {0.0, 1.0, 0.0};
  double worst = 0.0;
  for (size_t i = 0; i < sizeof om / sizeof *om; i++) {
    double complex th, wl;
    damped_ok(&l, om[i], eta, &q, &th, &wl);
    fm_exact_state re, im;
    ck_assert_int_eq(fm_exact_harmonic_damped(&l, om[i], eta, &q, &re, &im, &e), FM_OK);
    const double complex eis = ei * (1.0 + I * eta), b = cpow(rho * om[i] * om[i] / eis, 0.25),
                         x = b * len;
    const double complex want =
        (csin(x) * ccosh(x) - ccos(x) * csinh(x)) / (eis * b * b * b * (1.0 + ccos(x) * ccosh(x)));
    const double r = cabs(wl - want) / cabs(want);
    printf("cantilever eta %g, omega %.10g: w(L)/F %.12e%+.12ei, closed form %.12e%+.12ei "
           "(%.1e)\n",
           eta, om[i], creal(wl), cimag(wl), creal(want), cimag(want), r);
    worst = fmax(worst, r);
    ck_assert(th == 0.0);
    double complex a[4][4], rhs[4] = {0, 0, 0, -1.0 / eis}, c[4], row[4];
    zbasis(b, 0.0, 0, a[0]);
    zbasis(b, 0.0, 1, a[1]);
    zbasis(b, len, 2, a[2]);
    zbasis(b, len, 3, a[3]);
    zsolve4(a, rhs, c);
    zbasis(b, len, 1, row);
    const double complex slope = zsum(row, c);
    zbasis(b, 0.55, 0, row);
    const double complex wp = zsum(row, c);
    zbasis(b, 0.0, 2, row);
    const double complex m0 = ei * zsum(row, c);
    const double rs = cabs(re.theta_tip + I * im.theta_tip - slope) / cabs(slope);
    const double rp = cabs(re.w_pt[0] + I * im.w_pt[0] - wp) / cabs(wp);
    const double rm = cabs(re.root_moment + I * im.root_moment - m0) / cabs(m0);
    printf("  tip slope %.1e, w(0.55) %.1e, root moment %.12e%+.12ei vs %.12e%+.12ei (%.1e)\n", rs,
           rp, re.root_moment, im.root_moment, creal(m0), cimag(m0), rm);
    ck_assert_msg(rs < 1e-9 && rp < 1e-9 && rm < 1e-9,
                  "omega %g: slope %.2e, w(x_p) %.2e, root moment %.2e > 1e-9", om[i], rs, rp, rm);
  }
  ck_assert_msg(worst < 1e-10, "damped cantilever vs closed form: %.2e > 1e-10", worst);
  /* a tiny eta: the complex path next to the real one */
  for (int i = 0; i < 2; i++) {
    const double w = i ? 40.0 : 0.37;
    double complex th, wl;
    damped_ok(&l, w, 1e-9, &q, &th, &wl);
    fm_exact_state s;
    ck_assert_int_eq(fm_exact_harmonic_load(&l, w, &q, &s, &e), FM_OK);
    ck_assert_msg(cabs(wl - s.w_tip) / fabs(s.w_tip) < 1e-8, "eta 1e-9, omega %g: %.3e", w,
                  cabs(wl - s.w_tip) / fabs(s.w_tip));
  }
  /* bad loss factors */
  fm_exact_state re, im;
  ck_assert_int_eq(fm_exact_harmonic_damped(&l, 1.0, -0.1, &q, &re, &im, &e), FM_EINPUT);
  ck_assert_int_eq(fm_exact_harmonic_damped(&l, 1.0, NAN, &q, &re, &im, &e), FM_EINPUT);
  ck_assert_int_eq(fm_exact_harmonic_damped(&l, 1.0, INFINITY, &q, &re, &im, &e), FM_EINPUT);
}
END_TEST

/* The FE model's theta_0 and w(L) (hub_acc: the hub-frame w(L), theta_0
 * unused) of the all-features link at per elements a segment (clamped:
 * kt = INFINITY), input in (0 hub torque, 1 tip force, 2 hub acceleration),
 * eta on the bending part only. */
static void fe_all_features(long per, int clamped, int in, double eta, int nom, const double *om,
                            double complex (*out)[2]) {
  fm_link l = fm_test_all_features(per);
  if (clamped)
    l.kt = INFINITY;
  fe_dense d = fe_build(&l);
  const fm_linkfe *fe = d.fe;
  const int t = fe->nnodes - 1;
  double complex *b = calloc((size_t)d.n, sizeof *b), *x = malloc((size_t)d.n * sizeof *x);
  double *mr = malloc((size_t)d.n * sizeof *mr), jr = 0.0;
  ck_assert(b && x && mr);
  if (in == 2) {
    fm_error e = {0};
    ck_assert_int_eq(fm_link_rigid_load(fe, mr, &jr, &e), FM_OK);
    for (int i = 0; i < d.n; i++)
      b[i] = -mr[i];
  } else
    b[in ? fe->dof_w[t] : fe->dof_t[0]] = 1.0;
  for (int k = 0; k < nom; k++) {
    fe_solve(&d, om[k], eta, 0.0, b, x);
    out[k][0] = fe->dof_t[0] >= 0 ? x[fe->dof_t[0]] : 0.0;
    out[k][1] = x[fe->dof_w[t]];
  }
  free(b);
  free(x);
  free(mr);
  fe_free(&d);
}

/* The exact response's (theta_0, w(L)) against the FE model's at 12, 25, 50
 * and 100 elements per segment and against the Richardson extrapolation
 * (16 F_50 - F_25) / 15 of the h^4 error; asserts the h^4 fall 12 -> 25 ->
 * 50 (each at least 10x), the 50-element error below 3e-6 and the
 * extrapolation's within 1e-6 at the natural frequencies (res[k] = 1) and
 * 3e-8 between them.  The floor is the FE reference's: at 100 the dense
 * solve's round-off (K's condition ~ N^4, ~1e-16 N^4 relative, times about
 * 1 / eta at a resonance) overtakes the h^4 error: printed, not asserted. */
static void fe_compare(int clamped, int in, double eta, int nom, const double *om, const int *res,
                       double complex (*ex)[2], int nout) {
  const long els[] = {12, 25, 50, 100};
  double complex f[4][8][2];
  ck_assert_int_le(nom, 8);
  double e[4] = {0, 0, 0, 0}, er[2] = {0.0, 0.0};
  for (int m = 0; m < 4; m++) {
    fe_all_features(els[m], clamped, in, eta, nom, om, f[m]);
    for (int k = 0; k < nom; k++)
      for (int o = 2 - nout; o < 2; o++)
        e[m] = fmax(e[m], cabs(ex[k][o] - f[m][k][o]) / cabs(f[m][k][o]));
  }
  for (int k = 0; k < nom; k++)
    for (int o = 2 - nout; o < 2; o++) {
      const double complex r = (16.0 * f[2][k][o] - f[1][k][o]) / 15.0;
      const double rel = cabs(ex[k][o] - r) / cabs(r);
      printf("  eta %g, omega %.10g rad/s, input %d, %s: exact %.12e%+.12ei, FE(50) "
             "%.12e%+.12ei (%.1e), Richardson (%.1e)\n",
             eta, om[k], in, o ? "w_L" : "theta_0", creal(ex[k][o]), cimag(ex[k][o]),
             creal(f[2][k][o]), cimag(f[2][k][o]), cabs(ex[k][o] - f[2][k][o]) / cabs(f[2][k][o]),
             rel);
      er[res[k]] = fmax(er[res[k]], rel);
    }
  printf("eta %g, input %d: max rel |exact - FE| at 12, 25, 50, 100 elements per segment: %.3e "
         "%.3e %.3e %.3e; Richardson(25, 50) %.3e between the natural frequencies, %.3e at them\n",
         eta, in, e[0], e[1], e[2], e[3], er[0], er[1]);
  ck_assert_msg(e[1] < e[0] / 10.0 && e[2] < e[1] / 10.0, "no h^4 fall: %.3e %.3e %.3e", e[0], e[1],
                e[2]);
  ck_assert_msg(e[2] < 3e-6, "50 elements per segment: %.3e > 3e-6", e[2]);
  ck_assert_msg(er[0] < 3e-8 && er[1] < 1e-6,
                "exact vs extrapolated FE: %.3e (> 3e-8?) between, %.3e (> 1e-6?) at the natural "
                "frequencies",
                er[0], er[1]);
}

/* (a) The exact damped response of the all-features link (two segments,
 * axial rods, pre-tension, cables, a point with mass and spring, kt with jm,
 * an offset payload) against the FE model's (K_b (1 + i eta) + K_rest -
 * omega^2 M) x = b, hub torque and tip force, theta_0 and w(L), eta = 0.02,
 * at the 1st, 2nd and 3rd exact natural frequencies (where the undamped D is
 * singular), between the 2nd and the 3rd, and at half the first
 * (fe_compare; the resonant points amplify the FE frequencies' h^4 error
 * by about 2 / eta). */
START_TEST(fe_reference) {
  const double eta = 0.02;
  fm_link l = fm_test_all_features(10);
  fm_error e = {0};
  ck_assert_int_eq(fm_link_check(&l, &e), FM_OK);
  double wn[3];
  ck_assert_msg(fm_exact_modes(&l, 3, wn, NULL, &e) == FM_OK, "%s", e.msg);
  const double om[] = {0.5 * wn[0], wn[0], wn[1], sqrt(wn[1] * wn[2]), wn[2]};
  const int res[] = {0, 1, 1, 0, 1};
  enum { NOM = sizeof om / sizeof *om };
  for (int in = 0; in < 2; in++) {
    double complex ex[NOM][2];
    for (int k = 0; k < NOM; k++) {
      const fm_exact_load q = {in ? 0.0 : 1.0, in ? 1.0 : 0.0, 0.0};
      damped_ok(&l, om[k], eta, &q, &ex[k][0], &ex[k][1]);
    }
    fe_compare(0, in, eta, NOM, om, res, ex, 2);
  }
}
END_TEST

/* The same with a clamped hub and the hub acceleration as input: the FE
 * model in the hub frame, (K* - omega^2 M) v = -M r a, against the exact
 * (absolute) solution's w(L) - L theta_0, eta = 0.05, at a third of the
 * first frequency, at the first two and between them (fe_compare). */
START_TEST(fe_reference_hub_acc) {
  const double eta = 0.05;
  fm_link l = fm_test_all_features(10);
  l.kt = INFINITY;
  fm_error e = {0};
  ck_assert_int_eq(fm_link_check(&l, &e), FM_OK);
  double wn[2];
  ck_assert_msg(fm_exact_modes(&l, 2, wn, NULL, &e) == FM_OK, "%s", e.msg);
  const double om[] = {0.3 * wn[0], wn[0], sqrt(wn[0] * wn[1]), wn[1]};
  const fm_exact_load q = {0.0, 0.0, 1.0};
  const double len = fm_link_length(&l);
  double complex ex[4][2];
  for (int k = 0; k < 4; k++) {
    double complex th, wl;
    damped_ok(&l, om[k], eta, &q, &th, &wl);
    ex[k][0] = 0.0;
    ex[k][1] = wl - len * th;
  }
  const int res[] = {0, 1, 0, 1};
  fe_compare(1, 2, eta, 4, om, res, ex, 1);
}
END_TEST

/* (b) The reduced damped response with every mode kept (the Table 1 link on
 * a free hub, jm = 1e-4 kg m^2, no cable: K = K_b, asserted to 1e-12, so the
 * modal 1/(omega_i^2 (1 + i eta) - omega^2) is exact) against the same FE
 * system on the same mesh, at each of the first four modes' frequencies and
 * between them: hub_torque -> hub_angle, tip_position, tip_acceleration,
 * root_moment (c^T x with the first element's EI), 1e-9 relative. */
static void all_modes_check(int cable) {
  const double eta = 0.04;
  fm_link l = table1(cable, 16);
  l.kt = 0.0;
  l.jm = 1e-4;
  fe_dense d = fe_build(&l);
  const fm_linkfe *fe = d.fe;
  if (cable) /* the cables carry a share of the strain energy: K_b's modal matrix is full */
    ck_assert_msg(rest_share(&d) > 1e-3, "K - K_b: %.3e", rest_share(&d));
  else
    ck_assert_msg(rest_share(&d) < 1e-12, "K - K_b: %.3e", rest_share(&d));
  const int t = fe->nnodes - 1, n = d.n;
  const fm_plant_kind outs[] = {FM_OUT_HUB_ANGLE, FM_OUT_TIP_POSITION, FM_OUT_TIP_ACCELERATION,
                                FM_OUT_ROOT_MOMENT};
  fm_response *r0 = fm_test_respond(&l, FM_IN_HUB_TORQUE, FM_OUT_HUB_ANGLE, n, eta, 1.0, 1.0, 1);
  double hz[9];
  for (int i = 0; i < 4; i++)
    hz[2 * i] = r0->plant->hz[i + 1];
  for (int i = 0; i < 4; i++)
    hz[2 * i + 1] = sqrt(hz[2 * i] * (i < 3 ? hz[2 * i + 2] : 2.0 * hz[2 * i]));
  hz[8] = 0.1 * hz[0];
  fm_response_free(r0);
  double complex *b = calloc((size_t)n, sizeof *b), *x = malloc((size_t)n * sizeof *x);
  b[fe->dof_t[0]] = 1.0;
  const double h1 = fe->x[1] - fe->x[0], ei = fe->el_ei[0];
  double worst = 0.0;
  for (int k = 0; k < 9; k++) {
    const double w = 2.0 * PI * hz[k];
    fe_solve(&d, w, eta, 0.0, b, x);
    const double complex fo[4] = {
        x[fe->dof_t[0]], x[fe->dof_w[t]], -w * w * x[fe->dof_w[t]],
        ei * (-4.0 * h1 * x[fe->dof_t[0]] + 6.0 * x[fe->dof_w[1]] - 2.0 * h1 * x[fe->dof_t[1]]) /
            (h1 * h1)};
    for (int o = 0; o < 4; o++) {
      fm_response *r = fm_test_respond(&l, FM_IN_HUB_TORQUE, outs[o], n, eta, hz[k], hz[k], 1);
      const double rel = cabs(r->reduced[0] - fo[o]) / cabs(fo[o]);
      printf("all %d modes, eta %g, %.10g Hz, output %d: reduced %.12e%+.12ei FE %.12e%+.12ei "
             "(%.1e)\n",
             n, eta, hz[k], o, creal(r->reduced[0]), cimag(r->reduced[0]), creal(fo[o]),
             cimag(fo[o]), rel);
      worst = fmax(worst, rel);
      fm_response_free(r);
    }
  }
  ck_assert_msg(worst < (cable ? 1e-8 : 1e-9), "reduced (all modes, cable %d) vs FE: %.3e", cable,
                worst);
  free(b);
  free(x);
  fe_free(&d);
}

START_TEST(reduced_all_modes) {
  all_modes_check(0);
}
END_TEST

/* (b') The same with the cables (Table 1 on the motor): the hysteretic EI in
 * the modal basis is i eta Phi^T K_b Phi, full, not i eta Omega^2 (which
 * would damp the cables' share too: 0.45 off at the peaks of the README's
 * 10-mode example before); with every mode kept it is exact: 1e-8 (the FE
 * reference's dense solve: 2.3e-9 on the netlib reference LAPACK, 1e-10 on
 * OpenBLAS). */
START_TEST(reduced_all_modes_cables) {
  all_modes_check(1);
}
END_TEST

/* (b) The static correction's residual flexibility damped too: a clamped
 * Table 1 link without cable, tip force, three modes kept, at a tenth of the
 * first frequency, against the FE system on the same mesh (every mode):
 * tip_deflection and root_moment within 1e-6 (what the truncated modes'
 * dynamic part leaves, about (omega/omega_4)^2 of the residual), where
 * leaving the residual undamped would be off by eta times its share (asserted
 * to be over 1e-5). */
START_TEST(reduced_static_correction) {
  const double eta = 0.05;
  fm_link l = table1(0, 40);
  fe_dense d = fe_build(&l);
  const fm_linkfe *fe = d.fe;
  ck_assert_msg(rest_share(&d) < 1e-12, "K - K_b: %.3e", rest_share(&d));
  const int t = fe->nnodes - 1, n = d.n;
  double complex *b = calloc((size_t)n, sizeof *b), *x = malloc((size_t)n * sizeof *x);
  b[fe->dof_w[t]] = 1.0;
  fm_response *r = fm_test_respond(&l, FM_IN_TIP_FORCE, FM_OUT_TIP_DEFLECTION, 3, eta, 1.0, 1.0, 1);
  const double hz = 0.1 * r->plant->hz[0], w = 2.0 * PI * hz;
  fm_response_free(r);
  fe_solve(&d, w, eta, 0.0, b, x);
  const double h1 = fe->x[1] - fe->x[0], ei = fe->el_ei[0];
  const double complex fo[2] = {
      x[fe->dof_w[t]], ei * (6.0 * x[fe->dof_w[1]] - 2.0 * h1 * x[fe->dof_t[1]]) / (h1 * h1)};
  const fm_plant_kind outs[2] = {FM_OUT_TIP_DEFLECTION, FM_OUT_ROOT_MOMENT};
  for (int o = 0; o < 2; o++) {
    r = fm_test_respond(&l, FM_IN_TIP_FORCE, outs[o], 3, eta, hz, hz, 1);
    const double rel = cabs(r->reduced[0] - fo[o]) / cabs(fo[o]);
    const double share = fabs(r->plant->d[0]) / cabs(fo[o]);
    printf("3 modes + static correction, eta %g, %.6g Hz, output %d: reduced %.12e%+.12ei FE "
           "%.12e%+.12ei (%.1e; the residual's share %.2e)\n",
           eta, hz, o, creal(r->reduced[0]), cimag(r->reduced[0]), creal(fo[o]), cimag(fo[o]), rel,
           share);
    ck_assert_msg(rel < 1e-6, "output %d: %.3e > 1e-6", o, rel);
    ck_assert_msg(eta * share > 10.0 * 1e-6, "output %d: the residual (%.2e) too small to tell", o,
                  share);
    fm_response_free(r);
  }
  free(b);
  free(x);
  fe_free(&d);
}
END_TEST

/* (c) eta = 0: the damped entry points give the undamped figures bit for
 * bit (the exact state, the reduced and exact response, the zeros) on the
 * all-features link and on the motor. */
START_TEST(eta_zero_identical) {
  fm_link l = fm_test_all_features(40);
  fm_error e = {0};
  ck_assert_int_eq(fm_link_check(&l, &e), FM_OK);
  const fm_exact_load q = {1.0, 0.0, 0.0};
  const double om[] = {3.0, 77.0, 410.0};
  for (int k = 0; k < 3; k++) {
    fm_exact_state a, re, im;
    ck_assert_int_eq(fm_exact_harmonic_load(&l, om[k], &q, &a, &e), FM_OK);
    ck_assert_int_eq(fm_exact_harmonic_damped(&l, om[k], 0.0, &q, &re, &im, &e), FM_OK);
    ck_assert(a.theta0 == re.theta0 && a.w_tip == re.w_tip && a.theta_tip == re.theta_tip &&
              a.root_moment == re.root_moment && a.npts == re.npts && a.w_pt[0] == re.w_pt[0]);
    ck_assert(im.theta0 == 0.0 && im.w_tip == 0.0 && im.root_moment == 0.0);
  }
  fm_link lm = table1(1, 60);
  lm.kt = 0.0;
  lm.jm = 1e-4;
  fm_plant_opts o;
  fm_plant_opts_init(&o, FM_IN_HUB_TORQUE, 6);
  o.nout = 1;
  o.out[0] = (fm_plant_output){FM_OUT_TIP_POSITION, 0};
  fm_response *a = NULL, *b = NULL;
  ck_assert_int_eq(fm_response_new(&lm, &o, 0.5, 200.0, 40, &a, &e), FM_OK);
  ck_assert_int_eq(fm_response_new_damped(&lm, &o, 0.0, 0.5, 200.0, 40, &b, &e), FM_OK);
  ck_assert(!memcmp(a->exact, b->exact, 40 * sizeof *a->exact));
  ck_assert(!memcmp(a->reduced, b->reduced, 40 * sizeof *a->reduced));
  ck_assert(a->nezeros == b->nezeros && a->nrzeros == b->nrzeros);
  ck_assert(a->nezeros == 0 ||
            !memcmp(a->ezeros, b->ezeros, (size_t)a->nezeros * sizeof *a->ezeros));
  ck_assert(b->eta == 0.0);
  fm_response_free(a);
  fm_response_free(b);
  ck_assert_int_eq(fm_response_new_damped(&lm, &o, 1.0, 0.5, 200.0, 40, &b, &e), FM_EINPUT);
  ck_assert_msg(!strncmp(e.msg, "--eta", 5), "%s", e.msg);
  ck_assert_int_eq(fm_response_new_damped(&lm, &o, NAN, 0.5, 200.0, 40, &b, &e), FM_EINPUT);
  ck_assert_int_eq(fm_response_new_damped(&lm, &o, -1e-3, 0.5, 200.0, 40, &b, &e), FM_EINPUT);
}
END_TEST

/* With eta the exact response is finite at the natural frequencies: a band
 * through the motor's first four (hit exactly at its points) has no singular
 * point and every exact value finite. */
START_TEST(finite_at_resonance) {
  fm_link l = table1(1, 100);
  l.kt = 0.0;
  l.jm = 1e-4;
  fm_error e = {0};
  ck_assert_int_eq(fm_link_check(&l, &e), FM_OK);
  double wn[4];
  ck_assert_int_eq(fm_exact_modes(&l, 4, wn, NULL, &e), FM_OK);
  for (int i = 1; i < 4; i++) {
    fm_response *r = fm_test_respond(&l, FM_IN_HUB_TORQUE, FM_OUT_HUB_ANGLE, 6, 0.01,
                                     wn[i] / (2 * PI), wn[i] / (2 * PI), 1);
    ck_assert_int_eq(r->nsingular, 0);
    ck_assert(isfinite(creal(r->exact[0])) && isfinite(cimag(r->exact[0])));
    ck_assert(cimag(r->exact[0]) != 0.0);
    fm_response_free(r);
  }
}
END_TEST

/* (e) Hysteretic damping and the viscous hub friction together (the exact
 * side closes the damper around the hysteretic dynamic stiffness): the
 * all-features link (kt = 50 N m/rad, jm), c = 0.5 N m s/rad, eta = 0.03,
 * against the FE model (K + i eta K_b + i omega c e e^T - omega^2 M) x = b
 * at 50 elements per segment (its own error about 1e-6 at a resonance, see
 * fe_reference), hub_torque -> hub_angle and tip_force -> tip_position at
 * 0.5 f_1, f_1 and between f_2 and f_3: 1e-6 (measured 1.8e-7 at most; the
 * damper closed on the undamped hub angle: 5e-6).  The damper's share there is
 * asserted above 1e-2, so a response that left it out would fail. */
START_TEST(eta_with_friction) {
  const double eta = 0.03, c = 0.5, hz[3] = {1.0876, 2.1753, 11.0};
  fm_link l = fm_test_all_features(50);
  l.friction = c;
  fe_dense d = fe_build(&l);
  const fm_linkfe *fe = d.fe;
  const size_t nn = (size_t)d.n;
  const int t = fe->nnodes - 1, th = fe->dof_t[0], wl = fe->dof_w[t];
  ck_assert_int_ge(th, 0);
  double complex *a = malloc(nn * nn * sizeof *a), *x = malloc(nn * sizeof *x);
  lapack_int *piv = malloc(nn * sizeof *piv);
  ck_assert(a && x && piv);
  for (int in = 0; in < 2; in++)
    for (int k = 0; k < 3; k++) {
      const double omega = 2.0 * FM_PI * hz[k];
      for (size_t i = 0; i < nn * nn; i++)
        a[i] = d.k[i] + I * eta * d.kb[i] - omega * omega * d.m[i];
      a[(size_t)th + (size_t)th * nn] += I * omega * c;
      memset(x, 0, nn * sizeof *x);
      x[in ? wl : th] = 1.0;
      ck_assert_int_eq(LAPACKE_zgesv(LAPACK_COL_MAJOR, d.n, 1, (lapack_complex_double *)a, d.n, piv,
                                     (lapack_complex_double *)x, d.n),
                       0);
      const double complex want = in ? x[wl] : x[th];
      fm_response *r =
          fm_test_respond(&l, in ? FM_IN_TIP_FORCE : FM_IN_HUB_TORQUE,
                          in ? FM_OUT_TIP_POSITION : FM_OUT_HUB_ANGLE, 10, eta, hz[k], hz[k], 1);
      fm_link l0 = l;
      l0.friction = 0.0;
      fm_response *r0 =
          fm_test_respond(&l0, in ? FM_IN_TIP_FORCE : FM_IN_HUB_TORQUE,
                          in ? FM_OUT_TIP_POSITION : FM_OUT_HUB_ANGLE, 10, eta, hz[k], hz[k], 1);
      double err = cabs(r->exact[0] - want) / cabs(want);
      double share = cabs(r0->exact[0] - r->exact[0]) / cabs(r->exact[0]);
      printf("eta %g, friction %g, %s at %g Hz: exact vs FE %.2e, the damper's share %.2e\n", eta,
             c, in ? "tip_force -> tip_position" : "hub_torque -> hub_angle", hz[k], err, share);
      ck_assert_msg(err <= 1e-6, "%g Hz, input %d: exact %.12g%+.12gi vs FE %.12g%+.12gi (%.2e)",
                    hz[k], in, creal(r->exact[0]), cimag(r->exact[0]), creal(want), cimag(want),
                    err);
      ck_assert_msg(share > 1e-2, "%g Hz: the damper's share %.2e is too small to test", hz[k],
                    share);
      fm_response_free(r);
      fm_response_free(r0);
    }
  free(a);
  free(x);
  free(piv);
  fe_free(&d);
}
END_TEST

static Suite *suite(void) {
  setvbuf(stdout, NULL, _IOLBF, 0); /* a failing test's figures still print */
  Suite *s = suite_create("response");
  TCase *t = tcase_create("core");
  tcase_set_timeout(t, 600);
  tcase_add_test(t, cantilever_closed_form);
  tcase_add_test(t, fe_reference);
  tcase_add_test(t, fe_reference_hub_acc);
  tcase_add_test(t, reduced_all_modes);
  tcase_add_test(t, reduced_all_modes_cables);
  tcase_add_test(t, reduced_static_correction);
  tcase_add_test(t, eta_zero_identical);
  tcase_add_test(t, finite_at_resonance);
  tcase_add_test(t, eta_with_friction);
  suite_add_tcase(s, t);
  return s;
}
FM_RUN_SUITE(suite)

/*
 * test_plant.c -- the reduced plant (modal/control/plant.c, fm_plant.h) against
 * independent references: the poles of A (LAPACK dgeev) against the modal
 * run's frequencies; static gains against closed forms of the cantilever and
 * the hub spring, a dense LAPACK solve with K from the coordinate lists, and
 * (free hub) the elastic compliance summed over every mode of a dense
 * eigensolve; the bad pairs a hub configuration has not.
 */
#include "fm_cable.h"
#include "fm_linkfe.h"
#include "fm_plant.h"
#include "fm_test.h"

#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static fm_link table1(int cable, long el) {
  fm_model m = fm_test_table1(cable, el);
  return fm_link_from_model(&m);
}

static fm_plant_opts opts(fm_plant_input in, int modes) {
  fm_plant_opts o;
  fm_plant_opts_init(&o, in, modes);
  return o;
}

static void add_out(fm_plant_opts *o, fm_plant_kind k, int point) {
  o->out[o->nout++] = (fm_plant_output){k, point};
}

static fm_plant *build(const fm_link *l, const fm_plant_opts *o) {
  fm_error e = {0};
  fm_plant *p = NULL;
  ck_assert_msg(fm_link_check(l, &e) == FM_OK, "%s", e.msg);
  ck_assert_msg(fm_plant_new(l, o, &p, &e) == FM_OK, "%s", e.msg);
  return p;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* The poles of A by dgeev: |Im| sorted, and the largest |Re| (zeta = 0). */
static void poles(const fm_plant *p, double *im, double *re_max) {
  int n = p->nx;
  double *a = malloc((size_t)n * (size_t)n * sizeof *a), *wr = malloc((size_t)n * sizeof *wr);
  memcpy(a, p->a, (size_t)n * (size_t)n * sizeof *a);
  ck_assert_int_eq(LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'N', n, a, n, wr, im, NULL, 1, NULL, 1), 0);
  *re_max = 0.0;
  for (int i = 0; i < n; i++) {
    *re_max = fmax(*re_max, fabs(wr[i]));
    im[i] = fabs(im[i]);
  }
  qsort(im, (size_t)n, sizeof *im, cmp_double);
  free(a);
  free(wr);
}

/* Poles against the modal run (what `modal` prints for the same link) to
 * 1e-9, and against the exact dynamic-stiffness frequencies to 1e-6. */
static void check_poles(const fm_link *l, fm_plant_input in, int modes) {
  fm_plant_opts o = opts(in, modes);
  add_out(&o, FM_OUT_TIP_DEFLECTION, 0);
  fm_plant *p = build(l, &o);
  fm_link_result *r = NULL;
  fm_error e = {0};
  ck_assert_msg(fm_run_link(l, modes, &r, &e) == FM_OK, "%s", e.msg);
  ck_assert(r->checks_ok);
  double *im = malloc((size_t)p->nx * sizeof *im), re = 0.0;
  poles(p, im, &re);
  ck_assert_msg(re < 1e-12, "zeta = 0 but a pole has |Re| = %g", re);
  for (int i = 0; i < modes; i++) {
    double w = 2.0 * FM_PI * r->fe_hz[i]; /* a conjugate pair: im[2i], im[2i+1] */
    for (int k = 0; k < 2; k++) {
      double got = im[2 * i + k];
      if (w == 0.0)
        ck_assert_msg(got == 0.0, "rigid mode: |Im| %g", got);
      else
        ck_assert_msg(fabs(got / w - 1.0) < 1e-9, "mode %d: pole %.15g vs modal %.15g (%.2e)",
                      i + 1, got, w, got / w - 1.0);
    }
    if (r->ex_hz[i] > 0.0)
      ck_assert_msg(fabs(p->hz[i] / r->ex_hz[i] - 1.0) < 1e-6, "mode %d: %g vs exact %g", i + 1,
                    p->hz[i], r->ex_hz[i]);
    printf("poles mode %d: %.12g Hz, |pole/omega_modal - 1| = %.2e\n", i + 1, p->hz[i],
           w > 0.0 ? fabs(im[2 * i] / w - 1.0) : 0.0);
  }
  free(im);
  fm_link_result_free(r);
  fm_plant_free(p);
}

START_TEST(poles_free_hub) { /* torque-driven Table 1 link: free hub, jm = 1e-4 */
  fm_link l = table1(1, 100);
  l.kt = 0.0;
  l.jm = 1e-4;
  check_poles(&l, FM_IN_HUB_TORQUE, 6);
}
END_TEST

START_TEST(poles_clamped) { /* the paper's Table 1 link, clamped */
  fm_link l = table1(1, 100);
  check_poles(&l, FM_IN_TIP_FORCE, 6);
  check_poles(&l, FM_IN_HUB_ACCELERATION, 6);
}
END_TEST

/* Cantilever under a unit tip force: w(L) = L^3/(3 EI), root moment L; a
 * stepped one: w(L) = (L^3 - b^3)/(3 EI_1) + b^3/(3 EI_2), b = L - a.
 * Cubic elements are exact for nodal loads, so 1e-10 is round-off. */
START_TEST(static_tip_force) {
  fm_link l = table1(0, 60);
  l.mp = l.jp = 0.0;
  fm_plant_opts o = opts(FM_IN_TIP_FORCE, 3);
  add_out(&o, FM_OUT_TIP_DEFLECTION, 0);
  add_out(&o, FM_OUT_ROOT_MOMENT, 0);
  add_out(&o, FM_OUT_TIP_ACCELERATION, 0);
  fm_plant *p = build(&l, &o);
  const double L = 0.6, ei = 0.1775, w = L * L * L / (3.0 * ei);
  ck_assert_msg(fabs(p->dc_reduced[0] / w - 1.0) < 1e-10, "%.15g vs %.15g", p->dc_reduced[0], w);
  ck_assert_msg(fabs(p->dc_reduced[1] / L - 1.0) < 1e-10, "%.15g vs %.15g", p->dc_reduced[1], L);
  ck_assert_msg(fabs(p->dc_full[0] / w - 1.0) < 1e-10, "full %.15g vs %.15g", p->dc_full[0], w);
  ck_assert_msg(fabs(p->dc_reduced[2]) < 1e-12, "acceleration DC %g", p->dc_reduced[2]);
  ck_assert(p->dc_err < 1e-10);
  /* without the correction the truncated modes are missing: the error is
   * reported, and it is what the matrices give */
  ck_assert_msg(p->dc_err_uncorr > 1e-4, "uncorrected error %g", p->dc_err_uncorr);
  double e0 = fabs(p->dc_uncorr[0] / w - 1.0);
  printf("cantilever tip force, 3 modes: tip DC error %.2e with the correction, %.2e "
         "without; root moment without %.2e\n",
         fabs(p->dc_reduced[0] / w - 1.0), e0, fabs(p->dc_uncorr[1] / L - 1.0));
  fm_plant_free(p);
  o.static_correction = 0;
  p = build(&l, &o);
  ck_assert_msg(fabs(p->d[0]) == 0.0 && fabs(p->d[1]) == 0.0, "D without correction");
  /* the DC gain of the uncorrected matrices: -C A^{-1} B + D, by a solve */
  int n = p->nx;
  double *a = malloc((size_t)n * (size_t)n * sizeof *a), *x = malloc((size_t)n * sizeof *x);
  int *ipiv = malloc((size_t)n * sizeof *ipiv);
  memcpy(a, p->a, (size_t)n * (size_t)n * sizeof *a);
  memcpy(x, p->b, (size_t)n * sizeof *x);
  ck_assert_int_eq(LAPACKE_dgesv(LAPACK_ROW_MAJOR, n, 1, a, n, ipiv, x, 1), 0);
  double dc = p->d[0];
  for (int j = 0; j < n; j++)
    dc -= p->c[j] * x[j];
  ck_assert_msg(fabs(dc / w - 1.0 - (p->dc_uncorr[0] / w - 1.0)) < 1e-12, "%g", dc);
  ck_assert_msg(fabs(fabs(dc / w - 1.0) - e0) < 1e-12, "uncorrected error %g vs %g",
                fabs(dc / w - 1.0), e0);
  ck_assert(e0 > 1e-5);
  free(a);
  free(x);
  free(ipiv);
  fm_plant_free(p);
  /* stepped: 0.35 m at EI 0.1775, 0.25 m at 0.09 */
  l.nseg = 2;
  l.seg[0].length = 0.35;
  l.seg[0].elements = 35;
  l.seg[1] = l.seg[0];
  l.seg[1].length = 0.25;
  l.seg[1].ei = 0.09;
  l.seg[1].elements = 25;
  o.static_correction = 1;
  p = build(&l, &o);
  const double b = 0.25, ws = (L * L * L - b * b * b) / (3.0 * ei) + b * b * b / (3.0 * 0.09);
  ck_assert_msg(fabs(p->dc_reduced[0] / ws - 1.0) < 1e-10, "stepped %.15g vs %.15g",
                p->dc_reduced[0], ws);
  ck_assert_msg(fabs(p->dc_reduced[1] / L - 1.0) < 1e-10, "stepped root moment %.15g",
                p->dc_reduced[1]);
  fm_plant_free(p);
}
END_TEST

/* Motion-driven: a unit hub angular acceleration loads the cantilever (hub
 * frame) with -rho x per length, -mp (L + ex) on the tip and the moment
 * -(mp ex (L + ex) + jp).  Tip deflection by the unit-load integrals
 * int_0^L x^2 (3L - x)/(6 EI) (-rho x) dx = -11 rho L^5 / (120 EI), a tip
 * force's F L^3/(3 EI), a tip moment's M L^2/(2 EI).  The root moment is
 * -(the rotary inertia about the hub) J = rho L^3/3 + mp (L + ex)^2 + jp
 * (d'Alembert); the tip's absolute acceleration is L. */
START_TEST(static_hub_acceleration) {
  fm_link l = table1(0, 100);
  l.ex = 0.02;
  fm_plant_opts o = opts(FM_IN_HUB_ACCELERATION, 4);
  add_out(&o, FM_OUT_TIP_DEFLECTION, 0);
  add_out(&o, FM_OUT_ROOT_MOMENT, 0);
  add_out(&o, FM_OUT_TIP_ACCELERATION, 0);
  fm_plant *p = build(&l, &o);
  const double L = 0.6, ei = 0.1775, rho = 0.164, mp = 0.01, jp = 3.537e-3, ex = 0.02;
  const double w =
      -(11.0 * rho * pow(L, 5) / (120.0 * ei) + mp * (L + ex) * pow(L, 3) / (3.0 * ei) +
        (mp * ex * (L + ex) + jp) * L * L / (2.0 * ei));
  const double j = rho * L * L * L / 3.0 + mp * (L + ex) * (L + ex) + jp;
  printf("hub acceleration -> tip deflection: %.15g (closed form %.15g, %.2e); root moment "
         "%.12g (-J %.12g, %.2e); uncorrected tip error %.2e\n",
         p->dc_reduced[0], w, fabs(p->dc_reduced[0] / w - 1.0), p->dc_reduced[1], -j,
         fabs(p->dc_reduced[1] / -j - 1.0), fabs(p->dc_uncorr[0] / w - 1.0));
  ck_assert_msg(fabs(p->dc_reduced[0] / w - 1.0) < 1e-10, "%.15g vs %.15g", p->dc_reduced[0], w);
  /* w''(0+) of the first cubic under a distributed load: O(h^2) */
  ck_assert_msg(fabs(p->dc_reduced[1] / -j - 1.0) < 1e-4, "%.15g vs %.15g", p->dc_reduced[1], -j);
  ck_assert_msg(fabs(p->dc_reduced[2] / L - 1.0) < 1e-12, "tip acceleration %.15g",
                p->dc_reduced[2]);
  ck_assert(fabs(p->dc_uncorr[0] / w - 1.0) > 1e-6);
  fm_plant_free(p);
}
END_TEST

/* Dense K from the coordinate lists (column-major, upper). */
static double *dense(const fm_linkfe *fe, int mass) {
  size_t n = (size_t)fe->n;
  double *k = calloc(n * n, sizeof *k);
  for (long q = 0; q < fe->nz; q++)
    k[(size_t)fe->ri[q] + (size_t)fe->ci[q] * n] += mass ? fe->mv[q] : fe->kv[q];
  return k;
}

/* The output functionals by hand: hub angle, tip position, tip deflection. */
static void functionals(const fm_linkfe *fe, double *c) {
  size_t n = (size_t)fe->n;
  int t = fe->nnodes - 1;
  memset(c, 0, 3 * n * sizeof *c);
  c[fe->dof_t[0]] = 1.0;
  c[n + (size_t)fe->dof_w[t]] = 1.0;
  c[2 * n + (size_t)fe->dof_w[t]] = 1.0;
  c[2 * n + (size_t)fe->dof_t[0]] = -fe->x[t];
}

/* Compliant hub: without cables the link rides the spring, theta_0 = T/kt;
 * with cables and a pre-tension, K^{-1} b by dposv on a coarse mesh
 * (cond(K) ~ 1e5: round-off 1e-11). */
START_TEST(static_compliant_hub) {
  fm_link l = table1(0, 40);
  l.kt = 50.0;
  l.jm = 1e-4;
  fm_plant_opts o = opts(FM_IN_HUB_TORQUE, 3);
  add_out(&o, FM_OUT_HUB_ANGLE, 0);
  add_out(&o, FM_OUT_TIP_POSITION, 0);
  add_out(&o, FM_OUT_TIP_DEFLECTION, 0);
  add_out(&o, FM_OUT_ROOT_MOMENT, 0);
  fm_plant *p = build(&l, &o);
  ck_assert_msg(fabs(p->dc_reduced[0] * 50.0 - 1.0) < 1e-10, "%.15g", p->dc_reduced[0]);
  ck_assert_msg(fabs(p->dc_reduced[1] * 50.0 / 0.6 - 1.0) < 1e-10, "%.15g", p->dc_reduced[1]);
  ck_assert_msg(fabs(p->dc_reduced[2]) < 1e-12 && fabs(p->dc_reduced[3]) < 1e-9, "%g %g",
                p->dc_reduced[2], p->dc_reduced[3]);
  fm_plant_free(p);

  l = table1(1, 8);
  l.kt = 50.0;
  l.jm = 1e-4;
  l.t0 = 0.5;
  for (int in = 0; in < 2; in++) {
    o = opts(in ? FM_IN_TIP_FORCE : FM_IN_HUB_TORQUE, 4);
    add_out(&o, FM_OUT_HUB_ANGLE, 0);
    add_out(&o, FM_OUT_TIP_POSITION, 0);
    add_out(&o, FM_OUT_TIP_DEFLECTION, 0);
    p = build(&l, &o);
    fm_error e = {0};
    fm_linkfe *fe = fm_linkfe_new(&l, &e);
    size_t n = (size_t)fe->n;
    double *k = dense(fe, 0), *b = calloc(n, sizeof *b), *c = malloc(3 * n * sizeof *c);
    b[in ? fe->dof_w[fe->nnodes - 1] : fe->dof_t[0]] = 1.0;
    ck_assert_int_eq(LAPACKE_dposv(LAPACK_COL_MAJOR, 'U', (int)n, 1, k, (int)n, b, (int)n), 0);
    functionals(fe, c);
    /* a hub torque turns the link and its cables' anchors rigidly (no
     * deflection): the tolerance is on the scale of the largest gain */
    double ref[3] = {0, 0, 0}, scale = 0.0;
    for (int q = 0; q < 3; q++) {
      for (size_t i = 0; i < n; i++)
        ref[q] += c[(size_t)q * n + i] * b[i];
      scale = fmax(scale, fabs(ref[q]));
    }
    for (int q = 0; q < 3; q++) {
      ck_assert_msg(fabs(p->dc_reduced[q] - ref[q]) <= 1e-10 * scale,
                    "input %d output %d: %.15g vs %.15g", in, q, p->dc_reduced[q], ref[q]);
      printf("compliant hub, input %d, output %d: %.15g vs dposv %.15g; uncorrected error "
             "%.2e of the largest gain\n",
             in, q, p->dc_reduced[q], ref[q], fabs(p->dc_uncorr[q] - ref[q]) / scale);
    }
    ck_assert(p->dc_err_uncorr > 1e-6);
    free(k);
    free(b);
    free(c);
    fm_linkfe_free(fe);
    fm_plant_free(p);
  }
}
END_TEST

/* Free hub: the elastic compliance sum over every elastic mode of a dense
 * dsygv of (K, M), c^T phi phi^T b / lambda, against the reduced model's
 * (rigid mode left out) with the correction. */
START_TEST(static_free_hub) {
  fm_link l = table1(1, 8);
  l.kt = 0.0;
  l.jm = 1e-4;
  for (int in = 0; in < 2; in++) {
    fm_plant_opts o = opts(in ? FM_IN_TIP_FORCE : FM_IN_HUB_TORQUE, 3);
    add_out(&o, FM_OUT_HUB_ANGLE, 0);
    add_out(&o, FM_OUT_TIP_POSITION, 0);
    add_out(&o, FM_OUT_TIP_DEFLECTION, 0);
    fm_plant *p = build(&l, &o);
    ck_assert_int_eq(p->nrigid, 1);
    fm_error e = {0};
    fm_linkfe *fe = fm_linkfe_new(&l, &e);
    int n = fe->n;
    double *k = dense(fe, 0), *m = dense(fe, 1), *lam = malloc((size_t)n * sizeof *lam);
    double *b = calloc((size_t)n, sizeof *b), *c = malloc(3 * (size_t)n * sizeof *c);
    ck_assert_int_eq(LAPACKE_dsygv(LAPACK_COL_MAJOR, 1, 'V', 'U', n, k, n, m, n, lam), 0);
    b[in ? fe->dof_w[fe->nnodes - 1] : fe->dof_t[0]] = 1.0;
    functionals(fe, c);
    ck_assert(fabs(lam[0]) < 1e-8 * lam[1]);
    for (int q = 0; q < 3; q++) {
      double ref = 0.0;
      for (int j = 1; j < n; j++) {
        const double *ph = k + (size_t)j * (size_t)n;
        double cp = 0.0, pb = 0.0;
        for (int i = 0; i < n; i++) {
          cp += c[(size_t)q * (size_t)n + (size_t)i] * ph[i];
          pb += ph[i] * b[i];
        }
        ref += cp * pb / lam[j];
      }
      ck_assert_msg(fabs(p->dc_reduced[q] - ref) <= 1e-9 * fabs(ref),
                    "input %d output %d: %.15g vs %.15g", in, q, p->dc_reduced[q], ref);
      printf("free hub, input %d, output %d: elastic compliance %.15g vs all-mode sum %.15g "
             "(%.2e); uncorrected %.2e\n",
             in, q, p->dc_reduced[q], ref, fabs(p->dc_reduced[q] / ref - 1.0),
             fabs(p->dc_uncorr[q] / ref - 1.0));
    }
    free(k);
    free(m);
    free(lam);
    free(b);
    free(c);
    fm_linkfe_free(fe);
    fm_plant_free(p);
  }
}
END_TEST

/* Free hub without cables, by inertia relief in closed form: the balanced
 * load accelerates the link rigidly at alpha = (r^T b)/J, J = jm + rho L^3/3 +
 * mp L^2 + jp, and in the hub frame the link is a cantilever under -rho x
 * alpha, -mp L alpha and -jp alpha at the tip, plus b's own part off the
 * hub: the tip deflection (invariant to the rigid rotation) is
 *   hub torque: -(1/J) (11 rho L^5/120 + mp L^4/3 + jp L^2/2) / EI,
 *   tip force:  L^3/(3 EI) - (L/J) (the same bracket). */
START_TEST(static_free_hub_closed) {
  fm_link l = table1(0, 100);
  l.kt = 0.0;
  l.jm = 1e-4;
  const double L = 0.6, ei = 0.1775, rho = 0.164, mp = 0.01, jp = 3.537e-3;
  const double j = 1e-4 + rho * L * L * L / 3.0 + mp * L * L + jp;
  const double br = (11.0 * rho * pow(L, 5) / 120.0 + mp * pow(L, 4) / 3.0 + jp * L * L / 2.0) / ei;
  const double want[2] = {-br / j, L * L * L / (3.0 * ei) - L * br / j};
  for (int in = 0; in < 2; in++) {
    fm_plant_opts o = opts(in ? FM_IN_TIP_FORCE : FM_IN_HUB_TORQUE, 4);
    add_out(&o, FM_OUT_TIP_DEFLECTION, 0);
    fm_plant *p = build(&l, &o);
    printf("free hub, closed form, input %d: tip deflection %.15g vs %.15g (%.2e); "
           "uncorrected %.2e\n",
           in, p->dc_reduced[0], want[in], fabs(p->dc_reduced[0] / want[in] - 1.0),
           fabs(p->dc_uncorr[0] / want[in] - 1.0));
    ck_assert_msg(fabs(p->dc_reduced[0] / want[in] - 1.0) < 1e-10, "input %d: %.15g vs %.15g", in,
                  p->dc_reduced[0], want[in]);
    ck_assert(fabs(p->dc_uncorr[0] / want[in] - 1.0) > 1e-6);
    fm_plant_free(p);
  }
}
END_TEST

/* Damping: the poles -zeta omega +- i omega sqrt(1 - zeta^2), per mode. */
START_TEST(damping) {
  fm_link l = table1(1, 40);
  fm_plant_opts o = opts(FM_IN_TIP_FORCE, 3);
  add_out(&o, FM_OUT_TIP_DEFLECTION, 0);
  o.nzeta = 3;
  o.zeta[0] = 0.01;
  o.zeta[1] = 0.02;
  o.zeta[2] = 0.05;
  fm_plant *p = build(&l, &o);
  for (int i = 0; i < 3; i++) {
    double a[4] = {p->a[(2 * i) * 6 + 2 * i], p->a[(2 * i) * 6 + 2 * i + 1],
                   p->a[(2 * i + 1) * 6 + 2 * i], p->a[(2 * i + 1) * 6 + 2 * i + 1]};
    double wr[2], wi[2], w = 2.0 * FM_PI * p->hz[i], z = o.zeta[i];
    ck_assert_int_eq(LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'N', 2, a, 2, wr, wi, NULL, 1, NULL, 1),
                     0);
    ck_assert_msg(fabs(wr[0] / (-z * w) - 1.0) < 1e-12, "Re %g", wr[0]);
    ck_assert_msg(fabs(fabs(wi[0]) / (w * sqrt(1.0 - z * z)) - 1.0) < 1e-12, "Im %g", wi[0]);
  }
  fm_plant_free(p);
}
END_TEST

/* Rayleigh damping C = alpha M + beta K (the deck's [damping] alpha_m,
 * beta_k): the plant's poles against the full FE model's, the eigenvalues of
 * [0 I; -M^-1 K -M^-1 C] on the same mesh by dgeev (no modes, no ratio
 * formula), to 1e-9 relative; on a free hub, whose rigid rotation gives the
 * poles 0 and -alpha, and on the clamped link.  Measured below 1e-11. */
/* The FE model's M and K, dense and full (row-major n x n, zeroed by the
 * caller), from the coordinate lists (one triangle). */
static void dense_mk(const fm_linkfe *fe, double *m, double *k) {
  const size_t n = (size_t)fe->n;
  for (long q = 0; q < fe->nz; q++) {
    size_t i = (size_t)fe->ri[q], c = (size_t)fe->ci[q];
    m[i * n + c] += fe->mv[q];
    k[i * n + c] += fe->kv[q];
    if (i != c) {
      m[c * n + i] += fe->mv[q];
      k[c * n + i] += fe->kv[q];
    }
  }
}

/* The eigenvalues (wr, wi, 2n) of the full FE model's first-order form
 * [0 I; -M^-1 K, -M^-1 C] by dgeev, C = alpha M + beta K + c e e^T (e on
 * theta_0: the hub friction) */
static void full_model_eigs(const fm_linkfe *fe, double alpha, double beta, double c, double *wr,
                            double *wi) {
  const size_t n = (size_t)fe->n, N = 2 * n;
  double *m = calloc(n * n, sizeof *m), *k = calloc(n * n, sizeof *k);
  double *a = calloc(N * N, sizeof *a);
  double *rhs = malloc(n * 2 * n * sizeof *rhs);
  dense_mk(fe, m, k);
  for (size_t i = 0; i < n; i++)
    for (size_t j = 0; j < n; j++) {
      rhs[i * 2 * n + j] = k[i * n + j];
      rhs[i * 2 * n + n + j] = alpha * m[i * n + j] + beta * k[i * n + j];
    }
  const size_t d0 = (size_t)fe->dof_t[0];
  rhs[d0 * 2 * n + n + d0] += c;
  ck_assert_int_eq(
      LAPACKE_dposv(LAPACK_ROW_MAJOR, 'L', (int)n, (int)(2 * n), m, (int)n, rhs, (int)(2 * n)), 0);
  for (size_t i = 0; i < n; i++) {
    a[i * N + n + i] = 1.0;
    for (size_t j = 0; j < n; j++) {
      a[(n + i) * N + j] = -rhs[i * 2 * n + j];
      a[(n + i) * N + n + j] = -rhs[i * 2 * n + n + j];
    }
  }
  ck_assert_int_eq(
      LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'N', (int)N, a, (int)N, wr, wi, NULL, 1, NULL, 1), 0);
  free(m);
  free(k);
  free(a);
  free(rhs);
}

START_TEST(rayleigh_against_full_model) {
  for (int hub = 0; hub < 2; hub++) {
    fm_link l = table1(1, 12);
    if (hub) {
      l.kt = 0.0;
      l.jm = 1e-4;
    }
    fm_error e = {0};
    ck_assert_msg(fm_link_check(&l, &e) == FM_OK, "%s", e.msg);
    const double alpha = 0.8, beta = 2e-5;
    fm_plant_opts o = opts(hub ? FM_IN_HUB_TORQUE : FM_IN_TIP_FORCE, 4);
    add_out(&o, FM_OUT_TIP_DEFLECTION, 0);
    o.ray_a = alpha;
    o.ray_b = beta;
    fm_plant *p = build(&l, &o);
    fm_linkfe *fe = fm_linkfe_new(&l, &e);
    ck_assert_msg(fe != NULL, "%s", e.msg);
    const size_t n = (size_t)fe->n, N = 2 * n;
    double *m = calloc(n * n, sizeof *m), *k = calloc(n * n, sizeof *k);
    double *a = calloc(N * N, sizeof *a), *wr = malloc(N * sizeof *wr),
           *wi = malloc(N * sizeof *wi);
    dense_mk(fe, m, k);
    /* X = M^-1 [K C] by Cholesky, then the first-order form */
    double *rhs = malloc(n * 2 * n * sizeof *rhs);
    for (size_t i = 0; i < n; i++)
      for (size_t j = 0; j < n; j++) {
        rhs[i * 2 * n + j] = k[i * n + j];
        rhs[i * 2 * n + n + j] = alpha * m[i * n + j] + beta * k[i * n + j];
      }
    ck_assert_int_eq(
        LAPACKE_dposv(LAPACK_ROW_MAJOR, 'L', (int)n, (int)(2 * n), m, (int)n, rhs, (int)(2 * n)),
        0);
    for (size_t i = 0; i < n; i++) {
      a[i * N + n + i] = 1.0;
      for (size_t j = 0; j < n; j++) {
        a[(n + i) * N + j] = -rhs[i * 2 * n + j];
        a[(n + i) * N + n + j] = -rhs[i * 2 * n + n + j];
      }
    }
    ck_assert_int_eq(
        LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'N', (int)N, a, (int)N, wr, wi, NULL, 1, NULL, 1), 0);
    /* the plant's poles, each matched with the nearest full-model eigenvalue */
    const int nx = p->nx;
    const size_t ux = (size_t)nx;
    double *pa = malloc(ux * ux * sizeof *pa), *pr = malloc(ux * sizeof *pr),
           *pi = malloc(ux * sizeof *pi);
    memcpy(pa, p->a, ux * ux * sizeof *pa);
    ck_assert_int_eq(
        LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'N', nx, pa, nx, pr, pi, NULL, 1, NULL, 1), 0);
    double worst = 0.0, worst_rigid = 0.0;
    for (int i = 0; i < nx; i++) {
      double complex s = pr[i] + I * pi[i], best = INFINITY;
      for (size_t j = 0; j < N; j++)
        best = fmin(creal(best), cabs(s - (wr[j] + I * wi[j])));
      /* the elastic poles relative to |s|; the rigid ones (|s| < 1)
       * absolute: the full model's dgeev puts eps ||A|| ~ 1e-9 (omega_max^2
       * ~ 1e7) on them */
      if (cabs(s) >= 1.0)
        worst = fmax(worst, creal(best) / cabs(s));
      else
        worst_rigid = fmax(worst_rigid, creal(best));
    }
    /* the free hub: the poles 0 and -alpha are in the plant */
    int zero = 0, ma = 0;
    for (int i = 0; hub && i < nx; i++) {
      zero += cabs(pr[i] + I * pi[i]) < 1e-9;
      ma += fabs(pr[i] + alpha) < 1e-9 * alpha && fabs(pi[i]) < 1e-9;
    }
    printf("Rayleigh alpha %g 1/s, beta %g s, %s: plant poles vs the full model's, worst rel "
           "%.2e, rigid abs %.2e\n",
           alpha, beta, hub ? "free hub" : "clamped", worst, worst_rigid);
    ck_assert_msg(worst < 1e-10 && worst_rigid < 1e-8,
                  "%s: plant poles vs the full FE model's: rel %.2e (tol 1e-10), rigid abs %.2e "
                  "(tol 1e-8)",
                  hub ? "free hub" : "clamped", worst, worst_rigid);
    if (hub)
      ck_assert_msg(zero == 1 && ma == 1, "free hub: poles at 0: %d, at -alpha: %d (want 1, 1)",
                    zero, ma);
    free(pa);
    free(pr);
    free(pi);
    free(rhs);
    free(m);
    free(k);
    free(a);
    free(wr);
    free(wi);
    fm_linkfe_free(fe);
    fm_plant_free(p);
  }
}
END_TEST

/* What a hub configuration has not: FM_EINPUT naming the option. */
/* Viscous hub friction c (non-proportional: phi^T C phi is full) with every
 * mode kept: the plant's poles against the damped eigenvalues of the full
 * FE model [0 I; -M^-1 K, -M^-1 C], C = c e e^T on theta_0 (dgeev), Table 1
 * with its cables on 12 elements, a free motor (jm = 1e-4) and a compliant
 * hub (kt = 5 N m/rad), c = 0.05 N m s/rad (the free hub's rigid pole goes
 * to -2.64 1/s, about -c / J);
 * poles to 1e-10 of |s|, slow ones (|s| < 10 1/s) to 1e-8 absolute (the
 * full model's dgeev leaves eps ||A|| ~ 1e-9 on them).
 * And, with 6 modes: the compliant hub's static gain from the matrices,
 * D - C A^-1 B (dgesv), against the undamped full model's K^-1 b (the
 * plant's dc_full, which c does not enter) to 1e-10; the hub_torque ->
 * tip_position zeros with c against those without, to 1e-9 of |s| (the
 * damper is the state feedback u - c theta_0' of the corrected plant). */
START_TEST(friction_against_full_model) {
  for (int hub = 0; hub < 2; hub++) {
    fm_link l = table1(1, 12);
    l.kt = hub ? 5.0 : 0.0;
    l.jm = 1e-4;
    l.friction = 0.05;
    fm_error e = {0};
    ck_assert_msg(fm_link_check(&l, &e) == FM_OK, "%s", e.msg);
    fm_linkfe *fe = fm_linkfe_new(&l, &e);
    ck_assert_msg(fe != NULL, "%s", e.msg);
    const size_t n = (size_t)fe->n, N = 2 * n;
    fm_plant_opts o = opts(FM_IN_HUB_TORQUE, (int)n);
    add_out(&o, FM_OUT_TIP_POSITION, 0);
    fm_plant *p = build(&l, &o);
    double *wr = malloc(N * sizeof *wr), *wi = malloc(N * sizeof *wi);
    full_model_eigs(fe, 0.0, 0.0, l.friction, wr, wi);
    const size_t ux = (size_t)p->nx;
    double *pa = malloc(ux * ux * sizeof *pa), *pr = malloc(ux * sizeof *pr),
           *pi = malloc(ux * sizeof *pi);
    memcpy(pa, p->a, ux * ux * sizeof *pa);
    ck_assert_int_eq(
        LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'N', p->nx, pa, p->nx, pr, pi, NULL, 1, NULL, 1), 0);
    double worst = 0.0, worst_slow = 0.0, slowest = INFINITY, zmax = 0.0;
    for (size_t i = 0; i < ux; i++) {
      double complex s = pr[i] + I * pi[i];
      double best = INFINITY;
      for (size_t j = 0; j < N; j++)
        best = fmin(best, cabs(s - (wr[j] + I * wi[j])));
      if (cabs(s) >= 10.0)
        worst = fmax(worst, best / cabs(s));
      else
        worst_slow = fmax(worst_slow, best);
      if (cabs(s) > 1e-6)
        slowest = fmin(slowest, cabs(s));
      if (fabs(cimag(s)) > 0.0)
        zmax = fmax(zmax, -creal(s) / cabs(s));
    }
    printf("friction %g N m s/rad, %s hub, all %d modes: plant poles vs the full FE model's, "
           "worst rel %.2e, slow abs %.2e; slowest nonzero pole %.6g 1/s, max elastic zeta %.3g\n",
           l.friction, hub ? "compliant" : "free", (int)n, worst, worst_slow, slowest, zmax);
    ck_assert_msg(worst < 1e-10 && worst_slow < 1e-8,
                  "friction, %s hub: plant poles vs the full FE model's: rel %.2e (tol 1e-10), "
                  "slow abs %.2e (tol 1e-8)",
                  hub ? "compliant" : "free", worst, worst_slow);
    fm_plant_free(p);
    free(pa);
    free(pr);
    free(pi);
    free(wr);
    free(wi);
    fm_linkfe_free(fe);
    /* six modes: statics and zeros */
    fm_link l0 = l;
    l0.friction = 0.0;
    fm_plant_opts o6 = opts(FM_IN_HUB_TORQUE, 6);
    add_out(&o6, FM_OUT_TIP_POSITION, 0);
    fm_plant *pf = build(&l, &o6), *p0 = build(&l0, &o6);
    if (hub) {
      const int nx = pf->nx;
      double *am = malloc((size_t)nx * (size_t)nx * sizeof *am);
      double *xb = malloc((size_t)nx * sizeof *xb);
      lapack_int *piv = malloc((size_t)nx * sizeof *piv);
      memcpy(am, pf->a, (size_t)nx * (size_t)nx * sizeof *am);
      for (int i = 0; i < nx; i++)
        xb[i] = -pf->b[i];
      ck_assert_int_eq(LAPACKE_dgesv(LAPACK_ROW_MAJOR, nx, 1, am, nx, piv, xb, 1), 0);
      double dc = pf->d[0];
      for (int i = 0; i < nx; i++)
        dc += pf->c[i] * xb[i];
      const double rel = fabs(dc / p0->dc_full[0] - 1.0);
      printf("friction, compliant hub: static gain D - C A^-1 B %.15e vs full K^-1 b %.15e (rel "
             "%.1e)\n",
             dc, p0->dc_full[0], rel);
      ck_assert_msg(rel < 1e-10, "friction: static gain %.17g vs K^-1 b %.17g, rel %.2e > 1e-10",
                    dc, p0->dc_full[0], rel);
      free(am);
      free(xb);
      free(piv);
    }
    double complex *zf = NULL, *z0 = NULL;
    int nzf = 0, nz0 = 0;
    ck_assert_int_eq(fm_plant_zeros(pf, 0, &zf, &nzf, &e), FM_OK);
    ck_assert_int_eq(fm_plant_zeros(p0, 0, &z0, &nz0, &e), FM_OK);
    ck_assert_int_eq(nzf, nz0);
    double zw = 0.0;
    for (int i = 0; i < nzf; i++) {
      double best = INFINITY;
      for (int j = 0; j < nz0; j++)
        best = fmin(best, cabs(zf[i] - z0[j]) / cabs(z0[j]));
      zw = fmax(zw, best);
    }
    printf("friction, %s hub: %d reduced zeros with c vs without, worst rel %.2e\n",
           hub ? "compliant" : "free", nzf, zw);
    ck_assert_msg(zw < 1e-9, "friction, %s hub: zeros moved by rel %.2e > 1e-9",
                  hub ? "compliant" : "free", zw);
    free(zf);
    free(z0);
    fm_plant_free(pf);
    fm_plant_free(p0);
  }
}
END_TEST

/* cable_tension against the true geometry: the full FE model's static
 * response q = K^-1 b to a tip force or hub torque of +-F (dense dposv),
 * (u_L, w_L, theta_0) put into the cable's true length l = |P| (fm_cables_eval3,
 * no linearisation) and the +D cable's tension k (l - l_n) differenced,
 * (T(+F) - T(-F)) / 2F, against the plant's static gain of cable_tension
 * (c^T K^-1 b, the C row's functional) to 1e-7: the pre-tensioned
 * all-features link (both cables taut; axial rods, so u_L counts; a
 * compliant hub, so theta_0 does).  The paper's t0 = 0 Table 1 link on a
 * compliant hub one-sided (F toward -y, the +D cable stretched; Richardson
 * on F and F/2) to 1e-7;
 * there a hub torque turns the link rigidly with the bar the cables hang
 * on, which stretches neither to first order: the gain is 0 (to 1e-12 of
 * the tip force's) and the one-sided difference is second order (O(F)).
 * With the static correction the reduced model's gain (6 modes) equals it
 * to 1e-10. */
START_TEST(cable_tension_geometry) {
  for (int deck = 0; deck < 2; deck++)
    for (int in = 0; in < 2; in++) {
      fm_link l = deck ? table1(1, 40) : fm_test_all_features(20);
      if (deck) {
        l.kt = 20.0;
        l.jm = 1e-4;
      }
      fm_plant_opts o = opts(in ? FM_IN_TIP_FORCE : FM_IN_HUB_TORQUE, 6);
      add_out(&o, FM_OUT_CABLE_TENSION, 0);
      fm_plant *p = build(&l, &o);
      fm_error e = {0};
      fm_linkfe *fe = fm_linkfe_new(&l, &e);
      ck_assert_msg(fe != NULL, "%s", e.msg);
      const size_t n = (size_t)fe->n;
      const int t = fe->nnodes - 1;
      double *m = calloc(n * n, sizeof *m), *k = calloc(n * n, sizeof *k),
             *q = calloc(n, sizeof *q);
      dense_mk(fe, m, k);
      q[in ? fe->dof_w[t] : fe->dof_t[0]] = 1.0;
      ck_assert_int_eq(LAPACKE_dposv(LAPACK_ROW_MAJOR, 'L', (int)n, 1, k, (int)n, q, 1), 0);
      const double len = fm_link_length(&l);
      const fm_cables cab = fm_cables_make(1, l.k, l.d, len, l.t0);
      /* F: a tip deflection of about 1e-6 m */
      const double f = 1e-6 / fabs(q[fe->dof_w[t]]);
      double tt[4][2]; /* at F, -F, F/2, -F/2 */
      for (int sg = 0; sg < 4; sg++) {
        const double a = (sg & 1 ? -f : f) / (sg & 2 ? 2.0 : 1.0);
        const double u = fe->dof_u[t] >= 0 ? a * q[fe->dof_u[t]] : 0.0;
        fm_cables_eval3(&cab, u, a * q[fe->dof_w[t]], a * q[fe->dof_t[0]], NULL, NULL, NULL,
                        tt[sg]);
      }
      double fd;
      if (l.t0 > 0.0)
        fd = (tt[0][0] - tt[1][0]) / (2.0 * f);
      else { /* one-sided, on the sign of F that stretches the +D cable, and
              * Richardson on F, F/2 (the one-sided difference is O(F)) */
        const int sg = tt[0][0] > 0.0 ? 0 : 1;
        const double s1 = sg ? -1.0 : 1.0;
        fd = 2.0 * tt[sg + 2][0] / (s1 * f / 2.0) - tt[sg][0] / (s1 * f);
      }
      const double rel = fabs(p->dc_full[0] / fd - 1.0),
                   relr = fabs(p->dc_reduced[0] / p->dc_full[0] - 1.0);
      const double tol = 1e-7;
      if (deck && !in) { /* the rigid rotation: no first-order stretch */
        printf("cable_tension, Table 1 t0 = 0, kt 20, hub torque: static gain %.3e N/(N m) "
               "(the rigid turn stretches no cable), one-sided FD %.3e at F = %.3g N m\n",
               p->dc_full[0], fd, f);
        ck_assert_msg(fabs(p->dc_full[0]) < 1e-12 * l.k && fabs(fd) < 1e-3 * l.k * f / 1e-6,
                      "cable_tension, hub torque on the t0 = 0 link: gain %.3e, FD %.3e",
                      p->dc_full[0], fd);
        goto next;
      }
      printf("cable_tension, %s, %s: static gain %.12e N per unit input, geometry FD %.12e (rel "
             "%.1e); reduced (6 modes) rel %.1e\n",
             deck ? "Table 1 t0 = 0, kt 20" : "all features t0 0.2 N",
             in ? "tip force" : "hub torque", p->dc_full[0], fd, rel, relr);
      ck_assert_msg(rel < tol && relr < 1e-10,
                    "cable_tension: %.15e vs the true length's FD %.15e, rel %.2e (tol %.0e); "
                    "reduced rel %.2e (tol 1e-10)",
                    p->dc_full[0], fd, rel, tol, relr);
    next:
      free(m);
      free(k);
      free(q);
      fm_linkfe_free(fe);
      fm_plant_free(p);
    }
}
END_TEST

START_TEST(bad_pairs) {
  fm_link clamped = table1(1, 20), free_hub = clamped;
  free_hub.kt = 0.0;
  free_hub.jm = 1e-4;
  struct {
    const fm_link *l;
    fm_plant_input in;
    fm_plant_kind out;
    int point, modes, nzeta;
    const char *msg;
  } cases[] = {
      {&clamped, FM_IN_HUB_TORQUE, FM_OUT_TIP_DEFLECTION, 0, 3, 1, "--input hub_torque"},
      {&free_hub, FM_IN_HUB_ACCELERATION, FM_OUT_TIP_DEFLECTION, 0, 3, 1,
       "--input hub_acceleration"},
      {&clamped, FM_IN_TIP_FORCE, FM_OUT_HUB_ANGLE, 0, 3, 1, "--output hub_angle"},
      {&clamped, FM_IN_HUB_ACCELERATION, FM_OUT_HUB_RATE, 0, 3, 1, "--output hub_rate"},
      {&clamped, FM_IN_HUB_ACCELERATION, FM_OUT_TIP_POSITION, 0, 3, 1, "--output tip_position"},
      {&clamped, FM_IN_TIP_FORCE, FM_OUT_POINT_DEFLECTION, 0, 3, 1, "--output point[1].deflection"},
      {&clamped, FM_IN_TIP_FORCE, FM_OUT_TIP_DEFLECTION, 0, 3, 2, "--zeta"},
      {&clamped, FM_IN_TIP_FORCE, FM_OUT_TIP_DEFLECTION, 0, 100000, 1, "--modes"},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    fm_plant_opts o = opts(cases[i].in, cases[i].modes);
    add_out(&o, cases[i].out, cases[i].point);
    o.nzeta = cases[i].nzeta;
    fm_plant *p = NULL;
    fm_error e = {0};
    ck_assert_int_eq(fm_plant_new(cases[i].l, &o, &p, &e), FM_EINPUT);
    ck_assert(p == NULL);
    ck_assert_msg(strstr(e.msg, cases[i].msg) != NULL, "case %zu: '%s' lacks '%s'", i, e.msg,
                  cases[i].msg);
  }
  fm_plant_output po;
  ck_assert(fm_plant_output_parse("point[2].deflection", &po) && po.point == 1);
  ck_assert(!fm_plant_output_parse("point[0].deflection", &po));
  ck_assert(!fm_plant_output_parse("point[2].deflectionx", &po));
  ck_assert(!fm_plant_output_parse("tip", &po));
  fm_plant_input pi;
  ck_assert(!fm_plant_input_parse("torque", &pi));
}
END_TEST

static Suite *suite(void) {
  Suite *s = suite_create("plant");
  TCase *tc = tcase_create("core");
  tcase_add_test(tc, poles_free_hub);
  tcase_add_test(tc, poles_clamped);
  tcase_add_test(tc, static_tip_force);
  tcase_add_test(tc, static_hub_acceleration);
  tcase_add_test(tc, static_compliant_hub);
  tcase_add_test(tc, static_free_hub);
  tcase_add_test(tc, static_free_hub_closed);
  tcase_add_test(tc, damping);
  tcase_add_test(tc, rayleigh_against_full_model);
  tcase_add_test(tc, friction_against_full_model);
  tcase_add_test(tc, cable_tension_geometry);
  tcase_add_test(tc, bad_pairs);
  suite_add_tcase(s, tc);
  return s;
}

FM_RUN_SUITE(suite)

/*
 * test_zeros.c -- the transmission zeros and the remaining exact input of
 * `response` (modal/control/plant_zeros.c, modal/exact/exact_zeros.c, the hub acceleration
 * of fm_exact_harmonic_load) against independent references:
 *   - collocated hub_torque -> hub_angle: the reduced zeros (dggev on the
 *     Rosenbrock pencil) against the clamped-hub frequencies of the
 *     Wittrick-Williams count, converging as --modes grows;
 *   - hub_torque -> tip_position without cables: the exact real zero sigma
 *     (dynamic stiffness at lambda = -sigma^2, Brent) against a fine FE
 *     model's constrained eigenproblem [K b; c^T 0] v = lambda [M 0; 0 0] v
 *     (the torque a Lagrange multiplier holding w(L) = 0; inverted, dense
 *     dgesv + dgeev), and
 *     the reduced real zero converging to it;
 *   - the exact solver on the real axis against the FE model's
 *     (K + sigma^2 M)^{-1} b on the all-features link;
 *   - hub_acceleration on a clamped hub: the exact response's static limit
 *     (Richardson on two small omega) against the cantilever's closed form
 *     under the distributed inertia load, and the exact response against the
 *     modal sum of 30 modes on the all-features link (pre-tension, cables,
 *     a point spring, axial rods, an offset payload).
 */
#include "fm_exact.h"
#include "fm_linkfe.h"
#include "fm_response.h"
#include "fm_test.h"
#include "fm_test_response.h"

#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static fm_link table1(int cable, long el) {
  fm_model m = fm_test_table1(cable, el);
  return fm_link_from_model(&m);
}

static fm_link motor(int cable, long el) { /* torque-driven: free hub, jm = 1e-4 kg m^2 */
  fm_link l = table1(cable, el);
  l.kt = 0.0;
  l.jm = 1e-4;
  return l;
}

/* The relative difference of exact zero i and its nearest reduced one. */
static double zdiff(const fm_response *r, int i) {
  ck_assert_int_ge(r->zmatch[i], 0);
  return cabs(r->rzeros[r->zmatch[i]] - r->ezeros[i]) / cabs(r->ezeros[i]);
}

/* Collocated: zeros on the imaginary axis at the clamped-hub frequencies. */
START_TEST(collocated) {
  fm_link l = motor(1, 100), lc = l;
  lc.kt = INFINITY;
  double wc[3];
  fm_error e = {0};
  ck_assert_int_eq(fm_exact_modes(&lc, 3, wc, NULL, &e), FM_OK);
  const int ms[] = {4, 8, 16, 32};
  double prev[3] = {INFINITY, INFINITY, INFINITY};
  for (int k = 0; k < 4; k++) {
    fm_response *r =
        fm_test_respond(&l, FM_IN_HUB_TORQUE, FM_OUT_HUB_ANGLE, ms[k], 0.0, 1.0, 1.0, 1);
    ck_assert_int_ge(r->nezeros, 3);
    /* D != 0 (the static correction): the pencil of size nx + 1 has nx
     * finite zeros, nmodes conjugate pairs on the imaginary axis (the last
     * one far out, where D balances the kept modes), and one infinite
     * eigenvalue, which the |beta| test must drop */
    ck_assert_msg(r->nrzeros == ms[k], "%d modes: %d finite zeros", ms[k], r->nrzeros);
    for (int i = 0; i < r->nrzeros; i++)
      ck_assert_msg(cimag(r->rzeros[i]) > 0.0 &&
                        fabs(creal(r->rzeros[i])) < 1e-9 * cabs(r->rzeros[i]),
                    "zero %d: %g%+gi", i, creal(r->rzeros[i]), cimag(r->rzeros[i]));
    printf("collocated, %2d modes:", ms[k]);
    for (int i = 0; i < 3 && i < r->nezeros; i++) {
      /* the exact list is W-W's own (the reference): i omega_c */
      ck_assert(fabs(cimag(r->ezeros[i]) / wc[i] - 1.0) < 1e-14 && creal(r->ezeros[i]) == 0.0);
      double d = zdiff(r, i);
      printf(" zero %d %.3e", i + 1, d);
      if (ms[k] <= 16) /* 32: at the FE mesh's floor (1e-11 .. 6e-9) */
        ck_assert_msg(d < prev[i], "zero %d: %.3e with %d modes, not below %.3e", i + 1, d, ms[k],
                      prev[i]);
      prev[i] = d;
    }
    printf("\n");
    /* 16 modes: at the 100-element FE model's own floor (measured 1.7e-11,
     * 1.4e-9, 5.6e-9) */
    const double tol16[3] = {1e-10, 1e-8, 2e-8};
    if (ms[k] == 16)
      for (int i = 0; i < 3; i++)
        ck_assert_msg(zdiff(r, i) < tol16[i], "zero %d: reduced vs clamped-hub %.3e > %.0e", i + 1,
                      zdiff(r, i), tol16[i]);
    fm_response_free(r);
  }
}
END_TEST

/* sigma from a fine FE model: [K b; c^T 0] v = lambda [M 0; 0 0] v, the
 * real negative lambda nearest -sigma0^2 (the torque is the multiplier of
 * the constraint w(L) = 0). */
static double fe_sigma(const fm_link *l, double sigma0) {
  fm_error e = {0};
  fm_linkfe *fe = fm_linkfe_new(l, &e);
  ck_assert_msg(fe != NULL, "%s", e.msg);
  const int n = fe->n + 1;
  const size_t nn = (size_t)n;
  double *a = calloc(nn * nn, sizeof *a), *b = calloc(nn * nn, sizeof *b);
  double *ar = malloc(nn * sizeof *ar), *ai = malloc(nn * sizeof *ai),
         *be = malloc(nn * sizeof *be);
  for (long q = 0; q < fe->nz; q++) { /* upper triangles: mirror */
    size_t i = (size_t)fe->ri[q], j = (size_t)fe->ci[q];
    a[i + j * nn] += fe->kv[q];
    b[i + j * nn] += fe->mv[q];
    if (i != j) {
      a[j + i * nn] += fe->kv[q];
      b[j + i * nn] += fe->mv[q];
    }
  }
  a[(size_t)fe->dof_t[0] + (nn - 1) * nn] = 1.0;              /* the torque */
  a[(nn - 1) + (size_t)fe->dof_w[fe->nnodes - 1] * nn] = 1.0; /* w(L) = 0 */
  /* invert: mu = 1 / lambda, the eigenvalues of [K b; c^T 0]^{-1} [M 0; 0 0]
   * (dgesv, dgeev): the small lambda are the dominant mu, accurate as in a
   * shift-invert (the pencil's QZ loses eps ||K|| / ||M|| on them) */
  lapack_int *piv = malloc(nn * sizeof *piv);
  ck_assert_int_eq(LAPACKE_dgesv(LAPACK_COL_MAJOR, n, n, a, n, piv, b, n), 0);
  ck_assert_int_eq(LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'N', n, b, n, ar, ai, NULL, 1, NULL, 1), 0);
  free(piv);
  for (int j = 0; j < n; j++)
    be[j] = 1.0;
  for (int j = 0; j < n; j++) { /* lambda = 1 / mu */
    double mu = ar[j];
    ar[j] = mu != 0.0 && ai[j] == 0.0 ? 1.0 / mu : 0.0;
  }
  double best = NAN;
  for (int j = 0; j < n; j++) {
    if (!(fabs(be[j]) > 1e-10 * fabs(ar[j])) || ai[j] != 0.0 || ar[j] / be[j] >= 0.0)
      continue;
    double s = sqrt(-ar[j] / be[j]);
    if (isnan(best) || fabs(s - sigma0) < fabs(best - sigma0))
      best = s;
  }
  free(a);
  free(b);
  free(ar);
  free(ai);
  free(be);
  fm_linkfe_free(fe);
  return best;
}

/* Non-collocated: the right-half-plane real zero of the tip position. */
START_TEST(tip_sigma) {
  fm_link l = motor(0, 100);
  const int ms[] = {2, 4, 8, 16, 32};
  double sigma = NAN, prev = INFINITY;
  for (int k = 0; k < 5; k++) {
    fm_response *r =
        fm_test_respond(&l, FM_IN_HUB_TORQUE, FM_OUT_TIP_POSITION, ms[k], 0.0, 1.0, 1.0, 1);
    ck_assert_int_ge(r->nezeros, 2);
    /* ascending |s|, -sigma first: the pair is real and symmetric */
    double s1 = creal(r->ezeros[1]);
    ck_assert(s1 > 0.0 && creal(r->ezeros[0]) == -s1 && cimag(r->ezeros[1]) == 0.0);
    if (isnan(sigma))
      sigma = s1;
    ck_assert_msg(fabs(s1 / sigma - 1.0) < 1e-12, "exact sigma %.17g vs %.17g", s1, sigma);
    double d = zdiff(r, 1);
    ck_assert_msg(cimag(r->rzeros[r->zmatch[1]]) == 0.0, "the reduced zero is real");
    printf("tip position, %2d modes: exact sigma %.12f 1/s, reduced %.12f, rel %.3e\n", ms[k], s1,
           creal(r->rzeros[r->zmatch[1]]), d);
    if (ms[k] >= 8)
      ck_assert_msg(d < prev, "%d modes: %.3e not below %.3e", ms[k], d, prev);
    prev = d;
    if (ms[k] == 32)
      ck_assert_msg(d < 1e-7, "32 modes: reduced sigma rel %.3e > 1e-7", d);
    fm_response_free(r);
  }
  fm_link fine = motor(0, 200);
  double sf = fe_sigma(&fine, sigma);
  printf("tip position: exact sigma %.15g, FE (200 elements, constrained, inverted dgeev) %.15g, "
         "rel %.2e\n",
         sigma, sf, fabs(sf / sigma - 1.0));
  ck_assert_msg(fabs(sf / sigma - 1.0) < 5e-9, "exact sigma %.15g vs FE %.15g: rel %.2e > 5e-9",
                sigma, sf, fabs(sf / sigma - 1.0));
  /* with the cables (hub to tip) there is no real zero in the searched range */
  fm_link lc = motor(1, 100);
  fm_response *r = fm_test_respond(&lc, FM_IN_HUB_TORQUE, FM_OUT_TIP_POSITION, 8, 0.0, 1.0, 1.0, 1);
  ck_assert_int_eq(r->nezeros, 0);
  fm_response_free(r);
}
END_TEST

static double tip_deflection(const fm_link *l, double omega) {
  fm_exact_load q = {0.0, 0.0, 1.0};
  fm_exact_state s;
  fm_error e = {0};
  ck_assert_msg(fm_exact_harmonic_load(l, omega, &q, &s, &e) == FM_OK, "%s", e.msg);
  return s.w_tip - fm_link_length(l) * s.theta0;
}

/* Hub acceleration, omega -> 0: the cantilever under -rho x a, the payload's
 * -mp (L + ex) a and -(mp ex (L + ex) + jp) a (test_plant's closed form). */
START_TEST(hub_acc_static) {
  fm_link l = table1(0, 100);
  l.ex = 0.02;
  const double L = 0.6, ei = 0.1775, rho = 0.164, mp = 0.01, jp = 3.537e-3, ex = 0.02;
  const double w =
      -(11.0 * rho * pow(L, 5) / (120.0 * ei) + mp * (L + ex) * pow(L, 3) / (3.0 * ei) +
        (mp * ex * (L + ex) + jp) * L * L / (2.0 * ei));
  double w1[1];
  fm_error e = {0};
  ck_assert_int_eq(fm_exact_modes(&l, 1, w1, NULL, &e), FM_OK);
  const double om = 1e-3 * w1[0];
  double g1 = tip_deflection(&l, om), g2 = tip_deflection(&l, 2.0 * om);
  double g0 = (4.0 * g1 - g2) / 3.0; /* G(omega) = G0 + c omega^2 + O(omega^4) */
  printf("hub acceleration, static limit: exact %.15g (Richardson), closed form %.15g, rel %.2e\n",
         g0, w, fabs(g0 / w - 1.0));
  ck_assert_msg(fabs(g0 / w - 1.0) < 1e-9, "exact %.15g vs closed form %.15g: rel %.2e > 1e-9", g0,
                w, fabs(g0 / w - 1.0));
}
END_TEST

/* Hub acceleration against the modal sum (30 modes, static correction) on a
 * clamped all-features link, below half the 10th frequency. */
START_TEST(hub_acc_modal) {
  fm_link l = fm_test_all_features(100);
  l.kt = INFINITY;
  const fm_plant_kind outs[] = {FM_OUT_TIP_DEFLECTION, FM_OUT_ROOT_MOMENT, FM_OUT_TIP_ACCELERATION,
                                FM_OUT_POINT_DEFLECTION};
  double wm[10];
  fm_error e = {0};
  ck_assert_int_eq(fm_exact_modes(&l, 10, wm, NULL, &e), FM_OK);
  for (int k = 0; k < 4; k++) {
    double worst = 0.0;
    for (int j = 0; j < 7; j++) {
      double hz = wm[0] / (2.0 * FM_PI) * pow(0.5 * wm[9] / wm[0] * 10.0, j / 6.0) / 10.0;
      fm_response *r = fm_test_respond(&l, FM_IN_HUB_ACCELERATION, outs[k], 30, 0.0, hz, hz, 1);
      ck_assert_int_eq(r->nsingular, 0);
      worst = fmax(worst, r->err[0]);
      fm_response_free(r);
    }
    printf("hub acceleration, output %d: max rel |exact - 30-mode| %.2e\n", k, worst);
    /* the root moment's FE value is the first element's cubic: O(h^2); the
     * acceleration has no static correction (its truncated modes' part
     * grows as omega^2) */
    const double tol =
        outs[k] == FM_OUT_ROOT_MOMENT || outs[k] == FM_OUT_TIP_ACCELERATION ? 1e-4 : 1e-6;
    ck_assert_msg(worst < tol, "output %d: %.3e > %.0e", k, worst, tol);
  }
}
END_TEST

/* The exact solver on the real s axis (lambda = -sigma^2 < 0: hyperbolic
 * members, sinh/cosh rods) against the FE model's (K + sigma^2 M) u = b
 * (dense dposv, 200 elements per segment) on the all-features link: axial
 * rods, pre-tension, cables, a point with a spring, an offset payload, a
 * compliant hub; both the hub torque and the tip force. */
START_TEST(real_axis) {
  fm_link l = fm_test_all_features(200);
  fm_error e = {0};
  fm_linkfe *fe = fm_linkfe_new(&l, &e);
  ck_assert_msg(fe != NULL, "%s", e.msg);
  const int n = fe->n, t = fe->nnodes - 1;
  const size_t nn = (size_t)n;
  const double sig[] = {20.0, 200.0};
  for (int k = 0; k < 2; k++)
    for (int in = 0; in < 2; in++) {
      double *a = calloc(nn * nn, sizeof *a), *u = calloc(nn, sizeof *u);
      for (long q = 0; q < fe->nz; q++)
        a[(size_t)fe->ri[q] + (size_t)fe->ci[q] * nn] += fe->kv[q] + sig[k] * sig[k] * fe->mv[q];
      u[in ? fe->dof_w[t] : fe->dof_t[0]] = 1.0;
      ck_assert_int_eq(LAPACKE_dposv(LAPACK_COL_MAJOR, 'U', n, 1, a, n, u, n), 0);
      const fm_exact_load q = {in ? 0.0 : 1.0, in ? 1.0 : 0.0, 0.0};
      fm_exact_state s;
      ck_assert_msg(fm_exact_real_axis(&l, sig[k], &q, &s, &e) == FM_OK, "%s", e.msg);
      const double fw = u[fe->dof_w[t]], ft = u[fe->dof_t[0]];
      const double rw = fabs(s.w_tip / fw - 1.0), rt = fabs(s.theta0 / ft - 1.0);
      printf("real axis, sigma %g, input %d: w_L exact %.12e FE %.12e (%.1e); theta_0 %.12e "
             "FE %.12e (%.1e)\n",
             sig[k], in, s.w_tip, fw, rw, s.theta0, ft, rt);
      ck_assert_msg(rw < 1e-7 && rt < 1e-7, "sigma %g input %d: rel %.2e, %.2e > 1e-7", sig[k], in,
                    rw, rt);
      free(a);
      free(u);
    }
  fm_linkfe_free(fe);
}
END_TEST

/* The rod on the real axis against its Taylor series in z = sigma h
 * sqrt(rho/EA): kd h/EA = z coth z = 1 + z^2/3 - z^4/45 + 2 z^6/945 - ...,
 * ko h/EA = -z/sinh z = -(1 - z^2/6 + 7 z^4/360 - 31 z^6/15120 + ...), at
 * z = 0.05 (closed form) and z = 5e-5 (its own series branch), 1e-13. */
START_TEST(rod_real) {
  const double ea = 4.3e6, rho = 0.164, h = 0.1, zs[] = {0.05, 5e-5};
  for (int i = 0; i < 2; i++) {
    double z = zs[i], sigma = z / (h * sqrt(rho / ea)), k[4], z2 = z * z;
    fm_exact_rod_member_real(ea, rho, h, sigma, k);
    double kd = 1.0 + z2 / 3.0 - z2 * z2 / 45.0 + 2.0 * z2 * z2 * z2 / 945.0;
    double ko = -(1.0 - z2 / 6.0 + 7.0 * z2 * z2 / 360.0 - 31.0 * z2 * z2 * z2 / 15120.0);
    ck_assert_msg(fabs(k[0] * h / ea / kd - 1.0) < 1e-13 && fabs(k[1] * h / ea / ko - 1.0) < 1e-13,
                  "z %g: kd %.17g vs %.17g, ko %.17g vs %.17g", z, k[0] * h / ea, kd, k[1] * h / ea,
                  ko);
    ck_assert(k[3] == k[0] && k[2] == k[1]);
  }
}
END_TEST

/* The viscous hub friction c on the exact side (i omega c on theta_0,
 * closed around the undamped dynamic stiffness) against the FE model's
 * harmonic solve (K + i omega C - omega^2 M) u = b, C = c e e^T on theta_0
 * (dense zgesv, 200 elements per segment): the all-features link on its
 * compliant hub and the Table 1 link on a free motor, hub torque and tip
 * force, hub angle and tip position, at a third and two thirds of the first
 * elastic frequency and between the first two; c puts the hub's damping
 * where it shows (c omega |theta| ~ 0.1 - 1).  Two figures: the response
 * itself, to 5e-7 (the 200-element mesh's own error here, 1.8e-7 at most
 * with c = 0), and the damper's share d = 1 - y(c) / y(0) (0.002 to 0.4
 * here; the mesh's error on it is that of theta_0, up to 2.3e-7 on OpenBLAS
 * and 7.2e-7 on the netlib reference LAPACK, whose dense solve rounds
 * differently), to 1.5e-6 relative: c moved by 1e-5 moves d by about 1e-5
 * of itself (the plant's poles test catches c moved by 1e-6). */
START_TEST(friction_harmonic) {
  for (int link = 0; link < 2; link++) {
    fm_link l = link ? motor(1, 200) : fm_test_all_features(200), l0 = l;
    l.friction = link ? 0.05 : 0.5;
    fm_error e = {0};
    ck_assert_msg(fm_link_check(&l, &e) == FM_OK, "%s", e.msg);
    double wm[3];
    int nrig = 0;
    ck_assert_int_eq(fm_exact_modes(&l, 3, wm, &nrig, &e), FM_OK);
    const double w1 = wm[nrig], w2 = wm[nrig + 1];
    const double hz[] = {w1 / 3.0 / (2.0 * FM_PI), 2.0 * w1 / 3.0 / (2.0 * FM_PI),
                         sqrt(w1 * w2) / (2.0 * FM_PI)};
    fm_linkfe *fe = fm_linkfe_new(&l, &e);
    ck_assert_msg(fe != NULL, "%s", e.msg);
    const int n = fe->n, t = fe->nnodes - 1, d0 = fe->dof_t[0];
    const size_t nn = (size_t)n;
    double worst = 0.0, worst_f = 0.0;
    for (int k = 0; k < 3; k++)
      for (int in = 0; in < 2; in++) {
        const double w = 2.0 * FM_PI * hz[k];
        double complex fev[2][2]; /* [with c, without][hub angle, tip position] */
        for (int damped = 0; damped < 2; damped++) {
          double complex *a = calloc(nn * nn, sizeof *a), *u = calloc(nn, sizeof *u);
          lapack_int *piv = malloc(nn * sizeof *piv);
          for (long q = 0; q < fe->nz; q++) {
            size_t i = (size_t)fe->ri[q], c = (size_t)fe->ci[q];
            double v = fe->kv[q] - w * w * fe->mv[q];
            a[i + c * nn] += v;
            if (i != c)
              a[c + i * nn] += v;
          }
          if (!damped)
            a[(size_t)d0 + (size_t)d0 * nn] += I * w * l.friction;
          u[in ? fe->dof_w[t] : d0] = 1.0;
          ck_assert_int_eq(LAPACKE_zgesv(LAPACK_COL_MAJOR, n, 1, (lapack_complex_double *)a, n, piv,
                                         (lapack_complex_double *)u, n),
                           0);
          fev[damped][0] = u[d0];
          fev[damped][1] = u[fe->dof_w[t]];
          free(a);
          free(u);
          free(piv);
        }
        const fm_plant_kind outs[] = {FM_OUT_HUB_ANGLE, FM_OUT_TIP_POSITION};
        const fm_plant_input inp = in ? FM_IN_TIP_FORCE : FM_IN_HUB_TORQUE;
        for (int o = 0; o < 2; o++) {
          fm_response *r = fm_test_respond(&l, inp, outs[o], 6, 0.0, hz[k], hz[k], 1);
          fm_response *r0 = fm_test_respond(&l0, inp, outs[o], 6, 0.0, hz[k], hz[k], 1);
          ck_assert_int_eq(r->nsingular + r0->nsingular, 0);
          const double rel = cabs(r->exact[0] - fev[0][o]) / cabs(fev[0][o]);
          const double complex fx = 1.0 - r->exact[0] / r0->exact[0],
                               ff = 1.0 - fev[0][o] / fev[1][o];
          const double relf = cabs(fx - ff) / cabs(ff);
          printf("friction %g N m s/rad, %s, %.6g Hz, input %d, output %d: exact %.10e%+.10ei FE "
                 "%.10e%+.10ei (rel %.1e); damper share 1 - y(c)/y(0) exact %.10e%+.10ei FE "
                 "%.10e%+.10ei "
                 "(rel %.1e)\n",
                 l.friction, link ? "free motor" : "all features", hz[k], in, o, creal(r->exact[0]),
                 cimag(r->exact[0]), creal(fev[0][o]), cimag(fev[0][o]), rel, creal(fx), cimag(fx),
                 creal(ff), cimag(ff), relf);
          ck_assert_msg(rel < 5e-7 && relf < 1.5e-6,
                        "friction: %.6g Hz input %d output %d: exact vs FE (200 el) rel %.2e (tol "
                        "5e-7), damper share rel %.2e (tol 1.5e-6)",
                        hz[k], in, o, rel, relf);
          worst = fmax(worst, rel);
          worst_f = fmax(worst_f, relf);
          fm_response_free(r);
          fm_response_free(r0);
        }
      }
    printf("friction, %s: worst exact vs FE %.2e, damper share %.2e\n",
           link ? "free motor" : "all features", worst, worst_f);
    fm_linkfe_free(fe);
  }
}
END_TEST

/* cable_tension on the exact side (the +D cable's k g . (u_L, w_L,
 * theta_0) of the exact state) against the reduced plant's (30 modes, with
 * the static correction) on the all-features link (pre-tension, axial rods:
 * u_L counts; a compliant hub: theta_0 does), hub torque and tip force, at
 * a tenth and a half of the first frequency and between the first two:
 * 1e-8 (1.7e-10 seen). */
START_TEST(cable_tension_exact) {
  fm_link l = fm_test_all_features(100);
  double wm[2];
  fm_error e = {0};
  ck_assert_int_eq(fm_exact_modes(&l, 2, wm, NULL, &e), FM_OK);
  const double hz[] = {wm[0] / 10.0 / (2.0 * FM_PI), wm[0] / 2.0 / (2.0 * FM_PI),
                       sqrt(wm[0] * wm[1]) / (2.0 * FM_PI)};
  double worst = 0.0;
  for (int in = 0; in < 2; in++)
    for (int k = 0; k < 3; k++) {
      fm_response *r = fm_test_respond(&l, in ? FM_IN_TIP_FORCE : FM_IN_HUB_TORQUE,
                                       FM_OUT_CABLE_TENSION, 30, 0.0, hz[k], hz[k], 1);
      ck_assert_int_eq(r->nsingular, 0);
      printf("cable_tension, input %d, %.6g Hz: exact %.12e reduced %.12e (rel %.1e)\n", in, hz[k],
             creal(r->exact[0]), creal(r->reduced[0]), r->err[0]);
      worst = fmax(worst, r->err[0]);
      fm_response_free(r);
    }
  ck_assert_msg(worst < 1e-8, "cable_tension: exact vs 30-mode reduced rel %.2e > 1e-8", worst);
}
END_TEST

static Suite *suite(void) {
  Suite *s = suite_create("zeros");
  TCase *tc = tcase_create("core");
  tcase_set_timeout(tc, 600);
  tcase_add_test(tc, collocated);
  tcase_add_test(tc, tip_sigma);
  tcase_add_test(tc, real_axis);
  tcase_add_test(tc, rod_real);
  tcase_add_test(tc, hub_acc_static);
  tcase_add_test(tc, hub_acc_modal);
  tcase_add_test(tc, friction_harmonic);
  tcase_add_test(tc, cable_tension_exact);
  suite_add_tcase(s, tc);
  return s;
}

FM_RUN_SUITE(suite)

/* test_trajectory.c -- fm_simulate's hub-move results (README "Verified",
 * transient table) against a trajectory computed here by another method,
 * sharing no code with fem/ or modal/time/transient*.c / integrate.c:
 *
 *   - the Hermite beam's element matrices by Gauss quadrature of the shape
 *     functions (not the tabulated matrices of fem/element.c), the spin
 *     tension's geometric stiffness the same way;
 *   - the equations of motion in the turning frame derived from the kinetic
 *     energy (REFERENCE.md, paper Eq. 9): T = 1/2 int rho [(w_t + thd x)^2 +
 *     thd^2 w^2] + 1/2 mp [(w_t(L) + thd L)^2 + thd^2 w(L)^2] + 1/2 Jp (thd +
 *     w_t'(L))^2, the spin tension P(x) = int_x^L rho s ds + mp L stiffening
 *     by +thd^2 int P w'^2 / 2 when asked, the two tension-only cables with
 *     their true lengths;
 *   - reduced to the lowest NM modes of the linearised model (LAPACK dsygv,
 *     mass-normalised) and integrated by the classical fourth-order
 *     Runge-Kutta method with SUB steps per library step: the library
 *     integrates all 80 DOFs by Newmark's average acceleration (implicit,
 *     second order), so the two differ by Newmark's error, the truncation to
 *     NM modes and RK4's error; measured below, and the tolerances are about
 *     10x what they leave.
 *
 * The identified frequency is fm_identify applied to this trajectory's d_rtp
 * (the identification itself is checked against closed-form signals in
 * test_identify.c); the summary figures (peaks, tensions, alternations) are
 * computed here from the reference history by their README definitions. */
#include "fm_io.h"
#include "fm_test.h"
#include "fm_transient.h"

#include <lapacke.h>
#include <stdio.h>
#include <string.h>

enum { NEL = 40, NDOF = 2 * NEL, NM = 30 };

/* 5-point Gauss-Legendre on [0, 1] */
static const double GX[5] = {0.046910077030668, 0.230765344947158, 0.5, 0.769234655052842,
                             0.953089922969332};
static const double GW[5] = {0.118463442528095, 0.239314335249683, 0.284444444444444,
                             0.239314335249683, 0.118463442528095};

/* Hermite cubics on an element of length h at xi in [0, 1]: values, d/dx,
 * d2/dx2, for the DOFs (w1, w1', w2, w2'). */
static void hermite(double xi, double h, double n[4], double d1[4], double d2[4]) {
  double x2 = xi * xi, x3 = x2 * xi;
  n[0] = 1 - 3 * x2 + 2 * x3;
  n[1] = h * (xi - 2 * x2 + x3);
  n[2] = 3 * x2 - 2 * x3;
  n[3] = h * (-x2 + x3);
  d1[0] = (-6 * xi + 6 * x2) / h;
  d1[1] = 1 - 4 * xi + 3 * x2;
  d1[2] = (6 * xi - 6 * x2) / h;
  d1[3] = -2 * xi + 3 * x2;
  d2[0] = (-6 + 12 * xi) / (h * h);
  d2[1] = (-4 + 6 * xi) / h;
  d2[2] = (6 - 12 * xi) / (h * h);
  d2[3] = (-2 + 6 * xi) / h;
}

typedef struct {
  double len, ei, rho, mp, jp, k, d, ln, kc;
  double nc;          /* the link's compression 2 T0 L/l0 when the cables see the tip's
                         foreshortening (with a pre-tension, as fm_simulate), else 0, N */
  int comp;           /* the cables on (L + u, w) (with a pre-tension, or ref_compression) */
  int cable;
  double om2[NM];     /* basis eigenvalues, (rad/s)^2 */
  double A[NM * NM];  /* Phi^T M_th Phi, M_th = M_w (- G) */
  double G1[NM * NM]; /* Phi^T G_1 Phi, int w'^2 */
  double b[NM];       /* Phi^T M r */
  double p[NM];       /* tip deflection of each mode */
  double f1;          /* the linearised model's lowest frequency, Hz */
  double eta0[NM];    /* modal coordinates of the initial shape (unit tip deflection) */
} refsys;

/* 1: the reference's cables see the foreshortening also without a
 * pre-tension (fm_sim_opts compression = 1). */
static int ref_compression = 0;

/* Assemble K, M, M_w, G (spin), G1 and M r densely on the free DOFs (root
 * clamped), solve the linearised eigenproblem, project. */
static void ref_build(const fm_model *m, int centrifugal, double t0, refsys *rs) {
  const int n = NDOF;
  const size_t nf = NDOF + 2; /* with the root's two DOFs */
  static double K[(NDOF + 2) * (NDOF + 2)], M[(NDOF + 2) * (NDOF + 2)];
  static double G[(NDOF + 2) * (NDOF + 2)], G1[(NDOF + 2) * (NDOF + 2)];
  memset(K, 0, sizeof K);
  memset(M, 0, sizeof M);
  memset(G, 0, sizeof G);
  memset(G1, 0, sizeof G1);
  double L = m->length, h = L / NEL;
  rs->len = L;
  rs->ei = m->ei;
  rs->rho = m->rho;
  rs->mp = m->mp;
  rs->jp = m->jp;
  rs->cable = m->has_cable;
  rs->k = m->k;
  rs->d = m->d;
  double l0 = sqrt(L * L + m->d * m->d);
  rs->ln = l0 - t0 / m->k; /* natural length: T0 at w = 0 */
  rs->kc = !m->has_cable ? 0.0
           : t0 > 0.0    ? 2 * (m->k * m->d * m->d / (l0 * l0) + t0 * L * L / (l0 * l0 * l0))
                         : m->k * m->d * m->d / (l0 * l0);
  rs->nc = m->has_cable && t0 > 0.0 ? 2.0 * t0 * L / l0 : 0.0;
  rs->comp = t0 > 0.0 || ref_compression;
  for (int e = 0; e < NEL; e++)
    for (int g = 0; g < 5; g++) {
      double x = (e + GX[g]) * h, wq = GW[g] * h, nn[4], d1[4], d2[4];
      double P = 0.5 * m->rho * (L * L - x * x) + m->mp * L;
      hermite(GX[g], h, nn, d1, d2);
      for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) {
          size_t at = (size_t)(2 * e + i) * nf + (size_t)(2 * e + j);
          K[at] += wq * m->ei * d2[i] * d2[j];
          M[at] += wq * m->rho * nn[i] * nn[j];
          G[at] += wq * P * d1[i] * d1[j];
          G1[at] += wq * d1[i] * d1[j];
        }
    }
  /* payload: mp on w_L, Jp on w'_L */
  M[(nf - 2) * nf + (nf - 2)] += m->mp;
  M[(nf - 1) * nf + (nf - 1)] += m->jp;
  /* M r, r = (x, 1) at every node (the root's slope included) */
  static double Mr[NDOF + 2];
  for (size_t i = 0; i < nf; i++) {
    Mr[i] = 0;
    for (size_t j = 0; j < nf; j++)
      Mr[i] += M[i * nf + j] * (j % 2 ? 1.0 : (double)(j / 2) * h);
  }
  /* free-DOF matrices (column-major = row-major: symmetric) */
  static double Kf[NDOF * NDOF], Mf[NDOF * NDOF], Mth[NDOF * NDOF], G1f[NDOF * NDOF];
  for (size_t i = 0; i < NDOF; i++)
    for (size_t j = 0; j < NDOF; j++) {
      size_t a = (i + 2) * nf + (j + 2), b = i * NDOF + j;
      Kf[b] = K[a];
      Mf[b] = M[a];
      Mth[b] = M[a] - (centrifugal ? G[a] : 0.0);
      G1f[b] = G1[a];
    }
  Mth[(NDOF - 1) * NDOF + (NDOF - 1)] -= m->jp; /* rotary inertia: no thd^2 w'^2 term */
  /* the initial shape: the cantilever's under a tip load (no cable), unit tip
   * deflection */
  static double q0[NDOF], Kc[NDOF * NDOF];
  memcpy(Kc, Kf, sizeof Kc);
  memset(q0, 0, sizeof q0);
  q0[NDOF - 2] = 1.0;
  ck_assert_int_eq(LAPACKE_dposv(LAPACK_COL_MAJOR, 'U', n, 1, Kc, n, q0, n), 0);
  double qt = q0[NDOF - 2];
  for (size_t i = 0; i < NDOF; i++)
    q0[i] /= qt;
  Kf[(NDOF - 2) * NDOF + (NDOF - 2)] += rs->kc; /* the basis: the linearised cable */
  for (size_t i = 0; i < NDOF * NDOF; i++) /* and the compression's geometric stiffness */
    Kf[i] -= rs->nc * G1f[i];
  static double V[NDOF * NDOF], B[NDOF * NDOF], w[NDOF];
  memcpy(V, Kf, sizeof V);
  memcpy(B, Mf, sizeof B);
  ck_assert_int_eq(LAPACKE_dsygv(LAPACK_COL_MAJOR, 1, 'V', 'U', n, V, n, B, n, w), 0);
  /* dsygv's eigenvalues carry eps ||K|| ||M^-1|| (1e-7 relative for mode 1
   * here): take each as the Rayleigh quotient with the stiffness in energy
   * form, sum over elements of int EI (phi'')^2 by the same quadrature (a sum
   * of squares), which is accurate to second order in the vector's error */
  static double T[NDOF * NM];
  for (size_t a = 0; a < NM; a++) {
    const double *pa = V + a * NDOF;
    double ek = rs->kc * pa[n - 2] * pa[n - 2], em = 0;
    for (int e = 0; e < NEL; e++)
      for (int g = 0; g < 5; g++) {
        double nn[4], d1[4], d2[4], c = 0;
        hermite(GX[g], h, nn, d1, d2);
        for (int i = 0; i < 4; i++)
          c += d2[i] * (2 * e + i - 2 >= 0 ? pa[2 * e + i - 2] : 0.0);
        ek += GW[g] * h * m->ei * c * c;
      }
    for (size_t i = 0; i < NDOF; i++)
      for (size_t j = 0; j < NDOF; j++) {
        em += pa[i] * Mf[i * NDOF + j] * pa[j];
        ek -= rs->nc * pa[i] * G1f[i * NDOF + j] * pa[j];
      }
    rs->om2[a] = ek / em;
    rs->eta0[a] = 0;
    for (size_t i = 0; i < NDOF; i++)
      for (size_t j = 0; j < NDOF; j++)
        rs->eta0[a] += pa[i] * Mf[i * NDOF + j] * q0[j];
    rs->p[a] = pa[n - 2];
    rs->b[a] = 0;
    for (size_t i = 0; i < NDOF; i++)
      rs->b[a] += pa[i] * Mr[i + 2];
  }
  rs->f1 = sqrt(rs->om2[0]) / (2 * FM_PI);
  const double *mats[2] = {Mth, G1f};
  double *outs[2] = {rs->A, rs->G1};
  for (int q = 0; q < 2; q++) {
    for (size_t a = 0; a < NM; a++)
      for (size_t i = 0; i < NDOF; i++) {
        double s = 0;
        for (size_t j = 0; j < NDOF; j++)
          s += mats[q][i * NDOF + j] * V[a * NDOF + j];
        T[a * NDOF + i] = s;
      }
    for (size_t a = 0; a < NM; a++)
      for (size_t c = 0; c < NM; c++) {
        double s = 0;
        for (size_t i = 0; i < NDOF; i++)
          s += V[a * NDOF + i] * T[c * NDOF + i];
        outs[q][a * NM + c] = s;
      }
  }
}

/* Cable tensions with the tip at (L + u, w) (cable 0 anchored at +D), N, the
 * transverse force they put on the tip, N, and in *fu the axial one, N. */
static double cables(const refsys *rs, double u, double w, double ten[2], double *fu) {
  double f = 0.0, a = rs->len + u;
  ten[0] = ten[1] = 0.0;
  *fu = 0.0;
  if (!rs->cable)
    return 0.0;
  for (int j = 0; j < 2; j++) {
    double dy = w - (j ? -rs->d : rs->d), l = sqrt(a * a + dy * dy);
    double t = rs->k * (l - rs->ln);
    if (t > 0) {
      ten[j] = t;
      f += t * dy / l;
      *fu += t * a / l;
    }
  }
  return f;
}

/* d/dt (eta, etadot) at time t for the quintic move. */
static void rhs(const refsys *rs, const fm_motion *mo, double t, const double *y, double *dy) {
  double th, thd, thdd, w = 0, u = 0, ten[2], fu, g1y[NM];
  fm_motion_eval(mo, t, &th, &thd, &thdd);
  for (int a = 0; a < NM; a++) {
    w += rs->p[a] * y[a];
    g1y[a] = 0;
    for (int c = 0; c < NM; c++)
      g1y[a] += rs->G1[a * NM + c] * y[c];
    u -= 0.5 * y[a] * g1y[a];
  }
  /* the cables on (L + u, w) when they compress the link, else on (L, w);
   * the basis holds kc w and -nc G1 already */
  double fc = cables(rs, rs->comp ? u : 0.0, w, ten, &fu) - rs->kc * w;
  double fg = rs->comp ? fu - rs->nc : 0.0;
  for (int a = 0; a < NM; a++) {
    double s = -rs->om2[a] * y[a] - rs->p[a] * fc + fg * g1y[a] - thdd * rs->b[a];
    if (thd != 0.0)
      for (int c = 0; c < NM; c++)
        s += thd * thd * rs->A[a * NM + c] * y[c];
    dy[a] = y[NM + a];
    dy[NM + a] = s;
  }
}

typedef struct {
  double peak_move, peak_free, tmax[2], f_ident, f1;
  long alternations, both_taut;
} refsum;

/* Integrate to t_end sampling every dt (the library's step), summarise. */
static refsum ref_run(const fm_model *m, int centrifugal, double t0, double w0, const fm_motion *mo,
                      double dt, long nsteps, int sub_steps, double f_modal) {
  static refsys rs;
  ref_build(m, centrifugal, t0, &rs);
  double y[2 * NM] = {0}, k1[2 * NM], k2[2 * NM], k3[2 * NM], k4[2 * NM], yt[2 * NM];
  for (int a = 0; a < NM; a++)
    y[a] = w0 * rs.eta0[a];
  double *d = malloc((size_t)(nsteps + 1) * sizeof *d);
  refsum s = {0};
  s.f1 = rs.f1;
  double t_end_move = fm_motion_end(mo), h = dt / sub_steps;
  int single = 0;
  long kf = -1;
  for (long k = 0; k <= nsteps; k++) {
    double t = (double)k * dt;
    if (k > 0)
      for (int sub = 0; sub < sub_steps; sub++) {
        double ts = (double)(k - 1) * dt + sub * h;
        rhs(&rs, mo, ts, y, k1);
        for (int i = 0; i < 2 * NM; i++)
          yt[i] = y[i] + 0.5 * h * k1[i];
        rhs(&rs, mo, ts + 0.5 * h, yt, k2);
        for (int i = 0; i < 2 * NM; i++)
          yt[i] = y[i] + 0.5 * h * k2[i];
        rhs(&rs, mo, ts + 0.5 * h, yt, k3);
        for (int i = 0; i < 2 * NM; i++)
          yt[i] = y[i] + h * k3[i];
        rhs(&rs, mo, ts + h, yt, k4);
        for (int i = 0; i < 2 * NM; i++)
          y[i] += h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
      }
    double w = 0, u = 0, ten[2];
    for (int a = 0; a < NM; a++) {
      w += rs.p[a] * y[a];
      for (int c = 0; c < NM; c++)
        u -= 0.5 * y[a] * rs.G1[a * NM + c] * y[c];
    }
    double fu;
    cables(&rs, rs.comp ? u : 0.0, w, ten, &fu);
    d[k] = m->length * atan2(w, m->length + u); /* d_rtp (fm_transient.h) */
    int after = t >= t_end_move * (1 - 1e-12);
    if (after && kf < 0)
      kf = k;
    if (!after)
      s.peak_move = fmax(s.peak_move, fabs(d[k]));
    else
      s.peak_free = fmax(s.peak_free, fabs(d[k]));
    for (int j = 0; j < 2; j++)
      s.tmax[j] = fmax(s.tmax[j], ten[j]);
    if (after && rs.cable) {
      int now = ten[0] > 0 && ten[1] == 0 ? 1 : ten[1] > 0 && ten[0] == 0 ? 2 : 0;
      s.both_taut += ten[0] > 0 && ten[1] > 0;
      if (now && single && now != single)
        s.alternations++;
      if (now)
        single = now;
    }
  }
  fm_identify_opts io = fm_identify_opts_default();
  io.max_peaks = 5;
  io.trend = 0; /* as fm_sim_summarize identifies d_rtp */
  fm_identification *id = NULL;
  fm_error e = {0};
  ck_assert_msg(fm_identify(d + kf, nsteps + 1 - kf, dt, &io, &id, &e) == FM_OK, "%s", e.msg);
  double best = INFINITY;
  s.f_ident = NAN;
  for (int i = 0; i < id->ncomp; i++)
    if (fabs(id->comp[i].freq / f_modal - 1) < best) {
      best = fabs(id->comp[i].freq / f_modal - 1);
      s.f_ident = id->comp[i].freq;
    }
  fm_identification_free(id);
  free(d);
  return s;
}

static fm_model deck_model(const char *name) { return fm_test_deck(name, NEL).model; }

/* The README's transient "Verified" table (40 elements, quintic 0 -> 90
 * degrees in 1 s, 10 s held), plus the centrifugal option's figures from the
 * README's model paragraph (steel: peak in the move 389.3 mm without cables,
 * overshoot 0.582 mm with).  The printed figures are fm_simulate's at its
 * default step; each is asserted to its printed digits and against the
 * reference trajectory with the tolerances tp, to, tt, tf (relative: peak in
 * the move, overshoot, peak tensions, identified f1 against the reference's
 * shifted by Newmark's period error), about 5-10x the differences measured on
 * that case (the reference itself is converged to 1e-8: 30 modes / 8 RK4
 * steps and 40 / 16 agree to that).  Newmark's error dominates; with cables
 * the kinks of the tension-only springs excite modes 3-5, whose periods the
 * default step resolves to 1 % (20 steps per period of mode 5), and the
 * overshoot after 10 s of free vibration carries 0.3-1.2 %: that case's
 * tolerance is loose, and a second run at dt/4 must bring every difference
 * down by at least 8x (second order) to show it is the integrator's. */
typedef struct {
  const char *deck;
  int centrifugal;
  double f_ident, f_modal, rel, peak_move, overshoot;
  long alternations;
  double tension;
  double tp, to, tt, tf;
} readme_row;

static const readme_row ROWS[] = {
    {"steel_cable", 0, 2.724519, 2.724224, 1.1e-04, 3.406, 0.5601, 139, 2.11, 2e-4, 2e-2, 2e-4,
     1e-5},
    {"steel_nocable", 0, 1.044645, 1.044648, -2.7e-06, 402.4, 402.4, 0, 0, 5e-5, 5e-5, 0, 2e-7},
    {"copper_cable", 0, 2.003704, 2.003453, 1.3e-04, 3.263, 1.116, 123, 2.02, 1e-4, 5e-2, 1e-4,
     6e-6},
    {"copper_nocable", 0, 0.761517, 0.761520, -3.6e-06, 367.8, 633.5, 0, 0, 1e-4, 1e-4, 0, 2e-7},
    {"aluminium_cable", 0, 1.592461, 1.592301, 1.0e-04, 3.670, 1.680, 108, 2.27, 3e-3, 1.5e-2, 3e-3,
     5e-5},
    {"aluminium_nocable", 0, 0.603126, 0.603128, -2.7e-06, 480.6, 770.8, 0, 0, 1e-4, 1e-4, 0, 2e-7},
    {"steel_nocable", 1, NAN, 1.044648, NAN, 389.3, NAN, 0, 0, 5e-5, 5e-5, 0, 2e-7},
    {"steel_cable", 1, NAN, 2.724224, NAN, 3.405, 0.582, -1, NAN, 2e-4, 2e-2, 2e-4, 1e-5},
};

/* Newmark's average acceleration integrates omega as (2/dt) atan(omega dt/2):
 * the frequency the library should identify from a trajectory whose own
 * frequency is f, at step dt. */
static double newmark_hz(double f, double dt) {
  double w = 2 * FM_PI * f;
  return 2.0 / dt * atan(0.5 * w * dt) / (2 * FM_PI);
}

/* |x - ref| <= tol |ref| with the message naming both and the tolerance */
#define CLOSE(what, lib, ref, tol)                                                                 \
  ck_assert_msg(fabs((lib) - (ref)) <= (tol)*fabs(ref),                                            \
                "%s%s, %s: fm_simulate %.9g vs reference trajectory %.9g, rel %.2e > tol %.1e",    \
                row->deck, row->centrifugal ? " (centrifugal)" : "", what, (double)(lib),          \
                (double)(ref), fabs((lib) - (ref)) / fabs(ref), (double)(tol))
/* the README's printed figure is fm_simulate's, to its last digit */
#define PRINTED(what, lib, printed, half)                                                          \
  ck_assert_msg(isnan(printed) || fabs((lib) - (printed)) <= (half),                               \
                "%s%s, %s: README prints %.7g, fm_simulate gives %.9g (+- %g)", row->deck,         \
                row->centrifugal ? " (centrifugal)" : "", what, (double)(printed), (double)(lib),  \
                (double)(half))

START_TEST(hub_move_against_reference) {
  const readme_row *row = &ROWS[_i];
  fm_model m = deck_model(row->deck);
  fm_sim_opts o = fm_sim_opts_default();
  o.t_end = 11.0;
  o.centrifugal = row->centrifugal;
  fm_sim_result *r = NULL;
  fm_error e = {0};
  ck_assert_msg(fm_simulate(&m, &o, &r, &e) == FM_OK, "simulate: %s", e.msg);
  refsum s = ref_run(&m, row->centrifugal, 0, 0, &o.motion, r->dt, r->nsteps, 8, r->modal_hz[0]);
  double tl = fmax(r->tmax[0], r->tmax[1]), tr = fmax(s.tmax[0], s.tmax[1]);
  double fpred = newmark_hz(s.f_ident, r->dt);
  printf("%s%s: peak move %.6f/%.6f mm (%.1e), overshoot %.6f/%.6f mm (%.1e), f %.8f/%.8f Hz "
         "(%.1e; Newmark-corrected %.1e), modal f1 %.9f/%.9f, tension %.6f/%.6f N (%.1e), "
         "alternations %ld/%ld\n",
         row->deck, row->centrifugal ? " (centrifugal)" : "", 1e3 * r->peak_move, 1e3 * s.peak_move,
         r->peak_move / s.peak_move - 1, 1e3 * r->peak_free, 1e3 * s.peak_free,
         r->peak_free / s.peak_free - 1, r->f_ident, s.f_ident, r->f_ident / s.f_ident - 1,
         r->f_ident / fpred - 1, r->modal_hz[0], s.f1, tl, tr, m.has_cable ? tl / tr - 1 : 0.0,
         r->alternations, s.alternations);
  fflush(stdout);
  /* the linearised model: the same 40-element discretization, eigenvalues by
   * dsygv with energy-form Rayleigh quotients (measured 1e-12) */
  CLOSE("linearised f1 [Hz]", r->modal_hz[0], s.f1, 1e-10);
  PRINTED("linearised f1 [Hz]", r->modal_hz[0], row->f_modal, 5e-7);
  CLOSE("peak d_rtp in the move [m]", r->peak_move, s.peak_move, row->tp);
  PRINTED("peak d_rtp in the move [mm]", 1e3 * r->peak_move, row->peak_move,
          row->peak_move > 100 ? 0.05 : 0.0005);
  CLOSE("overshoot [m]", r->peak_free, s.peak_free, row->to);
  PRINTED("overshoot [mm]", 1e3 * r->peak_free, row->overshoot,
          row->overshoot > 100 ? 0.05 : 0.0005);
  if (!row->centrifugal) {
    /* the frequency: Newmark's period error, (omega dt)^2/12 = 2.5e-6 .. 1.7e-5
     * here, predicted from the reference's; what is left is measured 1.9e-9 ..
     * 1.6e-8 without cables, 6e-7 .. 7.5e-6 with (the cables' nonlinearity
     * mixes the modes' errors) */
    CLOSE("identified f1 [Hz] (the reference's, Newmark-shifted)", r->f_ident, fpred, row->tf);
    PRINTED("identified f1 [Hz]", r->f_ident, row->f_ident, 5e-7);
    PRINTED("rel. diff identified - modal", r->f_rel, row->rel, 0.05 * fabs(row->rel));
  }
  if (m.has_cable) {
    CLOSE("peak tension +D [N]", r->tmax[0], s.tmax[0], row->tt);
    CLOSE("peak tension -D [N]", r->tmax[1], s.tmax[1], row->tt);
    PRINTED("peak tension [N]", tl, row->tension, 0.005);
    ck_assert_msg(r->both_taut == 0 && s.both_taut == 0, "%s: both taut in %ld / %ld steps",
                  row->deck, r->both_taut, s.both_taut);
    ck_assert_msg(r->alternations == s.alternations,
                  "%s: %ld alternations, the reference trajectory %ld", row->deck, r->alternations,
                  s.alternations);
    if (row->alternations >= 0)
      ck_assert_msg(r->alternations == row->alternations,
                    "%s: README %ld alternations, "
                    "fm_simulate %ld",
                    row->deck, row->alternations, r->alternations);
    if (!row->centrifugal) {
      /* the differences are Newmark's: at dt/4 they fall by 8x or more (the
       * identified frequency by 3x or more: aluminium's falls 9.6e-6 -> 2.8e-6,
       * where the fit of five damped sinusoids to a record of the nonlinear
       * cables has a floor of its own) */
      fm_sim_opts o4 = o;
      o4.dt = r->dt / 4;
      fm_sim_result *r4 = NULL;
      ck_assert_msg(fm_simulate(&m, &o4, &r4, &e) == FM_OK, "simulate: %s", e.msg);
      refsum s4 = ref_run(&m, 0, 0, 0, &o.motion, r4->dt, r4->nsteps, 2, r4->modal_hz[0]);
      const double a[4] = {fabs(r->peak_move / s.peak_move - 1),
                           fabs(r->peak_free / s.peak_free - 1), fabs(tl / tr - 1),
                           fabs(r->f_ident / s.f_ident - 1)};
      const double b[4] = {fabs(r4->peak_move / s4.peak_move - 1),
                           fabs(r4->peak_free / s4.peak_free - 1),
                           fabs(fmax(r4->tmax[0], r4->tmax[1]) / fmax(s4.tmax[0], s4.tmax[1]) - 1),
                           fabs(r4->f_ident / s4.f_ident - 1)};
      const char *nm[4] = {"peak in the move", "overshoot", "peak tension", "identified f1"};
      printf("%s at dt/4: %.1e %.1e %.1e %.1e (was %.1e %.1e %.1e %.1e)\n", row->deck, b[0], b[1],
             b[2], b[3], a[0], a[1], a[2], a[3]);
      for (int q = 0; q < 4; q++)
        ck_assert_msg(b[q] < a[q] / (q == 3 ? 3 : 8) || b[q] < 2e-6,
                      "%s, %s: fm_simulate vs reference %.2e at dt, %.2e at dt/4: not Newmark's "
                      "second-order error",
                      row->deck, nm[q], a[q], b[q]);
      fm_sim_result_free(r4);
    }
  }
  fm_sim_result_free(r);
}
END_TEST

/* README (the transient paragraph under "Verified"): the hub held, the tip
 * released from 0.3 mm (the cantilever's tip-load shape, at rest); with
 * T0 = 0.5 N both cables stay taut throughout and the identified f1 moves
 * from 2.724385 to 2.645353 Hz against the linearised 2.724224 -> 2.645237 Hz
 * (`modal`'s consistent model: the pre-tension compresses the link by
 * 2 T0 L/l0, which softens it more than the cables' T0 L^2/l0^3 stiffens the
 * tip; before the compression was included simulate gave 2.750067 Hz).
 * The reference trajectory: the same construction as above, both cables
 * with the natural length l0 - T0/k acting on the tip at (L + u, w), u its
 * foreshortening -1/2 int w'^2, and the compression's -N G1 in the
 * linearised basis; the initial shape solved for here. */
START_TEST(pretension_release_against_reference) {
  const double t0s[2] = {0.0, 0.5}, ident[2] = {2.724385, 2.645353}, lin[2] = {2.724224, 2.645237};
  fm_model m = deck_model("steel_cable");
  for (int c = 0; c < 2; c++) {
    fm_sim_opts o = fm_sim_opts_default();
    o.motion = fm_motion_smooth(FM_PROFILE_HOLD, 0, 0, 0);
    o.t_end = 10.0;
    o.w0 = 3e-4;
    o.t0 = t0s[c];
    fm_sim_result *r = NULL;
    fm_error e = {0};
    ck_assert_msg(fm_simulate(&m, &o, &r, &e) == FM_OK, "simulate: %s", e.msg);
    refsum s = ref_run(&m, 0, o.t0, o.w0, &o.motion, r->dt, r->nsteps, 8, r->modal_hz[0]);
    double fpred = newmark_hz(s.f_ident, r->dt);
    printf("release from 0.3 mm, T0 = %g N: identified %.8f Hz, reference %.8f (Newmark %.8f, "
           "rel %.1e), linearised %.9f / %.9f, both taut %ld / %ld of %ld\n",
           o.t0, r->f_ident, s.f_ident, fpred, r->f_ident / fpred - 1, r->modal_hz[0], s.f1,
           r->both_taut, s.both_taut, r->nout);
    fflush(stdout);
    ck_assert_msg(fabs(r->modal_hz[0] / s.f1 - 1) < 1e-10 && fabs(r->modal_hz[0] - lin[c]) < 5e-7,
                  "T0 = %g N: linearised f1 %.9f Hz vs reference %.9f, README %.6f", o.t0,
                  r->modal_hz[0], s.f1, lin[c]);
    /* measured 3.5e-6 (one cable taut at a time) and 6.5e-7 (both taut) */
    const double tol = c ? 5e-6 : 2e-5;
    ck_assert_msg(fabs(r->f_ident / fpred - 1) < tol,
                  "T0 = %g N: identified f1 %.9f Hz vs the reference trajectory's %.9f "
                  "(Newmark-shifted %.9f), rel %.2e > tol %.0e",
                  o.t0, r->f_ident, s.f_ident, fpred, r->f_ident / fpred - 1, tol);
    ck_assert_msg(fabs(r->f_ident - ident[c]) < 5e-7, "T0 = %g N: identified %.7f Hz, README %.6f",
                  o.t0, r->f_ident, ident[c]);
    if (c)
      ck_assert_msg(r->both_taut == r->nout && s.both_taut == r->nout,
                    "T0 = 0.5 N: both taut in %ld (reference %ld) of %ld steps", r->both_taut,
                    s.both_taut, r->nout);
    fm_sim_result_free(r);
  }
}
END_TEST

/* ---- the rotating frame: a hub spinning at a constant rate ----------------

 * In the frame turning at a constant Omega the link's free vibration obeys
 * M q'' + (K - Omega^2 M_th) q = 0, and for in-plane bending the first
 * frequency follows the Southwell form (R. V. Southwell and B. S. Gough,
 * ARC R&M 766, 1921; for in-plane bending the -Omega^2 of the rotating-frame
 * kinetic energy, e.g. A. D. Wright, C. E. Smith, R. W. Thresher and J. L. C.
 * Wang, J. Appl. Mech. 49 (1982) 197-202)
 *   omega^2 = omega_0^2 + (K_s - 1) Omega^2,
 * with, to first order in Omega^2 (Rayleigh quotient of the non-rotating
 * mode phi, mass-normalised), K_s - 1 = int P phi'^2 - phi^T M_w phi: the
 * spin tension's stiffening (centrifugal option) less the softening of the
 * mass that turns (M_w: without Jp).  Here -A11 of the reference's modal
 * projection.  The check on the coefficient itself: a uniform cantilever
 * without payload has K_s = 1.1933 (Wright et al. 1982, Table 1, hub radius
 * 0). */
START_TEST(southwell_coefficient_uniform) {
  fm_model m = fm_test_table1(0, NEL);
  m.mp = m.jp = 0.0;
  static refsys rs;
  ref_build(&m, 1, 0, &rs);
  double ks = 1.0 - rs.A[0];
  printf("uniform cantilever: K_s %.6f (Wright et al. 1.1933)\n", ks);
  ck_assert_msg(fabs(ks - 1.1933) < 2e-4,
                "uniform cantilever: Rayleigh-quotient K_s %.6f vs "
                "Wright et al. 1.1933 (tol 2e-4)",
                ks);
}
END_TEST

/* The hub turns at theta = Omega (t - 1) after a ramp theta = Omega t^2/4 on
 * [0, 2] s (a [motion] table, clamped spline through points every 0.05 s),
 * which excites the free vibration; f1 is identified from w_tip over
 * [3, 12] s, well inside the constant rate.  Against the lowest eigenvalue of
 * diag(omega_a^2) - Omega^2 A (the reference's 30-mode projection: a steady
 * eigenproblem, not a transient), shifted by Newmark's period error, and
 * against the Southwell form (first order in Omega^2: its own error is the
 * second-order term, measured and bounded below).  Steel, no cables,
 * Omega = 3 rad/s (Omega^2 = 9 against omega_0^2 = 43.1), with and without
 * the centrifugal stiffening. */
START_TEST(constant_spin_southwell) {
  const int cen = _i;
  const double om = 3.0;
  fm_model m = deck_model("steel_nocable");
  enum { NP = 281 };
  double tt[NP], th[NP];
  for (int i = 0; i < NP; i++) {
    tt[i] = 0.05 * i;
    th[i] = tt[i] < 2 ? om * tt[i] * tt[i] / 4 : om * (tt[i] - 1);
  }
  fm_sim_opts o = fm_sim_opts_default();
  fm_error e = {0};
  ck_assert_int_eq(fm_motion_table(&o.motion, tt, th, NP, &e), FM_OK);
  o.t_end = 14.0;
  o.centrifugal = cen;
  fm_sim_result *r = NULL;
  ck_assert_msg(fm_simulate(&m, &o, &r, &e) == FM_OK, "simulate: %s", e.msg);
  long k0 = 0, k1 = 0;
  while (r->h[FM_H_T][k0] < 3.0)
    k0++;
  while (k1 < r->nout && r->h[FM_H_T][k1] <= 12.0)
    k1++;
  for (long k = k0; k < k1; k++)
    ck_assert_msg(fabs(r->h[FM_H_THD][k] - om) < 1e-9, "theta-dot %.12g at t = %g, want %g",
                  r->h[FM_H_THD][k], r->h[FM_H_T][k], om);
  fm_identify_opts io = fm_identify_opts_default();
  io.max_peaks = 3;
  fm_identification *id = NULL;
  ck_assert_msg(fm_identify(r->h[FM_H_W] + k0, k1 - k0, r->dt, &io, &id, &e) == FM_OK, "%s", e.msg);
  static refsys rs;
  ref_build(&m, cen, 0, &rs);
  /* the rotating link's eigenvalues in the 30-mode basis (M = I there) */
  static double a[NM * NM], w[NM];
  for (int i = 0; i < NM * NM; i++)
    a[i] = -om * om * rs.A[i];
  for (int i = 0; i < NM; i++)
    a[i * NM + i] += rs.om2[i];
  ck_assert_int_eq(LAPACKE_dsyev(LAPACK_COL_MAJOR, 'N', 'U', NM, a, NM, w), 0);
  double f_eig = sqrt(w[0]) / (2 * FM_PI), f0 = sqrt(rs.om2[0]) / (2 * FM_PI);
  double f_sw = sqrt(rs.om2[0] - om * om * rs.A[0]) / (2 * FM_PI), ks = 1.0 - rs.A[0];
  double f = NAN, best = INFINITY;
  for (int i = 0; i < id->ncomp; i++)
    if (fabs(id->comp[i].freq / f_eig - 1) < best) {
      best = fabs(id->comp[i].freq / f_eig - 1);
      f = id->comp[i].freq;
    }
  double fpred = newmark_hz(f_eig, r->dt);
  printf("spin %g rad/s%s: identified %.9f Hz, rotating eigenvalue %.9f (Newmark %.9f, rel "
         "%.1e), Southwell %.9f (K_s %.5f, rel %.1e), at rest %.6f\n",
         om, cen ? " (centrifugal)" : "", f, f_eig, fpred, f / fpred - 1, f_sw, ks, f / f_sw - 1,
         f0);
  fflush(stdout);
  /* measured 7.2e-7 (softening only) and 3.0e-7 (with the centrifugal term) */
  ck_assert_msg(fabs(f / fpred - 1) < 3e-6,
                "spin %g rad/s%s: identified f1 %.9f Hz vs the "
                "rotating link's eigenvalue %.9f Hz (Newmark-shifted %.9f), rel %.2e > tol 3e-6",
                om, cen ? " (centrifugal)" : "", f, f_eig, fpred, f / fpred - 1);
  /* Southwell, first order: the second-order term is (Omega^2)^2 sum_a A_1a^2 /
   * (omega_1^2 - omega_a^2) / (2 omega_1^2) in f, bounded by 3x that estimate */
  double second = 0;
  for (int i = 1; i < NM; i++)
    second += rs.A[i] * rs.A[i] / (rs.om2[0] - rs.om2[i]);
  second = fabs(0.5 * pow(om, 4) * second / (rs.om2[0] - om * om * rs.A[0]));
  ck_assert_msg(fabs(f / f_sw - 1) < 3 * second + 1e-6,
                "spin %g rad/s%s: identified f1 %.9f Hz "
                "vs Southwell %.9f Hz (K_s %.5f), rel %.2e > tol %.1e (3x its second-order term)",
                om, cen ? " (centrifugal)" : "", f, f_sw, ks, f / f_sw - 1, 3 * second + 1e-6);
  fm_identification_free(id);
  fm_motion_clear(&o.motion);
  fm_sim_result_free(r);
}
END_TEST

/* The compression of the taut cable's dynamic tension without a pre-tension
 * (compression = 1): the paper's move on the steel and copper links against
 * the reference trajectory whose cables act on (L + u, w) too.  The
 * tolerances of the rows above (Newmark's error), the peak's at least 1e-3;
 * the steel link's identified f1 falls 1.4 % below the linearised one
 * (README).  (The aluminium link's record after the move has no stable mode
 * for the reference's identification: its peak tension passes the held-tip
 * buckling load.) */
START_TEST(compression_on_against_reference) {
  const readme_row *row = &ROWS[_i == 0 ? 0 : 2];
  fm_model m = deck_model(row->deck);
  fm_sim_opts o = fm_sim_opts_default();
  o.t_end = 11.0;
  o.compression = 1;
  fm_sim_result *r = NULL;
  fm_error e = {0};
  ck_assert_msg(fm_simulate(&m, &o, &r, &e) == FM_OK, "simulate: %s", e.msg);
  ref_compression = 1;
  refsum s = ref_run(&m, 0, 0, 0, &o.motion, r->dt, r->nsteps, 8, r->modal_hz[0]);
  ref_compression = 0;
  double fpred = newmark_hz(s.f_ident, r->dt);
  printf("%s, compression on: peak move %.6f/%.6f mm (%.1e), overshoot %.6f/%.6f mm (%.1e), "
         "f %.8f Hz vs Newmark-shifted reference %.8f (%.1e), linearised %.8f\n",
         row->deck, 1e3 * r->peak_move, 1e3 * s.peak_move, r->peak_move / s.peak_move - 1,
         1e3 * r->peak_free, 1e3 * s.peak_free, r->peak_free / s.peak_free - 1, r->f_ident, fpred,
         r->f_ident / fpred - 1, r->modal_hz[0]);
  fflush(stdout);
  /* measured: steel 1.8e-5, copper 3.3e-4 (the compression's stronger nonlinearity) */
  CLOSE("peak d_rtp in the move [m]", r->peak_move, s.peak_move, fmax(row->tp, 1e-3));
  CLOSE("overshoot [m]", r->peak_free, s.peak_free, row->to);
  CLOSE("identified f1 [Hz]", r->f_ident, fpred, 10 * row->tf);
  if (_i == 0)
    ck_assert_msg(r->f_rel < -0.01, "steel, compression on: identified %.6f Hz, rel %.2e",
                  r->f_ident, r->f_rel);
  fm_sim_result_free(r);
}
END_TEST

/* Issue 12: at T0 = 0.5 N simulate's linearised f1 is modal's (2.6452371 Hz),
 * yet after the paper's move (90 degrees in 1 s) the identified f1 sits
 * about 0.5 % above it.  The reference trajectory (its own Hermite model,
 * the cables of true length on (L + u, w), RK4) gives the same shift, so it
 * is the physics of this amplitude and not the integrator: the free
 * vibration's foreshortening shortens both cables, their mean tension falls
 * below T0, and with it the compression (which softens the link more than
 * the cables' geometric stiffness stiffens its tip).  A smaller move brings
 * the shift down (10 degrees: about 1e-5). */
START_TEST(pretension_move_against_reference) {
  const double amp[2] = {90.0, 10.0};
  fm_model m = deck_model("steel_cable");
  for (int c = 0; c < 2; c++) {
    fm_sim_opts o = fm_sim_opts_default();
    o.t_end = 11.0;
    o.t0 = 0.5;
    o.motion = fm_motion_smooth(FM_PROFILE_QUINTIC, amp[c] * FM_PI / 180.0, 0.0, 1.0);
    fm_sim_result *r = NULL;
    fm_error e = {0};
    ck_assert_msg(fm_simulate(&m, &o, &r, &e) == FM_OK, "simulate: %s", e.msg);
    refsum s = ref_run(&m, 0, o.t0, 0, &o.motion, r->dt, r->nsteps, 8, r->modal_hz[0]);
    double fpred = newmark_hz(s.f_ident, r->dt);
    int warned = 0;
    for (int i = 0; i < r->nwarn; i++)
      warned += strstr(r->warn[i], "mean tension after the move") != NULL;
    printf("T0 = 0.5 N, %g degree move: identified %.8f Hz, reference %.8f (Newmark %.8f, rel "
           "%.1e); linearised %.9f / %.9f: identified rel %.2e, reference's %.2e; warned %d\n",
           amp[c], r->f_ident, s.f_ident, fpred, r->f_ident / fpred - 1, r->modal_hz[0], s.f1,
           r->f_rel, s.f_ident / s.f1 - 1, warned);
    fflush(stdout);
    ck_assert_msg(fabs(r->modal_hz[0] / s.f1 - 1) < 1e-10, "linearised f1 %.9f vs reference %.9f",
                  r->modal_hz[0], s.f1);
    /* measured 1.1e-6 (90 degrees) and 2.7e-9 (10 degrees) */
    ck_assert_msg(fabs(r->f_ident / fpred - 1) < 1e-5,
                  "%g degrees: identified f1 %.9f Hz vs the reference's Newmark-shifted %.9f, "
                  "rel %.2e > tol 1e-5",
                  amp[c], r->f_ident, fpred, r->f_ident / fpred - 1);
    /* the shift is the reference's too: 5.4e-3 after 90 degrees, 1.1e-5 after 10 */
    if (c == 0)
      ck_assert_msg(s.f_ident / s.f1 - 1 > 3e-3 && warned == 1,
                    "90 degrees: reference's shift %.2e (want > 3e-3), warned %d (want 1)",
                    s.f_ident / s.f1 - 1, warned);
    else
      ck_assert_msg(fabs(r->f_rel) < 1e-4 && warned == 0,
                    "10 degrees: identified rel %.2e (want < 1e-4), warned %d (want 0)", r->f_rel,
                    warned);
    fm_sim_result_free(r);
  }
}
END_TEST

static Suite *suite(void) {
  Suite *s = suite_create("trajectory");
  TCase *tc = tcase_create("core");
  tcase_set_timeout(tc, 300);
  tcase_add_loop_test(tc, hub_move_against_reference, 0, (int)(sizeof ROWS / sizeof ROWS[0]));
  tcase_add_test(tc, pretension_release_against_reference);
  tcase_add_test(tc, pretension_move_against_reference);
  tcase_add_loop_test(tc, compression_on_against_reference, 0, 2);
  tcase_add_test(tc, southwell_coefficient_uniform);
  tcase_add_loop_test(tc, constant_spin_southwell, 0, 2);
  suite_add_tcase(s, tc);
  return s;
}

FM_RUN_SUITE(suite)

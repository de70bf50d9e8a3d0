/* exact_member.c -- exact dynamic stiffness of one beam-column member and of
 * one axial rod member (fm_exact.h).
 *
 * Beam-column.  With xi = x/h and the state z = (w, h w', h^2 w'', h^3 w'''),
 * EI w'''' + N w'' - rho omega^2 w = 0 reads z' = A z,
 *   A = [0 1 0 0; 0 0 1 0; 0 0 0 1; m 0 -v 0],
 *   m = rho omega^2 h^4 / EI, v = N h^2 / EI,
 * so z(1) = Phi z(0), Phi = exp(A), computed by scaling and squaring of a
 * Taylor series (the members are short: m and |v| are at most a few hundred,
 * so Phi has no overflow and little cancellation).  Given the end
 * displacements a = (w_0, h theta_0), b = (w_h, h theta_h), the unknown
 * initial curvatures p = (h^2 w''(0), h^3 w'''(0)) solve
 * Phi_12 p = b - Phi_11 a (Phi_12 is singular exactly at the clamped-clamped
 * frequencies, which the callers keep away from).  The generalised end forces
 * (from the boundary terms [EI w'' dw' - (EI w''' + N w') dw] of
 * 1/2 int EI w''^2 - N w'^2 - rho omega^2 w^2) are, times h^3/EI,
 *   (z3 + v z1)(0), -z2(0), -(z3 + v z1)(1), z2(1)
 * on (w_0, h theta_0, w_h, h theta_h). */
#include "fm_exact.h"

#include <math.h>
#include <string.h>

static void mat4_mul(const double a[16], const double b[16], double c[16]) {
  double t[16];
  for (int i = 0; i < 4; i++)
    for (int j = 0; j < 4; j++) {
      double s = 0.0;
      for (int k = 0; k < 4; k++)
        s += a[4 * i + k] * b[4 * k + j];
      t[4 * i + j] = s;
    }
  memcpy(c, t, sizeof t);
}

/* Phi = exp(A) for the companion matrix of the beam-column. */
static void transfer(double m, double v, double phi[16]) {
  double a[16] = {0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, m, 0, -v, 0};
  double nrm = fmax(1.0, fabs(m) + fabs(v)), sc = 1.0;
  int s = 0;
  while (nrm * sc > 0.25 && s < 200) {
    sc *= 0.5;
    s++;
  }
  for (int i = 0; i < 16; i++)
    a[i] *= sc;
  double term[16], e[16];
  memset(e, 0, sizeof e);
  for (int i = 0; i < 4; i++)
    e[5 * i] = 1.0;
  memcpy(term, e, sizeof e);
  for (int k = 1; k <= 30; k++) {
    mat4_mul(term, a, term);
    double tn = 0.0;
    for (int i = 0; i < 16; i++) {
      term[i] /= (double)k;
      e[i] += term[i];
      tn = fmax(tn, fabs(term[i]));
    }
    if (tn < 1e-20)
      break;
  }
  for (int i = 0; i < s; i++)
    mat4_mul(e, e, e);
  memcpy(phi, e, sizeof e);
}

/* The member from m = rho lambda h^4 / EI (either sign) and v. */
static void beam_member(double ei, double n, double h, double m, double k[16]) {
  double v = n * h * h / ei;
  double phi[16];
  transfer(m, v, phi);
  /* Phi_12 (rows 0-1, columns 2-3) and its inverse */
  double p11 = phi[2], p12 = phi[3], p21 = phi[6], p22 = phi[7];
  double det = p11 * p22 - p12 * p21;
  double inv[4] = {p22 / det, -p12 / det, -p21 / det, p11 / det};
  double knd[16];
  for (int j = 0; j < 4; j++) {
    double d[4] = {0, 0, 0, 0};
    d[j] = 1.0;
    double a0 = d[0], a1 = d[1], b0 = d[2], b1 = d[3];
    double r0 = b0 - (phi[0] * a0 + phi[1] * a1), r1 = b1 - (phi[4] * a0 + phi[5] * a1);
    double q0 = inv[0] * r0 + inv[1] * r1, q1 = inv[2] * r0 + inv[3] * r1; /* z2(0), z3(0) */
    double z2 = phi[8] * a0 + phi[9] * a1 + phi[10] * q0 + phi[11] * q1;
    double z3 = phi[12] * a0 + phi[13] * a1 + phi[14] * q0 + phi[15] * q1;
    knd[0 * 4 + j] = q1 + v * a1;
    knd[1 * 4 + j] = -q0;
    knd[2 * 4 + j] = -(z3 + v * b1);
    knd[3 * 4 + j] = z2;
  }
  const double t[4] = {1.0, h, 1.0, h};
  double s = ei / (h * h * h);
  for (int i = 0; i < 4; i++)
    for (int j = 0; j < 4; j++)
      k[4 * i + j] = s * t[i] * t[j] * 0.5 * (knd[4 * i + j] + knd[4 * j + i]);
}

void fm_exact_beam_member(double ei, double rho, double n, double h, double omega, double k[16]) {
  beam_member(ei, n, h, rho * omega * omega * h * h * h * h / ei, k);
}

void fm_exact_beam_member_real(double ei, double rho, double n, double h, double sigma,
                               double k[16]) {
  beam_member(ei, n, h, -(rho * sigma * sigma * h * h * h * h / ei), k);
}

void fm_exact_rod_member(double ea, double rho, double h, double omega, double k[4]) {
  double z = omega * sqrt(rho / ea) * h, kd, ko; /* z = gamma h */
  if (z < 1e-4) {                                /* series: error O(z^4) < eps */
    kd = ea / h * (1.0 - z * z / 3.0);
    ko = -ea / h * (1.0 + z * z / 6.0);
  } else {
    double f = ea * z / (h * sin(z));
    kd = f * cos(z);
    ko = -f;
  }
  k[0] = k[3] = kd;
  k[1] = k[2] = ko;
}

/* s = sigma real: gamma = i g, sin -> i sinh, cos -> cosh (real throughout). */
void fm_exact_rod_member_real(double ea, double rho, double h, double sigma, double k[4]) {
  double z = sigma * sqrt(rho / ea) * h, kd, ko; /* z = |gamma| h */
  if (z < 1e-4) {                                /* series: error O(z^4) < eps */
    kd = ea / h * (1.0 + z * z / 3.0);
    ko = -ea / h * (1.0 - z * z / 6.0);
  } else {
    double f = ea * z / (h * sinh(z));
    kd = f * cosh(z);
    ko = -f;
  }
  k[0] = k[3] = kd;
  k[1] = k[2] = ko;
}

/* Hysteretic damping (fm_exact_beam_member_damped): the same transfer matrix
 * with EI -> EI (1 + i eta), so m = rho omega^2 h^4 / (EI (1 + i eta)) and
 * v = N h^2 / (EI (1 + i eta)) are complex.  The Taylor series and the
 * squaring are the real ones' in complex arithmetic (no hyperbolic or
 * trigonometric closed form, no sign of m assumed: the complex wavenumbers
 * beta^4 = m / h^4 come out of exp(A) as they are). */
static void mat4_mul_z(const double complex a[16], const double complex b[16],
                       double complex c[16]) {
  double complex t[16];
  for (int i = 0; i < 4; i++)
    for (int j = 0; j < 4; j++) {
      double complex s = 0.0;
      for (int k = 0; k < 4; k++)
        s += a[4 * i + k] * b[4 * k + j];
      t[4 * i + j] = s;
    }
  memcpy(c, t, sizeof t);
}

static void transfer_z(double complex m, double complex v, double complex phi[16]) {
  double complex a[16] = {0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, m, 0, -v, 0};
  double nrm = fmax(1.0, cabs(m) + cabs(v)), sc = 1.0;
  int s = 0;
  while (nrm * sc > 0.25 && s < 200) {
    sc *= 0.5;
    s++;
  }
  for (int i = 0; i < 16; i++)
    a[i] *= sc;
  double complex term[16], e[16];
  for (int i = 0; i < 16; i++)
    e[i] = (i % 5 == 0) ? 1.0 : 0.0;
  memcpy(term, e, sizeof e);
  for (int k = 1; k <= 30; k++) {
    mat4_mul_z(term, a, term);
    double tn = 0.0;
    for (int i = 0; i < 16; i++) {
      term[i] /= (double)k;
      e[i] += term[i];
      tn = fmax(tn, cabs(term[i]));
    }
    if (tn < 1e-20)
      break;
  }
  for (int i = 0; i < s; i++)
    mat4_mul_z(e, e, e);
  memcpy(phi, e, sizeof e);
}

void fm_exact_beam_member_damped(double ei, double rho, double n, double h, double omega,
                                 double eta, double complex k[16]) {
  const double complex eic = ei * (1.0 + I * eta);
  const double complex m = rho * omega * omega * h * h * h * h / eic, v = n * h * h / eic;
  double complex phi[16];
  transfer_z(m, v, phi);
  double complex p11 = phi[2], p12 = phi[3], p21 = phi[6], p22 = phi[7];
  double complex det = p11 * p22 - p12 * p21;
  double complex inv[4] = {p22 / det, -p12 / det, -p21 / det, p11 / det};
  double complex knd[16];
  for (int j = 0; j < 4; j++) {
    double d[4] = {0, 0, 0, 0};
    d[j] = 1.0;
    double a0 = d[0], a1 = d[1], b0 = d[2], b1 = d[3];
    double complex r0 = b0 - (phi[0] * a0 + phi[1] * a1), r1 = b1 - (phi[4] * a0 + phi[5] * a1);
    double complex q0 = inv[0] * r0 + inv[1] * r1, q1 = inv[2] * r0 + inv[3] * r1;
    double complex z2 = phi[8] * a0 + phi[9] * a1 + phi[10] * q0 + phi[11] * q1;
    double complex z3 = phi[12] * a0 + phi[13] * a1 + phi[14] * q0 + phi[15] * q1;
    knd[0 * 4 + j] = q1 + v * a1;
    knd[1 * 4 + j] = -q0;
    knd[2 * 4 + j] = -(z3 + v * b1);
    knd[3 * 4 + j] = z2;
  }
  const double t[4] = {1.0, h, 1.0, h};
  const double complex s = eic / (h * h * h);
  for (int i = 0; i < 4; i++)
    for (int j = 0; j < 4; j++)
      k[4 * i + j] = s * t[i] * t[j] * 0.5 * (knd[4 * i + j] + knd[4 * j + i]);
}

/*
 * products.c -- K X and M X without storing K or M: each row is formed from
 * the (at most two) elements at its node.  Reads h, EI, rho per element
 * instead of a band per DOF, so a product over 10^6 elements touches a third
 * of the memory of a band product; the band itself is filled only where a
 * factorization needs it (fm_matrix_band).
 */
#include "fm_fem.h"

#include <math.h>
#include <string.h>

/* Element matrix e of K or M (row-major 4x4), cached while h/EI/rho repeat. */
typedef struct {
  int e;
  double h, c; /* h and the property it was built from */
  double a[16];
} elem_cache;

static inline const double *element_of(const fm_system *s, fm_matrix which, int e,
                                       elem_cache *ec) {
  double h = s->h[e], c = which == FM_STIFFNESS ? s->ei[e] : s->rho[e];
  if (ec->e >= 0 && h == ec->h && c == ec->c)
    return ec->a;
  if (which == FM_STIFFNESS)
    fm_element_stiffness(h, c, ec->a);
  else
    fm_element_mass(h, c, ec->a);
  ec->e = e;
  ec->h = h;
  ec->c = c;
  return ec->a;
}

/* Tip terms on the last node's rows. */
static double tip(const fm_system *s, fm_matrix which, int d) {
  if (which == FM_STIFFNESS)
    return d == 0 ? s->kc : 0.0;
  return d == 0 ? s->mp : s->jp;
}

/* Row r of K or M as six coefficients on the DOFs of nodes node-1, node,
 * node+1 (node = r/2 + 1); slots of the clamped node 0 or of a node beyond
 * the tip are zero. */
static inline void row_of(const fm_system *s, fm_matrix which, int r, elem_cache *left,
                          elem_cache *right, double c[6]) {
  int node = r / 2 + 1, d = r % 2; /* node 1..N, DOF 0 (w) or 1 (w') */
  const double *a = element_of(s, which, node - 1, left);
  for (int j = 0; j < 4; j++)
    c[j] = a[4 * (2 + d) + j];
  c[4] = c[5] = 0.0;
  if (node < s->nel) {
    const double *b = element_of(s, which, node, right);
    for (int j = 0; j < 4; j++)
      c[2 + j] += b[4 * d + j];
  } else {
    c[2 + d] += tip(s, which, d);
  }
  if (node == 1)
    c[0] = c[1] = 0.0;
}

void fm_matrix_rows(const fm_system *s, fm_matrix which, const double *x, int ldx, int p, int r0,
                    int r1, double *y, int ldy) {
  elem_cache left = {.e = -1}, right = {.e = -1};
  const double *prop = which == FM_STIFFNESS ? s->ei : s->rho;
  double c[2][6]; /* the node's two rows, kept while the elements repeat */
  int have = 0;
  for (int r = r0; r < r1;) {
    int node = r / 2 + 1, base = 2 * node - 4; /* first DOF of node-1 */
    int same = have && node > 2 && node < s->nel && s->h[node - 1] == s->h[node - 2] &&
               prop[node - 1] == prop[node - 2] && s->h[node] == s->h[node - 1] &&
               prop[node] == prop[node - 1];
    if (!same) {
      row_of(s, which, 2 * node - 2, &left, &right, c[0]);
      row_of(s, which, 2 * node - 1, &left, &right, c[1]);
      have = node > 1 && node < s->nel;
    }
    int j0 = base < 0 ? 2 : 0, j1 = base + 6 > s->n ? 4 : 6;
    int row0 = 2 * node - 2, d0 = r0 > row0 ? r0 - row0 : 0, d1 = r1 - row0 < 2 ? r1 - row0 : 2;
    for (int q = 0; q < p; q++) {
      const double *xc = x + (size_t)q * (size_t)ldx;
      double *yc = y + (size_t)q * (size_t)ldy;
      for (int d = d0; d < d1; d++) {
        const double *cd = c[d];
        double sum;
        if (j0 == 0 && j1 == 6) { /* interior node: straight-line */
          const double *u = xc + base;
          sum = cd[0] * u[0] + cd[1] * u[1] + cd[2] * u[2] + cd[3] * u[3] + cd[4] * u[4] +
                cd[5] * u[5];
        } else {
          sum = 0.0;
          for (int j = j0; j < j1; j++)
            sum += cd[j] * xc[base + j];
        }
        yc[row0 + d - r0] = sum;
      }
    }
    r = 2 * node;
  }
}

void fm_matrix_mv(const fm_system *s, fm_matrix which, const double *x, double *y) {
  fm_matrix_rows(s, which, x, s->n, 1, 0, s->n, y, s->n);
}

double fm_matrix_norm1(const fm_system *s, fm_matrix which) {
  elem_cache left = {.e = -1}, right = {.e = -1};
  double best = 0.0;
  for (int r = 0; r < s->n; r++) {
    double c[6], sum = 0.0;
    row_of(s, which, r, &left, &right, c);
    for (int j = 0; j < 6; j++)
      sum += fabs(c[j]);
    best = sum > best ? sum : best;
  }
  return best;
}

void fm_matrix_band(const fm_system *s, fm_matrix which, double *ab) {
  const int kd = FM_KD, ld = kd + 1;
  memset(ab, 0, (size_t)ld * (size_t)s->n * sizeof *ab);
  elem_cache ec = {.e = -1};
  for (int e = 0; e < s->nel; e++) {
    const double *a = element_of(s, which, e, &ec);
    int g[4] = {2 * e - 2, 2 * e - 1, 2 * e, 2 * e + 1}; /* element e+1: nodes e, e+1 */
    for (int r = 0; r < 4; r++)
      for (int c = r; c < 4; c++)
        if (g[r] >= 0)
          ab[(size_t)(kd + g[r] - g[c]) + (size_t)g[c] * (size_t)ld] += a[4 * r + c];
  }
  for (int d = 0; d < 2; d++)
    ab[(size_t)kd + (size_t)(s->n - 2 + d) * (size_t)ld] += tip(s, which, d);
}

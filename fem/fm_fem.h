/*
 * fm_fem.h -- the finite-element model of the link: cubic Hermite beam
 * elements (deflection w and slope w' per node), consistent mass, the root
 * clamped, payload mass/inertia and the cable's kc lumped at the tip node.
 *
 * DOF numbering: node i = 1..N carries w_i at 2(i-1) and w'_i at 2(i-1)+1;
 * the clamped root node 0 is eliminated, so n = 2N.  K and M are stored as
 * symmetric band matrices with kd = 3.
 *
 * Besides the assembled matrices, this module offers two operations that keep
 * their accuracy on fine meshes, where K's condition number (~N^4) destroys
 * that of any solver working from the assembled K:
 *   fm_flex_solve  -- u = K^{-1} f by statics: bending moments from the loads,
 *                     integrated twice from the clamp (exact for nodal loads
 *                     on Hermite elements), plus the cable by Sherman-Morrison;
 *   fm_energy_*    -- x^T K y element by element from K = G^T G, where each
 *                     element contributes the two orthogonal deformation rows
 *                     sqrt(3EI/h)(p+q) and sqrt(EI/h)(p-q), p and q being the
 *                     end slopes less the chord slope.
 */
#ifndef FM_FEM_H
#define FM_FEM_H

#include "fm_base.h"
#include "fm_model.h"

#define FM_KD 3 /* super-diagonals of K and M */

typedef struct {
  int nel;        /* number of elements N */
  int n;          /* number of DOFs, 2N */
  double *h;      /* element lengths, m [nel] */
  double *ei;     /* element bending stiffness, N m^2 [nel] */
  double *rho;    /* element mass per length, kg/m [nel] */
  double mp;      /* tip mass, kg */
  double jp;      /* tip rotary inertia, kg m^2 */
  double kc;      /* tip transverse spring, N/m */
  fm_band *k;     /* stiffness, N/m (w rows) and N m/rad (w' rows) */
  fm_band *m;     /* mass, kg and kg m^2 */
  double *vtip;   /* K_cantilever^{-1} e_tip (tip-load flexibility), [n] */
} fm_system;

/* 4x4 element matrices, row-major, DOFs (w1, w1', w2, w2').
 * h in m, ei in N m^2, rho in kg/m. */
void fm_element_stiffness(double h, double ei, double ke[16]);
void fm_element_mass(double h, double rho, double me[16]);

/* Build the FE system for a checked model (fm_model_check): uniform mesh of
 * m->elements elements.  NULL with err filled (FM_ESYS) when out of memory.
 * Free with fm_system_free. */
fm_system *fm_system_new(const fm_model *m, fm_error *err);
void fm_system_free(fm_system *s);

/* Bytes fm_system_new needs for nel elements (for refusing impossible meshes
 * before allocating). */
double fm_system_bytes(double nel);

/* In place: on entry x holds nodal loads f (forces on w rows, N; couples on w'
 * rows, N m); on return the displacements u = K^{-1} f.  work: 2*nel doubles.
 * O(N), no factorization, accuracy independent of K's conditioning. */
void fm_flex_solve(const fm_system *s, double *x, double *work);

/* x^T K y evaluated element by element (see the file comment). */
double fm_energy(const fm_system *s, const double *x, const double *y);

/* Kr = X^T K X for the p columns of X (column-major, leading dimension n),
 * element by element; Kr is p x p column-major, full. */
void fm_energy_gram(const fm_system *s, const double *x, int p, double *kr);

#endif

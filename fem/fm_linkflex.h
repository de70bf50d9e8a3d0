/*
 * fm_linkflex.h -- u = K^{-1} f for the extended link's FE model (fm_linkfe.h)
 * without factoring K: the statics operator of the paper's link (fem/flex.c)
 * generalised to every feature, so that the eigensolver's refinement keeps
 * the paper path's precision (round-off of sums, not eps cond(K) ~ eps N^4).
 *
 * K is split as K = (K_0 - N G) + U C U^T:
 *   K_0    the cantilever (per-element EI, axial rods EA) on a root spring
 *          k_root = kt + (the cables' hub-rotation term), applied by sums
 *          of the loads from the tip and integration from the root;
 *   N G    the compression of a pre-tensioned link (G the consistent
 *          geometric stiffness): the same sweeps with the P-delta term of
 *          the moment and the cables' transverse tip spring, affine in the
 *          one unknown w_L (fem/link_flex.c), a direct solve at the cost of
 *          about one more sweep;
 *   U C U^T the few lumped springs that couple DOFs far apart: points'
 *          ground springs and the rest of the cables' 3x3 on (u_L, w_L,
 *          theta_0), by Woodbury with the m columns Z = (K_0 - N G)^{-1} U
 *          and the m x m capacitance S = I + C U^T Z (LU).
 * A free hub (kt = 0, no ground spring) has a rigid rotation r (K r = 0):
 * K_0 then carries an artificial root spring k_art, and for balanced loads
 * (r^T f = 0, e.g. f = M x with x M-orthogonal to r) the result is the
 * solution of K u = f with theta_0 = 0; fm_linkflex_rigid gives r.
 */
#ifndef FM_LINKFLEX_H
#define FM_LINKFLEX_H

#include "fm_base.h"
#include "fm_linkfe.h"

typedef struct fm_linkflex fm_linkflex;

/* Prepare the operator of an assembled link (fe must outlive it).  NULL with
 * err filled when out of memory, when the lumped terms make K singular
 * beyond a rigid hub rotation, or when the compression buckles K_0 - N G. */
fm_linkflex *fm_linkflex_new(const fm_linkfe *fe, fm_error *err);
void fm_linkflex_free(fm_linkflex *f);

/* Doubles of work fm_linkflex_solve needs. */
size_t fm_linkflex_work(const fm_linkflex *f);

/* In place: loads f (N on u and w DOFs, N m on rotations) in, u = K^{-1} f
 * out (free hub: the solution with theta_0 = 0 of a balanced f). */
void fm_linkflex_solve(const fm_linkflex *f, double *x, double *work);

/* The rigid rotation r (w = x, theta = 1, theta_0 = 1, u = 0), n doubles,
 * when the hub is free and nothing holds the link; NULL otherwise. */
const double *fm_linkflex_rigid(const fm_linkflex *f);

/* DOFs of the operator. */
int fm_linkflex_n(const fm_linkflex *f);

/* Rows [r0, r1) of M X (p columns, leading dimensions ldx, ldy). */
void fm_linkflex_mass_rows(const fm_linkflex *f, const double *x, int ldx, int p, int r0, int r1,
                           double *y, int ldy);

/* With compression, the P-delta amplification 1 / |1 - w_b(L)| of the
 * direct solve (1 without; it grows without bound where the sweep's operator
 * buckles). */
double fm_linkflex_pdelta(const fm_linkflex *f);

#endif

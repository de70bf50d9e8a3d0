/*
 * fm_inertia.h -- the number of negative eigenvalues of a real symmetric
 * matrix (its inertia, Sylvester's law: the count of negative pivots of any
 * LDL^T congruence), as the Wittrick-Williams count of the exact solver
 * needs it (modal/exact/exact.c).
 */
#ifndef FM_INERTIA_H
#define FM_INERTIA_H

#include "fm_base.h"

/* Negative eigenvalues of the symmetric 2x2 [[a, b], [b, d]]. */
int fm_negcount2(double a, double b, double d);

/* Negative eigenvalues of the symmetric n x n a (column-major, ld n, the
 * lower triangle read), from LAPACK's Bunch-Kaufman LDL^T (dsytrf), which
 * overwrites a.  An exactly zero pivot (a singular a) is not counted.
 * O(n^3). */
fm_status fm_inertia_dense(double *a, int n, long *neg, fm_error *err);

/* The same count in O(n kd^2) for a matrix that is banded but for a few
 * "border" rows and columns (the hub's theta_0 coupled to the tip by the
 * cables, the one u of an axially rigid segment): the DOFs whose entries
 * reach farther than FM_INERTIA_BAND from the diagonal are moved last (at
 * most FM_INERTIA_BORDER of them), the banded rest is factored by LDL^T
 * without pivoting, and the border's Schur complement by fm_inertia_dense
 * (Haynsworth: In(A) = In(A11) + In(A / A11)).  Without pivoting the
 * factorization is backward stable only while its entries do not grow, so
 * it gives up (returns 1, *neg untouched, a unchanged) on a zero pivot or
 * on growth beyond FM_INERTIA_GROWTH times the largest entry of a, and
 * when the structure does not fit; the caller then takes fm_inertia_dense.
 * (The growth bounds the backward error, hence how close to a root the
 * count can be trusted: at 1e8, a cantilever's mode 42 came out 1e-10 off
 * against 9e-15 with Bunch-Kaufman; from 1e4 down every one of its 300
 * modes is within 1e-14.  Pivots vanish wherever a leading part of the
 * chain resonates, so a tight bound costs some dense fall-backs: 1e2.)
 * Returns 0 with *neg set, 1 as said, -1 out of memory. */
#define FM_INERTIA_BAND 40
#define FM_INERTIA_BORDER 64
#define FM_INERTIA_GROWTH 1e2
int fm_inertia_banded(const double *a, int n, long *neg);

#endif

/*
 * fm_brent.h -- Brent's root finder (Brent 1973, "zeroin"; Numerical Recipes'
 * zbrent), the one used by the frequency determinant (analytic.c) and the
 * exact real-axis zeros (exact_zeros.c).
 */
#ifndef FM_BRENT_H
#define FM_BRENT_H

#include "fm_base.h"

/* f(x) into *fx; a non-zero status stops the search and is returned. */
typedef fm_status (*fm_brent_fn)(void *ctx, double x, double *fx, fm_error *err);

/* A root of f in [a, b], given fa = f(a), fb = f(b) with fa fb <= 0, to
 * |delta x| <= 2 eps |x| + tol / 2 (tol >= 0, in x's units), in at most 200
 * evaluations.  *root is the last iterate in every case; FM_ENUM (with err
 * filled) when 200 evaluations did not meet the tolerance, else f's status. */
fm_status fm_brent(fm_brent_fn f, void *ctx, double a, double fa, double b, double fb, double tol,
                   double *root, fm_error *err);

#endif

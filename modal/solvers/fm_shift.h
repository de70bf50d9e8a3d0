/*
 * fm_shift.h -- the shifted pencil K - sigma M, factored (CHOLMOD LDL^T), for
 * shift-invert Lanczos and inertia counts at shifts away from the lowest
 * modes.
 */
#ifndef FM_SHIFT_H
#define FM_SHIFT_H

#include "fm_base.h"
#include "fm_fem.h"

typedef struct fm_shift fm_shift;

/* Factor K - sigma M (sigma in rad^2/s^2).  NULL with err on failure
 * (FM_ENUM if the factorization breaks down: sigma on an eigenvalue of a
 * leading block). */
fm_shift *fm_shift_new(const fm_system *s, double sigma, fm_error *err);
/* The same for a model given by symmetric coordinate lists (upper triangle,
 * duplicates summed: fm_linkfe's ri, ci, kv, mv), ordered by CHOLMOD (the
 * extended link's hub column makes the matrix arrow-shaped, not banded). */
fm_shift *fm_shift_new_lists(int n, long nz, const int *ri, const int *ci, const double *kv,
                             const double *mv, double sigma, fm_error *err);
void fm_shift_free(fm_shift *f);
/* In place: x = (K - sigma M)^{-1} x.  0 on success. */
int fm_shift_solve(fm_shift *f, double *x);
/* Number of negative pivots: eigenvalues below sigma (double precision). */
long fm_shift_inertia(const fm_shift *f);
double fm_shift_sigma(const fm_shift *f);

#endif

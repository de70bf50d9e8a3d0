/*
 * shift.c -- K - sigma M factored by CHOLMOD (simplicial LDL^T, natural
 * order: the matrix is banded, so there is no fill outside the band), for
 * shift-invert Lanczos away from the lowest modes and for the inertia of the
 * shifted pencil.
 *
 * LDL^T without pivoting is the classical choice for a Sturm-sequence shift
 * in structural codes; it is stable as long as the shift is not too close to
 * an eigenvalue of a leading block, which the slicing driver avoids by
 * placing shifts between computed eigenvalues.  Its precision (eps times
 * lambda_max, absolute) is fine for the modes near a high shift; for shifts
 * near the lowest modes of a fine mesh use fm_sturm_count and the statics
 * solve instead.
 */
#include "fm_shift.h"

#include <cholmod.h>
#include <stdlib.h>
#include <string.h>

struct fm_shift {
  cholmod_common c;
  cholmod_factor *l;
  cholmod_dense *b, *x, *y, *e; /* solve workspace, reused */
  int n;
  double sigma;
};

void fm_shift_free(fm_shift *f) {
  if (!f)
    return;
  cholmod_free_dense(&f->b, &f->c);
  cholmod_free_dense(&f->x, &f->c);
  cholmod_free_dense(&f->y, &f->c);
  cholmod_free_dense(&f->e, &f->c);
  cholmod_free_factor(&f->l, &f->c);
  cholmod_finish(&f->c);
  free(f);
}

/* A shift with its CHOLMOD common set for LDL^T (natural order: the paper's
 * banded matrices; else CHOLMOD's ordering, for the extended link's arrow). */
static fm_shift *shift_start(int n, double sigma, int natural) {
  fm_shift *f = calloc(1, sizeof *f);
  if (!f)
    return NULL;
  f->n = n;
  f->sigma = sigma;
  cholmod_start(&f->c);
  f->c.print = 0;
  f->c.supernodal = CHOLMOD_SIMPLICIAL;
  f->c.final_ll = 0; /* keep LDL^T: D carries the inertia */
  if (natural) {
    f->c.nmethods = 1;
    f->c.method[0].ordering = CHOLMOD_NATURAL;
    f->c.postorder = 0;
  }
  return f;
}

/* Factor a (upper triangle of K - sigma M) into f; frees a.  f on success,
 * NULL (f freed) with err. */
static fm_shift *shift_factor(fm_shift *f, cholmod_sparse *a, fm_error *err) {
  f->l = cholmod_analyze(a, &f->c);
  if (!f->l || !cholmod_factorize(a, f->l, &f->c) || f->c.status < CHOLMOD_OK) {
    fm_fail(err, f->c.status == CHOLMOD_OUT_OF_MEMORY ? FM_ESYS : FM_ENUM,
            "factorization of K - sigma M failed (sigma = %.6g, CHOLMOD status %d)", f->sigma,
            f->c.status);
    goto fail;
  }
  f->b = cholmod_allocate_dense((size_t)f->n, 1, (size_t)f->n, CHOLMOD_REAL, &f->c);
  if (!f->b) {
    fm_fail(err, FM_ESYS, "out of memory factoring K - sigma M (%d DOFs)", f->n);
    goto fail;
  }
  cholmod_free_sparse(&a, &f->c);
  return f;
fail:
  cholmod_free_sparse(&a, &f->c);
  fm_shift_free(f);
  return NULL;
}

fm_shift *fm_shift_new(const fm_system *s, double sigma, fm_error *err) {
  const int n = s->n, kd = FM_KD, ld = kd + 1;
  fm_shift *f = shift_start(n, sigma, 1);
  double *kb = fm_alloc((size_t)ld * (size_t)n * sizeof *kb);
  double *mb = fm_alloc((size_t)ld * (size_t)n * sizeof *mb);
  cholmod_sparse *a = NULL;
  if (!f || !kb || !mb)
    goto nomem;
  fm_matrix_band(s, FM_STIFFNESS, kb);
  fm_matrix_band(s, FM_MASS, mb);
  size_t nnz = (size_t)n * (size_t)ld;
  a = cholmod_allocate_sparse((size_t)n, (size_t)n, nnz, 1, 1, 1, CHOLMOD_REAL, &f->c);
  if (!a)
    goto nomem;
  int *ap = a->p, *ai = a->i;
  double *ax = a->x;
  int q = 0;
  for (int j = 0; j < n; j++) { /* upper triangle, column by column */
    ap[j] = q;
    for (int i = j - kd < 0 ? 0 : j - kd; i <= j; i++) {
      size_t o = (size_t)(kd + i - j) + (size_t)j * (size_t)ld;
      ai[q] = i;
      ax[q] = kb[o] - sigma * mb[o];
      q++;
    }
  }
  ap[n] = q;
  free(kb);
  free(mb);
  return shift_factor(f, a, err);
nomem:
  fm_fail(err, FM_ESYS, "out of memory factoring K - sigma M (%d DOFs)", n);
  if (f && a)
    cholmod_free_sparse(&a, &f->c);
  fm_shift_free(f);
  free(kb);
  free(mb);
  return NULL;
}

fm_shift *fm_shift_new_lists(int n, long nz, const int *ri, const int *ci, const double *kv,
                             const double *mv, double sigma, fm_error *err) {
  fm_shift *f = shift_start(n, sigma, 0);
  cholmod_triplet *t = NULL;
  cholmod_sparse *a = NULL;
  if (!f)
    goto nomem;
  t = cholmod_allocate_triplet((size_t)n, (size_t)n, (size_t)nz, 1, CHOLMOD_REAL, &f->c);
  if (!t)
    goto nomem;
  int *ti = t->i, *tj = t->j;
  double *tx = t->x;
  for (long q = 0; q < nz; q++) { /* upper triangle; duplicates are summed */
    ti[q] = ri[q];
    tj[q] = ci[q];
    tx[q] = kv[q] - sigma * mv[q];
  }
  t->nnz = (size_t)nz;
  a = cholmod_triplet_to_sparse(t, (size_t)nz, &f->c);
  cholmod_free_triplet(&t, &f->c);
  if (!a)
    goto nomem;
  return shift_factor(f, a, err);
nomem:
  fm_fail(err, FM_ESYS, "out of memory factoring K - sigma M (%d DOFs)", n);
  fm_shift_free(f);
  return NULL;
}

int fm_shift_solve(fm_shift *f, double *x) {
  memcpy(f->b->x, x, (size_t)f->n * sizeof *x);
  if (!cholmod_solve2(CHOLMOD_A, f->l, f->b, NULL, &f->x, NULL, &f->y, &f->e, &f->c))
    return -1;
  memcpy(x, f->x->x, (size_t)f->n * sizeof *x);
  return 0;
}

long fm_shift_inertia(const fm_shift *f) {
  const int *lp = f->l->p;
  const double *lx = f->l->x;
  long neg = 0;
  for (int j = 0; j < f->n; j++)
    neg += lx[lp[j]] < 0.0; /* simplicial LDL^T: D on the diagonal of L */
  return neg;
}

double fm_shift_sigma(const fm_shift *f) { return f->sigma; }

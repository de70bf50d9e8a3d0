/*
 * shapes.c -- mode shapes at the nodes, one representation for both models
 * (fm_shapes, fm_study.h): the paper's modes (fm_shapes_of_modal) and the
 * extended link's (fm_shapes_link, from fm_linkfe_modes's vectors), each
 * with its participation in a rigid rotation of the hub.  The writers
 * (io/study_write.c) take only this.
 */
#include "fm_study.h"

#include "fm_linkfe.h"
#include "fm_linkmodes.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void fm_shapes_free(fm_shapes *s) {
  if (!s)
    return;
  free(s->pos);
  free(s->w);
  free(s->slope);
  free(s->u);
  free(s->fe_hz);
  free(s->exact_hz);
  free(s->lambda);
  free(s->gamma);
  free(s->meff);
  free(s);
}

fm_shapes *fm_shapes_new(int nnodes, int nmodes, int axial) {
  fm_shapes *s = calloc(1, sizeof *s);
  if (!s)
    return NULL;
  size_t nm = (size_t)nmodes, t = (size_t)nnodes * nm;
  s->nnodes = nnodes;
  s->nmodes = nmodes;
  s->pos = calloc((size_t)nnodes, sizeof(double));
  s->w = calloc(t, sizeof(double));
  s->slope = calloc(t, sizeof(double));
  s->u = axial ? calloc(t, sizeof(double)) : NULL;
  s->fe_hz = calloc(nm, sizeof(double));
  s->exact_hz = calloc(nm, sizeof(double));
  s->lambda = calloc(nm, sizeof(double));
  s->gamma = calloc(nm, sizeof(double));
  s->meff = calloc(nm, sizeof(double));
  if (!s->pos || !s->w || !s->slope || (axial && !s->u) || !s->fe_hz || !s->exact_hz ||
      !s->lambda || !s->gamma || !s->meff) {
    fm_shapes_free(s);
    return NULL;
  }
  return s;
}

fm_shapes *fm_shapes_of_modal(const fm_modal_result *r) {
  const int ne = r->sys->nel, k = r->nmodes;
  const size_t n = (size_t)r->sys->n, nn = (size_t)ne + 1;
  fm_shapes *s = fm_shapes_new(ne + 1, k, 0);
  if (!s)
    return NULL;
  fm_node_positions(r->sys, s->pos);
  fm_hub_participation(r->sys, r->modes, s->gamma, s->meff, &s->total);
  for (int j = 0; j < k; j++) {
    const double *x = r->modes->x + (size_t)j * n;
    for (int i = 1; i <= ne; i++) { /* node 0, the clamped root, stays 0 */
      s->w[(size_t)j * nn + (size_t)i] = x[2 * i - 2];
      s->slope[(size_t)j * nn + (size_t)i] = x[2 * i - 1];
    }
    s->fe_hz[j] = r->fe_hz[j];
    s->exact_hz[j] = r->an_hz[j];
    s->lambda[j] = r->modes->lambda[j];
  }
  return s;
}

/* y = M x of an assembled link (symmetric upper-triangle coordinates). */
static void mass_mv(const fm_linkfe *fe, const double *x, double *y) {
  memset(y, 0, (size_t)fe->n * sizeof *y);
  for (long e = 0; e < fe->nz; e++) {
    int i = fe->ri[e], c = fe->ci[e];
    y[i] += fe->mv[e] * x[c];
    if (i != c)
      y[c] += fe->mv[e] * x[i];
  }
}

fm_status fm_link_rigid_load(const fm_linkfe *fe, double *mr, double *total, fm_error *err) {
  const fm_link *l = &fe->link;
  fm_linkfe *aux = NULL;
  const fm_linkfe *h = fe;
  if (isinf(l->kt)) {
    fm_link c = *l;
    c.kt = 1.0; /* K does not matter here; M is fe's with theta_0 added */
    c.jm = 0.0;
    if (!(aux = fm_linkfe_new(&c, err)))
      return err->status;
    h = aux;
  }
  const size_t na = (size_t)h->n;
  double *r = calloc(na, sizeof *r), *m = malloc(na * sizeof *m);
  fm_status st = FM_OK;
  if (!r || !m) {
    st = fm_fail(err, FM_ESYS, "out of memory");
    goto done;
  }
  for (int i = 0; i < h->nnodes; i++) {
    if (h->dof_w[i] >= 0)
      r[h->dof_w[i]] = h->x[i];
    if (h->dof_t[i] >= 0)
      r[h->dof_t[i]] = 1.0;
  }
  mass_mv(h, r, m);
  *total = 0.0;
  for (size_t i = 0; i < na; i++)
    *total += r[i] * m[i];
  memset(mr, 0, (size_t)fe->n * sizeof *mr);
  for (int i = 0; i < h->nnodes; i++) { /* h's rows onto fe's DOFs, node by node */
    if (fe->dof_w[i] >= 0)
      mr[fe->dof_w[i]] = m[h->dof_w[i]];
    if (fe->dof_t[i] >= 0)
      mr[fe->dof_t[i]] = m[h->dof_t[i]];
    if (fe->dof_u[i] >= 0)
      mr[fe->dof_u[i]] = m[h->dof_u[i]];
  }
done:
  free(r);
  free(m);
  fm_linkfe_free(aux);
  return st;
}

/* Participation in the hub's rigid rotation: gamma_j = x_j^T M r
 * (fm_link_rigid_load). */
static fm_status participation(const fm_linkfe *fe, const double *x, fm_shapes *s, fm_error *err) {
  const size_t n = (size_t)fe->n;
  double *mr = malloc(n * sizeof *mr);
  if (!mr)
    return fm_fail(err, FM_ESYS, "out of memory");
  fm_status st = fm_link_rigid_load(fe, mr, &s->total, err);
  for (int j = 0; !st && j < s->nmodes; j++) {
    const double *xj = x + (size_t)j * n;
    double g = 0.0;
    for (size_t i = 0; i < n; i++)
      g += xj[i] * mr[i];
    s->gamma[j] = g;
    s->meff[j] = g * g;
  }
  free(mr);
  return st;
}

fm_status fm_shapes_link(const fm_link *l, int nmodes, fm_shapes **out, fm_link_result **res,
                         fm_error *err) {
  *out = NULL;
  *res = NULL;
  fm_link_result *r = NULL;
  /* checks, buckling, exact, and the modes' vectors from the same solve */
  fm_status st = fm_run_link_keep(l, nmodes, 1, &r, err);
  if (st)
    return st;
  const fm_linkfe *fe = r->fe;
  const double *x = r->x;
  const size_t n = (size_t)fe->n;
  int axial = 0;
  for (int i = 0; i < fe->nnodes; i++)
    axial |= fe->dof_u[i] >= 0;
  fm_shapes *s = fm_shapes_new(fe->nnodes, nmodes, axial);
  if (!s) {
    st = fm_fail(err, FM_ESYS, "out of memory for %d mode shapes of %d DOFs", nmodes, fe->n);
    goto fail;
  }
  const size_t nn = (size_t)fe->nnodes;
  memcpy(s->pos, fe->x, nn * sizeof *s->pos);
  s->hub = !isinf(l->kt);
  s->extended = 1;
  for (int j = 0; j < nmodes; j++) {
    const double *xj = x + (size_t)j * n;
    for (size_t i = 0; i < nn; i++) {
      s->w[(size_t)j * nn + i] = fe->dof_w[i] >= 0 ? xj[fe->dof_w[i]] : 0.0;
      s->slope[(size_t)j * nn + i] = fe->dof_t[i] >= 0 ? xj[fe->dof_t[i]] : 0.0;
      if (s->u)
        s->u[(size_t)j * nn + i] = fe->dof_u[i] >= 0 ? xj[fe->dof_u[i]] : 0.0;
    }
    s->fe_hz[j] = r->fe_hz[j];
    s->exact_hz[j] = r->ex_hz[j];
    s->lambda[j] = r->fe_hz[j] > 0.0 ? r->lambda[j] : 0.0;
  }
  if ((st = participation(fe, x, s, err)))
    goto fail;
  *out = s;
  *res = r;
  return FM_OK;
fail:
  fm_shapes_free(s);
  fm_link_result_free(r);
  return st;
}

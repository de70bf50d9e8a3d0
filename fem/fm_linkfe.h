/*
 * fm_linkfe.h -- the finite-element model of the extended link (fm_link.h):
 * cubic Hermite beam elements with consistent mass, the geometric stiffness
 * of the cables' compression, linear axial rod elements when the link is
 * axially flexible, nodes at every segment end and point, and the lumped
 * terms of the points, the hub, the offset payload and the cables.
 *
 * The matrices are returned as symmetric coordinate lists (upper triangle,
 * duplicates to be summed), so that a dense or a sparse solver can take them;
 * the cable coupling of the hub rotation to the tip makes them arrow-shaped,
 * not banded, when the hub is compliant.
 *
 * DOFs: node 0 (root) has only theta_0, and only when the hub is not clamped;
 * every other node has w and theta, and u when the link is axially flexible.
 * The nodes of an axially rigid segment share the u of its root-side node
 * (the segment moves axially as a body; its mass rho h lands on that u).
 */
#ifndef FM_LINKFE_H
#define FM_LINKFE_H

#include "fm_base.h"
#include "fm_link.h"

typedef struct {
  int n;          /* DOFs */
  int nnodes;     /* nodes, root included */
  int nel;        /* beam elements */
  double *x;      /* node positions, m [nnodes] */
  int *dof_u;     /* DOF of each node's u, -1 when fixed or absent [nnodes] */
  int *dof_w;     /* ... of w (-1 at the root) [nnodes] */
  int *dof_t;     /* ... of theta (-1 at a clamped root) [nnodes] */
  int has_lists;  /* 0: the coordinate lists were not built (nz = 0) */
  long nz;        /* entries in the coordinate lists */
  int *ri, *ci;   /* row <= column of each entry [nz] */
  double *kv;     /* K (elastic + geometric + lumped springs + cables) [nz] */
  double *mv;     /* M [nz] */
  double *gv;     /* d K / d N: the geometric stiffness of a unit compression,
                     for the buckling check [nz] */
  double compression; /* N of the link, N */
  double ei_min;  /* smallest segment EI, N m^2 (scales) */
  double *el_ei;  /* per element EI, N m^2 [nel] */
  double *el_ea;  /* per element EA, N (INFINITY: rigid) [nel] */
  double *el_rho; /* per element mass per length, kg/m [nel] */
  fm_link link;   /* the link as meshed (lumped terms for fm_linkfe_energy) */
  int pt_node[FM_MAX_POINTS]; /* the node each of link.pts sits on */
} fm_linkfe;

/* Mesh and assemble a checked link (fm_link_check).  NULL with err on
 * failure. */
fm_linkfe *fm_linkfe_new(const fm_link *l, fm_error *err);
/* The same; lists = 0 leaves out the coordinate lists (nz = 0): what the
 * statics operator, the energies and the Sturm count need is the mesh and
 * the element data (fine meshes, where the lists would be most of the
 * memory). */
fm_linkfe *fm_linkfe_build(const fm_link *l, int lists, fm_error *err);
void fm_linkfe_free(fm_linkfe *fe);

/* x^T K x for a vector of the model's DOFs, element by element from sums of
 * squares: bending (EI/h)(3 (p+q)^2 + (p-q)^2), p and q the end slopes less
 * the chord slope c; compression -N h (c^2 + (2p^2 - pq + 2q^2)/15); axial
 * EA/h du^2; springs, hub and cables.  Unlike a product with the assembled K
 * it loses nothing to K's conditioning (~N^4), which is what makes the
 * Rayleigh quotient of a dense solver's vector accurate on fine meshes. */
double fm_linkfe_energy(const fm_linkfe *fe, const double *x);
/* The same, and (geo not NULL) x^T G x, G the geometric stiffness of a unit
 * compression (K = K_1 - N G), from the same pass. */
double fm_linkfe_energy_geo(const fm_linkfe *fe, const double *x, double *geo);
/* x^T K_b x, the bending part alone (sum over the elements of
 * (EI/h)(3 (p+q)^2 + (p-q)^2), as in fm_linkfe_energy), N m. */
double fm_linkfe_energy_bending(const fm_linkfe *fe, const double *x);
/* A scale of the lowest eigenvalues, EI / (m L^3) with the weakest EI and
 * the link's whole mass (segments, points, payload), rad^2/s^2 (for shifts
 * and thresholds). */
double fm_linkfe_lambda_scale(const fm_linkfe *fe);


/* The same link on a coarser mesh: each segment's elements scaled so that
 * about target elements remain (at least 2 a segment).  NULL with err. */
fm_linkfe *fm_linkfe_coarse(const fm_linkfe *fe, long target, int lists, fm_error *err);

/* Hermite-interpolate a vector xc of the mesh c onto the mesh f of the same
 * link (w cubic, theta its derivative, u linear, theta_0 copied): exact for
 * every field the coarse elements represent. */
void fm_linkfe_interp(const fm_linkfe *c, const double *xc, const fm_linkfe *f, double *xf);
/* The same for p columns at once (leading dimensions ldc, ldf), the
 * interpolation weights computed once for all of them: bit-identical to p
 * calls of fm_linkfe_interp. */
void fm_linkfe_interp_cols(const fm_linkfe *c, const double *xc, size_t ldc, int p,
                           const fm_linkfe *f, double *xf, size_t ldf);

/* Bytes fm_linkfe_new would allocate for this link (to refuse meshes the
 * machine cannot hold). */
double fm_linkfe_bytes(const fm_link *l);

#endif

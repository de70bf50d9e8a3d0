/*
 * fm_cable.h -- the two cables of the transient model as tension-only springs
 * with their true lengths (not the linearised kc of the modal model).
 *
 * In the frame that turns with the hub, cable j runs from its anchor (0, y_j)
 * on the hub bar, y_1 = +D, y_2 = -D, to the tip (L, w); w is the tip's
 * transverse deflection, the link's axial motion is neglected (rigid axial
 * link).  Length l_j = sqrt(L^2 + (w - y_j)^2); unstretched length
 * l_n = l_0 - T0/k, l_0 = sqrt(L^2 + D^2), T0 the pre-tension at w = 0;
 * tension T_j = k (l_j - l_n) when positive, else exactly 0 (slack).
 * The tip feels the transverse force -sum_j T_j (w - y_j)/l_j.
 *
 * Linearised about w = 0: with T0 = 0 exactly one cable is taut for w != 0
 * and each side has stiffness kc = k D^2/l_0^2 (paper Eq. 6); with T0 > 0
 * both are taut and the stiffness is 2 (k D^2/l_0^2 + T0 L^2/l_0^3).
 */
#ifndef FM_CABLE_H
#define FM_CABLE_H

typedef struct {
  int on;          /* 0: no cables */
  double k;        /* spring constant of each cable, N/m */
  double d;        /* anchor offset D, m */
  double length;   /* link length L, m */
  double t0;       /* pre-tension at w = 0, N (>= 0, < k l_0) */
  double ln;       /* unstretched length, m */
} fm_cables;

/* Cables of the given geometry; on = 0 gives the cable-free link. */
fm_cables fm_cables_make(int on, double k, double d, double length, double t0);

/* At tip deflection w (m): the internal force f = sum_j T_j (w - y_j)/l_j (N,
 * what the cables resist with; the tip load is -f), its derivative df/dw
 * (N/m, 0 where both are slack), the stored energy (J; relative to the
 * equilibrium w = 0, so 0 there also with pre-tension) and the tensions T[2]
 * (N, cable at +D first).  Any output pointer may be NULL. */
void fm_cables_eval(const fm_cables *c, double w, double *f, double *dfdw, double *energy,
                    double tension[2]);

/* The cables of the extended link (fm_link.h) in the frame of the motor:
 * cable j runs from its anchor on the hub bar, turned with the link root by
 * th0, at (-y_j sin th0, y_j cos th0), to the tip at (L + u, w); u is the
 * tip's axial displacement (in the transient, the foreshortening
 * -1/2 int w'^2, which is how the cables' pull compresses the link).  With
 * u = th0 = 0 it is fm_cables_eval.  Outputs (any may be NULL): grad[3] =
 * dV/d(u, w, th0) (N, N, N m), hess[9] (row-major 3x3, its Hessian:
 * sum_j k g_j g_j^T + T_j Hess l_j over the taut cables), the energy relative
 * to the pre-tensioned equilibrium (J) and the tensions (N, +D first). */
void fm_cables_eval3(const fm_cables *c, double u, double w, double th0, double grad[3],
                     double hess[9], double *energy, double tension[2]);

/* Stiffness of the linearisation about w = 0, N/m (see the file comment). */
double fm_cables_linear(const fm_cables *c);

#endif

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

/* Stiffness of the linearisation about w = 0, N/m (see the file comment). */
double fm_cables_linear(const fm_cables *c);

#endif

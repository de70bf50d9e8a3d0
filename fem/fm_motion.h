/*
 * fm_motion.h -- the prescribed hub rotation theta(t) of a transient run, and
 * its first two derivatives (the link is analysed in the frame that turns
 * with the hub, so theta-dot and theta-double-dot load it).
 *
 * Profiles (angles in rad, times in s):
 *   quintic   theta = A (10 s^3 - 15 s^4 + 6 s^5), s = (t - t0)/T in [0, 1]:
 *             zero velocity and acceleration at both ends (the default);
 *   cycloidal theta = A (s - sin(2 pi s)/(2 pi)): zero velocity and
 *             acceleration at both ends, peak acceleration 2 pi A/T^2;
 *   table     a clamped cubic spline through user points (t_i, theta_i):
 *             zero velocity at the first and last point, C2 inside;
 *   hold      theta = 0 throughout (free vibration from the initial state).
 * Before t0 (the first table point) theta is 0 (the first angle); after the
 * end it is held at the final angle.
 */
#ifndef FM_MOTION_H
#define FM_MOTION_H

#include "fm_base.h"

typedef enum { FM_PROFILE_QUINTIC = 0, FM_PROFILE_CYCLOIDAL, FM_PROFILE_TABLE, FM_PROFILE_HOLD }
fm_profile;

typedef struct {
  fm_profile profile;
  double angle;    /* total rotation A, rad (quintic, cycloidal) */
  double start;    /* t0, s */
  double duration; /* T, s (> 0) */
  int npts;        /* table points (>= 2), table only */
  double *t;       /* table times, strictly increasing, s [npts] */
  double *th;      /* table angles, rad [npts] */
  double *m;       /* spline second derivatives, rad/s^2 [npts] (fm_motion_prepare) */
} fm_motion;

/* A quintic move of angle rad over [start, start + duration]. */
fm_motion fm_motion_smooth(fm_profile p, double angle, double start, double duration);

/* Make a table motion from npts points (copied); FM_EINPUT if the times are
 * not strictly increasing or not finite, FM_ESYS when out of memory.  The
 * spline's second derivatives are solved here.  Free with fm_motion_clear. */
fm_status fm_motion_table(fm_motion *mo, const double *t, const double *th, int npts,
                          fm_error *err);
void fm_motion_clear(fm_motion *mo);
/* Copy src into dst (table arrays duplicated). */
fm_status fm_motion_copy(fm_motion *dst, const fm_motion *src, fm_error *err);

/* theta (rad), theta-dot (rad/s), theta-double-dot (rad/s^2) at time t (s). */
void fm_motion_eval(const fm_motion *mo, double t, double *th, double *thd, double *thdd);

/* Time the motion ends (hub still afterwards), s. */
double fm_motion_end(const fm_motion *mo);
/* Final angle, rad. */
double fm_motion_final(const fm_motion *mo);

#endif

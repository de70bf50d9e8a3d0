/* deck_sim.c -- the rules of the transient sections (deck_internal.h):
 * [motion] (the hub's prescribed angle), [damping], [simulate], and the
 * motor that drives a free hub, [control] or [motor]. */
#include "deck_internal.h"

#include <math.h>
#include <string.h>

/* The transient sections: fill d->sim (at its defaults, the pre-tension
 * already read with [cable]), check what one key alone cannot. */
fm_status fm_deck_sim(parser *p, fm_deck *d) {
  fm_sim_opts *o = &d->sim;
  o->t_end = p->key_line[K_T_END] ? p->val[K_T_END] : 0.0;
  const char *prof = p->word[K_PROFILE];
  fm_motion *mo = &o->motion;
  if (!strcmp(prof, "cycloidal"))
    mo->profile = FM_PROFILE_CYCLOIDAL;
  else if (!strcmp(prof, "table"))
    mo->profile = FM_PROFILE_TABLE;
  else if (!strcmp(prof, "hold"))
    mo->profile = FM_PROFILE_HOLD;
  if (p->key_line[K_ANGLE])
    mo->angle = p->val[K_ANGLE] * FM_PI / 180.0;
  if (p->key_line[K_START])
    mo->start = p->val[K_START];
  if (p->key_line[K_DURATION])
    mo->duration = p->val[K_DURATION];
  d->line_duration = p->key_line[K_DURATION];
  if (mo->profile == FM_PROFILE_TABLE) {
    if (!p->key_line[K_TABLE])
      return fm_deck_fail(p, p->key_line[K_PROFILE],
                          "profile = table needs 'table = FILE.csv' "
                          "(columns t in s, theta in degrees)");
    for (int k = K_ANGLE; k <= K_DURATION; k++)
      if (p->key_line[k])
        return fm_deck_fail(p, p->key_line[k],
                            "'%s' does not apply to profile = table (the table "
                            "gives the motion)",
                            fm_deck_keys[k].name);
    if (fm_deck_near(d, p->table, d->motion_table, sizeof d->motion_table))
      return fm_deck_fail(p, p->key_line[K_TABLE], "the table's path is too long");
    d->line_table = p->key_line[K_TABLE];
  } else if (p->key_line[K_TABLE])
    return fm_deck_fail(p, p->key_line[K_TABLE], "'table' needs profile = table");
  if (mo->profile == FM_PROFILE_HOLD)
    for (int k = K_ANGLE; k <= K_DURATION; k++)
      if (p->key_line[k])
        return fm_deck_fail(p, p->key_line[k], "'%s' does not apply to profile = hold",
                            fm_deck_keys[k].name);
  o->ray_a = p->val[K_ALPHA_M];
  o->ray_b = p->val[K_BETA_K];
  if (p->key_line[K_RATIO]) {
    if (p->val[K_RATIO] >= 1.0)
      return fm_deck_fail(p, p->key_line[K_RATIO],
                          "'ratio' is a damping ratio: it must be < 1, got %s", G(p->val[K_RATIO]));
    o->zeta = p->val[K_RATIO];
  }
  if (p->key_line[K_DT])
    o->dt = p->val[K_DT];
  if (p->key_line[K_RTOL]) {
    if (!(p->val[K_RTOL] < 1.0))
      return fm_deck_fail(
          p, p->key_line[K_RTOL],
          "'rtol' is a relative rms error of the history: it must lie in (0, 1), got %s",
          G(p->val[K_RTOL]));
    if (p->key_line[K_DT])
      return fm_deck_fail(p, p->key_line[K_RTOL],
                          "'rtol' chooses the time step, 'dt' (line %d) fixes it: give one of them",
                          p->key_line[K_DT]);
    o->rtol = p->val[K_RTOL];
  }
  if (p->key_line[K_HHT]) {
    double a = p->val[K_HHT];
    if (!(a >= -1.0 / 3.0 && a <= 0.0))
      return fm_deck_fail(p, p->key_line[K_HHT], "'alpha' (HHT) must lie in [-1/3, 0], got %s",
                          G(a));
    o->hht_alpha = a;
  }
  if (p->key_line[K_BASIS]) {
    o->basis = (int)p->val[K_BASIS];
    long nd = 2 * d->model.elements;
    if (o->basis > 400 || o->basis > nd)
      return fm_deck_fail(p, p->key_line[K_BASIS], "'basis' = %d modes: at most %ld (and 400)",
                          o->basis, nd);
  }
  if (o->zeta > 0.0 && !o->basis)
    return fm_deck_fail(p, p->key_line[K_RATIO],
                        "modal damping 'ratio' needs a modal basis ([simulate] basis = number of "
                        "modes); the full FE model takes Rayleigh damping (alpha_m, beta_k)");
  if (p->key_line[K_RESOLVE]) {
    o->resolve_modes = (int)p->val[K_RESOLVE];
    if (o->resolve_modes > 400)
      return fm_deck_fail(p, p->key_line[K_RESOLVE], "'resolve_modes' must be at most 400");
  }
  o->centrifugal = !strcmp(p->word[K_CENTRIFUGAL], "yes");
  if (p->key_line[K_W0]) {
    o->w0 = p->val[K_W0];
    if (fabs(o->w0) > 0.1 * d->model.length)
      return fm_deck_fail(
          p, p->key_line[K_W0],
          "'initial_tip' = %s m is beyond 10 %% of the link length (%s m): this is a "
          "small-deflection model",
          G(o->w0), G(0.1 * d->model.length));
  }
  if (p->key_line[K_EVERY]) {
    if (p->val[K_EVERY] > 1e9)
      return fm_deck_fail(p, p->key_line[K_EVERY], "'every' is too large");
    o->every = (int)p->val[K_EVERY];
  }
  if (p->key_line[K_SETTLE])
    o->settle_tol = p->val[K_SETTLE];
  /* the cables' compression of the link (--compression overrides); absent: on
   * with a pre-tension, off without (fm_sim_opts) */
  if (p->key_line[K_COMPRESSION])
    o->compression = !strcmp(p->word[K_COMPRESSION], "on");
  return FM_OK;
}

/* [control] and [motor]: the motor's torque (fm_drive); after fm_deck_hub (a
 * torque drives a free hub). */
fm_status fm_deck_drive(parser *p, fm_deck *d) {
  fm_drive *dr = &d->sim.drive;
  int cl = p->sec_line[SEC_CONTROL], ml = p->sec_line[SEC_MOTOR], tl = p->key_line[K_MOT_TORQUE];
  int ll = p->key_line[K_MOT_LIMIT];
  memset(dr, 0, sizeof *dr);
  d->line_control = cl;
  d->line_motor = ml;
  d->line_torque = tl;
  d->torque_table[0] = '\0';
  if (!cl && !ml)
    return FM_OK;
  if (cl && tl)
    return fm_deck_fail(
        p, tl,
        "'torque' (an open-loop torque table) and [control] (line %d) both drive the "
        "motor: give one of them",
        cl);
  if (!cl && !tl)
    return fm_deck_fail(p, ll ? ll : ml,
                        "[motor] needs 'torque = FILE.csv' (open loop) or a [control] section: "
                        "'torque_limit' alone drives nothing");
  int head = cl ? cl : tl;
  if (d->link.kt != 0.0)
    return fm_deck_fail(
        p, head,
        "%s drives the hub with a motor torque: it needs [hub] type = free (the hub "
        "here is %s)",
        cl ? "[control]" : "[motor] torque",
        isinf(d->link.kt) ? "clamped" : "compliant, held by kt");
  dr->torque_limit = ll ? p->val[K_MOT_LIMIT] : 0.0;
  if (cl) {
    if (!p->key_line[K_CTL_KP])
      return fm_deck_fail(p, cl, "[control] needs 'kp' (N m/rad)");
    dr->kind = FM_DRIVE_PID;
    dr->kp = p->val[K_CTL_KP];
    dr->kd = p->val[K_CTL_KD];
    dr->ki = p->val[K_CTL_KI];
    dr->kw = p->val[K_CTL_KW];
    dr->km = p->val[K_CTL_KM];
    return FM_OK;
  }
  dr->kind = FM_DRIVE_TABLE;
  if (p->sec_line[SEC_MOTION])
    return fm_deck_fail(
        p, p->sec_line[SEC_MOTION],
        "[motion] does not apply to an open-loop torque table ([motor] torque, line "
        "%d): the hub's angle is the response",
        tl);
  if (fm_deck_near(d, p->torque, d->torque_table, sizeof d->torque_table))
    return fm_deck_fail(p, tl, "the torque table's path is too long");
  return FM_OK;
}

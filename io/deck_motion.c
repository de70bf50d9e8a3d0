/* deck_motion.c -- load a deck's hub-motion table (fm_io.h, fm_deck_motion). */
#include "fm_io.h"
#include "fm_table.h"

#include <stdlib.h>

fm_status fm_deck_motion(fm_deck *deck, fm_error *err) {
  fm_motion *mo = &deck->sim.motion;
  if (mo->profile != FM_PROFILE_TABLE || mo->npts)
    return FM_OK;
  fm_table *t = NULL;
  fm_status st = fm_table_read(deck->motion_table, &t, err);
  if (st)
    return st;
  int ct = fm_table_column(t, "t"), ch = fm_table_column(t, "theta");
  if (ct < 0 || ch < 0) {
    st = fm_fail(err, FM_EINPUT,
                 "%s:1: a motion table needs columns 't' (s) and 'theta' (degrees) in its "
                 "header (named in %s:%d)",
                 t->path, deck->path, deck->line_table);
    fm_table_free(t);
    return st;
  }
  if (t->nrows < 2) {
    st = fm_fail(err, FM_EINPUT, "%s:%d: a motion table needs at least 2 rows, got 1", t->path,
                 t->line[0]);
    fm_table_free(t);
    return st;
  }
  double *tt = malloc((size_t)t->nrows * sizeof(double));
  double *th = malloc((size_t)t->nrows * sizeof(double));
  if (!tt || !th || t->nrows > 10000000L) {
    free(tt);
    free(th);
    fm_table_free(t);
    return fm_fail(err, FM_ESYS, "%s: out of memory for the motion table", deck->motion_table);
  }
  for (long r = 0; r < t->nrows; r++) {
    tt[r] = fm_table_at(t, r, ct);
    th[r] = fm_table_at(t, r, ch) * FM_PI / 180.0;
    if (r && !(tt[r] > tt[r - 1])) {
      st = fm_fail(err, FM_EINPUT,
                   "%s:%d: times must increase strictly: t = %g s after t = %g s", t->path,
                   t->line[r], tt[r], tt[r - 1]);
      break;
    }
    if (tt[r] < 0.0) {
      st = fm_fail(err, FM_EINPUT, "%s:%d: time %g s is negative: the run starts at t = 0",
                   t->path, t->line[r], tt[r]);
      break;
    }
  }
  if (!st)
    st = fm_motion_table(mo, tt, th, (int)t->nrows, err);
  free(tt);
  free(th);
  fm_table_free(t);
  return st;
}

void fm_deck_torque_clear(fm_deck *deck) {
  free(deck->torque_t);
  free(deck->torque_tau);
  deck->torque_t = deck->torque_tau = NULL;
  deck->sim.drive.tab_t = deck->sim.drive.tab_tau = NULL;
  deck->sim.drive.ntab = 0;
}

fm_status fm_deck_torque(fm_deck *deck, fm_error *err) {
  fm_drive *dr = &deck->sim.drive;
  if (dr->kind != FM_DRIVE_TABLE || deck->torque_t)
    return FM_OK;
  fm_table *t = NULL;
  fm_status st = fm_table_read(deck->torque_table, &t, err);
  if (st)
    return st;
  int ct = fm_table_column(t, "t"), cq = fm_table_column(t, "torque");
  if (ct < 0 || cq < 0) {
    st = fm_fail(err, FM_EINPUT,
                 "%s:1: a torque table needs columns 't' (s) and 'torque' (N m) in its header "
                 "(named in %s:%d)",
                 t->path, deck->path, deck->line_torque);
    fm_table_free(t);
    return st;
  }
  if (t->nrows < 2) {
    st = fm_fail(err, FM_EINPUT, "%s:%d: a torque table needs at least 2 rows, got 1", t->path,
                 t->line[0]);
    fm_table_free(t);
    return st;
  }
  double *tt = malloc((size_t)t->nrows * sizeof(double));
  double *tq = malloc((size_t)t->nrows * sizeof(double));
  if (!tt || !tq || t->nrows > 10000000L) {
    free(tt);
    free(tq);
    fm_table_free(t);
    return fm_fail(err, FM_ESYS, "%s: out of memory for the torque table", deck->torque_table);
  }
  for (long r = 0; r < t->nrows && !st; r++) {
    tt[r] = fm_table_at(t, r, ct);
    tq[r] = fm_table_at(t, r, cq);
    if (tt[r] < 0.0)
      st = fm_fail(err, FM_EINPUT, "%s:%d: time %g s is negative: the run starts at t = 0",
                   t->path, t->line[r], tt[r]);
    else if (r && !(tt[r] > tt[r - 1]))
      st = fm_fail(err, FM_EINPUT, "%s:%d: times must increase strictly: t = %g s after t = %g s",
                   t->path, t->line[r], tt[r], tt[r - 1]);
  }
  if (st) {
    free(tt);
    free(tq);
  } else {
    deck->torque_t = tt;
    deck->torque_tau = tq;
    dr->tab_t = tt;
    dr->tab_tau = tq;
    dr->ntab = (int)t->nrows;
  }
  fm_table_free(t);
  return st;
}

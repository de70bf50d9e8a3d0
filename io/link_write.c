/* link_write.c -- render an extended link's modal result (fm_linkio.h). */
#include "fm_linkio.h"
#include "io_internal.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

static int status_ok(const fm_link_result *r, double tol) {
  return r->checks_ok && r->max_rel_diff <= tol;
}

static double rigid_diff(const fm_link_result *r, const double *rigid_hz) {
  double d = 0.0;
  for (int j = 0; rigid_hz && j < r->nmodes; j++)
    if (rigid_hz[j] > 0.0)
      d = fmax(d, fabs(r->ex_hz[j] / rigid_hz[j] - 1.0));
  return d;
}

static void describe(FILE *f, const fm_link *l, const fm_link_result *r) {
  double a = 0.0;
  for (int s = 0; s < l->nseg; s++) {
    const fm_segment *g = &l->seg[s];
    fprintf(f, "%s [%g, %g] m: EI = %g N m^2, rho = %g kg/m, EA = ", s ? "        " : "link    ",
            a, a + g->length, g->ei, g->rho);
    if (isinf(g->ea))
      fprintf(f, "rigid");
    else
      fprintf(f, "%g N", g->ea);
    fprintf(f, ", %ld elements\n", g->elements);
    a += g->length;
  }
  for (int p = 0; p < l->npts; p++)
    fprintf(f, "%s x = %g m: mass %g kg, inertia %g kg m^2, spring %g N/m\n",
            p ? "        " : "points  ", l->pts[p].x, l->pts[p].mass, l->pts[p].inertia,
            l->pts[p].k);
  if (isinf(l->kt))
    fprintf(f, "hub      clamped\n");
  else if (l->kt == 0.0)
    fprintf(f, "hub      free (pinned), inertia jm = %g kg m^2\n", l->jm);
  else
    fprintf(f, "hub      torsional spring kt = %g N m/rad, inertia jm = %g kg m^2\n", l->kt,
            l->jm);
  fprintf(f, "payload  mp = %g kg, Jp = %g kg m^2 about its centre, offset (%g, %g) m\n", l->mp,
          l->jp, l->ex, l->ey);
  if (l->has_cable) {
    fprintf(f, "cables   k = %g N/m, D = %g m, pre-tension T0 = %g N (%s)", l->k, l->d, l->t0,
            l->t0 > 0.0 ? "both taut" : "one taut, the paper's model");
    if (l->t0 > 0.0)
      fprintf(f, "; link compression %.6g N", r->compression);
    if (isfinite(r->t0_crit))
      fprintf(f, "; buckles at T0 = %.6g N", r->t0_crit);
    fprintf(f, "\n");
  } else
    fprintf(f, "cables   none\n");
}

/* The modes, one row each, for the text table, the JSON "modes" and the
 * CSV; the last column only with the axially rigid comparison. */
static const fm_col MODE_COLS[] = {
    {"mode", FM_COL_INT, "%d", FM_COL_BOTH, 0, "%4d", NULL, 4},
    {"rigid", FM_COL_BOOL, "%d", FM_COL_BOTH, 0, NULL, NULL, 0},
    {"fe_hz", FM_COL_NUM, "%.12g", FM_COL_BOTH, 0, "%16.10g", "FE [Hz]", 16},
    {"exact_hz", FM_COL_NUM, "%.12g", FM_COL_BOTH, 0, "%16.10g", "exact [Hz]", 16},
    {"rel_diff", FM_COL_NUM, "%.6e", FM_COL_BOTH, 0, "%10.2e", "rel. diff", 10},
    {"scaled_residual", FM_COL_NUM, "%.3g", FM_COL_BOTH, 0, "%8.2g", "residual", 8},
    {"axially_rigid_exact_hz", FM_COL_NUM, "%.12g", FM_COL_BOTH, 0, NULL, NULL, 0},
};

static fm_out_table *modes_table(const fm_link_result *r, const double *rigid_hz) {
  int ncol = (int)(sizeof MODE_COLS / sizeof MODE_COLS[0]) - !rigid_hz;
  fm_out_table *t = fm_out_table_new(MODE_COLS, ncol, r->nmodes);
  for (int j = 0; t && j < r->nmodes; j++) {
    fm_cell *c = fm_out_row(t, j);
    c[0].x = j + 1;
    c[1].x = r->ex_hz[j] == 0.0;
    c[2].x = r->fe_hz[j];
    c[3].x = r->ex_hz[j];
    c[4].x = r->rel_diff[j];
    if (r->ex_hz[j] == 0.0 && r->fe_hz[j] == 0.0) { /* the text's words */
      c[2].s = c[3].s = "rigid (0)";
      c[4].s = "-";
    }
    c[5].x = r->resid[j];
    if (rigid_hz)
      c[6].x = rigid_hz[j];
  }
  return t;
}

static char *render_text(const fm_link_result *r, const fm_link *l, const char *path,
                         const double *rigid_hz, double tol) {
  char *buf = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&buf, &len);
  if (!f)
    return NULL;
  fprintf(f, "flexmodal %s modal analysis%s%s (extended model)\n", FM_VERSION, path ? " of " : "",
          path ? path : "");
  describe(f, l, r);
  fprintf(f,
          "mesh     %d elements, %d DOFs; solver %s, eigenvalues refined on the statics "
          "operator\n\n",
          r->nel, r->n, r->method);
  fm_out_table *t = modes_table(r, rigid_hz);
  if (!t) {
    fclose(f);
    free(buf);
    return NULL;
  }
  fm_out_table_text(f, t, "", "  ");
  fm_out_table_free(t);
  fprintf(f, "\nFE and exact (dynamic stiffness) agree to %.2e (tolerance %.2e): %s\n",
          r->max_rel_diff, tol, r->max_rel_diff <= tol ? "OK" : "FAILED");
  if (isnan(r->sturm_shift))
    fprintf(f, "Sturm check: not computed (no gap above mode %d to place the shift in)\n",
            r->nmodes);
  else
    fprintf(f, "Sturm check: FE %ld and Wittrick-Williams %ld frequencies below %.6g Hz (between "
               "modes %d and %d): %s\n",
            r->sturm_fe, r->ww_count, sqrt(r->sturm_shift) / (2 * FM_PI), r->nmodes,
            r->nmodes + 1,
            r->sturm_fe == r->nmodes && r->ww_count == r->nmodes ? "none missed" : "MISMATCH");
  if (rigid_hz)
    fprintf(f, "axial flexibility: the same link axially rigid differs by at most %.3e (exact)\n",
            rigid_diff(r, rigid_hz));
  return fm_memstream_finish(f, &buf);
}

static cJSON *num(double x) { return isfinite(x) ? cJSON_CreateNumber(x) : cJSON_CreateNull(); }

static char *render_json(const fm_link_result *r, const fm_link *l, const char *path,
                         const double *rigid_hz, double tol) {
  cJSON *root = cJSON_CreateObject();
  if (!root)
    return NULL;
  cJSON_AddStringToObject(root, "flexmodal", FM_VERSION);
  cJSON_AddStringToObject(root, "command", "modal");
  cJSON_AddStringToObject(root, "model_kind", "extended");
  if (path)
    cJSON_AddStringToObject(root, "deck", path);
  cJSON_AddStringToObject(root, "status", status_ok(r, tol) ? "ok" : "check_failed");
  cJSON *m = cJSON_AddObjectToObject(root, "model");
  if (m) {
    cJSON *segs = cJSON_AddArrayToObject(m, "segments");
    for (int s = 0; segs && s < l->nseg; s++) {
      cJSON *o = cJSON_CreateObject();
      if (!o)
        continue;
      cJSON_AddNumberToObject(o, "length", l->seg[s].length);
      cJSON_AddNumberToObject(o, "EI", l->seg[s].ei);
      cJSON_AddNumberToObject(o, "rho", l->seg[s].rho);
      cJSON_AddItemToObject(o, "EA", num(l->seg[s].ea));
      cJSON_AddNumberToObject(o, "elements", (double)l->seg[s].elements);
      cJSON_AddItemToArray(segs, o);
    }
    cJSON *pts = cJSON_AddArrayToObject(m, "points");
    for (int p = 0; pts && p < l->npts; p++) {
      cJSON *o = cJSON_CreateObject();
      if (!o)
        continue;
      cJSON_AddNumberToObject(o, "x", l->pts[p].x);
      cJSON_AddNumberToObject(o, "mass", l->pts[p].mass);
      cJSON_AddNumberToObject(o, "inertia", l->pts[p].inertia);
      cJSON_AddNumberToObject(o, "k", l->pts[p].k);
      cJSON_AddItemToArray(pts, o);
    }
    cJSON *hub = cJSON_AddObjectToObject(m, "hub");
    if (hub) {
      cJSON_AddStringToObject(hub, "type", isinf(l->kt) ? "clamped" : l->kt == 0.0 ? "free"
                                                                                    : "compliant");
      cJSON_AddItemToObject(hub, "kt", num(l->kt));
      cJSON_AddNumberToObject(hub, "jm", l->jm);
    }
    cJSON *pl = cJSON_AddObjectToObject(m, "payload");
    if (pl) {
      cJSON_AddNumberToObject(pl, "mass", l->mp);
      cJSON_AddNumberToObject(pl, "inertia", l->jp);
      cJSON_AddNumberToObject(pl, "offset_x", l->ex);
      cJSON_AddNumberToObject(pl, "offset_y", l->ey);
    }
    if (l->has_cable) {
      cJSON *c = cJSON_AddObjectToObject(m, "cable");
      if (c) {
        cJSON_AddNumberToObject(c, "k", l->k);
        cJSON_AddNumberToObject(c, "D", l->d);
        cJSON_AddNumberToObject(c, "pretension", l->t0);
        cJSON_AddNumberToObject(c, "compression", r->compression);
        cJSON_AddItemToObject(c, "critical_pretension", num(r->t0_crit));
      }
    } else
      cJSON_AddNullToObject(m, "cable");
    cJSON_AddNumberToObject(m, "elements", r->nel);
    cJSON_AddNumberToObject(m, "dofs", r->n);
  }
  cJSON_AddStringToObject(root, "solver", r->method ? r->method : "");
  cJSON *st = cJSON_AddObjectToObject(root, "sturm");
  if (st) {
    cJSON_AddItemToObject(st, "shift", num(r->sturm_shift));
    cJSON_AddNumberToObject(st, "fe_count", (double)r->sturm_fe);
    cJSON_AddNumberToObject(st, "wittrick_williams_count", (double)r->ww_count);
    cJSON_AddNumberToObject(st, "expected", r->nmodes);
  }
  fm_out_table *mt = modes_table(r, rigid_hz);
  cJSON *modes = mt ? fm_out_table_json(mt, 0, mt->nrow) : NULL;
  fm_out_table_free(mt);
  if (!modes || !cJSON_AddItemToObject(root, "modes", modes)) {
    cJSON_Delete(modes);
    cJSON_Delete(root);
    return NULL;
  }
  cJSON *ck = cJSON_AddObjectToObject(root, "checks");
  if (ck) {
    cJSON_AddNumberToObject(ck, "max_rel_diff", r->max_rel_diff);
    cJSON_AddNumberToObject(ck, "tolerance", tol);
    cJSON_AddBoolToObject(ck, "tolerance_ok", r->max_rel_diff <= tol);
    cJSON_AddBoolToObject(ck, "solver_ok", r->checks_ok);
    cJSON_AddNumberToObject(ck, "rigid_modes_fe", r->nrigid_fe);
    cJSON_AddNumberToObject(ck, "rigid_modes_exact", r->nrigid_ex);
    if (rigid_hz)
      cJSON_AddNumberToObject(ck, "axial_flexibility_effect", rigid_diff(r, rigid_hz));
  }
  cJSON *w = cJSON_AddArrayToObject(root, "warnings");
  for (int i = 0; w && i < r->nwarn; i++)
    cJSON_AddItemToArray(w, cJSON_CreateString(r->warn[i]));
  return fm_json_finish(root);
}

static char *render_csv(const fm_link_result *r, const double *rigid_hz) {
  fm_out_table *mt = modes_table(r, rigid_hz);
  char *buf = NULL;
  size_t len = 0;
  FILE *f = mt ? open_memstream(&buf, &len) : NULL;
  if (!f) {
    fm_out_table_free(mt);
    return NULL;
  }
  fm_out_table_csv(f, mt);
  fm_out_table_free(mt);
  return fm_memstream_finish(f, &buf);
}

char *fm_render_link(const fm_link_result *r, const fm_link *l, const char *deck_path,
                     const double *rigid_hz, double tol, fm_format fmt) {
  switch (fmt) {
  case FM_FMT_JSON:
    return render_json(r, l, deck_path, rigid_hz, tol);
  case FM_FMT_CSV:
    return render_csv(r, rigid_hz);
  case FM_FMT_TEXT:
    break;
  }
  return render_text(r, l, deck_path, rigid_hz, tol);
}

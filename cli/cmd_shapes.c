/* cmd_shapes.c -- `flexmodal shapes [DECK]`: mode shapes and hub participation. */
#include "fm_cli.h"
#include "fm_studyio.h"

#include <errno.h>
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static void help(void) {
  puts("usage: flexmodal shapes [DECK] [--modes K] [--out DIR] [--elements N]\n"
       "                        [--format text|json|csv] [--plot FILE] [-o FILE] [--relax]\n"
       "\n"
       "Mass-normalised mode shapes (w and w' at the nodes), modal mass and stiffness, and\n"
       "each mode's participation in a rigid rotation of the hub (what the motor excites):\n"
       "gamma = x^T M r with r: w = s, w' = 1, and the effective rotary inertia gamma^2,\n"
       "whose sum over all modes is the rigid inertia about the hub.\n"
       "\n"
       "  --out DIR   also write DIR/shapes.csv, DIR/shapes.json and DIR/shapes.vtk\n"
       "              (ParaView: one point-data vector per mode, to warp and animate)\n"
       "  --format    of the summary on stdout (or -o FILE): text, json (with the shapes)\n"
       "              or csv (the shapes)\n"
       "  --relax     report failed numerical checks but exit 0\n"
       "\n"
       "exit status: 0 ok, 1 internal/I/O error, 2 bad input, 3 a numerical check failed\n"
       "(FE and analytic differ beyond [analysis] tolerance, solver, residual, Sturm), as\n"
       "for modal: the result is still written.\n"
       "\n"
       "An extended deck runs the extended link (its FE vectors beside the exact\n"
       "dynamic-stiffness frequencies): the shapes add u when the link is axially\n"
       "flexible, and node 0's slope is the hub rotation theta_0 when the hub turns;\n"
       "--elements sets every segment's count.");
}

int fm_cmd_shapes(int argc, char **argv) {
  enum { O_OUTDIR = 256, O_ELEMENTS, O_RELAX };
  static const struct option opts[] = {
      {"out", required_argument, 0, O_OUTDIR},  {"elements", required_argument, 0, O_ELEMENTS},
      {"modes", required_argument, 0, 'm'},     {"format", required_argument, 0, 'f'},
      {"plot", required_argument, 0, 'p'},      {"output", required_argument, 0, 'o'},
      {"relax", no_argument, 0, O_RELAX},       {"help", no_argument, 0, 'h'},
      {0, 0, 0, 0}};
  fm_cli_common co = {0};
  const char *outdir = NULL;
  long elements = 0;
  int relax = 0, c;
  optind = 1;
  opterr = 0;
  while ((c = getopt_long(argc, argv, ":ho:", opts, NULL)) != -1) {
    int h = fm_cli_common_opt("shapes", c, optarg, &co);
    if (h < 0)
      return FM_EINPUT;
    if (h)
      continue;
    switch (c) {
    case O_OUTDIR:
      outdir = optarg;
      break;
    case O_ELEMENTS:
      if (!fm_cli_long("shapes", "--elements", optarg, 1, FM_MAX_ELEMENTS, &elements))
        return FM_EINPUT;
      break;
    case O_RELAX:
      relax = 1;
      break;
    default:
      return fm_cli_opt_tail("shapes", c, argv, optind, help);
    }
  }
  if (!fm_cli_deck_arg("shapes", argc, argv, optind, &co))
    return FM_EINPUT;
  fm_error err = {0};
  fm_deck deck;
  fm_modal_result *r = NULL;
  fm_link_result *lr = NULL;
  fm_shapes *sh = NULL;
  char *text = NULL, *files[3] = {NULL, NULL, NULL};
  int rc = FM_OK, id_file[3] = {-1, -1, -1};
  static const char *const NAME[3] = {"shapes.csv", "shapes.json", "shapes.vtk"};
  fm_cli_outset(&co);
  if (outdir) {
    struct stat sb;
    if (stat(outdir, &sb) != 0 || !S_ISDIR(sb.st_mode)) {
      fm_fail(&err, FM_EINPUT, "%s: --out needs an existing directory", outdir);
      goto fail;
    }
    for (int i = 0; i < 3; i++) {
      size_t len = strlen(outdir) + 16;
      if (!(files[i] = malloc(len))) {
        fm_fail(&err, FM_ESYS, "out of memory");
        goto fail;
      }
      snprintf(files[i], len, "%s/%s", outdir, NAME[i]);
      id_file[i] = fm_outset_output(co.os, files[i], "--out");
    }
  }
  if (fm_deck_read(co.deck, &deck, &err) || fm_cli_outputs_check(&co, &err))
    goto fail;
  fm_cli_deck_label(&deck, co.bundled);
  if (deck.extended) { /* the extended link's pipeline, against the dynamic stiffness */
    fm_link l = deck.link;
    if (elements)
      for (int i = 0; i < l.nseg; i++)
        l.seg[i].elements = elements;
    if (fm_shapes_link(&l, co.modes ? (int)co.modes : deck.model.modes, &sh, &lr, &err)) {
      fm_deck_locate(&deck, &err);
      goto fail;
    }
  } else {
    fm_model m = deck.model;
    if (co.modes)
      m.modes = (int)co.modes;
    if (elements)
      m.elements = elements;
    fm_solve_opts o = fm_solve_opts_default(m.modes);
    if (fm_run_modal(&m, &o, &r, &err))
      goto fail;
    if (!(sh = fm_shapes_of_modal(r))) {
      fm_fail(&err, FM_ESYS, "out of memory");
      goto fail;
    }
  }
  const char *fig = co.plot ? fm_cli_plot_file(&co, &err) : NULL;
  if (co.plot && (!fig || fm_plot_shapes(sh, fig, &err)))
    goto fail;
  if (outdir) {
    char *body[3] = {fm_render_shapes(sh, deck.path, FM_FMT_CSV),
                     fm_render_shapes(sh, deck.path, FM_FMT_JSON), fm_render_vtk(sh)};
    for (int i = 0; i < 3 && !err.status; i++)
      if (!body[i])
        fm_fail(&err, FM_ESYS, "out of memory");
      else
        fm_outset_text(co.os, id_file[i], body[i], &err);
    for (int i = 0; i < 3; i++)
      free(body[i]);
    if (err.status)
      goto fail;
  }
  text = fm_render_shapes(sh, deck.path, (fm_format)co.format);
  if (!text) {
    fm_fail(&err, FM_ESYS, "out of memory rendering the result");
    goto fail;
  }
  rc = fm_cli_emit(&co, text);
  int nwarn = r ? r->nwarn : lr->nwarn;
  for (int i = 0; i < nwarn; i++)
    fprintf(stderr, "flexmodal: warning: %s\n", r ? r->warn[i] : lr->warn[i]);
  /* the exit policy of modal: every check the result reports, the FE-analytic
   * (or FE-exact) tolerance included, decides the exit status */
  int ok = r ? r->tol_ok && r->checks_ok
             : lr->checks_ok && lr->max_rel_diff <= deck.model.tol;
  if (!rc && !ok) {
    fprintf(stderr, "flexmodal: %s\n",
            relax ? "numerical checks failed (--relax: exit 0)" : "numerical checks failed");
    rc = relax ? FM_OK : FM_ENUM;
  }
  goto done;
fail:
  rc = fm_cli_report(&err);
done:
  free(text);
  for (int i = 0; i < 3; i++)
    free(files[i]);
  fm_shapes_free(sh);
  fm_link_result_free(lr);
  fm_modal_result_free(r);
  fm_outset_free(co.os);
  return rc;
}

/* cmd_converge.c -- `flexmodal converge [DECK]`: mesh convergence study. */
#include "fm_cli.h"
#include "fm_studyio.h"

#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void help(void) {
  puts("usage: flexmodal converge [DECK] [--from N0] [--to N1] [--modes K] [--tol REL]\n"
       "                          [--no-cable] [--format text|json|csv] [--plot FILE] [-o FILE]\n"
       "\n"
       "The first K frequencies on meshes N0, 2 N0, 4 N0, ... <= N1 elements, each one's\n"
       "relative error against the frequency determinant (an extended deck: the exact\n"
       "dynamic-stiffness solution, with N0 spread over the segments as the deck's counts\n"
       "and every segment doubled per mesh), the observed order of convergence between\n"
       "successive meshes (4 for cubic Hermite elements), where round-off takes over,\n"
       "and the mesh that meets --tol (default: the deck's).\n"
       "\n"
       "  --from N0 (default 4)  --to N1 (default 4096)  --modes K (default 5)\n"
       "  --plot FILE.png|FILE.svg   log-log error against elements, with an O(h^4) guide\n"
       "\n"
       "exit status: 0 ok, 1 internal/I/O error, 2 bad input.");
}

int fm_cmd_converge(int argc, char **argv) {
  enum { O_FROM = 256, O_TO, O_TOL, O_NOCABLE };
  static const struct option opts[] = {
      {"from", required_argument, 0, O_FROM}, {"to", required_argument, 0, O_TO},
      {"tol", required_argument, 0, O_TOL},   {"no-cable", no_argument, 0, O_NOCABLE},
      {"modes", required_argument, 0, 'm'},   {"format", required_argument, 0, 'f'},
      {"plot", required_argument, 0, 'p'},    {"output", required_argument, 0, 'o'},
      {"help", no_argument, 0, 'h'},          {0, 0, 0, 0}};
  fm_cli_common co = {0};
  long n0 = 4, n1 = 4096;
  double tol = 0.0;
  int nocable = 0, c;
  optind = 1;
  opterr = 0;
  while ((c = getopt_long(argc, argv, ":ho:", opts, NULL)) != -1) {
    int h = fm_cli_common_opt("converge", c, optarg, &co);
    if (h < 0)
      return FM_EINPUT;
    if (h)
      continue;
    switch (c) {
    case O_FROM:
      if (!fm_cli_long("converge", "--from", optarg, 1, FM_MAX_ELEMENTS, &n0))
        return FM_EINPUT;
      break;
    case O_TO:
      if (!fm_cli_long("converge", "--to", optarg, 1, FM_MAX_ELEMENTS, &n1))
        return FM_EINPUT;
      break;
    case O_TOL:
      if (!fm_cli_pos("converge", "--tol", optarg, &tol))
        return FM_EINPUT;
      break;
    case O_NOCABLE:
      nocable = 1;
      break;
    default:
      return fm_cli_opt_tail("converge", c, argv, optind, help);
    }
  }
  if (!fm_cli_deck_arg("converge", argc, argv, optind, &co))
    return FM_EINPUT;
  if (n1 < n0) {
    fprintf(stderr, "flexmodal converge: --to %ld is below --from %ld\n", n1, n0);
    return FM_EINPUT;
  }
  fm_error err = {0};
  fm_deck deck;
  fm_converge_result *r = NULL;
  char *text = NULL;
  int rc = FM_OK;
  fm_cli_outset(&co);
  if (fm_deck_read(co.deck, &deck, &err) || fm_cli_outputs_check(&co, &err))
    goto fail;
  fm_cli_deck_label(&deck, co.bundled);
  if (nocable) {
    deck.model.has_cable = 0;
    deck.link.has_cable = 0;
    deck.link.t0 = 0.0;
  }
  int k = co.modes ? (int)co.modes : 5;
  double tl = tol > 0 ? tol : deck.model.tol;
  fm_cli_progress pg;
  fm_cli_progress_init(&pg, "converge");
  /* an extended deck through the extended link's pipeline against the exact
   * dynamic stiffness; the paper's deck through its own, against Eq. 35 */
  fm_status st = deck.extended ? fm_converge_link(&deck.link, n0, n1, k, tl, fm_cli_progress_cb,
                                                  &pg, &r, &err)
                               : fm_converge(&deck.model, n0, n1, k, tl, fm_cli_progress_cb,
                                             &pg, &r, &err);
  fm_cli_progress_end(&pg);
  if (st) {
    fm_deck_locate(&deck, &err);
    goto fail;
  }
  const char *fig = co.plot ? fm_cli_plot_file(&co, &err) : NULL;
  if (co.plot && (!fig || fm_plot_converge(r, fig, &err)))
    goto fail;
  text = fm_render_converge(r, deck.path, (fm_format)co.format);
  if (!text) {
    fm_fail(&err, FM_ESYS, "out of memory rendering the result");
    goto fail;
  }
  rc = fm_cli_emit(&co, text);
  goto done;
fail:
  rc = fm_cli_report(&err);
done:
  free(text);
  fm_converge_result_free(r);
  fm_outset_free(co.os);
  return rc;
}

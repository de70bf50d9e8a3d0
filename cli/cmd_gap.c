/* cmd_gap.c -- `flexmodal gap`: how far each suspected effect moves the paper's
 * modes 1-2, beside the Sect. 6 measurements. */
#include "fm_cli.h"
#include "fm_gapio.h"

#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void help(void) {
  puts("usage: flexmodal gap [--format text|json|csv] [--plot FILE] [-o FILE]\n"
       "                     [--meshes DIR] [--reference FILE]\n"
       "\n"
       "The experimental-gap study: modes 1 and 2 of the paper's steel and copper links\n"
       "(meshes/{steel,copper}_{cable,nocable}.ini), under each effect the paper blames for\n"
       "its Sect. 6 gaps, alone: cable pre-tension T0 = 0.1, 0.3, 0.6, 0.9 of the critical\n"
       "one (cables only), a hub of stiffness kt = 1000, 100, 30, 10 N m/rad with the motor\n"
       "inertia jm = 1e-4 kg m^2, a payload offset ey = 5, 10, 20 mm and ex = 10, 20 mm;\n"
       "then T0 and kt fitted to the measured modes 1-2 (cables), kt to mode 1 (no\n"
       "cable).  Each row: FE (100 elements) beside the exact frequencies (they must agree\n"
       "to 1e-6), the change against the paper's model, and the measured values, read\n"
       "from paper_reference.csv.\n"
       "\n"
       "  --plot FILE   one panel per case: f1 against each effect's step, measured dashed\n"
       "\n"
       "exit status: 0 ok, 1 internal/I/O error, 2 bad input, 3 FE and exact disagree.");
}

int fm_cmd_gap(int argc, char **argv) {
  enum { O_MESHES = 256, O_REF };
  static const struct option opts[] = {{"meshes", required_argument, 0, O_MESHES},
                                       {"reference", required_argument, 0, O_REF},
                                       {"format", required_argument, 0, 'f'},
                                       {"plot", required_argument, 0, 'p'},
                                       {"output", required_argument, 0, 'o'},
                                       {"help", no_argument, 0, 'h'},
                                       {0, 0, 0, 0}};
  fm_cli_common co = {0};
  const char *meshes = NULL, *ref = NULL;
  int c;
  optind = 1;
  opterr = 0;
  while ((c = getopt_long(argc, argv, ":ho:", opts, NULL)) != -1) {
    int h = fm_cli_common_opt("gap", c, optarg, &co);
    if (h < 0)
      return FM_EINPUT;
    if (h)
      continue;
    switch (c) {
    case O_MESHES:
      meshes = optarg;
      break;
    case O_REF:
      ref = optarg;
      break;
    default:
      return fm_cli_opt_tail("gap", c, argv, optind, help);
    }
  }
  if (optind < argc) {
    fprintf(stderr, "flexmodal gap: takes no deck (got '%s')\n",
            fm_quote((char[FM_QUOTE_SIZE]){0}, FM_QUOTE_SIZE, argv[optind]));
    return FM_EINPUT;
  }
  char deckdir[4096];
  fm_cli_data_paths(deckdir, sizeof deckdir, &meshes, &ref);
  fm_error err = {0};
  fm_link *links = malloc(FM_GAP_CASES * sizeof *links);
  double measured[FM_GAP_CASES][2];
  fm_gap_result *r = NULL;
  char *text = NULL;
  int rc = FM_OK;
  fm_cli_outset(&co); /* no deck: the reference data and the decks of --meshes */
  fm_outset_input(co.os, ref, "--reference");
  char decks[FM_GAP_CASES][4200];
  for (int k = 0; k < FM_GAP_CASES; k++) {
    snprintf(decks[k], sizeof decks[k], "%s/%s.ini", meshes, FM_GAP_CASE[k]);
    fm_outset_input(co.os, decks[k], "--meshes deck");
  }
  if (!links) {
    fm_fail(&err, FM_ESYS, "out of memory");
    goto fail;
  }
  if (fm_cli_outputs_check(&co, &err))
    goto fail;
  if (fm_gap_inputs(meshes, ref, links, measured, &err) ||
      fm_gap_study(links, (const double(*)[2])measured, &r, &err))
    goto fail;
  const char *fig = co.plot ? fm_cli_plot_file(&co, &err) : NULL;
  if (co.plot && (!fig || fm_plot_gap(r, fig, &err)))
    goto fail;
  text = fm_render_gap(r, (fm_format)co.format);
  if (!text) {
    fm_fail(&err, FM_ESYS, "out of memory rendering the result");
    goto fail;
  }
  rc = fm_cli_emit(&co, text);
  if (!rc && r->nflag) {
    fprintf(stderr, "flexmodal gap: %d row(s) where FE and exact disagree beyond 1e-6\n", r->nflag);
    rc = FM_ENUM;
  }
  goto done;
fail:
  rc = fm_cli_report(&err);
done:
  free(text);
  free(links);
  fm_gap_result_free(r);
  fm_outset_free(co.os);
  return rc;
}

/* cmd_validate.c -- `flexmodal validate`: the paper's comparisons. */
#include "fm_cli.h"
#include "fm_studyio.h"

#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void help(void) {
  puts("usage: flexmodal validate [--format text|json|csv] [--plot FILE] [--plot-materials FILE]\n"
       "                          [--meshes DIR] [--reference FILE] [-o FILE]\n"
       "\n"
       "Everything the paper compares, computed here beside its numbers: Tables 2 and 4\n"
       "(the six decks in meshes/), the cable-effect index chi of Eq. 37 for three\n"
       "materials and five modes (Fig. 5), the empirical formula of Eq. 36, the ANSYS,\n"
       "ADAMS and experimental values, and the relative errors the paper states,\n"
       "recomputed.  The paper's numbers are read from paper_reference.csv.\n"
       "\n"
       "  --plot FILE            Fig. 5: chi by mode and material (bars)\n"
       "  --plot-materials FILE  Fig. 4: frequencies by material, with and without cables\n"
       "\n"
       "exit status: 0 every computed value agrees to the paper's printed precision\n"
       "(except the misprint REFERENCE.md notes), 3 one does not, 1 I/O, 2 bad input.");
}

int fm_cmd_validate(int argc, char **argv) {
  enum { O_MATERIALS = 256, O_MESHES, O_REF };
  static const struct option opts[] = {
      {"plot-materials", required_argument, 0, O_MATERIALS},
      {"meshes", required_argument, 0, O_MESHES}, {"reference", required_argument, 0, O_REF},
      {"format", required_argument, 0, 'f'},      {"plot", required_argument, 0, 'p'},
      {"output", required_argument, 0, 'o'},      {"help", no_argument, 0, 'h'},
      {0, 0, 0, 0}};
  fm_cli_common co = {0};
  const char *plot_mat = NULL, *meshes = NULL, *ref = NULL;
  int c;
  optind = 1;
  opterr = 0;
  while ((c = getopt_long(argc, argv, ":ho:", opts, NULL)) != -1) {
    int h = fm_cli_common_opt("validate", c, optarg, &co);
    if (h < 0)
      return FM_EINPUT;
    if (h)
      continue;
    switch (c) {
    case O_MATERIALS:
      if (fm_cli_common_opt("validate", 'p', optarg, &(fm_cli_common){0}) < 0)
        return FM_EINPUT;
      plot_mat = optarg;
      break;
    case O_MESHES:
      meshes = optarg;
      break;
    case O_REF:
      ref = optarg;
      break;
    default:
      return fm_cli_opt_tail("validate", c, argv, optind, help);
    }
  }
  if (optind < argc) {
    fprintf(stderr, "flexmodal validate: takes no deck (got '%s')\n",
            fm_quote((char[FM_QUOTE_SIZE]){0}, FM_QUOTE_SIZE, argv[optind]));
    return FM_EINPUT;
  }
  char deckdir[4096];
  fm_cli_data_paths(deckdir, sizeof deckdir, &meshes, &ref);
  fm_error err = {0};
  fm_validation *v = NULL;
  char *text = NULL;
  int rc = FM_OK, id_mat = -1;
  fm_cli_outset(&co); /* no deck: the reference data and the decks of --meshes */
  fm_outset_input(co.os, ref, "--reference");
  char decks[6][4200];
  for (int k = 0; k < 6; k++) {
    snprintf(decks[k], sizeof decks[k], "%s/%s.ini", meshes, FM_CASES[k]);
    fm_outset_input(co.os, decks[k], "--meshes deck");
  }
  if (plot_mat)
    id_mat = fm_outset_output(co.os, plot_mat, "--plot-materials");
  if (fm_cli_outputs_check(&co, &err))
    goto fail;
  fm_cli_progress pg;
  fm_cli_progress_init(&pg, "validate");
  if (fm_validate(meshes, ref, &v, &err))
    goto fail;
  const char *fig = co.plot ? fm_cli_plot_file(&co, &err) : NULL;
  if (co.plot && (!fig || fm_plot_chi(v, fig, &err)))
    goto fail;
  const char *figm = plot_mat ? fm_outset_file(co.os, id_mat, &err) : NULL;
  if (plot_mat && (!figm || fm_plot_materials(v, figm, &err)))
    goto fail;
  text = fm_render_validation(v, (fm_format)co.format);
  if (!text) {
    fm_fail(&err, FM_ESYS, "out of memory rendering the result");
    goto fail;
  }
  rc = fm_cli_emit(&co, text);
  if (!rc && v->failures) {
    fprintf(stderr, "flexmodal: %d computed value%s outside the paper's printed precision\n",
            v->failures, v->failures == 1 ? "" : "s");
    rc = FM_ENUM;
  }
  goto done;
fail:
  rc = fm_cli_report(&err);
done:
  free(text);
  fm_validation_free(v);
  fm_outset_free(co.os);
  return rc;
}

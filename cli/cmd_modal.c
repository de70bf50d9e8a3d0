/* cmd_modal.c -- `flexmodal modal [DECK] [options]`. */
#include "fm_cli.h"
#include "fm_exact.h"
#include "fm_io.h"
#include "fm_linkio.h"
#include "fm_run.h"

#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void help(void) {
  puts("usage: flexmodal modal [DECK] [options]\n"
       "\n"
       "Natural frequencies of the link in DECK (INI; default: the bundled Table 1\n"
       "steel link with cables) from the FE model, beside the exact roots of the\n"
       "frequency determinant, with their relative difference.  DECK '-' reads stdin.\n"
       "\n"
       "options (override the deck):\n"
       "  --modes N          number of modes                  [analysis] modes\n"
       "  --elements N       Hermite elements along the link  [mesh] elements\n"
       "  --no-cable         ignore the [cable] section\n"
       "  --tol REL          accepted |FE - analytic|/analytic  [analysis] tolerance\n"
       "  --solver KIND      auto, dense or sparse            [analysis] solver\n"
       "  --format FMT       text (default), json or csv\n"
       "  -o, --output FILE  write there instead of stdout (all outputs land together or none)\n"
       "  --relax            report failed numerical checks but exit 0\n"
       "  --max-iter N       cap on refinement sweeps per mesh (default 50)\n"
       "  --lanczos-restarts N  cap on ARPACK restarts (default 300)\n"
       "  --residual-max X   largest accepted scaled residual (default 100)\n"
       "  -h, --help         this help\n"
       "\n"
       "exit status: 0 ok, 1 internal/I/O error, 2 bad input, 3 a numerical check\n"
       "failed (FE and analytic differ beyond --tol, solver not converged, residual).");
}

/* A deck beyond the paper's model: the extended link's FE model beside the
 * exact dynamic-stiffness frequencies (fm_run_link). */
static int run_extended(fm_deck *deck, fm_outset *os, int id, fm_format fmt, long modes,
                        long elements, int nocable, double tol, int relax, int solver_given,
                        fm_error *err) {
  fm_link l = deck->link;
  int nm = modes ? (int)modes : deck->model.modes;
  if (elements)
    for (int s = 0; s < l.nseg; s++)
      l.seg[s].elements = elements;
  if (nocable) {
    l.has_cable = 0;
    l.t0 = 0.0;
  }
  double tl = tol > 0.0 ? tol : deck->model.tol;
  fm_link_result *r = NULL;
  double *rigid_hz = NULL;
  char *text = NULL;
  int rc = FM_OK;
  if (fm_run_link(&l, nm, &r, err)) {
    fm_deck_locate(deck, err); /* a buckling refusal at the pretension key */
    goto fail;
  }
  if (solver_given && r->nwarn < FM_LINK_MAX_WARN)
    snprintf(r->warn[r->nwarn++], sizeof r->warn[0],
             "--solver/[analysis] solver applies to the paper's model only; this deck used %s",
             r->method);
  int axial = 0;
  for (int s = 0; s < l.nseg; s++)
    axial |= !isinf(l.seg[s].ea);
  if (axial && fm_link_axial(&l)) { /* the difference the real EA makes */
    fm_link rl = l;
    for (int s = 0; s < rl.nseg; s++)
      rl.seg[s].ea = INFINITY;
    double *om = malloc((size_t)nm * sizeof(double));
    rigid_hz = malloc((size_t)nm * sizeof(double));
    int nr = 0;
    if (!om || !rigid_hz) {
      free(om);
      fm_fail(err, FM_ESYS, "out of memory");
      goto fail;
    }
    fm_error e2 = {0};
    if (fm_exact_modes(&rl, nm, om, &nr, &e2)) {
      free(rigid_hz);
      rigid_hz = NULL;
    } else
      for (int j = 0; j < nm; j++)
        rigid_hz[j] = om[j] / (2.0 * FM_PI);
    free(om);
  }
  text = fm_render_link(r, &l, deck->path, rigid_hz, tl, fmt);
  if (!text) {
    fm_fail(err, FM_ESYS, "out of memory rendering the result");
    goto fail;
  }
  if (fm_outset_text(os, id, text, err) || fm_outset_commit(os, err))
    goto fail;
  for (int i = 0; i < r->nwarn; i++)
    fprintf(stderr, "flexmodal: warning: %s\n", r->warn[i]);
  if (!(r->checks_ok && r->max_rel_diff <= tl)) {
    fprintf(stderr, "flexmodal: %s\n",
            relax ? "numerical checks failed (--relax: exit 0)" : "numerical checks failed");
    rc = relax ? FM_OK : FM_ENUM;
  }
  goto done;
fail:
  rc = fm_cli_report(err);
done:
  free(text);
  free(rigid_hz);
  fm_link_result_free(r);
  return rc;
}

int fm_cmd_modal(int argc, char **argv) {
  enum {
    O_MODES = 256, O_ELEMENTS, O_NOCABLE, O_TOL, O_SOLVER, O_FORMAT, O_RELAX, O_MAXIT,
    O_RESTARTS, O_RESID
  };
  static const struct option opts[] = {
      {"modes", required_argument, 0, O_MODES},   {"elements", required_argument, 0, O_ELEMENTS},
      {"no-cable", no_argument, 0, O_NOCABLE},    {"tol", required_argument, 0, O_TOL},
      {"solver", required_argument, 0, O_SOLVER}, {"format", required_argument, 0, O_FORMAT},
      {"output", required_argument, 0, 'o'},      {"relax", no_argument, 0, O_RELAX},
      {"max-iter", required_argument, 0, O_MAXIT}, {"lanczos-restarts", required_argument, 0, O_RESTARTS},
      {"residual-max", required_argument, 0, O_RESID},
      {"help", no_argument, 0, 'h'},              {0, 0, 0, 0}};
  long modes = 0, elements = 0, maxit = -1, restarts = -1;
  double tol = 0.0, resid_max = 0.0;
  int nocable = 0, relax = 0, c;
  const char *solver = NULL, *output = NULL;
  fm_format fmt = FM_FMT_TEXT;
  optind = 1;
  opterr = 0;
  while ((c = getopt_long(argc, argv, ":ho:", opts, NULL)) != -1) {
    switch (c) {
    case O_MODES:
      if (!fm_cli_long("modal", "--modes", optarg, 1, 100000, &modes))
        return FM_EINPUT;
      break;
    case O_ELEMENTS:
      if (!fm_cli_long("modal", "--elements", optarg, 1, FM_MAX_ELEMENTS, &elements))
        return FM_EINPUT;
      break;
    case O_NOCABLE:
      nocable = 1;
      break;
    case O_TOL:
      if (!fm_cli_pos("modal", "--tol", optarg, &tol))
        return FM_EINPUT;
      break;
    case O_SOLVER:
      solver = optarg;
      if (strcmp(solver, "auto") && strcmp(solver, "dense") && strcmp(solver, "sparse")) {
        fprintf(stderr, "flexmodal modal: --solver expects auto, dense or sparse, got '%s'\n",
                fm_quote((char[FM_QUOTE_SIZE]){0}, FM_QUOTE_SIZE, solver));
        return FM_EINPUT;
      }
      break;
    case O_FORMAT:
      if (!strcmp(optarg, "text"))
        fmt = FM_FMT_TEXT;
      else if (!strcmp(optarg, "json"))
        fmt = FM_FMT_JSON;
      else if (!strcmp(optarg, "csv"))
        fmt = FM_FMT_CSV;
      else {
        fprintf(stderr, "flexmodal modal: --format expects text, json or csv, got '%s'\n",
                fm_quote((char[FM_QUOTE_SIZE]){0}, FM_QUOTE_SIZE, optarg));
        return FM_EINPUT;
      }
      break;
    case 'o':
      output = optarg;
      if (!output[0]) {
        fputs("flexmodal modal: -o/--output needs a file name\n", stderr);
        return FM_EINPUT;
      }
      break;
    case O_RELAX:
      relax = 1;
      break;
    case O_MAXIT:
      if (!fm_cli_long("modal", "--max-iter", optarg, 0, 100000, &maxit))
        return FM_EINPUT;
      break;
    case O_RESTARTS:
      if (!fm_cli_long("modal", "--lanczos-restarts", optarg, 1, 100000, &restarts))
        return FM_EINPUT;
      break;
    case O_RESID:
      if (!fm_cli_pos("modal", "--residual-max", optarg, &resid_max))
        return FM_EINPUT;
      break;
    default:
      return fm_cli_opt_tail("modal", c, argv, optind, help);
    }
  }
  if (argc - optind > 1) {
    fprintf(stderr, "flexmodal modal: one deck at most, got '%s' and '%s'\n",
            fm_quote((char[FM_QUOTE_SIZE]){0}, FM_QUOTE_SIZE, argv[optind]),
            fm_quote((char[FM_QUOTE_SIZE]){0}, FM_QUOTE_SIZE, argv[optind + 1]));
    return FM_EINPUT;
  }
  const char *path = optind < argc ? argv[optind] : fm_cli_default_deck();

  fm_error err = {0};
  fm_deck *deck = calloc(1, sizeof *deck);
  fm_modal_result *res = NULL;
  char *text = NULL;
  int rc = FM_OK;
  fm_outset *os = fm_outset_new();
  fm_outset_input(os, path, "deck");
  int id = fm_outset_output(os, output, "-o");
  if (!deck) {
    fm_fail(&err, FM_ESYS, "out of memory");
    goto fail;
  }
  if (fm_deck_read(path, deck, &err) || fm_outset_check(os, &err))
    goto fail;
  fm_cli_deck_label(deck, optind >= argc);
  if (deck->extended) {
    rc = run_extended(deck, os, id, fmt, modes, elements, nocable, tol, relax,
                      solver != NULL, &err);
    goto done;
  }
  fm_model m = deck->model;
  if (modes)
    m.modes = (int)modes;
  if (elements)
    m.elements = elements;
  if (nocable)
    m.has_cable = 0;
  if (tol > 0.0)
    m.tol = tol;
  if (!solver && deck->solver[0])
    solver = deck->solver;
  fm_solve_opts so = fm_solve_opts_default(m.modes);
  if (maxit >= 0)
    so.maxit = (int)maxit;
  if (restarts > 0)
    so.lanczos_maxit = (int)restarts;
  if (resid_max > 0.0)
    so.resid_max = resid_max;
  if (solver && !strcmp(solver, "dense"))
    so.solver = FM_SOLVER_DENSE;
  else if (solver && !strcmp(solver, "sparse"))
    so.solver = FM_SOLVER_SPARSE;
  if (fm_run_modal(&m, &so, &res, &err))
    goto fail;
  text = fm_render_modal(res, deck, fmt);
  if (!text) {
    fm_fail(&err, FM_ESYS, "out of memory rendering the result");
    goto fail;
  }
  if (fm_outset_text(os, id, text, &err) || fm_outset_commit(os, &err))
    goto fail;
  for (int i = 0; i < res->nwarn; i++)
    fprintf(stderr, "flexmodal: warning: %s\n", res->warn[i]);
  if (!(res->tol_ok && res->checks_ok)) {
    fprintf(stderr, "flexmodal: %s\n",
            relax ? "numerical checks failed (--relax: exit 0)" : "numerical checks failed");
    rc = relax ? FM_OK : FM_ENUM;
  }
  goto done;
fail:
  rc = fm_cli_report(&err);
done:
  free(text);
  fm_modal_result_free(res);
  free(deck);
  fm_outset_free(os);
  return rc;
}

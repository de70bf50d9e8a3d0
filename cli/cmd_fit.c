/* cmd_fit.c -- `flexmodal fit DECK --measured F1,...`: link unknowns from measured
 * natural frequencies. */
#include "fm_cli.h"
#include "fm_gapio.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void help(void) {
  puts(
      "usage: flexmodal fit [DECK] --measured F1[,F2...] [--modes I1[,I2...]]\n"
      "                     --param NAME[:LO:HI] [--param ...] [--sigma REL]\n"
      "                     [--restarts N] [--search-elements N]\n"
      "                     [--format text|json|csv] [-o FILE]\n"
      "\n"
      "Estimate unknowns of the deck's link from measured natural frequencies (Hz) by\n"
      "bounded least squares (Levenberg-Marquardt, several starts).  Residuals are\n"
      "(f_model - f_meas) / (sigma f_meas).  The report gives the estimates, their\n"
      "standard errors (a posteriori, scaled by the residual, and a priori from sigma),\n"
      "correlations, the residual per mode, active bounds, and flags a problem that is\n"
      "not identifiable (fewer measurements than unknowns, or cond(J^T J) > 1e12).\n"
      "\n"
      "  --measured F,...  measured frequencies, Hz (> 0)\n"
      "  --modes I,...     their mode numbers (default 1, 2, ...; as many as --measured)\n"
      "  --param NAME[:LO:HI]  an unknown and its bounds (default bounds in brackets):\n"
      "                    t0 cable pre-tension, N [0, 0.999 of the critical one]\n"
      "                    kt hub stiffness, N m/rad [0.1, 1e5] (log)\n"
      "                    jm hub inertia, kg m^2 [1e-6, 1e-2] (log)\n"
      "                    ex, ey payload offset, m [-0.05, 0.05], [0, 0.05]\n"
      "                    mp payload mass, kg [0, 10 mp]   jp payload inertia, kg m^2 [0, 10 Jp]\n"
      "                    k cable stiffness, N/m [k/100, 100 k] (log)\n"
      "                    ei_scale factor on every segment's EI [0.25, 4]\n"
      "                    The deck's values are the first start (a clamped hub's kt\n"
      "                    starts at its upper bound).\n"
      "  --sigma REL       relative measurement error (default 0.01)\n"
      "  --restarts N      starts besides the deck's values (default 8)\n"
      "  --search-elements N  mesh of the search (default 24; the final values always\n"
      "                    use the deck's mesh)\n"
      "\n"
      "exit status: 0 ok, 1 internal/I/O error, 2 bad input, 3 not identifiable or a\n"
      "numerical failure.");
}

/* Comma-separated numbers into v (at most max); 0 with a message on error. */
static int parse_list(const char *opt, const char *arg, int whole, double *v, int max, int *n) {
  char buf[1024];
  snprintf(buf, sizeof buf, "%s", arg);
  *n = 0;
  char *save = NULL;
  for (char *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
    double x = 0.0;
    int ok = !fm_parse_number(tok, &x) && x > 0.0;
    if (whole)
      ok = ok && x == floor(x) && x <= 512;
    if (!ok) {
      char q[FM_QUOTE_SIZE];
      fprintf(stderr, "flexmodal fit: %s expects %s, got '%s'\n", opt,
              whole ? "mode numbers 1..512" : "frequencies > 0 in Hz", fm_quote(q, sizeof q, tok));
      return 0;
    }
    if (*n == max) {
      fprintf(stderr, "flexmodal fit: %s: at most %d values\n", opt, max);
      return 0;
    }
    v[(*n)++] = x;
  }
  if (*n == 0) {
    fprintf(stderr, "flexmodal fit: %s needs at least one value\n", opt);
    return 0;
  }
  return 1;
}

/* NAME or NAME:LO:HI into the problem; 0 with a message on error. */
static int parse_param(const char *arg, fm_fit_problem *p) {
  char name[64];
  const char *colon = strchr(arg, ':');
  size_t len = colon ? (size_t)(colon - arg) : strlen(arg);
  fm_error err = {0};
  fm_fit_param q;
  snprintf(name, sizeof name, "%.*s", (int)(len < sizeof name ? len : sizeof name - 1), arg);
  if (fm_fit_param_parse(name, &q, &err)) {
    fprintf(stderr, "flexmodal fit: --param: %s\n", err.msg);
    return 0;
  }
  for (int j = 0; j < p->npar; j++)
    if (p->par[j] == q) {
      char qn[FM_QUOTE_SIZE];
      fprintf(stderr, "flexmodal fit: --param %s given twice\n", fm_quote(qn, sizeof qn, name));
      return 0;
    }
  if (colon) {
    char lo_s[64] = "", hi_s[64] = "", qa[FM_QUOTE_SIZE];
    const char *c2 = strchr(colon + 1, ':');
    double lo = 0.0, hi = 0.0;
    if (c2 && (size_t)(c2 - colon) <= sizeof lo_s && strlen(c2 + 1) < sizeof hi_s) {
      snprintf(lo_s, sizeof lo_s, "%.*s", (int)(c2 - colon - 1), colon + 1);
      snprintf(hi_s, sizeof hi_s, "%s", c2 + 1);
    }
    if (!c2 || fm_parse_number(lo_s, &lo) || fm_parse_number(hi_s, &hi)) {
      fprintf(stderr, "flexmodal fit: --param expects NAME or NAME:LO:HI, got '%s'\n",
              fm_quote(qa, sizeof qa, arg));
      return 0;
    }
    if (!(lo < hi)) {
      fprintf(stderr, "flexmodal fit: --param %s: bounds %g:%g, need lo < hi\n", name, lo, hi);
      return 0;
    }
    p->lo[q] = lo;
    p->hi[q] = hi;
  }
  p->par[p->npar++] = q;
  return 1;
}

int fm_cmd_fit(int argc, char **argv) {
  enum { O_MEAS = 256, O_MODES, O_PARAM, O_SIGMA, O_RESTARTS, O_SEARCH };
  static const struct option opts[] = {{"measured", required_argument, 0, O_MEAS},
                                       {"modes", required_argument, 0, O_MODES},
                                       {"param", required_argument, 0, O_PARAM},
                                       {"sigma", required_argument, 0, O_SIGMA},
                                       {"restarts", required_argument, 0, O_RESTARTS},
                                       {"search-elements", required_argument, 0, O_SEARCH},
                                       {"format", required_argument, 0, 'f'},
                                       {"output", required_argument, 0, 'o'},
                                       {"help", no_argument, 0, 'h'},
                                       {0, 0, 0, 0}};
  fm_cli_common co = {0};
  fm_fit_problem p = fm_fit_problem_default();
  double meas[FM_FIT_MAX_MEAS], modes[FM_FIT_MAX_MEAS];
  int nmeas = 0, nmodes = 0, c;
  long restarts = 8, search = 0;
  optind = 1;
  opterr = 0;
  while ((c = getopt_long(argc, argv, ":ho:", opts, NULL)) != -1) {
    int h = fm_cli_common_opt("fit", c, optarg, &co);
    if (h < 0)
      return FM_EINPUT;
    if (h)
      continue;
    switch (c) {
    case O_MEAS:
      if (!parse_list("--measured", optarg, 0, meas, FM_FIT_MAX_MEAS, &nmeas))
        return FM_EINPUT;
      break;
    case O_MODES:
      if (!parse_list("--modes", optarg, 1, modes, FM_FIT_MAX_MEAS, &nmodes))
        return FM_EINPUT;
      break;
    case O_PARAM:
      if (p.npar == FM_FIT_NPARAM) {
        fprintf(stderr, "flexmodal fit: at most %d --param\n", FM_FIT_NPARAM);
        return FM_EINPUT;
      }
      if (!parse_param(optarg, &p))
        return FM_EINPUT;
      break;
    case O_SIGMA:
      if (!fm_cli_pos("fit", "--sigma", optarg, &p.sigma))
        return FM_EINPUT;
      break;
    case O_RESTARTS:
      if (!fm_cli_long("fit", "--restarts", optarg, 0, 1000, &restarts))
        return FM_EINPUT;
      break;
    case O_SEARCH:
      if (!fm_cli_long("fit", "--search-elements", optarg, 1, 100000, &search))
        return FM_EINPUT;
      break;
    default:
      return fm_cli_opt_tail("fit", c, argv, optind, help);
    }
  }
  if (!fm_cli_deck_arg("fit", argc, argv, optind, &co))
    return FM_EINPUT;
  if (!nmeas) {
    fputs("flexmodal fit: --measured is required (measured frequencies in Hz)\n", stderr);
    return FM_EINPUT;
  }
  if (!p.npar) {
    fputs("flexmodal fit: --param is required (t0, kt, jm, ex, ey, mp, jp, k, ei_scale)\n", stderr);
    return FM_EINPUT;
  }
  if (nmodes && nmodes != nmeas) {
    fprintf(stderr,
            "flexmodal fit: %s --modes (%d) than --measured (%d): give one mode "
            "number per measured frequency\n",
            nmodes > nmeas ? "more" : "fewer", nmodes, nmeas);
    return FM_EINPUT;
  }
  p.nmeas = nmeas;
  for (int i = 0; i < nmeas; i++) {
    p.meas_hz[i] = meas[i];
    p.mode[i] = nmodes ? (int)modes[i] : i + 1;
    for (int k = 0; k < i; k++)
      if (p.mode[k] == p.mode[i]) {
        fprintf(stderr, "flexmodal fit: --modes: mode %d given twice\n", p.mode[i]);
        return FM_EINPUT;
      }
  }
  p.restarts = (int)restarts;
  p.search_elements = search;
  fm_error err = {0};
  fm_deck deck;
  fm_fit_result *r = malloc(sizeof *r);
  char *text = NULL;
  int rc = FM_OK;
  if (!r) {
    fm_fail(&err, FM_ESYS, "out of memory");
    goto fail;
  }
  fm_cli_outset(&co);
  if (fm_deck_read(co.deck, &deck, &err))
    goto fail;
  fm_cli_deck_label(&deck, co.bundled);
  if (fm_cli_outputs_check(&co, &err) || fm_fit_link(&deck.link, &p, r, &err))
    goto fail;
  text = fm_render_fit(r, deck.path, (fm_format)co.format);
  if (!text) {
    fm_fail(&err, FM_ESYS, "out of memory rendering the result");
    goto fail;
  }
  rc = fm_cli_emit(&co, text);
  for (int i = 0; i < r->nwarn; i++)
    fprintf(stderr, "flexmodal: warning: %s\n", r->warn[i]);
  if (!rc && !r->identifiable) {
    fprintf(stderr, "flexmodal fit: not identifiable: %s\n", r->why);
    rc = FM_ENUM;
  }
  goto done;
fail:
  rc = fm_cli_report(&err);
done:
  free(text);
  free(r);
  fm_outset_free(co.os);
  return rc;
}

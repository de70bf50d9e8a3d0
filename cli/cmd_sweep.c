/* cmd_sweep.c -- `flexmodal sweep [DECK] --param P`: parameter sweeps. */
#include "fm_cli.h"
#include "fm_studyio.h"

#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void help(void) {
  puts("usage: flexmodal sweep [DECK] --param P[,P...] [--from A --to B] [--steps N] [--log]\n"
       "                       [--modes K] [--format text|json|csv] [--plot FILE] [-o FILE]\n"
       "\n"
       "The first K frequencies (FE, with the determinant's beside them in JSON and CSV)\n"
       "as one parameter is swept and the others stay at the deck's values.  P is one\n"
       "of Eq. 39's non-dimensional parameters Mp, Gamma_p, K (K moves the cable k) or\n"
       "a physical input mp [kg], Jp [kg m^2], k [N/m], D [m], EI [N m^2], rho [kg/m],\n"
       "L [m].  Several parameters, comma-separated, give one panel each (the paper's\n"
       "Fig. 12: --param Mp,Gamma_p,K).\n"
       "\n"
       "  --from A --to B  range (default: Mp and Gamma_p 0..2, K 0..10000, a physical\n"
       "                   input half to twice the deck's value); one parameter only\n"
       "  --steps N        values (default 21)   --log  geometric spacing (A > 0)\n"
       "  --modes K        modes (default 3)\n"
       "\n"
       "exit status: 0 ok, 1 internal/I/O error, 2 bad input.");
}

static void default_range(const fm_model *m, fm_param p, double *a, double *b) {
  switch (p) {
  case FM_P_MP:
  case FM_P_GAMMA:
    *a = 0.0, *b = 2.0;
    break;
  case FM_P_K:
    *a = 0.0, *b = 10000.0;
    break;
  default: {
    double v = fm_param_get(m, p);
    *a = 0.5 * v, *b = 2.0 * v;
  }
  }
}

int fm_cmd_sweep(int argc, char **argv) {
  enum { O_PARAM = 256, O_FROM, O_TO, O_STEPS, O_LOG };
  static const struct option opts[] = {
      {"param", required_argument, 0, O_PARAM}, {"from", required_argument, 0, O_FROM},
      {"to", required_argument, 0, O_TO},       {"steps", required_argument, 0, O_STEPS},
      {"log", no_argument, 0, O_LOG},           {"modes", required_argument, 0, 'm'},
      {"format", required_argument, 0, 'f'},    {"plot", required_argument, 0, 'p'},
      {"output", required_argument, 0, 'o'},    {"help", no_argument, 0, 'h'},
      {0, 0, 0, 0}};
  fm_cli_common co = {0};
  char *params = NULL;
  double from = NAN, to = NAN;
  long steps = 21;
  int logsp = 0, c;
  optind = 1;
  opterr = 0;
  while ((c = getopt_long(argc, argv, ":ho:", opts, NULL)) != -1) {
    int h = fm_cli_common_opt("sweep", c, optarg, &co);
    if (h < 0)
      return FM_EINPUT;
    if (h)
      continue;
    switch (c) {
    case O_PARAM:
      params = optarg;
      break;
    case O_FROM:
    case O_TO: {
      double v;
      if (!fm_cli_number("sweep", c == O_FROM ? "--from" : "--to", optarg, -INFINITY, INFINITY,
                         "a number", &v))
        return FM_EINPUT;
      *(c == O_FROM ? &from : &to) = v;
      break;
    }
    case O_STEPS:
      if (!fm_cli_long("sweep", "--steps", optarg, 2, 10000, &steps))
        return FM_EINPUT;
      break;
    case O_LOG:
      logsp = 1;
      break;
    default:
      return fm_cli_opt_tail("sweep", c, argv, optind, help);
    }
  }
  if (!fm_cli_deck_arg("sweep", argc, argv, optind, &co))
    return FM_EINPUT;
  if (!params) {
    fputs("flexmodal sweep: --param is required (Mp, Gamma_p, K, mp, Jp, k, D, EI, rho, L)\n",
          stderr);
    return FM_EINPUT;
  }
  fm_error err = {0};
  fm_param list[FM_NPARAM];
  int np = 0;
  char buf[256];
  if (strlen(params) >= sizeof buf) {
    fprintf(stderr, "flexmodal sweep: --param is longer than %zu characters\n", sizeof buf - 1);
    return FM_EINPUT;
  }
  snprintf(buf, sizeof buf, "%s", params);
  /* every comma-separated name must be there: "Mp,", ",K", "Mp,,K" and "," are
   * refused rather than read as fewer parameters (or none, an empty sweep) */
  for (char *tok = buf, *next; tok; tok = next) {
    next = strchr(tok, ',');
    if (next)
      *next++ = '\0';
    if (!*tok) {
      fprintf(stderr,
              "flexmodal sweep: --param '%s' has an empty name; expected P[,P...] with P one "
              "of Mp, Gamma_p, K, mp, Jp, k, D, EI, rho, L\n",
              params);
      return FM_EINPUT;
    }
    if (np == FM_NPARAM || fm_param_parse(tok, &list[np], &err)) {
      if (!err.status)
        fm_fail(&err, FM_EINPUT, "too many parameters");
      fprintf(stderr, "flexmodal sweep: %s\n", err.msg);
      return FM_EINPUT;
    }
    np++;
  }
  if (np > 1 && (isfinite(from) || isfinite(to))) {
    fputs("flexmodal sweep: --from/--to need a single --param\n", stderr);
    return FM_EINPUT;
  }
  if (isfinite(from) != isfinite(to)) {
    fputs("flexmodal sweep: give both --from and --to\n", stderr);
    return FM_EINPUT;
  }
  fm_deck deck;
  fm_sweep_data sw[FM_NPARAM];
  memset(sw, 0, sizeof sw);
  char *text = NULL;
  int rc = FM_OK, k = co.modes ? (int)co.modes : 3;
  fm_cli_outset(&co);
  if (fm_deck_read(co.deck, &deck, &err) || fm_deck_paper_only(&deck, "sweep", 0, &err) ||
      fm_cli_outputs_check(&co, &err))
    goto fail;
  fm_cli_deck_label(&deck, co.bundled);
  fm_cli_progress pg;
  fm_cli_progress_init(&pg, "sweep");
  for (int q = 0; q < np; q++) {
    double a = from, b = to;
    if (!isfinite(a))
      default_range(&deck.model, list[q], &a, &b);
    if (!(b > a) || (logsp && !(a > 0))) {
      fm_fail(&err, FM_EINPUT, "%s: bad range %g .. %g%s", fm_param_name(list[q]), a, b,
              logsp ? " (--log needs 0 < from < to)" : " (from < to)");
      goto fail;
    }
    fm_sweep_data *s = &sw[q];
    s->param = list[q];
    s->nv = (int)steps;
    s->nmodes = k;
    s->values = malloc((size_t)steps * sizeof *s->values);
    s->fe_hz = malloc((size_t)steps * (size_t)k * sizeof *s->fe_hz);
    s->an_hz = malloc((size_t)steps * (size_t)k * sizeof *s->an_hz);
    if (!s->values || !s->fe_hz || !s->an_hz) {
      fm_fail(&err, FM_ESYS, "out of memory");
      goto fail;
    }
    for (int i = 0; i < s->nv; i++) {
      double t = (double)i / (double)(s->nv - 1);
      s->values[i] = logsp ? a * pow(b / a, t) : a + (b - a) * t;
    }
    if (fm_sweep(&deck.model, s->param, s->values, s->nv, k, fm_cli_progress_cb, &pg, s->fe_hz,
                 s->an_hz, &err))
      goto fail;
  }
  fm_cli_progress_end(&pg);
  const char *fig = co.plot ? fm_cli_plot_file(&co, &err) : NULL;
  if (co.plot && (!fig || fm_plot_sweep(sw, np, fig, &err)))
    goto fail;
  text = fm_render_sweep(sw, np, deck.path, (fm_format)co.format);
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
  for (int q = 0; q < np; q++) {
    free(sw[q].values);
    free(sw[q].fe_hz);
    free(sw[q].an_hz);
  }
  fm_outset_free(co.os);
  return rc;
}

/* cmd_statespace.c -- `flexmodal statespace [DECK]`: the link as a plant. */
#include "fm_cli.h"
#include "fm_plantio.h"

#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define Q(s) fm_quote((char[FM_QUOTE_SIZE]){0}, FM_QUOTE_SIZE, (s) ? (s) : "")

static void help(void) {
  puts("usage: flexmodal statespace [DECK] --input I --output O[,O2...] [options]\n"
       "\n"
       "A reduced-order plant (A, B, C, D) of the link in DECK from its mass-normalised\n"
       "modes, for control design: per elastic mode the states (omega eta, eta'), per\n"
       "rigid mode (eta, eta'), with modal damping and a static correction for the\n"
       "truncated modes (D = the residual flexibility, so that the static gain equals\n"
       "the full model's; for a free hub the elastic compliance with inertia relief).\n"
       "\n"
       "Settings, from the deck's [hub]:\n"
       "  free or compliant (kt, jm)  torque-driven: --input hub_torque (N m) or tip_force\n"
       "  clamped                     motion-driven (the paper's Section 4): --input\n"
       "                              hub_acceleration (rad/s^2, the hub frame's load\n"
       "                              -M r a) or tip_force (N)\n"
       "Outputs: hub_angle (rad), hub_rate (rad/s) and tip_position (m, L theta_0 + w(L))\n"
       "of a hub that turns; tip_deflection (m, w(L) in the hub frame), tip_acceleration\n"
       "(m/s^2, absolute), root_moment (N m, EI w''(0+) of the first element),\n"
       "cable_tension (N, with a [cable]: the tension change of the cable anchored at\n"
       "+D on the hub's bar, linearised, k (L u_L - D w_L + D L theta_0) / sqrt(L^2 +\n"
       "D^2): it tightens as the tip moves toward -y; with t0 = 0 the +D cable alone\n"
       "is taut in the linear model, negative: slack), point[i].deflection (m, the\n"
       "deck's point i from 1, in the hub frame).\n"
       "\n"
       "options:\n"
       "  --input I                 hub_torque, hub_acceleration or tip_force\n"
       "  --output O[,O2...]        the outputs, in this order (at most 16)\n"
       "  --modes N                 kept modes, the rigid one included ([analysis] modes)\n"
       "  --zeta Z | Z1,Z2,...      modal damping ratios: one for all, or one per kept\n"
       "                            mode (a rigid mode's is 0) (default: the deck's\n"
       "                            [damping]: ratio, and Rayleigh alpha_m, beta_k as\n"
       "                            zeta_i = alpha_m / (2 w_i) + beta_k w_i / 2, a rigid\n"
       "                            mode's rate damped by alpha_m; else 0)\n"
       "  --no-static-correction    D without the truncated modes (to compare)\n"
       "  --elements N              elements of every segment\n"
       "  --format FMT              json (default) or csv\n"
       "  -o FILE                   write there instead of stdout\n"
       "  --mat FILE.mat            also write a MATLAB/Octave MAT-file (v5): A, B, C, D,\n"
       "                            hz, zeta, dc_gain, state_names, output_names, input_name\n"
       "  --relax                   report failed numerical checks but exit 0\n"
       "\n"
       "stderr reports the static gains: the reduced model's error against the full\n"
       "model's with the correction and without it.\n"
       "\n"
       "exit status: 0 ok, 1 internal/I/O error, 2 bad input (an unknown input or output,\n"
       "an output the hub configuration has not), 3 a numerical check of the modes failed\n"
       "(as for modal: FE against exact beyond [analysis] tolerance, solver, Sturm); the\n"
       "plant is still written.");
}

/* Split a comma list of output names into o. 0 on a bad name (printed). */
static int parse_outputs(const char *arg, fm_plant_opts *o) {
  char buf[1024];
  if (strlen(arg) >= sizeof buf) {
    fprintf(stderr, "flexmodal statespace: --output is too long\n");
    return 0;
  }
  strcpy(buf, arg);
  o->nout = 0;
  for (char *save = NULL, *t = strtok_r(buf, ",", &save); t; t = strtok_r(NULL, ",", &save)) {
    if (o->nout == FM_PLANT_MAX_OUT) {
      fprintf(stderr, "flexmodal statespace: --output takes at most %d names\n", FM_PLANT_MAX_OUT);
      return 0;
    }
    if (!fm_plant_output_parse(t, &o->out[o->nout])) {
      fprintf(stderr,
              "flexmodal statespace: --output expects hub_angle, hub_rate, tip_deflection, "
              "tip_position, tip_acceleration, root_moment, cable_tension or "
              "point[i].deflection, got '%s'\n",
              Q(t));
      return 0;
    }
    o->nout++;
  }
  if (!o->nout) {
    fprintf(stderr, "flexmodal statespace: --output needs at least one name\n");
    return 0;
  }
  return 1;
}

static int parse_zeta(const char *arg, fm_plant_opts *o) {
  char buf[16384];
  if (strlen(arg) >= sizeof buf) {
    fprintf(stderr, "flexmodal statespace: --zeta is too long\n");
    return 0;
  }
  strcpy(buf, arg);
  o->nzeta = 0;
  for (char *save = NULL, *t = strtok_r(buf, ",", &save); t; t = strtok_r(NULL, ",", &save)) {
    if (o->nzeta == FM_PLANT_MAX_ZETA) {
      fprintf(stderr, "flexmodal statespace: --zeta takes at most %d ratios\n", FM_PLANT_MAX_ZETA);
      return 0;
    }
    if (!fm_cli_number("statespace", "--zeta", t, 0.0, 10.0, "damping ratios in [0, 10]",
                       &o->zeta[o->nzeta]))
      return 0;
    o->nzeta++;
  }
  if (!o->nzeta) {
    fprintf(stderr, "flexmodal statespace: --zeta needs a ratio\n");
    return 0;
  }
  return 1;
}

int fm_cmd_statespace(int argc, char **argv) {
  enum { O_INPUT = 256, O_OUTPUT, O_ZETA, O_NOSC, O_ELEMENTS, O_MAT, O_RELAX };
  static const struct option opts[] = {{"input", required_argument, 0, O_INPUT},
                                       {"output", required_argument, 0, O_OUTPUT},
                                       {"modes", required_argument, 0, 'm'},
                                       {"zeta", required_argument, 0, O_ZETA},
                                       {"no-static-correction", no_argument, 0, O_NOSC},
                                       {"elements", required_argument, 0, O_ELEMENTS},
                                       {"format", required_argument, 0, 'f'},
                                       {"mat", required_argument, 0, O_MAT},
                                       {"relax", no_argument, 0, O_RELAX},
                                       {"help", no_argument, 0, 'h'},
                                       {0, 0, 0, 0}};
  fm_cli_common co = {0};
  co.format = FM_FMT_JSON;
  static fm_plant_opts po; /* large (the zeta list) */
  fm_plant_opts_init(&po, FM_IN_HUB_TORQUE, 0);
  int have_input = 0, relax = 0, zeta_given = 0, c;
  long elements = 0;
  const char *mat = NULL;
  optind = 1;
  opterr = 0;
  while ((c = getopt_long(argc, argv, ":ho:", opts, NULL)) != -1) {
    int h = fm_cli_common_opt("statespace", c, optarg, &co);
    if (h < 0)
      return FM_EINPUT;
    if (h)
      continue;
    switch (c) {
    case O_INPUT:
      if (!fm_plant_input_parse(optarg, &po.input)) {
        fprintf(stderr,
                "flexmodal statespace: --input expects hub_torque, hub_acceleration or "
                "tip_force, got '%s'\n",
                Q(optarg));
        return FM_EINPUT;
      }
      have_input = 1;
      break;
    case O_OUTPUT:
      if (!parse_outputs(optarg, &po))
        return FM_EINPUT;
      break;
    case O_ZETA:
      if (!parse_zeta(optarg, &po))
        return FM_EINPUT;
      zeta_given = 1;
      break;
    case O_NOSC:
      po.static_correction = 0;
      break;
    case O_ELEMENTS:
      if (!fm_cli_long("statespace", "--elements", optarg, 1, FM_MAX_ELEMENTS, &elements))
        return FM_EINPUT;
      break;
    case O_MAT: {
      const char *dot = strrchr(optarg, '.');
      if (!dot || strcmp(dot, ".mat")) {
        fprintf(stderr, "flexmodal statespace: --mat expects a .mat file, got '%s'\n", Q(optarg));
        return FM_EINPUT;
      }
      mat = optarg;
      break;
    }
    case O_RELAX:
      relax = 1;
      break;
    default:
      return fm_cli_opt_tail("statespace", c, argv, optind, help);
    }
  }
  if (co.format == FM_FMT_TEXT) {
    fputs("flexmodal statespace: --format expects json or csv, got 'text'\n", stderr);
    return FM_EINPUT;
  }
  if (!have_input || !po.nout) {
    fprintf(stderr, "flexmodal statespace: %s is required (try 'flexmodal statespace --help')\n",
            have_input ? "--output" : "--input");
    return FM_EINPUT;
  }
  if (!fm_cli_deck_arg("statespace", argc, argv, optind, &co))
    return FM_EINPUT;
  fm_error err = {0};
  fm_deck deck;
  fm_plant *p = NULL;
  char *text = NULL;
  int rc = FM_OK, id_mat = -1;
  fm_cli_outset(&co);
  if (mat)
    id_mat = fm_outset_output(co.os, mat, "--mat");
  if (fm_deck_read(co.deck, &deck, &err) || fm_cli_outputs_check(&co, &err))
    goto fail;
  fm_cli_deck_label(&deck, co.bundled);
  fm_link l = fm_cli_plant_setup("statespace", &deck, &co, elements, zeta_given, 1, &po);
  if (fm_plant_new(&l, &po, &p, &err)) {
    fm_cli_plant_fail(&deck, &err);
    goto fail;
  }
  if (mat) {
    const char *tmp = fm_outset_file(co.os, id_mat, &err);
    if (!tmp || fm_plant_write_mat(p, tmp, &err))
      goto fail;
  }
  if (!(text = fm_render_plant(p, deck.path, (fm_format)co.format))) {
    fm_fail(&err, FM_ESYS, "out of memory rendering the plant");
    goto fail;
  }
  if ((rc = fm_cli_emit(&co, text)))
    goto done;
  for (int i = 0; i < p->run->nwarn; i++)
    fprintf(stderr, "flexmodal: warning: %s\n", p->run->warn[i]);
  fprintf(stderr,
          "flexmodal statespace: %d states (%d modes, highest %.6g Hz); static gain%s against "
          "the full model: max relative error %.3g %s, %.3g without the static correction\n",
          p->nx, p->nmodes, p->hz[p->nmodes - 1], p->nrigid ? " (elastic, inertia relief)" : "",
          p->dc_err,
          po.static_correction ? "with the correction" : "as written (--no-static-correction)",
          p->dc_err_uncorr);
  if (!p->checks_ok) {
    fprintf(stderr, "flexmodal: %s\n",
            relax ? "numerical checks failed (--relax: exit 0)" : "numerical checks failed");
    rc = relax ? FM_OK : FM_ENUM;
  }
  goto done;
fail:
  rc = fm_cli_report(&err);
done:
  free(text);
  fm_plant_free(p);
  fm_outset_free(co.os);
  return rc;
}

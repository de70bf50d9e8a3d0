/* cmd_simulate.c -- `flexmodal simulate [DECK]`: the hub move of Sect. 4. */
#include "fm_cli.h"
#include "fm_simio.h"

#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void help(void) {
  puts("usage: flexmodal simulate [DECK] [--t-end T] [--dt DT | --rtol R] [--out FILE.csv]\n"
       "                          [--plot FILE.png|.svg] [--format text|json|csv] [-o FILE]\n"
       "                          [--elements N] [--basis M] [--pretension T0] [--alpha A]\n"
       "                          [--every K] [--resolve-modes K] [--no-cable] [--relax]\n"
       "\n"
       "Transient response to the hub motion of the deck's [motion] section (default: the\n"
       "paper's move, 0 -> 90 degrees in 1 s, quintic profile), in the frame turning with\n"
       "the hub; the two cables are tension-only springs of true length.  With [hub] type =\n"
       "free and [control] (a PID on the [motion] reference) or [motor] torque = FILE.csv\n"
       "(open loop) the motor's torque drives the hub, whose angle is then a state; the\n"
       "summary adds peak torque, tracking error, residual vibration and saturation time.\n"
       "Prints the summary: overshoot, settling, peak cable tensions, energy checks, and the\n"
       "frequency and damping identified from d_rtp after the move beside the linearised\n"
       "modal one.\n"
       "\n"
       "  --t-end T      end time, s (default: [simulate] t_end, else the move's end + 10 s)\n"
       "  --dt DT        fixed time step of the history, s (its error is estimated and\n"
       "                 reported, not controlled)\n"
       "  --rtol R       relative rms error of the history (w_tip, d_rtp) to meet: dt starts\n"
       "                 at 20 steps per period of mode resolve_modes and is halved until\n"
       "                 the estimate meets it (default 2e-3; overrides [simulate] rtol/dt)\n"
       "  --out FILE     per-step history as CSV: t, theta, theta_dot, w_tip, slope_tip,\n"
       "                 d_rtp, T1, T2, kinetic, strain, cable, total, work, dissipated, torque\n"
       "                 (+ theta_ref, tau_p, tau_d, tau_i, tau_w, tau_m with a torque drive)\n"
       "  --plot FILE    d_rtp, cable tensions and the spectrum of d_rtp (.png or .svg); the\n"
       "                 motor torque with a torque drive\n"
       "  --format       of the summary on stdout (or -o FILE): text, json, or csv (the\n"
       "                 history)\n"
       "  --elements N   Hermite elements (overrides [mesh] elements)\n"
       "  --basis M      integrate in the M lowest modes (cables stay nonlinear); 0: full FE\n"
       "  --pretension T cable pre-tension, N (overrides [cable] pretension)\n"
       "  --alpha A      HHT alpha in [-1/3, 0] (0: average acceleration, no numerical damping)\n"
       "  --history H    richardson (default): the history is (4 y(dt/2) - y(dt))/3 of HHT\n"
       "                 runs at dt/2 and dt; hht: the HHT run at dt itself (its error\n"
       "                 estimated against the run at 2 dt; without --dt or --rtol at the\n"
       "                 default step, 20 per period of mode resolve_modes)\n"
       "  --every K      keep every K-th step in the --out history (the summary and the\n"
       "                 identification use every step)\n"
       "  --resolve-modes K  the default step resolves the period of mode K (20 steps)\n"
       "  --no-cable     drop the cables\n"
       "  --compression on|off  the cables' pull compresses the link (they act on the tip\n"
       "                 at (L + u, w), u its foreshortening); default: on with a\n"
       "                 pre-tension (the linearised model is then `modal`'s), off without\n"
       "                 (the paper's model); overrides [simulate] compression\n"
       "  --relax        exit 0 even when a check failed (the warnings still print)\n"
       "\n"
       "exit status: 0 ok, 1 internal/I/O error, 2 bad input (a move shorter than the\n"
       "step included), 3 a numerical check failed (Newton did not converge, the state\n"
       "diverged, the energy balance is off by more than 1 % of the largest energy, no\n"
       "frequency could be identified, rtol not met).\n"
       "\n"
       "The history's estimated error (per column: 3/4 |R(2 dt) - R(dt)|, or 2/3 |y(2 dt) -\n"
       "y(dt)| with --history hht) is in the summary.");
}

int fm_cmd_simulate(int argc, char **argv) {
  enum { O_TEND = 256, O_DT, O_OUT, O_ELEMENTS, O_BASIS, O_PRETENSION, O_ALPHA, O_EVERY,
         O_NOCABLE, O_RELAX, O_RESOLVE, O_COMP, O_RTOL, O_HISTORY };
  static const struct option opts[] = {
      {"t-end", required_argument, 0, O_TEND},        {"dt", required_argument, 0, O_DT},
      {"out", required_argument, 0, O_OUT},           {"elements", required_argument, 0, O_ELEMENTS},
      {"basis", required_argument, 0, O_BASIS},       {"pretension", required_argument, 0, O_PRETENSION},
      {"alpha", required_argument, 0, O_ALPHA},       {"every", required_argument, 0, O_EVERY},
      {"resolve-modes", required_argument, 0, O_RESOLVE},
      {"compression", required_argument, 0, O_COMP},
      {"rtol", required_argument, 0, O_RTOL},
      {"history", required_argument, 0, O_HISTORY},
      {"no-cable", no_argument, 0, O_NOCABLE},        {"relax", no_argument, 0, O_RELAX},
      {"format", required_argument, 0, 'f'},          {"plot", required_argument, 0, 'p'},
      {"output", required_argument, 0, 'o'},          {"help", no_argument, 0, 'h'},
      {0, 0, 0, 0}};
  fm_cli_common co = {0};
  const char *out = NULL;
  double t_end = 0.0, dt = 0.0, t0 = -1.0, alpha = 1.0, rtol = 0.0;
  long elements = 0, basis = -1, every = 0, resolve = 0;
  int nocable = 0, relax = 0, comp = -1, extrapolate = 1, c;
  optind = 1;
  opterr = 0;
  while ((c = getopt_long(argc, argv, ":ho:", opts, NULL)) != -1) {
    int h = fm_cli_common_opt("simulate", c, optarg, &co);
    if (h < 0)
      return FM_EINPUT;
    if (h)
      continue;
    switch (c) {
    case O_TEND:
      if (!fm_cli_pos("simulate", "--t-end", optarg, &t_end))
        return FM_EINPUT;
      break;
    case O_DT:
      if (!fm_cli_pos("simulate", "--dt", optarg, &dt))
        return FM_EINPUT;
      break;
    case O_RTOL:
      if (!fm_cli_number("simulate", "--rtol", optarg, 1e-12, 0.5, "a relative error in [1e-12, 0.5]",
                         &rtol))
        return FM_EINPUT;
      break;
    case O_HISTORY:
      if (strcmp(optarg, "richardson") && strcmp(optarg, "hht")) {
        fprintf(stderr, "flexmodal simulate: --history takes richardson or hht, got '%s'\n",
                optarg);
        return FM_EINPUT;
      }
      extrapolate = !strcmp(optarg, "richardson");
      break;
    case O_OUT:
      out = optarg;
      break;
    case O_ELEMENTS:
      if (!fm_cli_long("simulate", "--elements", optarg, 1, FM_MAX_ELEMENTS, &elements))
        return FM_EINPUT;
      break;
    case O_BASIS:
      if (!fm_cli_long("simulate", "--basis", optarg, 0, 400, &basis))
        return FM_EINPUT;
      break;
    case O_EVERY:
      if (!fm_cli_long("simulate", "--every", optarg, 1, 1000000000L, &every))
        return FM_EINPUT;
      break;
    case O_PRETENSION:
      if (!fm_cli_number("simulate", "--pretension", optarg, 0.0, INFINITY, "a force >= 0 N",
                         &t0))
        return FM_EINPUT;
      break;
    case O_ALPHA:
      if (!fm_cli_number("simulate", "--alpha", optarg, -1.0 / 3.0, 0.0, "a number in [-1/3, 0]",
                         &alpha))
        return FM_EINPUT;
      break;
    case O_RESOLVE:
      if (!fm_cli_long("simulate", "--resolve-modes", optarg, 1, 400, &resolve))
        return FM_EINPUT;
      break;
    case O_NOCABLE:
      nocable = 1;
      break;
    case O_COMP:
      if (strcmp(optarg, "on") && strcmp(optarg, "off")) {
        fprintf(stderr, "flexmodal simulate: --compression takes on or off, got '%s'\n", optarg);
        return FM_EINPUT;
      }
      comp = !strcmp(optarg, "on");
      break;
    case O_RELAX:
      relax = 1;
      break;
    default:
      return fm_cli_opt_tail("simulate", c, argv, optind, help);
    }
  }
  if (dt > 0.0 && rtol > 0.0) {
    fputs("flexmodal simulate: --dt fixes the step, --rtol chooses it: give one of them\n",
          stderr);
    return FM_EINPUT;
  }
  if (!fm_cli_deck_arg("simulate", argc, argv, optind, &co))
    return FM_EINPUT;
  fm_error err = {0};
  fm_deck deck;
  fm_sim_result *r = NULL;
  char *text = NULL, *hist = NULL;
  int rc = FM_OK;
  memset(&deck, 0, sizeof deck);
  int id_hist = -1;
  fm_cli_outset(&co);
  if (fm_deck_read(co.deck, &deck, &err))
    goto fail;
  fm_outset_input(co.os, deck.motion_table, "[motion] table");
  fm_outset_input(co.os, deck.torque_table, "[motor] torque");
  if (out)
    id_hist = fm_outset_output(co.os, out, "--out");
  if (fm_cli_outputs_check(&co, &err) || fm_deck_motion(&deck, &err) ||
      fm_deck_torque(&deck, &err))
    goto fail;
  fm_cli_deck_label(&deck, co.bundled);
  fm_model m = deck.model;
  fm_link l = deck.link;
  fm_sim_opts o = deck.sim;
  if (elements) {
    m.elements = elements * l.nseg;
    for (int s = 0; s < l.nseg; s++)
      l.seg[s].elements = elements;
  }
  if (nocable) {
    m.has_cable = 0;
    l.has_cable = 0;
    l.t0 = 0.0;
    o.t0 = 0.0;
  }
  if (basis >= 0)
    o.basis = (int)basis;
  if (t0 >= 0.0)
    o.t0 = t0;
  if (alpha <= 0.0)
    o.hht_alpha = alpha;
  if (every)
    o.every = (int)every;
  if (comp >= 0)
    o.compression = comp;
  if (resolve)
    o.resolve_modes = (int)resolve;
  if (dt > 0.0) { /* a fixed step: its error is estimated, not controlled */
    o.dt = dt;
    o.rtol = 0.0;
  }
  if (rtol > 0.0) {
    o.rtol = rtol;
    o.dt = 0.0;
  }
  if (!(o.dt > 0.0) && !(o.rtol > 0.0) && extrapolate) /* hht alone: the default step */
    o.rtol = FM_SIM_RTOL_DEFAULT;
  o.extrapolate = extrapolate;
  if (t_end > 0.0)
    o.t_end = t_end;
  if (!(o.t_end > 0.0))
    o.t_end = fm_motion_end(&o.motion) + 10.0;
  if (!o.resolve_modes && !o.basis) /* the deck's [analysis] modes */
    o.resolve_modes = m.modes;
  if (o.resolve_modes > 2 * m.elements)
    o.resolve_modes = (int)(2 * m.elements);
  l.t0 = o.t0;
  if (fm_simulate_link(&l, &o, &r, &err)) {
    fm_deck_locate(&deck, &err); /* the hub, the offset, the axial rods, a buckling pre-tension */
    /* a move shorter than the step: point at the deck's duration */
    if (err.status == FM_EINPUT && deck.line_duration &&
        !strncmp(err.msg, "motion 'duration'", 17)) {
      char msg[sizeof err.msg];
      snprintf(msg, sizeof msg, "%s", err.msg);
      if (snprintf(err.msg, sizeof err.msg, "%s:%d: %s", deck.path, deck.line_duration, msg) >=
          (int)sizeof err.msg)
        err.msg[sizeof err.msg - 1] = '\0'; /* cut at the buffer's end (a very long path) */
    }
    goto fail;
  }
  if (out) {
    if (!(hist = fm_render_history(r))) {
      fm_fail(&err, FM_ESYS, "out of memory rendering the history");
      goto fail;
    }
    if (fm_outset_text(co.os, id_hist, hist, &err))
      goto fail;
  }
  const char *fig = co.plot ? fm_cli_plot_file(&co, &err) : NULL;
  if (co.plot && (!fig || fm_plot_sim(r, fig, &err)))
    goto fail;
  text = fm_render_sim(r, &deck, &m, &o, (fm_format)co.format);
  if (!text) {
    fm_fail(&err, FM_ESYS, "out of memory rendering the result");
    goto fail;
  }
  rc = fm_cli_emit(&co, text);
  for (int i = 0; i < r->nwarn; i++)
    fprintf(stderr, "flexmodal: warning: %s\n", r->warn[i]);
  if (!rc && isnan(r->f_ident) && !r->driven) { /* a driven hub has no held-motor f1 to meet */
    fputs("flexmodal: no frequency could be identified from d_rtp after the move\n", stderr);
    if (!relax)
      rc = FM_ENUM;
  }
  if (!rc && !r->balance_ok) /* the warning above says by how much */
    rc = relax ? FM_OK : FM_ENUM;
  if (!rc && !r->err_ok) /* rtol not met: the warning above says by how much */
    rc = relax ? FM_OK : FM_ENUM;
  if (rc == FM_ENUM ||
      (relax && (!r->balance_ok || !r->err_ok || (isnan(r->f_ident) && !r->driven))))
    fprintf(stderr, "flexmodal: %s\n",
            relax ? "numerical checks failed (--relax: exit 0)" : "numerical checks failed");
  goto done;
fail:
  rc = fm_cli_report(&err);
done:
  free(text);
  free(hist);
  fm_sim_result_free(r);
  fm_motion_clear(&deck.sim.motion);
  fm_deck_torque_clear(&deck);
  fm_outset_free(co.os);
  return rc;
}

/* cmd_response.c -- `flexmodal response [DECK]`: the exact frequency response
 * beside the reduced plant's. */
#include "fm_cli.h"
#include "fm_plant.h"
#include "fm_response.h"
#include "fm_responseio.h"

#include <complex.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define Q(s) fm_quote((char[FM_QUOTE_SIZE]){0}, FM_QUOTE_SIZE, (s) ? (s) : "")

static void help(void) {
  puts("usage: flexmodal response [DECK] --input I --output O [options]\n"
       "\n"
       "The frequency response of one input/output pair two ways: exact, from the\n"
       "dynamic stiffness of the distributed link (no modes, no mesh; undamped unless\n"
       "--eta, but for the deck's [hub] friction, which both sides carry), and the\n"
       "reduced plant's of `statespace` (C (i omega I - A)^-1 B + D), with the reduced\n"
       "model's relative magnitude error per frequency and its maximum over the band\n"
       "below half the highest kept mode's frequency.  Modal damping has no exact\n"
       "counterpart: compare at --zeta 0 (the default).\n"
       "\n"
       "options:\n"
       "  --input I        hub_torque, tip_force, or hub_acceleration (clamped hub)\n"
       "  --output O       one output, as for statespace\n"
       "  --from F --to F  the band, Hz (default: a tenth of the first elastic mode's\n"
       "                   frequency to half the highest kept mode's)\n"
       "  --points N       log-spaced frequencies (default 200)\n"
       "  --modes N        kept modes of the reduced plant ([analysis] modes)\n"
       "  --zeta Z         the reduced plant's modal damping (default 0)\n"
       "  --eta E          hysteretic (structural) damping of loss factor 0 <= E < 1 in\n"
       "                   both: the exact link's EI -> EI (1 + i E) in every segment\n"
       "                   (cables, springs, hub and axial force undamped), the reduced\n"
       "                   model's elastic modes 1/(w_i^2 (1 + i E) - w^2) and its\n"
       "                   static correction over 1 + i E.  Frequency domain only: it\n"
       "                   has no state-space realisation (statespace and simulate take\n"
       "                   --zeta; zeta = E/2 gives the same peak at a resonance).  The\n"
       "                   exact response is then finite at the natural frequencies; the\n"
       "                   zeros listed stay the undamped link's\n"
       "  --no-static-correction   the reduced plant without it\n"
       "  --elements N     elements of every segment\n"
       "  --format FMT     text (default), json or csv\n"
       "  -o FILE          write there instead of stdout\n"
       "  --plot FILE      the Bode diagram (exact and reduced, and the error) and the\n"
       "                   pole-zero map (.png or .svg)\n"
       "\n"
       "Zeros: the reduced plant's transmission zeros (the finite eigenvalues of the\n"
       "Rosenbrock pencil [A B; C D]), and beside each exact zero known the nearest\n"
       "reduced one: for hub_torque -> hub_angle the natural frequencies of the same\n"
       "link with the hub clamped; for hub_torque -> tip_position the real pairs\n"
       "+-sigma (non-minimum phase), roots of the exact transfer on the real s axis.\n"
       "\n"
       "Magnitude per unit input (the output's unit over the input's), phase in degrees.\n"
       "At an exact natural frequency the undamped exact response is infinite: the row\n"
       "has no exact value (stderr counts them).\n"
       "\n"
       "exit status: 0 ok, 1 internal/I/O error, 2 bad input (an unknown input or output,\n"
       "an output the hub configuration has not, an empty or non-finite range), 3 a\n"
       "numerical check of the modes failed.");
}

static double deg(double complex z) {
  return carg(z) * 180.0 / FM_PI;
}

static void json_z(FILE *f, double complex z) {
  fprintf(f, "{\"re\": %.17g, \"im\": %.17g}", creal(z), cimag(z));
}

/* The zeros: exact (where known) with the nearest reduced one, and the
 * reduced plant's list. */
static void render_zeros(FILE *f, const fm_response *r, int fmt) {
  if (fmt == FM_FMT_JSON) {
    fputs(",\n  \"exact_zeros\": [", f);
    for (int i = 0; i < r->nezeros; i++) {
      fputs(i ? ", " : "", f);
      json_z(f, r->ezeros[i]);
    }
    fputs("],\n  \"exact_real_zeros_upto\": ", f);
    if (r->zeros_upto > 0.0)
      fprintf(f, "%.17g", r->zeros_upto);
    else
      fputs("null", f);
    fputs(",\n  \"reduced_zeros\": [", f);
    for (int i = 0; i < r->nrzeros; i++) {
      fputs(i ? ", " : "", f);
      json_z(f, r->rzeros[i]);
    }
    fputs("],\n  \"zeros\": [", f);
    for (int i = 0; i < r->nezeros; i++) {
      fputs(i ? ",\n    " : "\n    ", f);
      fputs("{\"exact\": ", f);
      json_z(f, r->ezeros[i]);
      if (r->zmatch[i] < 0)
        fputs(", \"reduced\": null, \"abs_diff\": null, \"rel_diff\": null}", f);
      else {
        double complex z = r->rzeros[r->zmatch[i]];
        double d = cabs(z - r->ezeros[i]);
        fputs(", \"reduced\": ", f);
        json_z(f, z);
        fprintf(f, ", \"abs_diff\": %.17g, \"rel_diff\": %.17g}", d, d / cabs(r->ezeros[i]));
      }
    }
    fputs(r->nezeros ? "\n  ]" : "]", f);
    return;
  }
  if (r->nezeros) {
    fputs("zeros, s-plane rad/s: exact, the nearest reduced, |difference| / |exact|\n", f);
    for (int i = 0; i < r->nezeros; i++) {
      fprintf(f, "  %+.12e %+.12ei", creal(r->ezeros[i]), cimag(r->ezeros[i]));
      if (r->zmatch[i] < 0)
        fputs("   (no reduced zero)\n", f);
      else {
        double complex z = r->rzeros[r->zmatch[i]];
        fprintf(f, "   %+.12e %+.12ei   %.3e\n", creal(z), cimag(z),
                cabs(z - r->ezeros[i]) / cabs(r->ezeros[i]));
      }
    }
  }
  if (r->zeros_upto > 0.0)
    fprintf(f, "exact zeros: the real axis searched on 0 < sigma <= %.6g 1/s (40 points a decade; "
               "beyond, the response there is below round-off); zeros off it not computed\n",
            r->zeros_upto);
  fprintf(f, "reduced zeros (%d finite, Im >= 0), rad/s:", r->nrzeros);
  for (int i = 0; i < r->nrzeros; i++)
    fprintf(f, "%s%.10g%+.10gi", i ? ", " : " ", creal(r->rzeros[i]), cimag(r->rzeros[i]));
  fputc('\n', f);
}

/* With --eta: the stiffness that is not bending (both sides leave it
 * undamped; the reduced model's residual flexibility is damped as if it
 * were bending); NULL when there is none. */
static const char *eta_note(const fm_link *l, double eta) {
  int springs = l->has_cable || (isfinite(l->kt) && l->kt > 0.0) || fm_link_compression(l) != 0.0;
  for (int i = 0; i < l->npts; i++)
    springs |= l->pts[i].k > 0.0;
  return eta > 0.0 && springs
             ? "the link has stiffness besides EI (cables, hub or point springs, axial force), "
               "left undamped: the exact response damps EI alone, the reduced model its "
               "kept modes' projection Phi^T K_b Phi (the modes coupled) and the truncated "
               "modes' residual flexibility by 1 / (1 + i eta)"
             : NULL;
}

static char *render(const fm_response *r, const char *deck, const char *in, const char *out,
                    int fmt, const char *note) {
  const char *damping = r->eta > 0.0 ? "hysteretic" : "none";
  char *buf = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&buf, &len);
  if (!f)
    return NULL;
  if (fmt == FM_FMT_JSON) {
    fprintf(f,
            "{\n  \"deck\": \"%s\",\n  \"input\": \"%s\",\n  \"output\": \"%s\",\n  "
            "\"exact_damping\": \"%s\",\n  \"eta\": %.17g,\n  \"modes\": %d,\n  "
            "\"band_hz\": %.17g,\n  \"max_error\": ",
            deck, in, out, damping, r->eta, r->plant->nmodes, r->band_hz);
    if (isnan(r->max_err))
      fputs("null", f);
    else
      fprintf(f, "%.17g", r->max_err);
    if (note)
      fprintf(f, ",\n  \"eta_note\": \"%s\"", note);
    else
      fputs(",\n  \"eta_note\": null", f);
    fputs(",\n  \"exact_zeros_hz\": [", f);
    for (int i = 0; i < r->nzeros; i++)
      fprintf(f, "%s%.17g", i ? ", " : "", r->zeros_hz[i]);
    fputc(']', f);
    render_zeros(f, r, fmt);
    fprintf(f, ",\n  \"singular_points\": %d,\n  \"checks_ok\": %s,\n  \"points\": [\n",
            r->nsingular, r->plant->checks_ok ? "true" : "false");
    for (int k = 0; k < r->n; k++) {
      fprintf(f, "    {\"hz\": %.17g, ", r->hz[k]);
      if (isnan(r->err[k]))
        fputs("\"exact_mag\": null, \"exact_phase_deg\": null, ", f);
      else
        fprintf(f, "\"exact_mag\": %.17g, \"exact_phase_deg\": %.17g, ", cabs(r->exact[k]),
                deg(r->exact[k]));
      fprintf(f, "\"reduced_mag\": %.17g, \"reduced_phase_deg\": %.17g, \"rel_error\": ",
              cabs(r->reduced[k]), deg(r->reduced[k]));
      if (isnan(r->err[k]))
        fputs("null}", f);
      else
        fprintf(f, "%.17g}", r->err[k]);
      fputs(k + 1 < r->n ? ",\n" : "\n", f);
    }
    fputs("  ]\n}\n", f);
  } else if (fmt == FM_FMT_CSV) {
    fputs("hz,exact_mag,exact_phase_deg,reduced_mag,reduced_phase_deg,rel_error,eta\n", f);
    for (int k = 0; k < r->n; k++) {
      fprintf(f, "%.17g,", r->hz[k]);
      if (isnan(r->err[k]))
        fputs(",,", f);
      else
        fprintf(f, "%.17g,%.17g,", cabs(r->exact[k]), deg(r->exact[k]));
      fprintf(f, "%.17g,%.17g,", cabs(r->reduced[k]), deg(r->reduced[k]));
      if (!isnan(r->err[k]))
        fprintf(f, "%.17g", r->err[k]);
      fprintf(f, ",%.17g\n", r->eta);
    }
  } else {
    const char *fr = r->friction > 0.0 ? ", and the hub friction" : "";
    if (r->eta > 0.0)
      fprintf(f,
              "# %s: %s -> %s, exact (hysteretic, eta = %g: EI (1 + i eta)%s) beside the "
              "reduced plant (%d modes, eta = %g; zeros undamped)\n",
              deck, in, out, r->eta, fr, r->plant->nmodes, r->eta);
    else
      fprintf(f, "# %s: %s -> %s, exact (undamped%s) beside the reduced plant (%d modes)\n", deck,
              in, out, r->friction > 0.0 ? " but for the hub friction" : "", r->plant->nmodes);
    fprintf(f, "%14s %14s %10s %14s %10s %10s\n", "Hz", "exact |G|", "phase", "reduced |G|",
            "phase", "rel err");
    for (int k = 0; k < r->n; k++) {
      if (isnan(r->err[k]))
        fprintf(f, "%14.6g %14s %10s ", r->hz[k], "-", "-");
      else
        fprintf(f, "%14.6g %14.6e %10.2f ", r->hz[k], cabs(r->exact[k]), deg(r->exact[k]));
      fprintf(f, "%14.6e %10.2f ", cabs(r->reduced[k]), deg(r->reduced[k]));
      if (isnan(r->err[k]))
        fputs("         -\n", f);
      else
        fprintf(f, "%10.3e\n", r->err[k]);
    }
    for (int i = 0; i < r->nzeros; i++)
      fprintf(f, "%s%.10g%s",
              i ? ", " : "exact zeros (clamped-hub frequencies), Hz: ", r->zeros_hz[i],
              i + 1 < r->nzeros ? "" : "\n");
    render_zeros(f, r, fmt);
    if (isnan(r->max_err))
      fprintf(f, "max rel error below %.6g Hz: no point there\n", r->band_hz);
    else
      fprintf(f, "max rel error below %.6g Hz (half the highest kept mode): %.3e\n", r->band_hz,
              r->max_err);
  }
  if (fclose(f)) {
    free(buf);
    return NULL;
  }
  return buf;
}

int fm_cmd_response(int argc, char **argv) {
  enum { O_INPUT = 256, O_OUTPUT, O_ZETA, O_NOSC, O_ELEMENTS, O_FROM, O_TO, O_POINTS, O_ETA };
  static const struct option opts[] = {{"input", required_argument, 0, O_INPUT},
                                       {"output", required_argument, 0, O_OUTPUT},
                                       {"modes", required_argument, 0, 'm'},
                                       {"zeta", required_argument, 0, O_ZETA},
                                       {"eta", required_argument, 0, O_ETA},
                                       {"no-static-correction", no_argument, 0, O_NOSC},
                                       {"elements", required_argument, 0, O_ELEMENTS},
                                       {"from", required_argument, 0, O_FROM},
                                       {"to", required_argument, 0, O_TO},
                                       {"points", required_argument, 0, O_POINTS},
                                       {"format", required_argument, 0, 'f'},
                                       {"plot", required_argument, 0, 'p'},
                                       {"help", no_argument, 0, 'h'},
                                       {0, 0, 0, 0}};
  fm_cli_common co = {0};
  co.format = FM_FMT_TEXT;
  static fm_plant_opts po;
  fm_plant_opts_init(&po, FM_IN_HUB_TORQUE, 0);
  int have_input = 0, c;
  long elements = 0, points = 200;
  double from = NAN, to = NAN, eta = 0.0;
  const char *in_name = "", *out_name = "";
  optind = 1;
  opterr = 0;
  while ((c = getopt_long(argc, argv, ":ho:", opts, NULL)) != -1) {
    int h = fm_cli_common_opt("response", c, optarg, &co);
    if (h < 0)
      return FM_EINPUT;
    if (h)
      continue;
    switch (c) {
    case O_INPUT:
      if (!fm_plant_input_parse(optarg, &po.input)) {
        fprintf(stderr, "flexmodal response: --input expects hub_torque, hub_acceleration or tip_force, "
                "got '%s'\n",
                Q(optarg));
        return FM_EINPUT;
      }
      in_name = optarg;
      have_input = 1;
      break;
    case O_OUTPUT:
      if (!fm_plant_output_parse(optarg, &po.out[0])) {
        fprintf(stderr,
                "flexmodal response: --output expects one of hub_angle, hub_rate, "
                "tip_deflection, tip_position, tip_acceleration, root_moment, "
                "cable_tension or point[i].deflection, got '%s'\n",
                Q(optarg));
        return FM_EINPUT;
      }
      out_name = optarg;
      po.nout = 1;
      break;
    case O_ZETA:
      if (!fm_cli_number("response", "--zeta", optarg, 0.0, 10.0, "a damping ratio in [0, 10]",
                         &po.zeta[0]))
        return FM_EINPUT;
      break;
    case O_ETA:
      if (!fm_cli_number("response", "--eta", optarg, 0.0, nextafter(1.0, 0.0),
                         "a loss factor 0 <= E < 1", &eta))
        return FM_EINPUT;
      break;
    case O_NOSC:
      po.static_correction = 0;
      break;
    case O_ELEMENTS:
      if (!fm_cli_long("response", "--elements", optarg, 1, FM_MAX_ELEMENTS, &elements))
        return FM_EINPUT;
      break;
    case O_FROM:
      if (!fm_cli_number("response", "--from", optarg, 1e-300, 1e300, "a finite frequency > 0 Hz",
                         &from))
        return FM_EINPUT;
      break;
    case O_TO:
      if (!fm_cli_number("response", "--to", optarg, 1e-300, 1e300, "a finite frequency > 0 Hz",
                         &to))
        return FM_EINPUT;
      break;
    case O_POINTS:
      if (!fm_cli_long("response", "--points", optarg, 1, 100000, &points))
        return FM_EINPUT;
      break;
    default:
      return fm_cli_opt_tail("response", c, argv, optind, help);
    }
  }
  if (!have_input || !po.nout) {
    fprintf(stderr, "flexmodal response: %s is required (try 'flexmodal response --help')\n",
            have_input ? "--output" : "--input");
    return FM_EINPUT;
  }
  if (!fm_cli_deck_arg("response", argc, argv, optind, &co))
    return FM_EINPUT;
  fm_error err = {0};
  fm_deck deck;
  fm_response *r = NULL;
  char *text = NULL;
  int rc = FM_OK;
  fm_cli_outset(&co);
  if (fm_deck_read(co.deck, &deck, &err) || fm_cli_outputs_check(&co, &err))
    goto fail;
  fm_cli_deck_label(&deck, co.bundled);
  fm_link l = fm_cli_plant_setup("response", &deck, &co, elements, 0, 0, &po);
  if (isnan(from) || isnan(to)) { /* the default band from the plant's modes */
    fm_plant *p = NULL;
    if (fm_plant_new(&l, &po, &p, &err))
      goto plant_fail;
    double f1 = p->hz[p->nrigid < p->nmodes ? p->nrigid : 0];
    if (isnan(from))
      from = f1 / 10.0;
    if (isnan(to))
      to = 0.5 * p->hz[p->nmodes - 1];
    fm_plant_free(p);
    if (!(to > from))
      to = from;
  }
  if (fm_response_new_damped(&l, &po, eta, from, to, (int)points, &r, &err))
    goto plant_fail;
  const char *note = eta_note(&l, eta);
  if (!(text = render(r, deck.path, in_name, out_name, co.format, note))) {
    fm_fail(&err, FM_ESYS, "out of memory rendering the response");
    goto fail;
  }
  const char *fig = co.plot ? fm_cli_plot_file(&co, &err) : NULL;
  if (co.plot && (!fig || fm_plot_response(r, in_name, out_name, fig, &err)))
    goto fail;
  if ((rc = fm_cli_emit(&co, text)))
    goto done;
  if (r->nsingular)
    fprintf(stderr,
            "flexmodal response: %d frequencies fall on an exact natural frequency (no "
            "exact value)\n",
            r->nsingular);
  fprintf(stderr,
          "flexmodal response: %d modes; max relative magnitude error of the reduced model "
          "below %.6g Hz: %.3g (exact %s%s, reduced zeta %g%s)\n",
          r->plant->nmodes, r->band_hz, r->max_err, eta > 0.0 ? "hysteretic" : "undamped",
          r->friction > 0.0 ? (eta > 0.0 ? " and the hub friction" : " but for the hub friction")
                            : "",
          po.zeta[0], eta > 0.0 ? " and the same eta" : "");
  if (note)
    fprintf(stderr, "flexmodal response: --eta: %s\n", note);
  if (!r->plant->checks_ok) {
    fputs("flexmodal: numerical checks failed\n", stderr);
    rc = FM_ENUM;
  }
  goto done;
plant_fail:
  fm_cli_plant_fail(&deck, &err);
fail:
  rc = fm_cli_report(&err);
done:
  free(text);
  fm_response_free(r);
  fm_outset_free(co.os);
  return rc;
}

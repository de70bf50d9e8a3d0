/* cmd_identify.c -- `flexmodal identify FILE.csv`: frequencies and damping of
 * a recorded or simulated signal. */
#include "fm_cli.h"
#include "fm_identio.h"
#include "fm_table.h"

#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void help(void) {
  puts("usage: flexmodal identify FILE.csv [--column NAME[,NAME..]] [--time NAME] [--from T0]\n"
       "                          [--to T1] [--peaks N] [--fmin F] [--fmax F]\n"
       "                          [--method pencil|fft] [--trend offset|linear|quadratic]\n"
       "                          [--order M] [--lags L] [--stab-freq TOL] [--stab-damp TOL]\n"
       "                          [--stab-orders N] [--snr-min S] [--format text|json|csv]\n"
       "                          [-o FILE] [--plot FILE.png|FILE.svg] [--relax]\n"
       "\n"
       "Frequencies and damping ratios of the free decay in a uniformly sampled CSV\n"
       "table (a header of column names, then rows of numbers; '#' comments).  The\n"
       "matrix pencil, swept over the model order, gives the poles; those stable\n"
       "across orders (the stabilization diagram) start one least-squares fit of\n"
       "trend + sum exp(-sigma t)(a cos wt + b sin wt), poles common to all columns,\n"
       "which gives each frequency and damping ratio with standard errors.\n"
       "FILE '-' reads stdin.\n"
       "\n"
       "  --column NAME      the signal(s): a name, repeated or comma-separated for\n"
       "                     several sensors of one record (default: d_rtp, else the\n"
       "                     first non-time column)\n"
       "  --time NAME        the time in s (default: a column t or time, else the first)\n"
       "  --from T0, --to T1 use the samples with T0 <= t <= T1 only (s)\n"
       "  --peaks N          most components reported, 1..16 (default 3)\n"
       "  --fmin F, --fmax F band searched, Hz (default 0 .. Nyquist)\n"
       "  --method M         pencil (default) or fft (spectral peaks start the fit)\n"
       "  --trend T          fitted with the modes: offset, linear (default) or quadratic\n"
       "  --order M          highest model order of the sweep, even, 4..120 (default 40)\n"
       "  --lags L           pencil parameter, 8..min(n/2, 2000) (default min(n/3, 300), n\n"
       "                     after decimation)\n"
       "  --stab-freq TOL    frequency tolerance between orders, relative (default 1e-4)\n"
       "  --stab-damp TOL    damping tolerance between orders, relative (default 2e-3)\n"
       "  --stab-orders N    consecutive stable orders for a mode (default 5)\n"
       "  --snr-min S        noise floor: least matched-filter SNR of a mode (default 10)\n"
       "  --format FMT       text (default), json or csv\n"
       "  -o, --output FILE  write there instead of stdout (all outputs land together or none)\n"
       "  --plot FILE        signal and model, and the stabilization diagram over the\n"
       "                     spectrum (.png or .svg)\n"
       "  --relax            report a failed fit but exit 0\n"
       "  -h, --help         this help\n"
       "\n"
       "exit status: 0 ok, 1 internal/I/O error, 2 bad input (table, columns, sampling,\n"
       "command line), 3 a numerical check failed (no mode above the noise floor, no\n"
       "stable pole, no peak, the fit did not converge).");
}

/* Column index by --NAME, or the default; -1 (message in err) if unknown. */
static int pick_column(const fm_table *t, const char *want, const char *what, fm_error *err) {
  int c = fm_table_column(t, want);
  if (c >= 0)
    return c;
  char list[512] = "";
  for (int i = 0; i < t->ncols; i++) {
    size_t u = strlen(list);
    snprintf(list + u, sizeof list - u, "%s%s", i ? ", " : "", t->names[i]);
  }
  fm_fail(err, FM_EINPUT, "%s: no %s column '%s'; the columns are: %s", t->path, what,
          fm_quote((char[FM_QUOTE_SIZE]){0}, FM_QUOTE_SIZE, want), list);
  return -1;
}

/* Rows [*r0, *r1) with from <= t <= to; checks t increases uniformly. */
static fm_status select_rows(const fm_table *t, int ct, double from, double to, long *r0, long *r1,
                             double *dt, fm_error *err) {
  long a = 0, b = t->nrows;
  double first = fm_table_at(t, 0, ct), last = fm_table_at(t, t->nrows - 1, ct);
  for (long r = 1; r < t->nrows; r++) /* increasing first: --from/--to need order */
    if (!(fm_table_at(t, r, ct) > fm_table_at(t, r - 1, ct)))
      return fm_fail(err, FM_EINPUT,
                     "%s:%d: time %.10g is not after %.10g on line %d: identify needs "
                     "strictly increasing, uniformly sampled time",
                     t->path, t->line[r], fm_table_at(t, r, ct), fm_table_at(t, r - 1, ct),
                     t->line[r - 1]);
  if (from > last)
    return fm_fail(err, FM_EINPUT,
                   "%s: --from %g s is beyond the end of the record (t = %g .. %g s)", t->path,
                   from, first, last);
  if (to < first)
    return fm_fail(err, FM_EINPUT,
                   "%s: --to %g s is before the start of the record (t = %g .. %g s)", t->path, to,
                   first, last);
  while (a < b && fm_table_at(t, a, ct) < from)
    a++;
  while (b > a && fm_table_at(t, b - 1, ct) > to)
    b--;
  if (b - a < 16)
    return fm_fail(err, FM_EINPUT,
                   "%s: %ld sample%s between t = %g and %g s, identify needs at least 16", t->path,
                   b - a, b - a == 1 ? "" : "s", fmax(from, first), fmin(to, last));
  double mean = (fm_table_at(t, b - 1, ct) - fm_table_at(t, a, ct)) / (double)(b - a - 1);
  for (long r = a + 1; r < b; r++) {
    double step = fm_table_at(t, r, ct) - fm_table_at(t, r - 1, ct);
    if (fabs(step - mean) > 1e-3 * mean)
      return fm_fail(err, FM_EINPUT,
                     "%s:%d: time step %.6g s (from line %d) differs from the mean step %.6g s "
                     "by more than 0.1 %%: identify needs uniform sampling",
                     t->path, t->line[r], step, t->line[r - 1], mean);
  }
  *r0 = a;
  *r1 = b;
  *dt = mean;
  return FM_OK;
}

int fm_cmd_identify(int argc, char **argv) {
  enum {
    O_COLUMN = 256,
    O_TIME,
    O_FROM,
    O_TO,
    O_PEAKS,
    O_FMIN,
    O_FMAX,
    O_RELAX,
    O_METHOD,
    O_TREND,
    O_ORDER,
    O_LAGS,
    O_SFREQ,
    O_SDAMP,
    O_SORDERS,
    O_SNR
  };
  static const struct option opts[] = {{"column", required_argument, 0, O_COLUMN},
                                       {"method", required_argument, 0, O_METHOD},
                                       {"trend", required_argument, 0, O_TREND},
                                       {"order", required_argument, 0, O_ORDER},
                                       {"lags", required_argument, 0, O_LAGS},
                                       {"stab-freq", required_argument, 0, O_SFREQ},
                                       {"stab-damp", required_argument, 0, O_SDAMP},
                                       {"stab-orders", required_argument, 0, O_SORDERS},
                                       {"snr-min", required_argument, 0, O_SNR},
                                       {"time", required_argument, 0, O_TIME},
                                       {"from", required_argument, 0, O_FROM},
                                       {"to", required_argument, 0, O_TO},
                                       {"peaks", required_argument, 0, O_PEAKS},
                                       {"fmin", required_argument, 0, O_FMIN},
                                       {"fmax", required_argument, 0, O_FMAX},
                                       {"relax", no_argument, 0, O_RELAX},
                                       {"format", required_argument, 0, 'f'},
                                       {"plot", required_argument, 0, 'p'},
                                       {"output", required_argument, 0, 'o'},
                                       {"help", no_argument, 0, 'h'},
                                       {0, 0, 0, 0}};
  fm_cli_common co = {0};
  fm_identify_opts io = fm_identify_opts_default();
  const char *tname = NULL;
  char *colspec = NULL; /* --column values joined by commas */
  double from = -INFINITY, to = INFINITY;
  long peaks = 0, lv = 0;
  int relax = 0, c, rc0 = FM_EINPUT;
  optind = 1;
  opterr = 0;
  while ((c = getopt_long(argc, argv, ":ho:", opts, NULL)) != -1) {
    int h = fm_cli_common_opt("identify", c, optarg, &co);
    if (h < 0)
      goto bad_opt;
    if (h)
      continue;
    switch (c) {
    case O_COLUMN: {
      size_t had = colspec ? strlen(colspec) : 0;
      char *ns = realloc(colspec, had + strlen(optarg) + 2);
      if (!ns) {
        free(colspec);
        fputs("flexmodal identify: out of memory\n", stderr);
        return FM_ESYS;
      }
      colspec = ns;
      snprintf(colspec + had, strlen(optarg) + 2, "%s%s", had ? "," : "", optarg);
      break;
    }
    case O_METHOD:
      if (!strcmp(optarg, "pencil") || !strcmp(optarg, "fft"))
        io.method = !strcmp(optarg, "fft") ? FM_ID_FFT : FM_ID_PENCIL;
      else {
        fprintf(stderr, "flexmodal identify: --method expects pencil or fft, got '%s'\n",
                fm_quote((char[FM_QUOTE_SIZE]){0}, FM_QUOTE_SIZE, optarg));
        goto bad_opt;
      }
      break;
    case O_TREND:
      if (!strcmp(optarg, "offset") || !strcmp(optarg, "linear") || !strcmp(optarg, "quadratic"))
        io.trend = !strcmp(optarg, "offset") ? 0 : !strcmp(optarg, "linear") ? 1 : 2;
      else {
        fprintf(stderr,
                "flexmodal identify: --trend expects offset, linear or quadratic, got '%s'\n",
                fm_quote((char[FM_QUOTE_SIZE]){0}, FM_QUOTE_SIZE, optarg));
        goto bad_opt;
      }
      break;
    case O_ORDER:
      if (!fm_cli_long("identify", "--order", optarg, 4, FM_ID_MAXORDER, &lv))
        goto bad_opt;
      if (lv % 2) {
        fprintf(stderr,
                "flexmodal identify: --order expects an even order (poles come in "
                "conjugate pairs), got '%ld'\n",
                lv);
        goto bad_opt;
      }
      io.max_order = (int)lv;
      break;
    case O_LAGS:
      /* the pencil's SVD is O(L^3) time and O(L^2) memory: 2000 lags is
       * about 10 s and 200 MB, far beyond what separates modes */
      if (!fm_cli_long("identify", "--lags", optarg, 8, 2000, &lv))
        goto bad_opt;
      io.lags = (int)lv;
      break;
    case O_SFREQ:
      if (!fm_cli_number("identify", "--stab-freq", optarg, 1e-12, 0.5,
                         "a relative tolerance in 1e-12..0.5", &io.stab_freq))
        goto bad_opt;
      break;
    case O_SDAMP:
      if (!fm_cli_number("identify", "--stab-damp", optarg, 1e-12, 5.0,
                         "a relative tolerance in 1e-12..5", &io.stab_damp))
        goto bad_opt;
      break;
    case O_SORDERS:
      if (!fm_cli_long("identify", "--stab-orders", optarg, 2, FM_ID_MAXORDER / 2, &lv))
        goto bad_opt;
      io.stab_orders = (int)lv;
      break;
    case O_SNR:
      if (!fm_cli_number("identify", "--snr-min", optarg, 0.0, 1e6, "a number in 0..1e6",
                         &io.snr_min))
        goto bad_opt;
      break;
    case O_TIME:
      tname = optarg;
      break;
    case O_FROM:
      if (!fm_cli_number("identify", "--from", optarg, -INFINITY, INFINITY, "a finite number",
                         &from))
        goto bad_opt;
      break;
    case O_TO:
      if (!fm_cli_number("identify", "--to", optarg, -INFINITY, INFINITY, "a finite number", &to))
        goto bad_opt;
      break;
    case O_PEAKS:
      if (!fm_cli_long("identify", "--peaks", optarg, 1, 16, &peaks))
        goto bad_opt;
      io.max_peaks = (int)peaks;
      break;
    case O_FMIN:
      if (!fm_cli_number("identify", "--fmin", optarg, -INFINITY, INFINITY, "a finite number",
                         &io.fmin))
        goto bad_opt;
      if (io.fmin < 0.0) {
        fprintf(stderr, "flexmodal identify: --fmin expects a number >= 0, got '%s'\n",
                fm_quote((char[FM_QUOTE_SIZE]){0}, FM_QUOTE_SIZE, optarg));
        goto bad_opt;
      }
      break;
    case O_FMAX:
      if (!fm_cli_pos("identify", "--fmax", optarg, &io.fmax))
        goto bad_opt;
      break;
    case O_RELAX:
      relax = 1;
      break;
    default:
      rc0 = fm_cli_opt_tail("identify", c, argv, optind, help);
      goto bad_opt;
    }
  }
  if (argc - optind != 1) {
    if (argc - optind > 1)
      fprintf(stderr, "flexmodal identify: one FILE.csv, got '%s' and '%s'\n",
              fm_quote((char[FM_QUOTE_SIZE]){0}, FM_QUOTE_SIZE, argv[optind]),
              fm_quote((char[FM_QUOTE_SIZE]){0}, FM_QUOTE_SIZE, argv[optind + 1]));
    else
      fputs("flexmodal identify: which FILE.csv? (try 'flexmodal identify --help')\n", stderr);
    goto bad_opt;
  }
  if (!(from < to)) {
    fprintf(stderr, "flexmodal identify: --from %g must be below --to %g\n", from, to);
    goto bad_opt;
  }
  if (!(io.fmin < io.fmax)) {
    fprintf(stderr, "flexmodal identify: --fmin %g must be below --fmax %g\n", io.fmin, io.fmax);
    goto bad_opt;
  }
  co.deck = argv[optind];

  fm_error err = {0};
  fm_table *t = NULL;
  fm_identification *id = NULL;
  double *tv = NULL, *yv = NULL;
  char *text = NULL;
  int rc = FM_OK, ncol = 0, cy[FM_ID_MAXCH];
  const char *cname[FM_ID_MAXCH];
  fm_cli_outset(&co);
  if (fm_table_read(co.deck, &t, &err) || fm_cli_outputs_check(&co, &err))
    goto fail;
  int ct = 0;
  if (tname)
    ct = pick_column(t, tname, "time", &err);
  else if ((ct = fm_table_column(t, "t")) < 0 && (ct = fm_table_column(t, "time")) < 0)
    ct = 0;
  if (ct < 0)
    goto fail;
  if (colspec) {
    for (char *sv = NULL, *nm = strtok_r(colspec, ",", &sv); nm; nm = strtok_r(NULL, ",", &sv)) {
      if (ncol == FM_ID_MAXCH) {
        fm_fail(&err, FM_EINPUT, "%s: --column names more than %d signals", t->path, FM_ID_MAXCH);
        goto fail;
      }
      if ((cy[ncol] = pick_column(t, nm, "signal", &err)) < 0)
        goto fail;
      for (int j = 0; j < ncol; j++)
        if (cy[j] == cy[ncol]) {
          fm_fail(&err, FM_EINPUT, "%s: --column names '%s' twice", t->path, t->names[cy[j]]);
          goto fail;
        }
      if (cy[ncol] == ct) {
        fm_fail(&err, FM_EINPUT, "%s: --column '%s' is the time column", t->path, t->names[ct]);
        goto fail;
      }
      ncol++;
    }
    if (ncol == 0) {
      fm_fail(&err, FM_EINPUT, "%s: --column names no column", t->path);
      goto fail;
    }
  } else {
    cy[0] = fm_table_column(t, "d_rtp");
    for (int i = 0; i < t->ncols && cy[0] < 0; i++)
      if (i != ct)
        cy[0] = i;
    if (cy[0] < 0 || cy[0] == ct) {
      fm_fail(&err, FM_EINPUT, "%s: %s, expected a signal column besides the time '%s'", t->path,
              t->ncols == 1 ? "one column only" : "the signal column is the time column",
              t->names[ct]);
      goto fail;
    }
    ncol = 1;
  }
  for (int j = 0; j < ncol; j++)
    cname[j] = t->names[cy[j]];
  long r0 = 0, r1 = 0;
  double dt = 0.0;
  if (select_rows(t, ct, from, to, &r0, &r1, &dt, &err))
    goto fail;
  long n = r1 - r0;
  tv = malloc((size_t)n * sizeof *tv);
  yv = malloc((size_t)n * (size_t)ncol * sizeof *yv);
  if (!tv || !yv) {
    fm_fail(&err, FM_ESYS, "out of memory");
    goto fail;
  }
  const double *ych[FM_ID_MAXCH];
  for (int j = 0; j < ncol; j++)
    ych[j] = yv + (size_t)j * (size_t)n;
  for (long i = 0; i < n; i++) {
    tv[i] = fm_table_at(t, r0 + i, ct);
    for (int j = 0; j < ncol; j++)
      yv[(size_t)j * (size_t)n + (size_t)i] = fm_table_at(t, r0 + i, cy[j]);
  }
  fm_error e2 = {0};
  fm_status st = fm_identify_multi(ych, ncol, n, dt, &io, &id, &e2);
  if (st) {
    if (ncol == 1)
      fm_fail(&err, st, "%s: column '%s': %s", t->path, cname[0], e2.msg);
    else
      fm_fail(&err, st, "%s: columns %s..%s: %s", t->path, cname[0], cname[ncol - 1], e2.msg);
    goto fail;
  }
  fm_ident_report rep = {t->path, cname[0], t->names[ct], tv[0], tv[n - 1], tv,
                         yv,      id,       ncol,         cname, ych};
  const char *fig = co.plot ? fm_cli_plot_file(&co, &err) : NULL;
  if (co.plot && (!fig || fm_plot_identify(&rep, fig, &err)))
    goto fail;
  text = fm_render_identify(&rep, (fm_format)co.format);
  if (!text) {
    fm_fail(&err, FM_ESYS, "out of memory rendering the result");
    goto fail;
  }
  if ((rc = fm_cli_emit(&co, text)))
    goto done;
  if (!id->fit_converged) {
    fputs("flexmodal: warning: the fit did not converge: frequencies are the starting values "
          "(spectral peaks or stable poles), no damping\n",
          stderr);
    fprintf(stderr, "flexmodal: %s\n",
            relax ? "numerical checks failed (--relax: exit 0)" : "numerical checks failed");
    rc = relax ? FM_OK : FM_ENUM;
  }
  goto done;
fail:
  rc = fm_cli_report(&err);
  if (rc == FM_ENUM && relax) {
    fputs("flexmodal: numerical checks failed (--relax: exit 0)\n", stderr);
    rc = FM_OK;
  }
done:
  free(text);
  free(tv);
  free(yv);
  fm_identification_free(id);
  fm_table_free(t);
  fm_outset_free(co.os);
  free(colspec);
  return rc;
bad_opt:
  free(colspec);
  return rc0;
}

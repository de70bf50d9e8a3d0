#!/usr/bin/env python3
"""readme_figures.py -- every figure README.md prints, made from the tool's output.

README.md marks each generated piece with a pair of HTML comments (invisible when
the Markdown is rendered):

    <!-- fig:NAME -->            a block: the lines up to the closing marker
    ...
    <!-- /fig -->

or inline, inside a sentence: `<!-- fig:NAME -->text<!-- /fig -->`.  REGISTRY
below says, for each NAME, the exact commands run with the built `flexmodal`
(from the source directory, so a deck named meshes/x.ini prints as such) and
how their output becomes the piece: verbatim text, a Markdown table made from
the command's JSON, or a sentence with the numbers filled in.  Decks the
figures need beyond meshes/ are written here and given on standard input
(`flexmodal CMD -`).

Measured figures that cannot be reproduced exactly (timings, peak RSS, fuzz
execution counts, coverage) are not re-measured: kind "measured" pieces are
copied from the bench result files bench/results*.md (written by the bench
scripts, each naming its machine and date), so --check verifies README.md
against those files.

usage: docs/readme_figures.py [--bin build/flexmodal] [--src DIR] [--readme FILE]
                              (--write | --check | --list) [--all] [--only NAME,...]

  --write   regenerate README.md in place (every figure, the slow ones included)
  --check   regenerate into memory; exit 1 with a unified diff when anything differs
  --all     with --check: also the figures marked slow (excluded from ctest's
            readme_figures; at present only bad-input-count, which reruns
            tests/cli/bad_input.sh)
  --list    the registry: each figure, its kind and the commands it runs

Python standard library only.
"""

import argparse
import difflib
import json
import math
import os
import re
import subprocess
import sys
import tempfile
import time

REGISTRY = {}  # name -> (function, kind, slow, doc)


def fig(name, kind="run", slow=False):
    """Register a figure: kind "run" (from flexmodal runs) or "measured" (from bench/)."""

    def deco(fn):
        assert name not in REGISTRY, name
        REGISTRY[name] = (fn, kind, slow, (fn.__doc__ or "").strip())
        return fn

    return deco


class Ctx:
    """Runs the command (cached: a command line and its stdin run once)."""

    def __init__(self, binary, src):
        self.bin = binary
        self.src = src
        self.cache = {}
        self.log = []  # commands of the current figure
        self.tmp = tempfile.mkdtemp(prefix="readme-figures.")

    def run(self, *args, stdin=None, codes=(0,), stderr=False):
        """stdout of `flexmodal ARGS` (stdin: text fed to it); stderr too when asked."""
        key = (args, stdin)
        shown = "flexmodal " + " ".join(args) + (" < (deck below)" if stdin else "")
        self.log.append(shown)
        if key not in self.cache:
            p = subprocess.run([self.bin, *args], cwd=self.src, input=stdin,
                               capture_output=True, text=True)
            if p.returncode not in codes:
                raise SystemExit(f"readme_figures: `{shown}` exited {p.returncode}:\n{p.stderr}")
            self.cache[key] = (p.stdout, p.stderr)
        out, err = self.cache[key]
        return (out, err) if stderr else out

    def json(self, *args, stdin=None, codes=(0,)):
        return json.loads(self.run(*args, "--format", "json", stdin=stdin, codes=codes))

    def deck(self, name):
        with open(os.path.join(self.src, "meshes", name + ".ini")) as f:
            return f.read()

    def read(self, rel):
        with open(os.path.join(self.src, rel)) as f:
            return f.read()


# ----------------------------------------------------------------- helpers

def code(text):
    return "```\n" + text.rstrip("\n") + "\n```"


def g(x, digits=3):
    """x to `digits` significant digits, %g style."""
    return f"{x:.{digits}g}"


def e1(x):
    return f"{x:.1e}"


def pct(x, d=1):
    return f"{x:.{d}f}"


def md_table(header, align, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "|".join(align) + "|"]
    out += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(out)


def bench_table(text):
    """The first Markdown table of a bench file: (header, rows)."""
    lines = [l for l in text.splitlines() if l.startswith("|")]
    cells = [[c.strip() for c in l.strip().strip("|").split("|")] for l in lines]
    return cells[0], cells[2:]


def bench_head(text):
    """A bench file's provenance: the machine (its 'Machine:' sentence) and the date."""
    m = re.search(r"^Machine: (.*?)\.(?:\s|$)", text, re.S | re.M)
    machine = " ".join(m.group(1).split()) if m else "machine not stated"
    machine = re.sub(r"; \d{4}-\d\d-\d\d.*$", "", machine)
    d = re.search(r"\d{4}-\d\d-\d\d", text)
    return f"{machine}; {d.group(0) if d else 'date not stated'}"


PAPER_DECKS = ["steel_nocable", "steel_cable", "copper_nocable", "copper_cable",
               "aluminium_nocable", "aluminium_cable"]


def with_sections(deck, extra):
    """The deck text plus extra INI lines (sections the deck does not have)."""
    return deck.rstrip("\n") + "\n\n" + extra.strip("\n") + "\n"


# ----------------------------------------------------------- Set up, modal

@fig("modal-default")
def _(c):
    """`flexmodal modal`, verbatim."""
    return code(c.run("modal"))


@fig("modal-est-ratio")
def _(c):
    """`flexmodal modal --format json`: range of err_est / |rel_diff| over the modes."""
    m = c.json("modal")["modes"]
    r = [x["err_est"] / abs(x["rel_diff"]) for x in m]
    lo, hi = f"{min(r):.2f}", f"{max(r):.2f}"
    return f"{lo}x" if lo == hi else f"{lo}-{hi}x"


# ----------------------------------------------------------------- studies

@fig("converge")
def _(c):
    """`flexmodal converge`, verbatim."""
    return code(c.run("converge"))


@fig("sweep-findings")
def _(c):
    """`flexmodal sweep --param P --from 0.99 p --to 1.01 p --steps 2` for Gamma_p, Mp, K
    (d ln f / d ln p as tests/test_study.c computes it) and `sweep --param Gamma_p --from 0
    --to 2 --steps 3` (mode 1's drop over [0, 1] against [1, 2])."""
    nd = c.json("modal")["model"]["nondimensional"]
    el = {}
    for p in ("Gamma_p", "Mp", "K"):
        v = nd[p]
        a, b = 0.99 * v, 1.01 * v
        pts = c.json("sweep", "--param", p, "--from", repr(a), "--to", repr(b),
                      "--steps", "2")["sweeps"][0]["points"]
        el[p] = [(math.log(pts[1]["fe_hz"][j]) - math.log(pts[0]["fe_hz"][j])) /
                 (math.log(pts[1]["value"]) - math.log(pts[0]["value"])) for j in range(3)]
    pts = c.json("sweep", "--param", "Gamma_p", "--from", "0", "--to", "2",
                  "--steps", "3")["sweeps"][0]["points"]
    f1 = [p["fe_hz"][0] for p in pts]
    ratio = (f1[0] - f1[1]) / (f1[1] - f1[2])
    return (f"mode 1's sensitivity d ln f / d ln p at the Table 1 values is "
            f"{el['Gamma_p'][0]:.2f} to Gamma_p against {el['Mp'][0]:.2g} to Mp and "
            f"{el['K'][0]:.2g} to K, and mode 1 drops {ratio:.0f}x more over Gamma_p in "
            f"[0, 1] than in [1, 2]")


@fig("shapes")
def _(c):
    """`flexmodal shapes --modes 3`, verbatim."""
    return code("$ ./build/flexmodal shapes --modes 3\n" + c.run("shapes", "--modes", "3"))


@fig("shapes-mode2")
def _(c):
    """`flexmodal shapes --modes 3 --format json`: mode 2's share of the hub rotation."""
    d = c.json("shapes", "--modes", "3")
    return f"{100 * d['modes'][1]['effective_fraction']:.0f} %"


@fig("converge-stepped")
def _(c):
    """`flexmodal converge meshes/stepped_link.ini`, verbatim."""
    return code("$ ./build/flexmodal converge meshes/stepped_link.ini\n" +
                c.run("converge", "meshes/stepped_link.ini"))


@fig("sweep-kt")
def _(c):
    """`flexmodal sweep --param hub.kt --from 1e-2 --to 1e8 --steps 6 --log --format json`
    on the bundled deck, beside its limits: `modal -` on the same link with `[hub] type =
    free` (jm = 0) and `modal` (the clamped hub, FE beside the determinant)."""
    pts = c.json("sweep", "--param", "hub.kt", "--from", "1e-2", "--to", "1e8", "--steps", "6",
                 "--log")["sweeps"][0]["points"]
    rows = [[f"{p['value']:g}"] + [f"{f:.6f}" for f in p["fe_hz"]] +
            [f"{max(abs(a - b) / b for a, b in zip(p['fe_hz'], p['exact_hz'])):.1e}"]
            for p in pts]
    free = c.deck("steel_cable") + "\n[hub]\ntype = free\njm = 0\n"
    fm = c.json("modal", "-", "--modes", "4", stdin=free)["modes"]
    rows.append(["0 (free hub; exact)", "rigid"] +
                [f"{m['exact_hz']:.6f}" for m in fm[1:3]] + [""])
    cm = c.json("modal", "--modes", "3")["modes"]
    rows.append(["clamped (determinant)"] + [f"{m['analytic_hz']:.6f}" for m in cm] + [""])
    return md_table(["kt [N m/rad]", "f1 [Hz]", "f2 [Hz]", "f3 [Hz]", "FE vs exact"],
                    ["---:", "---:", "---:", "---:", "---:"], rows)


def bound(x, floor=1e-12):
    """A round-off-level figure as a bound (it moves with summation order)."""
    return f"< {floor:.0e}" if x < floor else f"{x:.1e}"


@fig("statespace-table1")
def _(c):
    """`flexmodal statespace - --input hub_torque --output hub_angle,tip_position,root_moment
    --modes 4` on the bundled deck with `[hub] type = free, jm = 1e-4` (stdin), beside
    `modal -` on the same deck: the kept modes and the static gains (elastic, inertia
    relief) with the correction and without it."""
    deck = c.deck("steel_cable") + "\n[hub]\ntype = free\njm = 1e-4\n"
    p = json.loads(c.run("statespace", "-", "--input", "hub_torque", "--output",
                         "hub_angle,tip_position,root_moment", "--modes", "4", stdin=deck))
    m = c.json("modal", "-", "--modes", "4", stdin=deck)["modes"]
    rows = []
    for a, b in zip(p["modes"], m):
        d = "-" if a["rigid"] else bound(abs(a["hz"] / b["fe_hz"] - 1))
        rows.append([str(a["mode"]), "0 (rigid)" if a["rigid"] else f"{a['hz']:.9f}",
                     "0 (rigid)" if a["rigid"] else f"{b['fe_hz']:.9f}", d])
    t1 = md_table(["mode", "plant: omega_i / 2 pi [Hz]", "modal [Hz]", "difference"],
                  ["---:", "---:", "---:", "---:"], rows)
    sg = p["static_gain"]
    rows = []
    for k, o in enumerate(p["outputs"]):
        f = sg["full"][k]
        rows.append([f"`{o['name']}` [{o['unit']}/N m]", f"{f:.6g}",
                     bound(abs(sg["reduced"][k] / f - 1)),
                     f"{abs(sg['uncorrected'][k] / f - 1):.2g}"])
    t2 = md_table(["output", "full model", "reduced, corrected: error", "uncorrected: error"],
                  [":---", "---:", "---:", "---:"], rows)
    return t1 + "\n\n" + t2


@fig("response-table1")
def _(c):
    """`flexmodal response - --input hub_torque --output tip_position --modes 10 --elements
    400 --points 9` on the bundled deck with `[hub] type = free, jm = 1e-4` (stdin): the
    exact (undamped) response beside the reduced plant's, and the band's maximum error."""
    deck = c.deck("steel_cable") + "\n[hub]\ntype = free\njm = 1e-4\n"
    r = c.json("response", "-", "--input", "hub_torque", "--output", "tip_position",
               "--modes", "10", "--elements", "400", "--points", "9", stdin=deck)
    rows = []
    for p in r["points"]:
        rows.append([f"{p['hz']:.4g}", f"{p['exact_mag']:.6e}", f"{p['exact_phase_deg']:.0f}",
                     f"{p['reduced_mag']:.6e}", f"{p['reduced_phase_deg']:.0f}",
                     e1(p["rel_error"])])
    t = md_table(["Hz", "exact \\|G\\| [m/N m]", "phase [deg]", "reduced \\|G\\|",
                  "phase [deg]", "error"], ["---:"] * 6, rows)
    return t + (f"\n\nMaximum error below {r['band_hz']:.4g} Hz (half the 10th mode's "
                f"frequency): {e1(r['max_error'])}.")


@fig("control-example")
def _(c):
    """The worked example of "Control design": `flexmodal statespace
    meshes/steel_cable_motor.ini --input hub_torque --output hub_angle,tip_position --modes 10
    --elements 400`, `flexmodal modal` of the same deck with the hub clamped (stdin) and
    `flexmodal response` of both pairs (JSON): the plant's poles beside the exact zeros of
    hub_torque -> hub_angle and the clamped link's frequencies, the static gains, the
    band's maximum errors."""
    deck = "meshes/steel_cable_motor.ini"
    common = ("--modes", "10", "--elements", "400")
    p = json.loads(c.run("statespace", deck, "--input", "hub_torque", "--output",
                         "hub_angle,tip_position", *common))
    ra = c.json("response", deck, "--input", "hub_torque", "--output", "hub_angle", *common)
    rt = c.json("response", deck, "--input", "hub_torque", "--output", "tip_position", *common)
    clamped = "\n".join(l for l in c.read(deck).splitlines()
                        if not l.startswith(("type", "jm", "[hub]")))
    mc = c.json("modal", "-", *common, stdin=clamped)["modes"]
    rows = []
    z = ra["exact_zeros_hz"]
    for k, m in enumerate(p["modes"]):
        zero = f"{z[k - 1]:.6f}" if 0 < k <= len(z) else "-"
        cl = f"{mc[k - 1]['fe_hz']:.6f}" if 0 < k <= len(mc) else "-"
        rows.append([str(m["mode"]), "0 (rigid, double)" if m["rigid"] else f"{m['hz']:.6f}",
                     zero, cl])
    t = md_table(["mode", "pole: omega_i / 2 pi [Hz]",
                  "exact zero of hub_angle [Hz]", "clamped hub, `modal` [Hz]"],
                 ["---:", "---:", "---:", "---:"], rows)
    sg = p["static_gain"]
    return (t + "\n\n" +
            f"Elastic static compliance (inertia relief): hub angle {sg['full'][0]:.6g} rad/N m, "
            f"tip position {sg['full'][1]:.6g} m/N m, reduced equal to the full model's to "
            f"{bound(sg['max_rel_error'])} (without the correction: "
            f"{sg['max_rel_error_uncorrected']:.2g}). Largest magnitude error of the 10 modes "
            f"against the exact response below {ra['band_hz']:.4g} Hz (200 points): "
            f"{e1(ra['max_error'])} for the hub angle, {e1(rt['max_error'])} for the tip "
            f"position.")


@fig("shapes-rig")
def _(c):
    """`flexmodal shapes meshes/steel_cable_rig.ini --modes 3`, verbatim."""
    return code("$ ./build/flexmodal shapes meshes/steel_cable_rig.ini --modes 3\n" +
                c.run("shapes", "meshes/steel_cable_rig.ini", "--modes", "3"))


@fig("validate-prose")
def _(c):
    """`flexmodal validate --format json`: Eq. 36 and the paper's relative errors."""
    cmp_ = c.json("validate")["comparisons"]
    eq36 = next(x for x in cmp_ if x["source"] == "Eq. 36")
    rads = re.search(r"\(([\d.]+) rad/s\)", eq36["quantity"]).group(1)
    errs = [x for x in cmp_ if x["quantity"].startswith("error [%]")]
    parts = []
    for x in errs:
        own = re.search(r"printed values: ([\d.]+) %", x["note"]).group(1)
        parts.append(f"{x['ours']:.3g} % (stated {x['paper']:g}; from its own printed values "
                     f"{own})")
    return (f"Eq. 36 ({rads} rad/s = {eq36['ours']:.5g} Hz; the paper prints 8.26, a typo), "
            f"the ANSYS, ADAMS and experimental values, and the relative errors the paper "
            f"states recomputed from our values and from its own printed ones: "
            + ", ".join(parts))


# --------------------------------------------------------------- simulate

def sim_text(out):
    """simulate's text with its wall time masked (it is a measurement)."""
    return re.sub(r"(; \d+ halvings; )[\d.]+ s$", r"\1(wall time) s", out, flags=re.M)


@fig("simulate-sample")
def _(c):
    """`flexmodal simulate --elements 40`, verbatim but for the wall time on the steps
    line (a measurement, shown as "(wall time)")."""
    return code("$ ./build/flexmodal simulate --elements 40\n" +
                sim_text(c.run("simulate", "--elements", "40")))


@fig("response-eta")
def _(c):
    """`response --eta 0.02`, hub_torque -> tip_position, 10 modes, 400 elements, Table 1
    on the motor with cables and without: the largest error of the reduced model below
    half its 10th frequency, and the diagonal modal loss factor's figure it replaced."""
    r = [c.json("response", f"meshes/{d}.ini", "--input", "hub_torque", "--output",
                "tip_position", "--modes", "10", "--eta", "0.02", "--elements", "400")
         for d in ("steel_cable_motor", "steel_nocable_motor")]
    return (f"largest error below {r[0]['band_hz']:.0f} Hz of {e1(r[0]['max_error'])} "
            f"({e1(r[1]['max_error'])} without cables")


@fig("simulate-motor")
def _(c):
    """`flexmodal simulate meshes/pd_motor.ini`: its control and motion lines and the
    motor's block of the summary, verbatim."""
    lines = c.run("simulate", "meshes/pd_motor.ini").splitlines()
    keep = [l for l in lines if l.startswith(("control ", "motion "))]
    i = next(k for k, l in enumerate(lines) if l.startswith("motor ("))
    keep.append("...")
    keep.append(lines[i])
    for l in lines[i + 1:]:
        if not l.startswith("  ") or l.startswith("  energy"):
            break
        keep.append(l)
    return code("$ ./build/flexmodal simulate meshes/pd_motor.ini\n" + "\n".join(keep))


def sim(c, deck=None, *args, stdin=None):
    """The plain HHT history at the default step (`--history hht`: what the library's
    fm_simulate returns by default, which tests/test_transient.c and test_trajectory.c
    check these figures against)."""
    a = ("simulate",) + ((deck,) if deck else ()) + ("--elements", "40", "--history", "hht") + args
    return c.json(*a, stdin=stdin, codes=(0, 3))


@fig("simulate-centrifugal")
def _(c):
    """`flexmodal simulate - --elements 40` on steel_nocable / steel_cable with and without
    `[simulate] centrifugal = yes`."""
    def s(name, on):
        deck = c.deck(name)
        if on:
            deck = with_sections(deck, "[simulate]\ncentrifugal = yes")
        return sim(c, "-", stdin=deck)["summary"]
    nc0, nc1 = s("steel_nocable", 0), s("steel_nocable", 1)
    c0, c1 = s("steel_cable", 0), s("steel_cable", 1)
    mm = lambda x: 1e3 * x
    ch = 100 * (nc1["peak_drtp_move_m"] / nc0["peak_drtp_move_m"] - 1)
    return (f"peak d_rtp during the move {mm(nc0['peak_drtp_move_m']):.1f} -> "
            f"{mm(nc1['peak_drtp_move_m']):.1f} mm without cables ({ch:+.1f} %), "
            f"{mm(c0['peak_drtp_move_m']):.3f} -> {mm(c1['peak_drtp_move_m']):.3f} mm with cables; "
            f"overshoot after the move {mm(c0['overshoot_m']):.3f} -> {mm(c1['overshoot_m']):.3f} mm "
            f"with cables")


@fig("simulate-compression")
def _(c):
    """`flexmodal simulate --elements 40 --format json`: the peak tension of the taut
    cable whose compression the paper's model (T0 = 0) leaves out, from the warning."""
    w = " ".join(sim(c)["warnings"])
    return re.search(r"tension \(peak ([0-9.]+ N)\) compresses the link", w).group(1)


@fig("simulate-dt")
def _(c):
    """`flexmodal simulate --elements 40 --format json`: the default step (`dt_default_s`,
    where the error control starts)."""
    return f"{1e3 * sim(c)['run']['dt_default_s']:.2f} ms"


@fig("simulate-rtol")
def _(c):
    """`flexmodal simulate --elements 40 --format json` (the default: extrapolated, rtol
    2e-3): the step the error control chose, the histories it took, its estimate."""
    d = c.json("simulate", "--elements", "40", codes=(0, 3))
    e = d["error_estimate"]
    return (f"dt = {1e3 * d['run']['dt_s']:.3g} ms after {e['histories']} histories, "
            f"estimated error {e['rel_error']:.2g}")


@fig("simulate-basis")
def _(c):
    """`flexmodal simulate --elements 40 [--basis 10] --format json`: the basis against the
    full model."""
    full, red = sim(c)["summary"], sim(c, None, "--basis", "10")["summary"]
    df = abs(red["identified_hz"] / full["identified_hz"] - 1)
    dp = max(abs(red[k] / full[k] - 1) for k in ("peak_drtp_move_m", "overshoot_m"))
    dp = max(dp, max(abs(a / b - 1) for a, b in zip(red["peak_tension_N"], full["peak_tension_N"])))
    return (f"10 modes reproduce the full model's identified frequency to {e1(df)} and its "
            f"peaks (d_rtp, overshoot, tensions) to {100 * dp:.2g} %")


@fig("simulate-six")
def _(c):
    """`flexmodal simulate meshes/DECK.ini --elements 40 --format json` for the six decks."""
    rows = []
    for name in ["steel_cable", "steel_nocable", "copper_cable", "copper_nocable",
                 "aluminium_cable", "aluminium_nocable"]:
        d = sim(c, f"meshes/{name}.ini")
        s, cab = d["summary"], "nocable" not in name
        warn = not cab and any("of the link length" in w for w in d["warnings"])
        rows.append([name, f"{s['identified_hz']:.6f}", f"{s['modal_f1_hz']:.6f}",
                     f"{s['identified_rel_diff']:.1e}",
                     f"{1e3 * s['peak_drtp_move_m']:.4g}" + (" *" if warn else ""),
                     f"{1e3 * s['overshoot_m']:.4g}",
                     str(s["alternations"]) if cab else "-",
                     f"{max(s['peak_tension_N']):.3g}" if cab else "-"])
    return md_table(["deck", "identified f1 [Hz]", "linearised modal f1 [Hz]", "rel. diff",
                     "peak d_rtp in the move [mm]", "overshoot [mm]", "cable alternations",
                     "peak tension [N]"],
                    ["---", "---:", "---:", "---:", "---:", "---:", "---:", "---:"], rows)


@fig("simulate-nocable-deflection")
def _(c):
    """`flexmodal simulate meshes/steel_nocable.ini --elements 40 --format json`: the
    deflection warning."""
    w = " ".join(sim(c, "meshes/steel_nocable.ini")["warnings"])
    return re.search(r"= ([\d.]+ %) of the link length", w).group(1)


def hold_deck(c, tip, t_end=10):
    return with_sections(c.deck("steel_cable"),
                         f"[motion]\nprofile = hold\n\n[simulate]\ninitial_tip = {tip}\n"
                         f"t_end = {t_end}")


@fig("simulate-pretension")
def _(c):
    """`flexmodal simulate - --elements 40 [--pretension 0.5]` on steel_cable with the hub held
    and the tip released from 0.3 mm, 10 s."""
    deck = hold_deck(c, "3e-4")
    a = sim(c, "-", stdin=deck)["summary"]
    b = sim(c, "-", "--pretension", "0.5", stdin=deck)["summary"]
    return (f"the identified f1 moves from {a['identified_hz']:.6f} to {b['identified_hz']:.6f} Hz "
            f"against the linearised {a['modal_f1_hz']:.6f} -> {b['modal_f1_hz']:.6f} Hz")


@fig("simulate-energy-nocable")
def _(c):
    """`flexmodal simulate - --elements 40` on steel_nocable, hub held, tip released from 2 mm."""
    deck = hold_deck(c, "2e-3").replace(c.deck("steel_cable"), c.deck("steel_nocable"))
    return e1(sim(c, "-", stdin=deck)["summary"]["energy_drift"])


@fig("simulate-energy")
def _(c):
    """`flexmodal simulate - --elements 40 --history hht [--dt DT/2^k]` on steel_cable, hub
    held, tip released from 2 mm, 10 s, k = 0..3."""
    deck = hold_deck(c, "2e-3")
    d0 = sim(c, "-", stdin=deck)
    dt = d0["run"]["dt_s"]
    rows = [[f"{dt:.2e} (default)", f"{d0['summary']['energy_drift']:.2e}"]]
    for k in (1, 2, 3):
        d = sim(c, "-", "--dt", repr(dt / 2 ** k), stdin=deck)
        rows.append([f"{d['run']['dt_s']:.2e}", f"{d['summary']['energy_drift']:.2e}"])
    return md_table(["dt [s]", "energy drift"], ["---:", "---:"], rows)


@fig("simulate-identify-history")
def _(c):
    """`flexmodal simulate --elements 40 --out H.csv`, then `flexmodal identify H.csv --from 1
    --peaks 5 --trend offset --format json` (simulate's own settings: five components, no
    drift): the
    component nearest simulate's f1."""
    h = os.path.join(c.tmp, "history.csv")
    s = c.json("simulate", "--elements", "40", "--out", h)["summary"]
    comps = c.json("identify", h, "--from", "1", "--peaks", "5", "--trend", "offset")["components"]
    f = min((x["freq_hz"] for x in comps), key=lambda x: abs(x - s["identified_hz"]))
    return f"{abs(f / s['identified_hz'] - 1):.0e}".replace("e-0", "e-")


# --------------------------------------------------------------- identify

def write_signal(path, fs, y):
    with open(path, "w") as f:
        f.write("t,y\n")
        for i, v in enumerate(y):
            f.write(f"{i / fs!r},{v!r}\n")


def damped(n, fs, fr, zeta, amp, phi):
    y = []
    for i in range(n):
        t = i / fs
        s = 0.0
        for k in range(len(fr)):
            w = 2.0 * math.pi * fr[k]
            sg = zeta[k] * w / math.sqrt(1.0 - zeta[k] * zeta[k])
            s += amp[k] * math.exp(-sg * t) * math.cos(w * t + phi[k])
        y.append(s)
    return y


def xorshift_gauss():
    """tests/test_identify.c's fixed-seed noise: xorshift64* uniforms through Box-Muller."""
    state = [0x9E3779B97F4A7C15]
    M = (1 << 64) - 1

    def uniform():
        r = state[0]
        r ^= r >> 12
        r ^= (r << 25) & M
        r ^= r >> 27
        state[0] = r
        return ((((r * 0x2545F4914F6CDD1D) & M) >> 11) + 0.5) / 9007199254740992.0

    def gauss():
        u1 = uniform()
        u2 = uniform()
        return math.sqrt(-2.0 * math.log(u1)) * math.cos(2.0 * math.pi * u2)

    return gauss


def close_modes_csv(c, name):
    """Issue 17's acceptance record as tests/test_identify.c builds it: modes 2.42 and 2.60 Hz
    (1.8 / T apart), damping 1 % and 2 %, three sensors with their own residues, offset 0.5,
    drift 0.03 /s, 2 % noise (the test's generator, sensor after sensor), 400 Hz, 10 s."""
    n, fs = 4000, 400.0
    amp = ((1.0, 0.8), (0.5, 0.9), (0.3, 0.4))
    ph = ((0.3, 1.3), (-0.5, 2.0), (1.0, -1.0))
    gauss = xorshift_gauss()
    cols = []
    for ch in range(3):
        y = damped(n, fs, (2.42, 2.60), (0.01, 0.02), amp[ch], ph[ch])
        noise = 0.02 * math.sqrt(sum(v * v for v in y) / n)
        cols.append([v + 0.5 + 0.03 * i / fs + noise * gauss() for i, v in enumerate(y)])
    p = os.path.join(c.tmp, name)
    with open(p, "w") as f:
        f.write("t,tip_acc,root_strain,hub_enc\n")
        for i in range(n):
            f.write(f"{i / fs!r},{cols[0][i]!r},{cols[1][i]!r},{cols[2][i]!r}\n")
    return p


@fig("identify-sample")
def _(c):
    """`flexmodal identify close.csv --column tip_acc,root_strain,hub_enc`: the text output on
    issue 17's three-sensor record (written here as tests/test_identify.c writes it)."""
    p = close_modes_csv(c, "close.csv")
    out = c.run("identify", p, "--column", "tip_acc,root_strain,hub_enc")
    out = out.replace(p, "close.csv")
    return code("$ flexmodal identify close.csv --column tip_acc,root_strain,hub_enc\n" + out)


@fig("identify-close")
def _(c):
    """`flexmodal identify close.csv --column tip_acc --format json` (the test's one-sensor
    record) and `--column tip_acc,root_strain,hub_enc` (three sensors): errors against the
    truth."""
    p = close_modes_csv(c, "close.csv")
    fr, zeta = (2.42, 2.60), (0.01, 0.02)
    amp = ((1.0, 0.8), (0.5, 0.9), (0.3, 0.4))
    one = sorted(c.json("identify", p, "--column", "tip_acc")["components"],
                 key=lambda x: x["freq_hz"])
    ef = [abs(one[k]["freq_hz"] / fr[k] - 1) for k in range(len(one))]
    ez = [abs(one[k]["zeta"] / zeta[k] - 1) for k in range(len(one))]
    three = sorted(c.json("identify", p, "--column", "tip_acc,root_strain,hub_enc")["components"],
                   key=lambda x: x["freq_hz"])
    er = max(abs(three[k]["residues"][ch]["amplitude"] / amp[ch][k] - 1)
             for k in range(len(three)) for ch in range(3))
    return (f"{len(one)} components, f to {ef[0]:.1e} and {ef[1]:.1e} (tolerance 1e-3), zeta to "
            f"{ez[0]:.1e} and {ez[1]:.1e} relative (tolerance 0.1); the three sensors together: "
            f"{len(three)} poles, every residue amplitude within {er:.1e} (tolerance 0.05)")


@fig("identify-tests")
def _(c):
    """`flexmodal identify FILE.csv --format json` on the two signals of tests/test_identify.c,
    written here with the same formulas and the same xorshift64* / Box-Muller noise (the CSV
    carries every double exactly)."""
    n, fs = 5000, 500.0
    fr, zeta = (2.7, 6.9), (0.02, 0.01)
    y = damped(n, fs, fr, zeta, (1.0, 0.4), (0.3, -1.1))
    mean = sum(y) / n
    ss = 0.0
    for v in y:
        ss += (v - mean) * (v - mean)
    noise = 0.05 * math.sqrt(ss / n)
    gauss = xorshift_gauss()
    y = [v + noise * gauss() for v in y]
    p = os.path.join(c.tmp, "two_modes.csv")
    write_signal(p, fs, y)
    comps = sorted(c.json("identify", p)["components"], key=lambda x: x["freq_hz"])
    ef = [abs(comps[k]["freq_hz"] / fr[k] - 1) for k in range(2)]
    ez = [abs(comps[k]["zeta"] / zeta[k] - 1) for k in range(2)]
    fs2, N = 100.0, 1000
    b = fs2 / 4096.0
    f = (137.0 + 0.37) * b
    y = [v + 0.75 for v in damped(N, fs2, (f,), (0.0,), (2.5,), (0.7,))]
    p = os.path.join(c.tmp, "sinusoid.csv")
    write_signal(p, fs2, y)
    s = c.json("identify", p)["components"][0]
    sf = c.json("identify", p, "--method", "fft")["components"][0]
    efit, efft = abs(s["freq_hz"] - f) / f, abs(sf["freq_fft_hz"] - f) / f
    ebin = abs(round(f / b) * b - f) / f
    return (f"f to {ef[0]:.1e} and {ef[1]:.1e} (tolerance 1e-3), zeta to {ez[0]:.1e} and "
            f"{ez[1]:.1e} relative (tolerance 0.05). A noiseless sinusoid between FFT bins: the "
            f"fit to {efit:.1e} relative, the interpolated FFT peak {efft:.1e}, the nearest bin "
            f"{ebin:.1e}")


# ------------------------------------------------------------- validation

@fig("tables-2-4")
def _(c):
    """`flexmodal validate --format json`: Tables 2 and 4, ours / paper."""
    cmp_ = [x for x in c.json("validate")["comparisons"] if x["source"] in ("Table 2", "Table 4")]
    cols = [("steel", "no cable"), ("steel", "cables"), ("copper", "no cable"),
            ("copper", "cables"), ("aluminium", "no cable"), ("aluminium", "cables")]
    rows = []
    for mode in range(1, 6):
        r = [str(mode)]
        for mat, cab in cols:
            x = next(x for x in cmp_ if x["quantity"] == f"{mat}, {cab}, mode {mode} [Hz]")
            star = " *" if x["status"] == "known" else ""
            ours = f"{x['ours']:.6f}" if x["ours"] < 1 else f"{x['ours']:#.7g}"
            paper = f"{x['paper']:.3f}" if x["paper"] < 1 else f"{x['paper']:#.4g}"
            r.append(f"{ours} / {paper}{star}")
        rows.append(r)
    return md_table(["mode", "steel, no cable", "steel, cables", "copper, no cable",
                     "copper, cables", "alu, no cable", "alu, cables"],
                    ["---"] * 7, rows)


@fig("tables-agree")
def _(c):
    """`flexmodal modal meshes/DECK.ini --format json` for the six decks: the largest
    FE-determinant difference."""
    return g(max(c.json("modal", f"meshes/{d}.ini")["checks"]["max_rel_diff"]
                 for d in PAPER_DECKS), 2)


@fig("tables-notes")
def _(c):
    """`flexmodal modal meshes/copper_cable.ini` and `meshes/steel_cable.ini --format json`:
    the misprint and the rounding margin of steel mode 5."""
    cu = c.json("modal", "meshes/copper_cable.ini")["modes"][0]["analytic_hz"]
    st = c.json("modal", "meshes/steel_cable.ini")["modes"][4]["analytic_hz"]
    return (f"the determinant gives {cu:.6g} Hz. Steel with cables, mode 5, is {st:.6f}, "
            f"{60.285 - st:.1e} Hz short of the rounding boundary of the printed 60.29")


# ---------------------------------------------------------- extended model

@fig("stepped-link")
def _(c):
    """`flexmodal modal meshes/stepped_link.ini`, verbatim."""
    return code("$ ./build/flexmodal modal meshes/stepped_link.ini\n" +
                c.run("modal", "meshes/stepped_link.ini"))


@fig("rig-axial")
def _(c):
    """`flexmodal modal meshes/steel_cable_rig.ini --format json`: the axial-flexibility
    effect."""
    return g(c.json("modal", "meshes/steel_cable_rig.ini")["checks"]["axial_flexibility_effect"], 2)


def pretension_deck(c, t0):
    return c.deck("steel_cable").replace("D = 0.1 ", f"D = 0.1\npretension = {t0!r}\n", 1)


@fig("buckling")
def _(c):
    """`flexmodal modal - --format json` on steel_cable with `pretension = 1`: the critical
    pre-tension; the loads from it and Table 1 (L = 0.6 m, D = 0.1 m, EI = 0.1775 N m^2)."""
    tc = c.json("modal", "-", stdin=pretension_deck(c, 1.0))["model"]["cable"]["critical_pretension"]
    L, D, EI = 0.6, 0.1, 0.1775
    comp = 2 * tc * L / math.sqrt(L * L + D * D)
    return (f"For Table 1, Tc = {tc:.4g} N (compression {comp:.3g} N). That is far above the "
            f"clamped-free Euler load pi^2 EI/(4 L^2) = {math.pi ** 2 * EI / (4 * L * L):.3g} N, "
            f"because the taut cables hold the tip sideways; the column is nearly clamped-pinned "
            f"(20.19 EI/L^2 = {20.19 * EI / L ** 2:.3g} N)")


@fig("pretension-table")
def _(c):
    """`flexmodal modal - --format json` on steel_cable with `[cable] pretension = T0`,
    T0 = 0, 1.25, 2.5, 3.75, 4.955 and 5.0 N (the last two 0.99 and 0.999 of the Tc the runs
    report)."""
    rows = []
    m = c.json("modal", "meshes/steel_cable.ini")["modes"]
    rows.append(["0", f"{m[0]['fe_hz']:.6f}", f"{m[1]['fe_hz']:.6f}"])
    for t0 in (1.25, 2.5, 3.75, 4.955, 5.0):
        # --relax: within 1 % of buckling the FE's own Tc error exceeds the 1e-6 check
        d = c.json("modal", "-", "--relax", stdin=pretension_deck(c, t0))
        m, tc = d["modes"], d["model"]["cable"]["critical_pretension"]
        label = f"{t0:.2f}" if t0 < 4 else f"{t0:.3f} ({t0 / tc:.3g} Tc)"
        rows.append([label, f"{m[0]['fe_hz']:.6f}", f"{m[1]['fe_hz']:.6f}" if t0 < 4 else ""])
    return md_table(["T0 [N]", "f1 [Hz]", "f2 [Hz]"], ["---:", "---:", "---:"], rows)


TABLE1_SEG = "[segment]\nlength = {len}\nEI = {ei}\nrho = {rho}\nelements = 100\n{extra}\n"
TAIL = ("[payload]\nmass = 0.01\ninertia = 3.537e-3\n{offset}\n[cable]\nk = 3700\nD = 0.1\n"
        "{pre}\n{hub}[analysis]\nmodes = 5\n")


def link_deck(segs, points=(), kt=None, jm=None, free=False, ex=0.0, ey=0.0, t0=0.0):
    s = "".join(TABLE1_SEG.format(len=l, ei=ei, rho=rho, extra=f"EA = {ea}" if ea else "")
                for l, ei, rho, ea in segs)
    for x, m, j, k in points:
        s += f"[point]\nx = {x}\nmass = {m}\ninertia = {j}\nk = {k}\n\n"
    hub = ""
    if free:
        hub = f"[hub]\ntype = free\njm = {jm}\n\n"
    elif kt:
        hub = f"[hub]\nkt = {kt}\njm = {jm}\n\n"
    off = f"offset_x = {ex}\noffset_y = {ey}\n" if ex or ey else ""
    return s + TAIL.format(offset=off, pre=f"pretension = {t0}\n" if t0 else "", hub=hub)


STEEL = (0.6, 0.1775, 0.164, None)
STEPS = [(0.2, 0.1775, 0.164, None), (0.2, 0.3, 0.2, None), (0.2, 0.1, 0.12, None)]
OPTIONS = [
    ("pre-tension 0.3 N, rigid axial", dict(segs=[STEEL], t0=0.3)),
    ("pre-tension 0.3 N, EA = 4.3e6 N", dict(segs=[(0.6, 0.1775, 0.164, 4.3e6)], t0=0.3)),
    ("hub spring kt = 50 N m/rad, jm = 1e-4 kg m^2", dict(segs=[STEEL], kt=50, jm=1e-4)),
    ("free hub, jm = 1e-4 kg m^2", dict(segs=[STEEL], free=True, jm=1e-4)),
    ("payload offset (0.01, 0.005) m, EA = 4.3e6 N",
     dict(segs=[(0.6, 0.1775, 0.164, 4.3e6)], ex=0.01, ey=0.005)),
    ("payload offset (0.01, 0.005) m, rigid axial", dict(segs=[STEEL], ex=0.01, ey=0.005)),
    ("three segments, 5 g + 1e-6 kg m^2 + 50 N/m at 0.3 m",
     dict(segs=STEPS, points=[(0.3, 0.005, 1e-6, 50)])),
    ("all of it together (T0 = 0.2 N)",
     dict(segs=[(0.2, 0.1775, 0.164, 4.3e6), (0.2, 0.3, 0.2, 6e6), (0.2, 0.1, 0.12, None)],
          points=[(0.3, 0.005, 1e-6, 50), (0.45, 0.002, 0, 0)], kt=50, jm=1e-4, ex=0.01,
          ey=0.005, t0=0.2)),
]


def options_runs(c):
    return [(what, c.json("modal", "-", stdin=link_deck(**kw))) for what, kw in OPTIONS]


@fig("extended-options")
def _(c):
    """`flexmodal modal - --format json` on the decks of OPTIONS (the cases of
    tests/test_link.c's fe_matches_exact, Table 1 with cables, 100 elements per segment)."""
    rows = []
    for what, d in options_runs(c):
        f = ["rigid" if m["rigid"] else f"{m['exact_hz']:.6f}" for m in d["modes"]]
        s = d["sturm"]
        rows.append([what] + f + [f"{d['checks']['max_rel_diff']:.1e}",
                                  f"{s['fe_count']} / {s['wittrick_williams_count']}"])
    return md_table(["option", "f1", "f2", "f3", "f4", "f5", "max rel. diff", "counts"],
                    ["---"] + ["---:"] * 6 + ["---"], rows)


@fig("extended-options-note")
def _(c):
    """The single-segment rows of extended-options: their largest FE-exact difference."""
    one = [d for what, d in options_runs(c) if len(d["model"]["segments"]) == 1]
    return e1(max(d["checks"]["max_rel_diff"] for d in one))


@fig("extended-roundoff")
def _(c):
    """`flexmodal modal meshes/stepped_link.ini --elements N --format json` (N per segment:
    333 .. 13334, three segments): FE against exact as the mesh grows."""
    parts = []
    for n in (333, 1000, 4000, 13334):
        d = c.json("modal", "meshes/stepped_link.ini", "--elements", str(n), "--relax",
                   codes=(0, 3))
        parts.append((f"{d['model']['elements']:,}", e1(d["checks"]["max_rel_diff"])))
    (n1, a1), (n2, a2), (n3, a3), (n4, a4) = parts
    return (f"FE and exact agree to {a1} at {n1}, {a2} at {n2}, {a3} at {n3} and {a4} at {n4} "
            f"elements in all (`modal meshes/stepped_link.ini --elements N`, N per segment)")


# -------------------------------------------------------------------- gap

def gap_case(c, name):
    return next(x for x in c.json("gap")["cases"] if x["case"] == name)


def row(case, effect, value=None, label=None):
    for r in case["rows"]:
        if r["effect"] == effect and (value is None or abs(r["value"] - value) < 1e-12 * max(1, abs(value))) \
                and (label is None or r["label"].startswith(label)):
            return r
    raise KeyError((case["case"], effect, value))


def paper_r2(case):
    p = row(case, "paper")
    return ((p["fe_f1"] - case["measured_f1"]) / (0.01 * case["measured_f1"])) ** 2 + \
        ((p["fe_f2"] - case["measured_f2"]) / (0.01 * case["measured_f2"])) ** 2


@fig("gap-pretension")
def _(c):
    """`flexmodal gap --format json`: steel with cables, the pre-tension rows and the
    measurements' change against the paper's model."""
    s = gap_case(c, "steel_cable")
    t1 = row(s, "t0", label="T0 = 0.1 Tcr")
    t3 = row(s, "t0", label="T0 = 0.3 Tcr")
    p = row(s, "paper")
    m1 = 100 * (s["measured_f1"] / p["fe_f1"] - 1)
    m2 = 100 * (s["measured_f2"] / p["fe_f2"] - 1)
    return (f"*Pre-tension is the effect that matches the direction of the gap with cables.* It "
            f"makes both cables taut, nearly doubling the tip spring (f2 {t1['change_f2_pct']:+.0f} % "
            f"at 0.1 Tc), while the compression it puts into the link lowers f1 "
            f"({t3['change_f1_pct']:.0f} % at 0.3 Tc). The measurements have f1 {abs(m1):.0f} % "
            f"{'low' if m1 < 0 else 'high'} and f2 {abs(m2):.0f} % {'low' if m2 < 0 else 'high'}.")


def fit_row(case):
    return next(r for r in case["rows"] if r["effect"] == "fit")


@fig("gap-copper")
def _(c):
    """`flexmodal gap --format json`: the fit of (T0, kt) to copper with cables."""
    s = gap_case(c, "copper_cable")
    f = s["fit"]
    return (f"*Copper with cables:* T0 = {f['t0']['estimate']:.3f} ± {f['t0']['se_prior']:.2g} N "
            f"with kt = {f['kt']['estimate']:.0f} ± {f['kt']['se_prior']:.2g} N m/rad reproduces "
            f"{fit_row(s)['fe_f1']:.3f} / {fit_row(s)['fe_f2']:.3f} Hz (measured "
            f"{s['measured_f1']:.3f} / {s['measured_f2']:.3f}; sum r^2 "
            f"{'below 1e-20' if f['sum_r2'] < 1e-20 else '= %.0e' % f['sum_r2']}). That "
            f"T0 is {100 * f['t0']['estimate'] / s['t0_crit']:.0f} % of the critical "
            f"{s['t0_crit']:.3g} N, and the kt is plausible for a small motor hub.")


@fig("gap-steel")
def _(c):
    """`flexmodal gap --format json`: the fit of (T0, kt) to steel with cables; sum r^2 of the
    paper's model from its row (sigma = 0.01)."""
    s = gap_case(c, "steel_cable")
    f, r = s["fit"], fit_row(s)
    bound = "at its upper bound (a clamped hub)" if f["kt"]["at_bound"] else \
        f"= {f['kt']['estimate']:.3g} N m/rad"
    return (f"*Steel with cables:* the best is T0 = {f['t0']['estimate']:.3f} ± "
            f"{f['t0']['se_prior']:.2g} N with kt {bound}. That gives {r['fe_f1']:.3f} / "
            f"{r['fe_f2']:.3f} Hz against {s['measured_f1']:.3g} / {s['measured_f2']:.3g}: f2 "
            f"stays {100 * (1 - r['fe_f2'] / s['measured_f2']):.1f} % low, and a softer hub only "
            f"lowers f2 further (sum r^2 = {f['sum_r2']:.3g}, against {paper_r2(s):.0f} for the "
            f"paper's model).")


@fig("gap-offset")
def _(c):
    """`flexmodal gap --format json`: the payload-offset rows of steel with cables."""
    s = gap_case(c, "steel_cable")
    ey, ex = row(s, "ey", 0.02), row(s, "ex", 0.02)
    return (f"*The payload offset is negligible:* ey = 20 mm moves f1 by "
            f"{abs(ey['change_f1_pct']):.2f} %, ex = 20 mm by {abs(ex['change_f1_pct']):.2f} % "
            f"with cables.")


@fig("gap-nocable")
def _(c):
    """`flexmodal gap --format json`: the measured change without cables."""
    a = [100 * (gap_case(c, n)["measured_f1"] / row(gap_case(c, n), "paper")["fe_f1"] - 1)
         for n in ("steel_nocable", "copper_nocable")]
    return (f"*Without cables the experiments are {a[0]:.1f} % (steel) and {a[1]:.1f} % (copper) "
            f"above the model.*")


@fig("fit-recovery")
def _(c):
    """`flexmodal modal - --format json` on Table 1 with T0 = 0.3 N, kt = 40 N m/rad,
    jm = 1e-4 kg m^2 (modes 1-3), then `flexmodal fit - --measured F1,F2,F3 --param t0
    --param kt --format json` on the same deck started from T0 = 0.05 N, kt = 500 N m/rad
    (the case of tests/test_fit.c)."""
    base = c.deck("steel_cable").replace("[analysis]\nmodes = 5", "[analysis]\nmodes = 3")

    def deck(t0, kt):
        return with_sections(base.replace("D = 0.1 ", f"D = 0.1\npretension = {t0}\n", 1),
                             f"[hub]\nkt = {kt}\njm = 1e-4")
    fe = [m["fe_hz"] for m in c.json("modal", "-", stdin=deck(0.3, 40))["modes"]]
    r = c.json("fit", "-", "--measured", ",".join(repr(f) for f in fe), "--param", "t0",
               "--param", "kt", stdin=deck(0.05, 500))
    est = {p["name"]: p["estimate"] for p in r["parameters"]}
    err = max(abs(est["t0"] / 0.3 - 1), abs(est["kt"] / 40 - 1))
    # at round-off the last digit depends on the BLAS build (CI runs three)
    return "better than 1e-12" if err < 1e-12 else f"{err:.0e}".replace("e-0", "e-")


# ------------------------------------------------------------ measurements

def measured_block(c, rel, keep=None, rows=None, script=None, how=None):
    """A table copied from a bench file (columns keep, rows filtered), with its provenance:
    the script that writes the file, or how it was recorded (how)."""
    text = c.read(rel)
    head, body = bench_table(text)
    idx = [head.index(k) for k in keep] if keep else list(range(len(head)))
    body = [r for r in body if rows is None or rows(r)]
    out = md_table([head[i] for i in idx],
                   ["---:" if all(re.match(r"^[-\d.,e+]+$", r[i]) for r in body) else "---"
                    for i in idx],
                   [[r[i] for i in idx] for r in body])
    src = f"written by `{script}`" if script else how
    return (f"Measured on {bench_head(text)} (copied from [`{rel}`]({rel}), {src}):\n\n{out}")


@fig("speed-simulate", kind="measured")
def _(c):
    """bench/results_simulate.md's table."""
    return measured_block(c, "bench/results_simulate.md", script="bash bench/simulate.sh")


@fig("speed-link", kind="measured")
def _(c):
    """bench/results_link.md's table."""
    return measured_block(c, "bench/results_link.md", script="bash bench/link.sh")


PERF_COLS = ["elements", "modes", "whole [ms]", "solve [ms]", "peak RSS [MB]",
             "max rel. err, modes 1-5", "max rel. err, all modes", "max est / max true", "Sturm"]


@fig("performance", kind="measured")
def _(c):
    """bench/results.md's table, the columns the README discusses."""
    return measured_block(c, "bench/results.md", keep=PERF_COLS,
                          rows=lambda r: r[1] == "5" or r[0] not in ("10", "1,000"),
                          script="python3 bench/bench.py")


def perf_rows(c):
    head, body = bench_table(c.read("bench/results.md"))
    num = lambda s: float(s.replace(",", ""))
    return head, [{h: (num(v) if re.match(r"^[-\d.,e+]+$", v) else v) for h, v in zip(head, r)}
                  for r in body]


@fig("performance-prose", kind="measured")
def _(c):
    """From bench/results.md: its exponent sentence, the solve's exponents 10^5 -> 10^6, the
    estimate's ratios."""
    text = c.read("bench/results.md")
    expo = re.search(r"^Whole-process time against N.*$", text, re.M).group(0)
    head, rs = perf_rows(c)
    solve = {(r["elements"], r["modes"]): r["solve [ms]"] for r in rs}
    e5 = math.log10(solve[(1e6, 5)] / solve[(1e5, 5)])
    e10 = math.log10(solve[(1e6, 10)] / solve[(1e5, 10)])
    rat = [r["max est / max true"] for r in rs]
    under = int(sum(r["est < true"] for r in rs))
    single = max(r["est/true, modes 1-5 (max)"] for r in rs)
    return (f"{expo} For the solve alone, 10^5 to 10^6 elements: exponent {e5:.2f} at 5 modes "
            f"({solve[(1e6, 5)]:.0f} ms / {solve[(1e5, 5)]:.0f} ms), {e10:.2f} at 10. The error "
            f"estimate bounds the true error in every row (`est < true` is {under} throughout "
            f"`bench/results.md`) and is within a factor of {min(rat):.3g}-{max(rat):.2g} of the "
            f"largest true error of modes 1-5; where the true errors are at round-off a single "
            f"mode's estimate can be up to {single:.0f}x its own error.")


@fig("roundoff-range", kind="measured")
def _(c):
    """From bench/results.md: modes 1-5's error from 10,000 elements up."""
    head, rs = perf_rows(c)
    big = [r["max rel. err, modes 1-5"] for r in rs if r["elements"] >= 1e4]
    return (f"modes 1-5 stay at round-off ({min(big):.1e} .. {max(big):.1e}) from 10,000 to "
            f"10^6 elements")


@fig("startup", kind="measured")
def _(c):
    """bench/results_startup.md's table."""
    text = c.read("bench/results_startup.md")
    if "Transcribed" in text:
        return measured_block(c, "bench/results_startup.md",
                              how="transcribed from hyperfine and bench_roots runs; "
                                  "`python3 bench/startup.py` re-measures")
    return measured_block(c, "bench/results_startup.md", script="python3 bench/startup.py")


@fig("hardening-measured", kind="measured")
def _(c):
    """bench/results_hardening.md's table."""
    return measured_block(c, "bench/results_hardening.md",
                          how="transcribed from `FUZZ_SECONDS=600 bash .ci/hardening fuzz` and "
                              "`bash .ci/coverage`")


@fig("bad-input-count", slow=True)
def _(c):
    """`sh tests/cli/bad_input.sh build/flexmodal meshes`: the number of cases it runs (slow:
    it reruns the whole suite, 20-40 s, which ctest runs anyway as cli_bad_input)."""
    if "bad" not in c.cache:
        p = subprocess.run(["sh", os.path.join(c.src, "tests/cli/bad_input.sh"), c.bin,
                            os.path.join(c.src, "meshes")], capture_output=True, text=True)
        c.log.append("sh tests/cli/bad_input.sh FLEXMODAL meshes")
        m = re.search(r"^# (\d+) cases, (\d+) passed", p.stdout, re.M)
        if not m or p.returncode:
            raise SystemExit("readme_figures: bad_input.sh failed:\n" + p.stdout[-2000:])
        c.cache["bad"] = m.group(1)
    return c.cache["bad"]


# ------------------------------------------------------------------ driver

# an opening marker inside inline code (`<!-- fig:NAME -->`, as in the README's own
# description of them) is text, not a marker
MARK = re.compile(r"(?<!`)<!-- fig:([\w-]+) -->(.*?)<!-- /fig -->", re.S)


def regenerate(readme, ctx, names, allslow):
    seen, skipped, errors, times = set(), [], [], {}

    def sub(m):
        name, old = m.group(1), m.group(2)
        if name not in REGISTRY:
            errors.append(f"README names an unknown figure '{name}'")
            return m.group(0)
        seen.add(name)
        fn, kind, slow, _ = REGISTRY[name]
        if (slow and not allslow) or (names and name not in names):
            skipped.append(name)
            return m.group(0)
        t = time.time()
        new = fn(ctx)
        times[name] = time.time() - t
        block = old.startswith("\n")
        body = "\n" + new + "\n" if block else new
        return f"<!-- fig:{name} -->{body}<!-- /fig -->"

    out = MARK.sub(sub, readme)
    missing = [n for n in REGISTRY if n not in seen]
    if missing:
        errors.append("figures with no marker in README: " + ", ".join(missing))
    return out, skipped, errors, times


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bin", default=None, help="the flexmodal command (default SRC/build/flexmodal)")
    ap.add_argument("--src", default=os.path.dirname(here), help="the source directory")
    ap.add_argument("--readme", default=None, help="default SRC/README.md")
    mode = ap.add_mutually_exclusive_group(required=True)
    mode.add_argument("--write", action="store_true")
    mode.add_argument("--check", action="store_true")
    mode.add_argument("--list", action="store_true")
    ap.add_argument("--all", action="store_true", help="also the slow figures")
    ap.add_argument("--only", default="", help="comma-separated figure names")
    a = ap.parse_args()
    src = os.path.abspath(a.src)
    binary = os.path.abspath(a.bin or os.path.join(src, "build", "flexmodal"))
    readme_path = a.readme or os.path.join(src, "README.md")
    if a.list:
        for name, (fn, kind, slow, doc) in REGISTRY.items():
            print(f"{name} [{kind}{', slow' if slow else ''}]\n    " +
                  "\n    ".join(doc.splitlines()))
        return 0
    ctx = Ctx(binary, src)
    with open(readme_path) as f:
        old = f.read()
    names = set(filter(None, a.only.split(",")))
    t0 = time.time()
    new, skipped, errors, times = regenerate(old, ctx, names, a.all or a.write)
    for e in errors:
        print("readme_figures: " + e, file=sys.stderr)
    if errors:
        return 2
    slow = sorted(times, key=times.get, reverse=True)[:3]
    print(f"readme_figures: {len(times)} figures in {time.time() - t0:.1f} s (slowest: " +
          ", ".join(f"{n} {times[n]:.1f} s" for n in slow) + ")" +
          (f"; not regenerated: {', '.join(skipped)}" if skipped else ""))
    if a.write:
        if new != old:
            with open(readme_path, "w") as f:
                f.write(new)
            print(f"readme_figures: wrote {readme_path}")
        else:
            print("readme_figures: README.md already up to date")
        return 0
    if new != old:
        sys.stdout.writelines(difflib.unified_diff(old.splitlines(True), new.splitlines(True),
                                                   "README.md", "README.md (regenerated)"))
        print("readme_figures: README.md differs from the tool's output; run "
              "`python3 docs/readme_figures.py --write` and review the diff", file=sys.stderr)
        return 1
    print("readme_figures: every generated figure matches")
    return 0


if __name__ == "__main__":
    sys.exit(main())

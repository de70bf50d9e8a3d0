#!/usr/bin/env python3
"""sim_accuracy.py -- the default `flexmodal simulate` run of every deck simulate
takes, against a converged reference (issue 15's acceptance: history within
0.1 % rms of it; the reported error estimate within 10x of the true error and
never below it).

Per deck:
  default    flexmodal simulate DECK --out d.csv --format json -o d.json
  reference  in time: --dt = the default's dt / 16 (Richardson history, every
             16th row kept: the default's time grid); accepted when its own
             estimated error (JSON error_estimate.rel_error) is < 1/50 of the
             default's true error, else dt / 32, dt / 64.
             in space: the default's step (--dt = its dt) at twice the deck's
             elements (--elements 2N, every segment): the change of the history
             against the default's is the spatial error the default carries at
             that step; it must be < 1/50 of the default's true (time) error
             for the time-only reference to stand as the converged one.
The true error of w_tip and d_rtp: rms of (default - reference) over the rows
of the default's grid (whole run, and t >= the move's end), relative to the
reference's rms over the same rows (tests/test_sim_error.c).  The estimate:
the JSON's rel_rms / rel_rms_after_move of the column, and rel_error (the
largest of them, what rtol bounds).

usage: python3 bench/sim_accuracy.py [--bin build/flexmodal] [--jobs 1]
                                     [--out bench/results_sim_accuracy.md] [DECK ...]
stdlib only.
"""

import argparse
import concurrent.futures as cf
import csv
import datetime
import json
import math
import os
import platform
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
DECKS = [
    "aluminium_cable",
    "aluminium_nocable",
    "copper_cable",
    "copper_nocable",
    "pd_motor",
    "pretensioned_hub",
    "steel_cable",
    "steel_nocable",
    "stepped_link",
]
REFUSED = {
    "all_features": "payload offset_y (refused at the deck line)",
    "steel_cable_rig": "payload offset_y (refused at the deck line)",
    "steel_cable_motor": "a free hub under a prescribed [motion] (refused)",
    "steel_nocable_motor": "a free hub under a prescribed [motion] (refused)",
}
COLS = ("w_tip", "d_rtp")
MAX_REF_STEPS = 2e6  # finer references than this are not run (reported)


def run(bin_, args, tmp, tag):
    """Run flexmodal simulate ARGS --out tag.csv --format json -o tag.json."""
    csvp, jsp = os.path.join(tmp, tag + ".csv"), os.path.join(tmp, tag + ".json")
    cmd = [bin_, "simulate"] + args + ["--out", csvp, "--format", "json", "-o", jsp]
    t0 = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if not os.path.exists(jsp):
        raise RuntimeError("%s: exit %d: %s" % (" ".join(cmd), p.returncode, p.stderr))
    with open(jsp) as f:
        js = json.load(f)
    return read_csv(csvp), js, wall, p.returncode


def read_csv(path):
    with open(path) as f:
        rows = [r for r in csv.reader(line for line in f if not line.startswith("#"))]
    head, data = rows[0], rows[1:]
    return {h: [float(r[i]) for r in data] for i, h in enumerate(head)}


def aligned(a, b):
    """Index pairs (i, j) of the rows of a and b at the same time."""
    ta, tb = a["t"], b["t"]
    pairs, j = [], 0
    for i, t in enumerate(ta):
        while j < len(tb) and tb[j] < t - 1e-9:
            j += 1
        if j < len(tb) and abs(tb[j] - t) <= 1e-9 * max(1.0, abs(t)):
            pairs.append((i, j))
    return pairs


def rel_err(a, b, col, pairs, t0):
    """rms(a - b) / rms(b) over the aligned rows at t >= t0."""
    se = sy = 0.0
    for i, j in pairs:
        if a["t"][i] >= t0 * (1.0 - 1e-12):
            e = a[col][i] - b[col][j]
            se += e * e
            sy += b[col][j] ** 2
    return math.sqrt(se / sy) if sy > 0 else float("nan")


def errors(a, b, t_move):
    pairs = aligned(a, b)
    if len(pairs) < 0.99 * len(a["t"]):
        raise RuntimeError("only %d of %d rows aligned" % (len(pairs), len(a["t"])))
    return {c: (rel_err(a, b, c, pairs, 0.0), rel_err(a, b, c, pairs, t_move)) for c in COLS}


def measure(bin_, deck):
    path = os.path.join(ROOT, "meshes", deck + ".ini")
    with tempfile.TemporaryDirectory(prefix="simacc_") as tmp:
        d, dj, dwall, drc = run(bin_, [path], tmp, "default")
        dt, tm = dj["run"]["dt_s"], dj["summary"]["t_move_end_s"]
        el = dj["run"]["elements"]
        out = {"deck": deck, "dt": dt, "steps": dj["run"]["steps"], "wall": dwall,
               "rc": drc, "tries": dj["error_estimate"].get("histories"),
               "est": dj["error_estimate"]["rel_error"], "elements": el,
               "est_col": {c: (dj["error_estimate"][c]["rel_rms"],
                               dj["error_estimate"][c]["rel_rms_after_move"]) for c in COLS}}
        for s in (16, 32, 64):
            if s > 16 and dj["run"]["t_end_s"] / (dt / s) > MAX_REF_STEPS:
                break  # reported as "reference not converged in time"
            r, rj, rwall, _ = run(bin_, [path, "--dt", repr(dt / s), "--every", str(s),
                                         "--relax"], tmp, "ref")
            true = errors(d, r, tm)
            worst = max(max(v) for v in true.values())
            rest = rj["error_estimate"]["rel_error"]
            if rest < worst / 50.0:
                break
        out.update(ref_div=s, ref_est=rest, ref_wall=rwall, true=true, worst=worst)
        # in space: the default's step at twice the elements (every segment)
        sp, _, swall, _ = run(bin_, [path, "--dt", repr(dt), "--elements", str(2 * el),
                                     "--relax"], tmp, "space")
        space = errors(d, sp, tm)
        out.update(space=max(max(v) for v in space.values()), space_wall=swall)
        return out


def verdict(o):
    bad = []
    if o["worst"] > 1e-3:
        bad.append("true > 0.1 %")
    ratio = o["est"] / o["worst"]
    if ratio < 1.0:
        bad.append("estimate < true")
    if ratio > 10.0:
        bad.append("estimate > 10x true")
    if o["ref_est"] >= o["worst"] / 50.0:
        bad.append("reference not converged in time")
    if o["space"] >= o["worst"] / 50.0:
        bad.append("spatial change >= 1/50")
    return "ok" if not bad else "; ".join(bad)


def table(res):
    lines = [
        "| deck | dt [s] | steps | tries | w_tip true whole / after | d_rtp true whole / after "
        "| estimate (rel_error) | est / worst true | ref dt | ref est / true | space / true "
        "| wall [s] | exit | verdict |",
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|",
    ]
    for o in res:
        t = o["true"]
        lines.append(
            "| %s | %.4g | %d | %s | %.2e / %.2e | %.2e / %.2e | %.2e | %.2f | dt/%d | %.1e | "
            "%.1e | %.1f | %d | %s |"
            % (o["deck"], o["dt"], o["steps"], o["tries"], t["w_tip"][0], t["w_tip"][1],
               t["d_rtp"][0], t["d_rtp"][1], o["est"], o["est"] / o["worst"], o["ref_div"],
               o["ref_est"] / o["worst"], o["space"] / o["worst"], o["wall"], o["rc"],
               verdict(o)))
    lines.append("")
    lines.append("Per column, the estimate against the true error (whole run; after the move):")
    lines.append("")
    lines.append("| deck | w_tip est / true | d_rtp est / true |")
    lines.append("|---|---:|---:|")
    for o in res:
        cells = []
        for c in COLS:
            e, t = o["est_col"][c], o["true"][c]
            cells.append("%.2f ; %.2f" % (e[0] / t[0], e[1] / t[1]))
        lines.append("| %s | %s | %s |" % (o["deck"], cells[0], cells[1]))
    lines.append("")
    for k, why in REFUSED.items():
        lines.append("- %s: out of scope, simulate refuses it: %s." % (k, why))
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bin", default=os.path.join(ROOT, "build", "flexmodal"))
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--out", default=os.path.join(HERE, "results_sim_accuracy.md"))
    ap.add_argument("decks", nargs="*", default=DECKS)
    a = ap.parse_args()
    load0 = os.getloadavg()
    t0 = time.time()
    res = []
    with cf.ThreadPoolExecutor(max_workers=a.jobs) as ex:
        futs = {ex.submit(measure, a.bin, k): k for k in a.decks}
        for fu in cf.as_completed(futs):
            res.append(fu.result())
            with open(a.out + ".partial", "w") as f:  # what is done so far
                f.write(table(res) + "\n")
    load1 = os.getloadavg()
    tab = table(res)
    print(tab)
    head = [
        "# simulate: the default run of every deck against a converged reference",
        "",
        "Date: %s UTC.  Machine: %s, %d cores; load average %.2f %.2f %.2f before, "
        "%.2f %.2f %.2f after (%d jobs; %.0f s in all)."
        % (datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M"),
           platform.machine(), os.cpu_count(), *load0, *load1, a.jobs, time.time() - t0),
        "",
        "Command: `python3 bench/sim_accuracy.py %s`" % " ".join(sys.argv[1:]),
        "",
        "True error: rms(default - reference) / rms(reference) of w_tip and d_rtp on the "
        "default's time grid, the whole run and after the move.  Reference: fixed --dt = the "
        "default's dt / 16 (Richardson), its own estimate / the default's worst true error in "
        "`ref est / true` (< 0.02 required); space: the default's step at twice the elements, "
        "the history's change over the worst true error (< 0.02).  Estimate: the JSON's "
        "error_estimate.rel_error (what rtol bounds; the largest of w_tip's and d_rtp's whole "
        "and after-the-move figures), `est / worst true` must be in [1, 10]; wall: the "
        "default run, whole process.",
        "",
    ]
    with open(a.out, "w") as f:
        f.write("\n".join(head) + tab + "\n")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""bench.py -- time and size flexmodal's modal solve (stdlib only).

For each mesh N and mode count k, runs `flexmodal modal --elements N --modes k
--format json` several times and records the median of: the whole process
(wall clock around the child), the library's own assembly and solve phases
(from the JSON), and the child's peak resident memory (wait4 rusage).  Also
the accuracy of modes 1-5 against the frequency determinant, the largest
ratio of the reported error estimate to the true error, the Sturm check and
the worst scaled residual.  Writes a Markdown table (default
bench/results.md) that the README quotes, headed by the machine it ran on.

usage: bench/bench.py [--bin build/flexmodal] [--out bench/results.md] [--quick]
"""
import argparse
import json
import math
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time

GRID = [(n, k) for n in (10, 100, 1000, 10_000, 100_000, 1_000_000) for k in (5, 10, 20)]
GRID += [(4_000, 5), (40_000, 5), (10_000, 1000), (20_000, 1000)]
QUICK = [(100, 5), (1000, 10), (10_000, 10), (100_000, 10)]


def runs_for(n, k):
    if k >= 1000:
        return 3
    return 5 if n >= 100_000 else 9


def run_once(binary, n, k):
    """One run: wall clock (posix_spawn to wait4), peak RSS (KB), parsed JSON."""
    args = [binary, "modal", "--elements", str(n), "--modes", str(k), "--format", "json",
            "--tol", "1", "--relax"]
    out = tempfile.TemporaryFile()
    fa = [(os.POSIX_SPAWN_DUP2, out.fileno(), 1),
          (os.POSIX_SPAWN_OPEN, 2, os.devnull, os.O_WRONLY, 0)]
    t0 = time.perf_counter()
    pid = os.posix_spawn(binary, args, os.environ, file_actions=fa)
    _, status, ru = os.wait4(pid, 0)
    wall = time.perf_counter() - t0
    if os.waitstatus_to_exitcode(status) != 0:
        sys.exit(f"flexmodal failed (N={n}, k={k}, status {status})")
    out.seek(0)
    return wall, ru.ru_maxrss, json.loads(out.read())


def machine():
    cpu = "unknown CPU"
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    mem = ""
    try:
        for line in open("/proc/meminfo"):
            if line.startswith("MemTotal"):
                mem = f"{int(line.split()[1]) / 2**20:.0f} GiB"
    except OSError:
        pass
    env = {k: v for k, v in os.environ.items() if k.startswith("OPENBLAS")}
    return (f"{cpu}, {os.cpu_count()} cores, {mem} RAM; {platform.system()} "
            f"{platform.release()}; Python {platform.python_version()}; env {env}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", default="build/flexmodal")
    ap.add_argument("--out", default="bench/results.md")
    ap.add_argument("--quick", action="store_true")
    a = ap.parse_args()
    grid = QUICK if a.quick else GRID
    rows, fits = [], {}
    for n, k in grid:
        if k > 2 * n:
            continue
        r = runs_for(n, k)
        walls, asm, sol, rsss, last = [], [], [], [], None
        for _ in range(r):
            w, rss, d = run_once(a.bin, n, k)
            walls.append(w)
            rsss.append(d["peak_rss_mb"] * 1024.0)
            asm.append(d["timing_s"]["assemble"])
            sol.append(d["timing_s"]["solve"])
            last = d
        rss = max(rsss)
        m = last["modes"]
        first = m[:5]
        worst = max(abs(x["rel_diff"]) for x in first)
        # a true error of exactly 0 (the FE value hit the determinant's double)
        # is counted as one unit of round-off
        eps = 2.220446049250313e-16
        est = [x["err_est"] if x["err_est"] is not None else float("nan") for x in first]
        ratio = max(e / max(abs(x["rel_diff"]), eps) for e, x in zip(est, first))
        ratio_worst = max(est) / max(worst, eps)
        under = sum(1 for e, x in zip(est, first) if not e >= abs(x["rel_diff"]))
        allw = max(abs(x["rel_diff"]) for x in m)
        res = max(x["scaled_residual"] for x in m)
        row = dict(n=n, k=k, runs=r, wall=statistics.median(walls), asm=statistics.median(asm),
                   solve=statistics.median(sol), rss=rss / 1024.0, worst5=worst, worst_all=allw,
                   est_ratio=ratio, est_worst=ratio_worst, under=under, sturm=last["sturm"]["result"],
                   levels=last["solver"]["mesh_levels"], windows=last["solver"]["slicing_windows"],
                   resid=res, method=last["solver"]["method"])
        rows.append(row)
        if k == 10:
            fits[n] = row["wall"]
        print(f"N={n:>8} k={k:>5}: {row['wall']*1e3:9.1f} ms (median of {r}), "
              f"{row['rss']:7.1f} MB, modes 1-5 {worst:.1e}, all {allw:.1e}, "
              f"Sturm {row['sturm']}", flush=True)
    ns = [n for n in sorted(fits) if 10_000 <= n <= 1_000_000]
    slope = None
    if len(ns) >= 2:
        xs = [math.log(n) for n in ns]
        ys = [math.log(fits[n]) for n in ns]
        mx, my = statistics.mean(xs), statistics.mean(ys)
        slope = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
    with open(a.out, "w") as f:
        f.write("# flexmodal benchmark\n\n")
        f.write(f"Machine: {machine()}.\n")
        f.write(f"Generated by `bench/bench.py` on {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}. ")
        f.write("Deck: the bundled Table 1 steel link with cables. Times are medians of the runs "
                "shown; `whole` is the wall clock of the process (start, read the deck, solve, "
                "check, write JSON); `assemble` and `solve` are the library's phases; memory is "
                "the largest peak RSS the process reported (getrusage, at the end of the "
                "analysis) over the runs.\n\n")
        f.write("| elements | modes | runs | whole [ms] | assemble [ms] | solve [ms] | peak RSS [MB] "
                "| levels | windows | max rel. err, modes 1-5 | max rel. err, all modes "
                "| est/true, modes 1-5 (max) | max est / max true | est < true | Sturm "
                "| max scaled residual |\n")
        f.write("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|\n")
        for r in rows:
            f.write(f"| {r['n']:,} | {r['k']} | {r['runs']} | {r['wall']*1e3:.1f} | "
                    f"{r['asm']*1e3:.1f} | {r['solve']*1e3:.1f} | {r['rss']:.1f} | {r['levels']} | "
                    f"{r['windows']} | {r['worst5']:.1e} | {r['worst_all']:.1e} | "
                    f"{r['est_ratio']:.3g} | {r['est_worst']:.3g} | {r['under']} | {r['sturm']} | "
                    f"{r['resid']:.2g} |\n")
        if slope is not None:
            f.write(f"\nWhole-process time against N for 10 modes, N = 10^4 .. 10^6: "
                    f"exponent {slope:.3f} (least squares on log-log).\n")
        f.write("\n`max rel. err` is |f_FE - f_exact| / f_exact against the frequency "
                "determinant (discretization plus round-off); `est/true` is the reported "
                "`err_est` over that error, the error floored at eps = 2.2e-16 (>= 1: the "
                "estimate bounds it); `max est / max true` "
                "compares the largest estimate with the largest error over modes 1-5; "
                "`est < true` counts modes 1-5 whose estimate fell below the true error (or "
                "had none).\n")
    print(f"wrote {a.out}" + (f"; exponent {slope:.3f}" if slope is not None else ""))


if __name__ == "__main__":
    main()

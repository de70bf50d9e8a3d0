#!/usr/bin/env python3
"""startup.py -- start-up cost of the command and the determinant's root timing.

Times whole runs of `flexmodal modal` (the bundled default deck) and
`flexmodal --version` (median of --runs process starts, wall clock from
Python's perf_counter around fork/exec/wait), reads the analysis's own time
from the JSON (`timing_s`: assemble + solve + analytic, median), and runs
`bench_roots` (the first 1000 roots of the determinant, median of 21, as it
reports).  Writes bench/results_startup.md, headed by the machine, which the
README copies (docs/readme_figures.py, figure "startup").

usage: python3 bench/startup.py [--bin build/flexmodal] [--roots build/bench_roots]
                                [--runs 200] [--out bench/results_startup.md]
Python standard library only.
"""

import argparse
import datetime
import json
import os
import platform
import statistics
import subprocess
import time


def machine():
    cpu = "unknown CPU"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    mem = ""
    try:
        with open("/proc/meminfo") as f:
            kb = int(f.readline().split()[1])
            mem = f", {kb / 2**20:.0f} GiB"
    except (OSError, ValueError, IndexError):
        pass
    return f"{cpu}, {os.cpu_count()} cores{mem}; Linux {platform.release()}"


def wall(cmd, runs):
    """Median wall time of cmd in ms: posix_spawn + waitpid (subprocess.run adds ~10 ms of
    Python around each start), stdout and stderr redirected to /dev/null."""
    acts = [(os.POSIX_SPAWN_OPEN, 1, os.devnull, os.O_WRONLY, 0),
            (os.POSIX_SPAWN_OPEN, 2, os.devnull, os.O_WRONLY, 0)]
    ts = []
    for _ in range(runs):
        t = time.perf_counter()
        pid = os.posix_spawn(cmd[0], cmd, os.environ, file_actions=acts)
        _, st = os.waitpid(pid, 0)
        ts.append(time.perf_counter() - t)
        if os.waitstatus_to_exitcode(st) != 0:
            raise SystemExit(f"{' '.join(cmd)} failed")
    return 1e3 * statistics.median(ts)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", default="build/flexmodal")
    ap.add_argument("--roots", default="build/bench_roots")
    ap.add_argument("--runs", type=int, default=200)
    ap.add_argument("--out", default="bench/results_startup.md")
    a = ap.parse_args()
    for _ in range(5):  # warm-up
        subprocess.run([a.bin, "modal"], stdout=subprocess.DEVNULL, check=True)
    modal = wall([a.bin, "modal"], a.runs)
    version = wall([a.bin, "--version"], a.runs)
    an = []
    for _ in range(21):
        d = json.loads(subprocess.run([a.bin, "modal", "--format", "json"], capture_output=True,
                                      text=True, check=True).stdout)
        an.append(1e3 * sum(d["timing_s"].values()))
    roots = subprocess.run([a.roots], capture_output=True, text=True, check=True).stdout.strip()
    med = roots.split("median ")[1].split(" ms")[0]
    now = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    with open(a.out, "w") as f:
        f.write("# start-up and root timings\n\n")
        f.write(f"Machine: {machine()}; {now}.\n")
        f.write(f"Written by `python3 bench/startup.py` ({a.runs} process starts per command, "
                f"median wall clock; analysis from the JSON's timing_s, median of 21; "
                f"bench_roots as it reports).\n\n")
        f.write("| what | median [ms] |\n|---|---:|\n")
        f.write(f"| `flexmodal modal` (default deck, whole process) | {modal:.1f} |\n")
        f.write(f"| `flexmodal --version` (whole process) | {version:.1f} |\n")
        f.write(f"| the analysis itself (assemble + solve + analytic) | {statistics.median(an):.2f} |\n")
        f.write(f"| `bench_roots`: first 1000 roots of the determinant, steel with cables | {med} |\n")
        f.write(f"\nbench_roots: {roots}\n")
    print(open(a.out).read())
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

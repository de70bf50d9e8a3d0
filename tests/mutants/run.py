#!/usr/bin/env python3
"""run.py -- flexmodal's mutation check (tests/mutants/README.md).

Copies the source tree to a scratch directory, builds it once, then for each
mutant of mutants.txt: replaces its `find` text (which must occur exactly once
in its file) by `replace`, rebuilds incrementally, runs the fast tests
(ctest -E 'valgrind|oom'), restores the file, and records which tests failed.
Prints a markdown table; exit status 0 only when every mutant was killed.

Python 3 standard library only.
"""
import argparse
import os
import re
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
SKIP = {".git", "build"}


def parse_list(path):
    mutants, cur = [], None
    with open(path, encoding="utf-8") as f:
        for no, line in enumerate(f, 1):
            line = line.rstrip("\n")
            if not line.strip() or line.lstrip().startswith("#"):
                continue
            m = re.fullmatch(r"\[([A-Za-z0-9_.-]+)\]", line.strip())
            if m:
                cur = {"id": m.group(1), "line": no}
                mutants.append(cur)
                continue
            m = re.match(r"(file|find|replace|why) = (.*)$", line)
            if not m or cur is None:
                sys.exit(f"{path}:{no}: expected '[id]' or 'key = value', got {line!r}")
            if m.group(1) in cur:
                sys.exit(f"{path}:{no}: duplicate '{m.group(1)}' in [{cur['id']}]")
            cur[m.group(1)] = m.group(2)
    ids = set()
    for mu in mutants:
        for k in ("file", "find", "replace", "why"):
            if k not in mu:
                sys.exit(f"{path}:{mu['line']}: [{mu['id']}] has no '{k}'")
        if mu["id"] in ids:
            sys.exit(f"{path}:{mu['line']}: duplicate id [{mu['id']}]")
        if mu["find"] == mu["replace"]:
            sys.exit(f"{path}:{mu['line']}: [{mu['id']}] replaces its text by itself")
        ids.add(mu["id"])
    return mutants


def sync_tree(src, dst):
    """Copy src to dst (build and .git left out), writing only files whose
    content differs so that the scratch build stays incremental."""
    for dirpath, dirnames, filenames in os.walk(src):
        dirnames[:] = [d for d in dirnames if d not in SKIP]
        rel = os.path.relpath(dirpath, src)
        os.makedirs(os.path.join(dst, rel), exist_ok=True)
        for name in filenames:
            s, d = os.path.join(dirpath, name), os.path.join(dst, rel, name)
            with open(s, "rb") as f:
                data = f.read()
            try:
                with open(d, "rb") as f:
                    same = f.read() == data
            except OSError:
                same = False
            if not same:
                with open(d, "wb") as f:
                    f.write(data)
                shutil.copymode(s, d)


def run(cmd, cwd, timeout=None):
    p = subprocess.run(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                       text=True, timeout=timeout)
    return p.returncode, p.stdout


def build(scratch, jobs):
    return run(["cmake", "--build", os.path.join(scratch, "build"), "-j", str(jobs)], scratch)


def ctest(scratch, jobs, timeout, exclude, stop=False):
    cmd = ["ctest", "--test-dir", os.path.join(scratch, "build"), "-E", exclude, "-j", str(jobs),
           "--timeout", str(timeout)]
    if stop:
        cmd.append("--stop-on-failure")
    try:
        rc, out = run(cmd, scratch, timeout=timeout * 4)
    except subprocess.TimeoutExpired:
        return 1, ["(ctest timed out)"]
    failed = re.findall(r"^\s*\d+ - (\S+) \(", out.split("The following tests FAILED:")[-1],
                        re.M) if "The following tests FAILED:" in out else []
    if rc != 0 and not failed:
        failed = ["(ctest failed: " + out.strip().splitlines()[-1] + ")"]
    return rc, failed


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--list", default=os.path.join(HERE, "mutants.txt"))
    ap.add_argument("--scratch", default="/tmp/flexmodal-mutants",
                    help="scratch copy of the tree (kept between runs for incremental builds)")
    ap.add_argument("--only", nargs="*", help="mutant ids to run (default: all)")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--timeout", type=int, default=300, help="per-test timeout, s")
    ap.add_argument("--exclude", default="valgrind|oom|readme_figures|blas_once|pkgconfig_user",
                    help="ctest -E regex (the README drift check compares the code with its own"
                    " earlier output: a regression check, not a reference)")
    ap.add_argument("--all-tests", action="store_true",
                    help="run every test on each mutant (default: stop at the first failure, "
                         "so 'killed by' names the first test that failed)")
    ap.add_argument("--out", help="also write the table to this file")
    ap.add_argument("--check", action="store_true",
                    help="only check that every mutant applies to the current tree")
    a = ap.parse_args()

    mutants = parse_list(a.list)
    if a.only:
        known = {m["id"] for m in mutants}
        bad = [i for i in a.only if i not in known]
        if bad:
            sys.exit("unknown mutant ids: " + ", ".join(bad))
        mutants = [m for m in mutants if m["id"] in a.only]
    # Fail loudly before any build when a mutant does not apply to the tree.
    errors = []
    for mu in mutants:
        path = os.path.join(ROOT, mu["file"])
        try:
            with open(path, encoding="utf-8") as f:
                n = f.read().count(mu["find"])
        except OSError as e:
            errors.append(f"[{mu['id']}] {mu['file']}: {e.strerror}")
            continue
        if n != 1:
            errors.append(f"[{mu['id']}] {mu['file']}: original text found {n} times, "
                          f"expected once: {mu['find']!r}")
    if errors:
        print("mutants.txt does not match the code (update the list):", file=sys.stderr)
        for e in errors:
            print("  " + e, file=sys.stderr)
        sys.exit(2)
    if a.check:
        print(f"{len(mutants)} mutants apply to {ROOT}")
        return 0

    scratch = os.path.abspath(a.scratch)
    if os.path.commonpath([scratch, ROOT]) == ROOT:
        sys.exit("the scratch directory must lie outside the source tree")
    t0 = time.time()
    sync_tree(ROOT, scratch)
    rc, out = run(["cmake", "-S", scratch, "-B", os.path.join(scratch, "build"),
                   "-DCMAKE_BUILD_TYPE=RelWithDebInfo"], scratch)
    if rc:
        sys.exit("configure failed:\n" + out)
    rc, out = build(scratch, a.jobs)
    if rc:
        sys.exit("the unmutated tree does not build:\n" + out[-4000:])
    rc, failed = ctest(scratch, a.jobs, a.timeout, a.exclude)
    if rc:
        sys.exit("the unmutated tree fails its tests: " + ", ".join(failed))
    print(f"baseline built and green ({time.time() - t0:.0f} s)", file=sys.stderr)

    rows, survived, broken = [], 0, 0
    for i, mu in enumerate(mutants, 1):
        path = os.path.join(scratch, mu["file"])
        with open(path, encoding="utf-8") as f:
            orig = f.read()
        t1 = time.time()
        try:
            with open(path, "w", encoding="utf-8") as f:
                f.write(orig.replace(mu["find"], mu["replace"], 1))
            rc, out = build(scratch, a.jobs)
            if rc:
                status, by = "BUILD ERROR", "-"
                broken += 1
                print(out[-3000:], file=sys.stderr)
            else:
                rc, failed = ctest(scratch, a.jobs, a.timeout, a.exclude, not a.all_tests)
                status = "killed" if failed else "SURVIVED"
                by = ", ".join(failed) if failed else "-"
                survived += 0 if failed else 1
        finally:
            with open(path, "w", encoding="utf-8") as f:
                f.write(orig)
        rows.append((mu["id"], mu["why"], mu["file"], status, by))
        print(f"[{i}/{len(mutants)}] {mu['id']}: {status} ({by}) {time.time() - t1:.0f} s",
              file=sys.stderr, flush=True)
    build(scratch, a.jobs)  # leave the scratch build unmutated

    lines = ["| mutant | description | file | result | killed by |", "|---|---|---|---|---|"]
    for r in rows:
        lines.append("| " + " | ".join(x.replace("|", "\\|") for x in r) + " |")
    killed = len(rows) - survived - broken
    lines.append("")
    lines.append(f"{killed} of {len(rows)} killed, {survived} survived, {broken} did not build "
                 f"({time.time() - t0:.0f} s).")
    table = "\n".join(lines) + "\n"
    print(table)
    if a.out:
        with open(a.out, "w", encoding="utf-8") as f:
            f.write(table)
    return 0 if survived == 0 and broken == 0 else 1


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""writers_same.py OLD NEW [WORKDIR [FILTER]] -- every writer's output of two flexmodal
binaries, byte for byte.

Runs each command (modal, converge, sweep, shapes --out, validate, gap, fit,
identify, response, statespace, simulate --out) on several decks in each of its
formats (text, json, csv) with both binaries, and compares stdout, stderr, the
exit status and every file written (shapes' DIR, simulate's history CSV).  Only
what differs between two runs of one binary is masked: JSON "timing_s" objects,
"wall..." and "peak_rss_mb" values.  Prints one line per differing file and the
counts; exit 1 when any differs.  FILTER (a regular expression) keeps the
cases whose name matches.  Stdlib only.
"""
import os
import re
import subprocess
import sys

MASKS = [
    (re.compile(rb'"timing_s":\s*\{[^}]*\}'), b'"timing_s": {}'),
    (re.compile(rb'"(wall[a-z_]*|peak_rss_mb)":\s*[-+0-9.eE]+'), rb'"\1": 0'),
    (re.compile(rb'halvings; [0-9.]+ s'), b'halvings; WALL s'),  # simulate's text wall time
]

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MESH = os.path.join(ROOT, "meshes")
DECKS = ["steel_cable", "steel_nocable_motor", "all_features", "stepped_link",
         "pretensioned_hub", "copper_cable"]
FMT3 = ["text", "json", "csv"]


def cases():
    """(name, argv after the binary, formats, extra output names)"""
    out = []
    for d in DECKS:
        p = os.path.join(MESH, d + ".ini")
        out.append((d + "_modal", ["modal", p], FMT3, []))
        out.append((d + "_converge", ["converge", p, "--to", "64", "--modes", "4"], FMT3, []))
        out.append((d + "_sweep", ["sweep", p, "--param", "Mp,Gamma_p,K", "--steps", "5"], FMT3,
                    []))
        out.append((d + "_sweep_ext", ["sweep", p, "--param", "cable.pretension", "--from", "0",
                                       "--to", "500", "--steps", "6"], FMT3, []))
        out.append((d + "_sweep_kt", ["sweep", p, "--param", "hub.kt", "--from", "10", "--to",
                                      "1e4", "--log", "--steps", "4"], FMT3, []))
        out.append((d + "_shapes", ["shapes", p, "--out", "@shapes"], ["text", "json"],
                    ["shapes/shapes.csv", "shapes/shapes.json", "shapes/shapes.vtk"]))
        for tag, io in (("torque", ["--input", "hub_torque", "--output", "tip_position"]),
                        ("accel", ["--input", "hub_acceleration", "--output", "tip_deflection"])):
            out.append((d + "_response_" + tag, ["response", p, "--points", "40"] + io, FMT3, []))
            out.append((d + "_statespace_" + tag, ["statespace", p] + io, ["json", "csv"], []))
        out.append((d + "_fit", ["fit", p, "--measured", "@f12", "--param", "kt",
                                 "--restarts", "2"], FMT3, []))
    for d in ["pd_motor", "steel_cable", "all_features"]:
        p = os.path.join(MESH, d + ".ini")
        out.append((d + "_simulate", ["simulate", p, "--t-end", "1.5", "--out", "@hist.csv"],
                    FMT3, ["hist.csv"]))
        out.append((d + "_simulate_every", ["simulate", p, "--t-end", "0.8", "--every", "3",
                                            "--basis", "6", "--out", "@hist.csv"],
                    ["csv"], ["hist.csv"]))
    out.append(("steel_cable_simulate_ident", ["simulate", os.path.join(MESH, "steel_cable.ini"),
                                               "--t-end", "4", "--basis", "8"], FMT3[:2], []))
    out.append(("validate", ["validate"], FMT3, []))
    out.append(("gap", ["gap"], FMT3, []))
    return out


def mask(b):
    for rx, rep in MASKS:
        b = rx.sub(rep, b)
    return b


def run(binary, argv, fmt, wd, env):
    os.makedirs(os.path.join(wd, "shapes"), exist_ok=True)
    a = [binary] + [os.path.join(wd, x[1:]) if x.startswith("@") and x != "@f12" else x
                    for x in argv] + ["--format", fmt]
    p = subprocess.run(a, cwd=wd, env=env, capture_output=True, timeout=600)
    for k, v in (("stdout", p.stdout), ("stderr", p.stderr)):
        with open(os.path.join(wd, "_" + k), "wb") as f:
            f.write(v)
    w = wd.encode()  # the run's own directory, named in messages
    return p.returncode, p.stdout.replace(w, b"WD"), p.stderr.replace(w, b"WD")


def main():
    old, new = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    work = sys.argv[3] if len(sys.argv) > 3 else "/tmp/writers_same"
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1")
    # measured frequencies for fit: modes 1, 2 of steel_cable, 2 % off
    f12 = "2.9,11.5"
    # a signal for identify: the simulate history of steel_cable
    sig = os.path.join(work, "signal")
    os.makedirs(sig, exist_ok=True)
    subprocess.run([old, "simulate", os.path.join(MESH, "steel_cable.ini"), "--t-end", "4",
                    "--out", os.path.join(sig, "h.csv")], env=env, capture_output=True)
    cs = cases()
    cs.append(("identify", ["identify", os.path.join(sig, "h.csv"), "--column", "w_tip,d_rtp",
                            "--peaks", "2"], FMT3, []))
    cs.append(("identify_3ch", ["identify", os.path.join(sig, "h.csv"), "--column",
                                "w_tip,d_rtp,slope_tip"], FMT3, []))
    cs.append(("identify_fft_nofit", ["identify", os.path.join(sig, "h.csv"), "--column", "T1",
                                      "--method", "fft", "--peaks", "16"], FMT3, []))
    cs.append(("identify_fft", ["identify", os.path.join(sig, "h.csv"), "--column", "d_rtp",
                                "--method", "fft"], FMT3, []))
    if len(sys.argv) > 4:
        cs = [c for c in cs if re.search(sys.argv[4], c[0])]
    nfile = nsame = 0
    kinds = {}
    bad = []
    for name, argv, fmts, extra in cs:
        argv = [f12 if x == "@f12" else x for x in argv]
        for fmt in fmts:
            res = {}
            for tag, b in (("old", old), ("new", new)):
                wd = os.path.join(work, tag, name + "." + fmt)
                rc, so, se = run(b, argv, fmt, wd, env)
                files = {"stdout": so, "stderr": se, "rc": str(rc).encode()}
                for e in extra:
                    pth = os.path.join(wd, e)
                    if os.path.exists(pth):
                        with open(pth, "rb") as f:
                            files[e] = f.read().replace(wd.encode(), b"WD")
                    else:
                        files[e] = b"<missing>"
                res[tag] = files
            for k in res["old"]:
                nfile += 1
                kk = k if k in ("stdout", "stderr", "rc") else "written"
                kinds.setdefault(kk, [0, 0])[0] += 1
                if mask(res["old"][k]) == mask(res["new"][k]):
                    nsame += 1
                    kinds[kk][1] += 1
                else:
                    bad.append("%s.%s %s" % (name, fmt, k))
                    print("DIFFERS %s.%s %s" % (name, fmt, k))
    print("compared %d files (stdout, stderr, exit status, written files): %d identical, "
          "%d differ" % (nfile, nsame, nfile - nsame))
    print("  " + "; ".join("%s %d/%d" % (k, v[1], v[0]) for k, v in sorted(kinds.items())))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())

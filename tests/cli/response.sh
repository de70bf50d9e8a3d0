#!/bin/sh
# response.sh -- `flexmodal response` from the command line (issue 14, stage
# 2): the exact response at omega -> 0 against the static gain of
# `statespace` (the full model's, 1e-10) and against the cantilever's
# L^3/(3 EI) (1e-10); the reduced model with 10 modes within 1 % of the
# exact response over the band below half its 10th frequency, for Table 1 on
# a motor (hub_torque -> hub_angle, tip_position) and the stepped link with
# its point mass (tip_force -> tip_deflection, the point's deflection); the
# bad inputs (exit 2, the option named, nothing written); the collocated
# zeros against modal's clamped analytic frequencies (1e-9); the real zero
# pair of hub_torque -> tip_position in the JSON beside the reduced one; the
# hub_acceleration response at omega -> 0 against statespace's static gain
# (1e-6); --eta against the damped cantilever's closed form, its JSON, CSV
# and bad values.  The exact solver
# itself is checked against closed forms in test_exact.
#
# usage: tests/cli/response.sh PATH/TO/flexmodal MESHES_DIR
set -u
HERE=$(cd "$(dirname "$0")" && pwd) || exit 1
. "$HERE/lib.sh"
fm_cli_setup resp "$@"

{ cat "$MESHES/steel_cable.ini"; printf '[hub]\ntype = free\njm = 1e-4\n'; } >"$WORK/motor.ini"
cat >"$WORK/cantilever.ini" <<'INI'
[link]
length = 0.6
EI     = 0.1775
rho    = 0.164
[mesh]
elements = 100
[analysis]
modes = 4
INI

# omega -> 0: the exact response is the static gain
"$BIN" response "$WORK/cantilever.ini" --input tip_force --output tip_deflection --from 1e-7 \
  --to 1e-7 --points 1 --format json -o "$WORK/c.json" 2>"$WORK/err"
rc=$?
if [ $rc -eq 0 ] && python3 - "$WORK/c.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
w = 0.6 ** 3 / (3 * 0.1775)
p = r["points"][0]
assert abs(p["exact_mag"] / w - 1) < 1e-10 and p["exact_phase_deg"] == 0, p
assert r["exact_damping"] == "none" and r["checks_ok"], r
PY
then pass "cantilever: exact w(L)/F at omega -> 0 is L^3/(3 EI) (1e-10)"; else fail "cantilever static" "$(cat "$WORK/err")"; fi

for o in tip_deflection root_moment 'point[1].deflection'; do
  "$BIN" response "$MESHES/stepped_link.ini" --input tip_force --output "$o" --from 1e-7 \
    --to 1e-7 --points 1 --format json -o "$WORK/s.json" 2>"$WORK/err"
  rc=$?
  "$BIN" statespace "$MESHES/stepped_link.ini" --input tip_force --output "$o" \
    -o "$WORK/ss.json" 2>>"$WORK/err"
  rc2=$?
  if [ $rc -eq 0 ] && [ $rc2 -eq 0 ] && python3 - "$WORK/s.json" "$WORK/ss.json" <<'PY'
import json, sys
r, s = (json.load(open(f)) for f in sys.argv[1:3])
g = s["static_gain"]["full"][0]
p = r["points"][0]
e = p["exact_mag"] * (1 if p["exact_phase_deg"] == 0 else -1)
assert abs(e / g - 1) < 1e-10, (e, g)
PY
  then pass "stepped link: exact $o at omega -> 0 is statespace's static gain (1e-10)"
  else fail "stepped link static $o" "$(cat "$WORK/err")"; fi
done

# 10 modes against exact: below 1 % up to half the 10th frequency
band() {
  desc=$1 deck=$2 in=$3 out=$4
  "$BIN" response "$deck" --input "$in" --output "$out" --modes 10 --elements 400 \
    --points 300 --format json -o "$WORK/b.json" 2>"$WORK/err"
  rc=$?
  if [ $rc -eq 0 ] && python3 - "$WORK/b.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
assert r["modes"] == 10 and r["checks_ok"], r["modes"]
errs = [p["rel_error"] for p in r["points"] if p["hz"] < r["band_hz"] and p["rel_error"] is not None]
assert len(errs) > 250 and max(errs) == r["max_error"] and r["max_error"] < 0.01, r["max_error"]
PY
  then pass "$desc: 10 modes within 1 % of exact below half the 10th frequency"
  else fail "$desc" "$(cat "$WORK/err")"; fi
}
band "Table 1 on a motor, hub_torque -> hub_angle" "$WORK/motor.ini" hub_torque hub_angle
band "Table 1 on a motor, hub_torque -> tip_position" "$WORK/motor.ini" hub_torque tip_position
band "stepped link, tip_force -> tip_deflection" "$MESHES/stepped_link.ini" tip_force tip_deflection
band "stepped link, tip_force -> point[1].deflection" "$MESHES/stepped_link.ini" tip_force \
  'point[1].deflection'

# collocated zeros: the clamped link's frequencies from modal's analytic
# (the paper's determinant) column, 1e-9; the exact |G| at the first one is
# (numerically) zero against 0.9 times it
"$BIN" response "$WORK/motor.ini" --input hub_torque --output hub_angle --modes 6 \
  --points 3 --format json -o "$WORK/z.json" 2>"$WORK/err"
rc=$?
"$BIN" modal "$MESHES/steel_cable.ini" --modes 5 --format json >"$WORK/zm.json" 2>>"$WORK/err"
rc2=$?
if [ $rc -eq 0 ] && [ $rc2 -eq 0 ] && python3 - "$WORK/z.json" "$WORK/zm.json" "$BIN" "$WORK/motor.ini" <<'PY'
import json, subprocess, sys
r, m = (json.load(open(f)) for f in sys.argv[1:3])
z = r["exact_zeros_hz"]
a = [x["analytic_hz"] for x in m["modes"]]
assert len(z) == 5, z
for zi, ai in zip(z, a):
    assert abs(zi / ai - 1) < 1e-9, (zi, ai)
def mag(f):
    out = subprocess.run([sys.argv[3], "response", sys.argv[4], "--input", "hub_torque",
                          "--output", "hub_angle", "--modes", "6", "--from", repr(f), "--to",
                          repr(f), "--points", "1", "--format", "json"], capture_output=True,
                         text=True, check=True).stdout
    return json.loads(out)["points"][0]["exact_mag"]
assert mag(z[0]) < 1e-6 * mag(0.9 * z[0]), (mag(z[0]), mag(0.9 * z[0]))
PY
then pass "hub_torque -> hub_angle: exact zeros are the clamped link's analytic frequencies (1e-9)"
else fail "collocated zeros" "$(cat "$WORK/err")"; fi

# bad input: exit 2, the option named, nothing written
bad() {
  desc=$1 text=$2
  shift 2
  rm -f "$WORK/bad.json"
  "$BIN" response "$@" -o "$WORK/bad.json" >"$WORK/out" 2>"$WORK/err"
  rc=$?
  if [ $rc -ne 2 ]; then fail "$desc" "exit $rc, expected 2: $(cat "$WORK/err")"
  elif ! grep -qF -e "$text" "$WORK/err"; then fail "$desc" "stderr lacks '$text': $(cat "$WORK/err")"
  elif [ -e "$WORK/bad.json" ] || [ -s "$WORK/out" ]; then fail "$desc" "an output was written"
  else pass "$desc"; fi
}
bad "unknown input" "--input expects hub_torque, hub_acceleration or tip_force, got 'torque'" \
  --input torque --output tip_deflection
bad "unknown output" "--output expects one of hub_angle" --input tip_force --output tip
bad "hub_angle of a clamped hub" "--output hub_angle: a clamped hub has no hub angle" \
  --input tip_force --output hub_angle
bad "hub_acceleration on a hub that turns" "--input hub_acceleration is the motion-driven setting" \
  "$WORK/motor.ini" --input hub_acceleration --output tip_deflection
bad "--from 0" "--from" --input tip_force --output tip_deflection --from 0 --to 5
bad "--from nan" "--from" --input tip_force --output tip_deflection --from nan --to 5
bad "--to inf" "--to" --input tip_force --output tip_deflection --from 1 --to inf
bad "empty range" "--to: expected a finite frequency >= --from" --input tip_force \
  --output tip_deflection --from 5 --to 1
bad "--points 1 on a range" "--points" --input tip_force --output tip_deflection --from 1 \
  --to 5 --points 1
bad "--points 0" "--points" --input tip_force --output tip_deflection --points 0
bad "no --output" "--output is required" --input tip_force

# hub_torque -> tip_position without cables: the real pair +-sigma in the
# JSON, the reduced zero beside it (16 modes: test_zeros measures 3e-9)
{ cat "$MESHES/steel_nocable.ini"; printf '[hub]\ntype = free\njm = 1e-4\n'; } >"$WORK/nc.ini"
"$BIN" response "$WORK/nc.ini" --input hub_torque --output tip_position --modes 16 \
  --elements 200 --from 1 --to 1 --points 1 --format json -o "$WORK/z.json" 2>"$WORK/err"
rc=$?
if [ $rc -le 3 ] && [ -s "$WORK/z.json" ] && python3 - "$WORK/z.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
ez = r["exact_zeros"]
assert len(ez) >= 2 and ez[0]["im"] == 0 and ez[1]["im"] == 0 and ez[1]["re"] > 0 and ez[0]["re"] == -ez[1]["re"], ez
s = ez[1]["re"]
assert r["exact_real_zeros_upto"] >= s, r["exact_real_zeros_upto"]
z = [p for p in r["zeros"] if p["exact"]["re"] == s][0]
assert z["reduced"]["im"] == 0 and z["rel_diff"] < 1e-7, z
assert abs(abs(z["reduced"]["re"] - s) / s - z["rel_diff"]) < 1e-12, z
assert any(q["im"] == 0 and q["re"] > 0 for q in r["reduced_zeros"]), r["reduced_zeros"]
PY
then pass "tip_position: exact +-sigma and the reduced real zero within 1e-7 (JSON)"
else fail "tip_position zeros" "exit $rc: $(cat "$WORK/err")"; fi

# hub_acceleration at omega -> 0 (clamped Table 1): the exact tip deflection
# per unit hub acceleration is statespace's full static gain (the FE
# statics of the distributed inertia load), 1e-6 (the exact hub-frame
# deflection loses (omega_1/omega)^2 eps to w - L theta_0: 1e-7 here)
"$BIN" response "$MESHES/steel_cable.ini" --input hub_acceleration --output tip_deflection \
  --from 1e-4 --to 1e-4 --points 1 --format json -o "$WORK/a.json" 2>"$WORK/err"
rc=$?
"$BIN" statespace "$MESHES/steel_cable.ini" --input hub_acceleration --output tip_deflection \
  -o "$WORK/as.json" 2>>"$WORK/err"
rc2=$?
if [ $rc -eq 0 ] && [ $rc2 -eq 0 ] && python3 - "$WORK/a.json" "$WORK/as.json" <<'PY'
import json, sys
r, s = (json.load(open(f)) for f in sys.argv[1:3])
g = s["static_gain"]["full"][0]
p = r["points"][0]
e = p["exact_mag"] * (1 if abs(p["exact_phase_deg"]) < 90 else -1)
assert abs(e / g - 1) < 1e-6, (e, g)
PY
then pass "hub_acceleration: exact tip deflection at omega -> 0 is statespace's static gain (1e-6)"
else fail "hub_acceleration static" "$(cat "$WORK/err")"; fi

# --eta (hysteretic damping, EI (1 + i eta)): the cantilever's exact w(L)/F
# against its closed form with the complex wavenumber (Python's cmath), at
# omega -> 0 (L^3 / (3 EI (1 + i eta))), at the first natural frequency
# (finite now, no singular point) and between modes, 1e-9 in magnitude and
# 1e-7 deg in phase; the JSON and the CSV carry eta; --eta 0 is the
# undamped output byte for byte
F1=$(python3 -c '
import math
lo, hi = 1.8, 1.9  # the first root of 1 + cos x cosh x: the undamped f_1
for _ in range(200):
    mid = 0.5 * (lo + hi)
    if (1 + math.cos(lo) * math.cosh(lo)) * (1 + math.cos(mid) * math.cosh(mid)) <= 0: hi = mid
    else: lo = mid
print(repr(lo ** 2 / 0.6 ** 2 * math.sqrt(0.1775 / 0.164) / (2 * math.pi)))')
for f in 1e-7 "$F1" 5.0 18.29; do
  "$BIN" response "$WORK/cantilever.ini" --input tip_force --output tip_deflection --from $f \
    --to $f --points 1 --eta 0.03 --format json -o "$WORK/eta_$f.json" 2>"$WORK/err" || break
done
rc=$?
if [ $rc -eq 0 ] && python3 - "$WORK" "$F1" <<'PY'
import cmath, json, math, sys
L, EI, rho, eta = 0.6, 0.1775, 0.164, 0.03
for tag in ("1e-7", sys.argv[2], "5.0", "18.29"):
    r = json.load(open(sys.argv[1] + "/eta_%s.json" % tag))
    assert r["eta"] == eta and r["exact_damping"] == "hysteretic" and r["singular_points"] == 0, r
    p = r["points"][0]
    f = p["hz"]
    assert f == float(tag), (f, tag)
    w = 2 * math.pi * f
    eis = EI * (1 + 1j * eta)
    b = (rho * w * w / eis) ** 0.25
    x = b * L
    g = (cmath.sin(x) * cmath.cosh(x) - cmath.cos(x) * cmath.sinh(x)) / (eis * b ** 3 * (1 + cmath.cos(x) * cmath.cosh(x)))
    if tag == "1e-7":
        assert abs(g / (L ** 3 / (3 * eis)) - 1) < 1e-9, g
    ph = math.degrees(cmath.phase(g))
    assert abs(p["exact_mag"] / abs(g) - 1) < 1e-9, (f, p["exact_mag"], abs(g))
    assert abs(p["exact_phase_deg"] - ph) < 1e-7, (f, p["exact_phase_deg"], ph)
PY
then pass "--eta 0.03: cantilever w(L)/F against the complex-wavenumber closed form (1e-9), finite at f_1"
else fail "--eta cantilever" "exit $rc: $(cat "$WORK/err")"; fi

"$BIN" response "$WORK/motor.ini" --input hub_torque --output tip_position --modes 6 --points 20 \
  --eta 0.02 --format csv -o "$WORK/eta.csv" 2>"$WORK/err"
rc=$?
if [ $rc -le 3 ] && python3 - "$WORK/eta.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 20 and all(float(r["eta"]) == 0.02 for r in rows), rows[:2]
assert all(r["exact_mag"] != "" for r in rows), rows
PY
then pass "--eta: the CSV carries eta in every row"
else fail "--eta csv" "exit $rc: $(cat "$WORK/err")"; fi

"$BIN" response "$WORK/motor.ini" --input hub_torque --output tip_position --modes 6 --points 30 \
  --format json -o "$WORK/e0a.json" 2>"$WORK/err"
"$BIN" response "$WORK/motor.ini" --input hub_torque --output tip_position --modes 6 --points 30 \
  --eta 0 --format json -o "$WORK/e0b.json" 2>>"$WORK/err"
if cmp -s "$WORK/e0a.json" "$WORK/e0b.json" && grep -q '"eta": 0,' "$WORK/e0a.json"; then
  pass "--eta 0: the undamped output byte for byte"
else fail "--eta 0" "outputs differ: $(cat "$WORK/err")"; fi

bad "--eta negative" "--eta expects a loss factor 0 <= E < 1, got '-0.01'" --input tip_force \
  --output tip_deflection --eta -0.01
bad "--eta 1" "--eta expects a loss factor 0 <= E < 1, got '1'" --input tip_force \
  --output tip_deflection --eta 1
bad "--eta nan" "--eta expects a loss factor 0 <= E < 1, got 'nan'" --input tip_force \
  --output tip_deflection --eta nan
bad "--eta text" "--eta expects a loss factor" --input tip_force --output tip_deflection --eta x

# the deck's [damping], through the one place both commands build their plant
# options (cli/plant_opts.c): response notes it is not applied, statespace
# applies it (zeta of mode 2 = alpha_m / (2 omega_2) + its zeta) unless --zeta
# replaces it, with a note
{ cat "$WORK/motor.ini"; printf '[damping]\nalpha_m = 0.5\n'; } >"$WORK/damped.ini"
"$BIN" response "$WORK/damped.ini" --input hub_torque --output hub_angle --from 1 --to 2 \
  --points 2 -o "$WORK/d.txt" 2>"$WORK/derr"
rc=$?
"$BIN" statespace "$WORK/damped.ini" --input hub_torque --output hub_angle -o "$WORK/d.json" \
  2>"$WORK/serr"
rc2=$?
"$BIN" statespace "$WORK/damped.ini" --input hub_torque --output hub_angle --zeta 0.01 \
  -o "$WORK/dz.json" 2>"$WORK/zerr"
rc3=$?
if [ $rc -eq 0 ] && [ $rc2 -eq 0 ] && [ $rc3 -eq 0 ] &&
  grep -q "flexmodal response: the deck's \[damping\] is not applied: the exact response is undamped (or hysteretic with --eta), and --zeta (default 0) damps the reduced one" "$WORK/derr" &&
  ! grep -q "damping" "$WORK/serr" &&
  grep -q "flexmodal statespace: --zeta replaces the deck's \[damping\]" "$WORK/zerr" &&
  python3 - "$WORK/d.json" "$WORK/dz.json" <<'PY'
import json, math, sys
d, z = (json.load(open(f)) for f in sys.argv[1:3])
m, mz = d["modes"][1], z["modes"][1]
w = 2 * math.pi * m["hz"]
assert abs(m["zeta"] / (0.5 / (2 * w)) - 1) < 1e-12, (m["zeta"], 0.5 / (2 * w))
assert mz["zeta"] == 0.01 and z["rayleigh"]["alpha_m"] == 0, (mz, z["rayleigh"])
PY
then pass "[damping]: response notes it is not applied; statespace applies it (alpha_m / (2 omega), 1e-12), --zeta replaces it with a note"
else fail "[damping] in response and statespace" "$(cat "$WORK/derr" "$WORK/serr" "$WORK/zerr")"; fi

fm_cli_done

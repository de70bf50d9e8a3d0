#!/bin/sh
# statespace.sh -- `flexmodal statespace` from the command line (issue 14):
# the plant's frequencies against `modal`'s for the same deck (1e-9), the
# static gain of a cantilever under a tip force against w = F L^3 / (3 EI)
# (1e-10), the uncorrected error reported and > 0, the CSV and the .mat
# written together, and the bad inputs (exit 2, the option named, nothing
# written).  With octave and its control package: Octave's pole and dcgain on
# the .mat (tests/octave/check_plant.m), its freqresp/bode against `response`'s
# reduced magnitude and phase (1e-9), its zero against the reduced zeros
# (1e-8) and its lsim against `simulate` of a small
# move, without cables and with pre-tensioned ones (1e-6 of the peak;
# tests/octave/check_response.m); exit 77 (skipped)
# without them, with the reason.
#
# usage: tests/cli/statespace.sh PATH/TO/flexmodal [--octave]
set -u
HERE=$(cd "$(dirname "$0")" && pwd) || exit 1
. "$HERE/lib.sh"
fm_cli_setup ss "${1:-}" # the Octave part runs in the work directory: BIN is absolute
OCTAVE=${2:-}

# Table 1 on a free hub with a motor of jm = 1e-4 kg m^2 (torque-driven)
cat >"$WORK/free.ini" <<'INI'
[link]
length = 0.6
EI     = 0.1775
rho    = 0.164
[payload]
mass    = 0.01
inertia = 3.537e-3
[cable]
k = 3700
D = 0.1
[hub]
type = free
jm = 1e-4
[mesh]
elements = 100
[analysis]
modes = 6
INI
# the paper's link without payload or cables: a plain cantilever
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

if [ "$OCTAVE" = --octave ]; then
  if ! command -v octave >/dev/null 2>&1; then
    echo "SKIP: octave is not installed (Debian: octave octave-control; .ci/packages has them)"
    exit 77
  fi
  if ! octave --no-gui --quiet --eval 'pkg load control' >/dev/null 2>&1; then
    echo "SKIP: octave has no control package (Debian: octave-control)"
    exit 77
  fi
  "$BIN" statespace "$WORK/free.ini" --input hub_torque \
    --output hub_angle,tip_position,tip_deflection,root_moment --modes 6 \
    -o "$WORK/free.json" --mat "$WORK/free.mat" 2>"$WORK/err" || { cat "$WORK/err"; exit 1; }
  "$BIN" modal "$WORK/free.ini" --format json >"$WORK/free_modal.json" || exit 1
  "$BIN" statespace --input tip_force --output tip_deflection,root_moment --modes 5 \
    -o "$WORK/t1.json" --mat "$WORK/t1.mat" 2>"$WORK/err" || { cat "$WORK/err"; exit 1; }
  "$BIN" modal --format json >"$WORK/t1_modal.json" || exit 1
  "$BIN" statespace "$WORK/cantilever.ini" --input tip_force --output tip_deflection \
    --modes 2 --zeta 0 -o "$WORK/c.json" --mat "$WORK/c.mat" 2>"$WORK/err" || exit 1
  "$BIN" modal "$WORK/cantilever.ini" --format json >"$WORK/c_modal.json" || exit 1
  cd "$WORK" || exit 1
  octave --no-gui --quiet --eval "files = {'free.json', 'free.mat', 'free_modal.json'; \
    't1.json', 't1.mat', 't1_modal.json'; 'c.json', 'c.mat', 'c_modal.json'}; \
    closed = {[], [], 0.6^3 / (3 * 0.1775)}; \
    source('$HERE/../octave/check_plant.m')" 2>"$WORK/oerr"
  rc=$?
  grep -v "execution_exception" "$WORK/oerr" >&2
  # bode: `response`'s reduced model (its JSON) beside the same plant's .mat,
  # torque-driven Table 1 on the motor (collocated and not) and the clamped
  # Table 1 link under a tip force; zeta 0 both ways
  for pair in hub_angle:hub_torque:free.ini tip_position:hub_torque:free.ini \
    tip_deflection:tip_force:; do
    o=${pair%%:*} rest=${pair#*:} i=${rest%%:*} d=${rest#*:}
    "$BIN" response ${d:+"$WORK/$d"} --input "$i" --output "$o" --modes 6 --points 60 \
      --from 0.1 --to 200 --format json -o "$WORK/r_$o.json" 2>"$WORK/err" ||
      { cat "$WORK/err"; exit 1; }
    "$BIN" statespace ${d:+"$WORK/$d"} --input "$i" --output "$o" --modes 6 --zeta 0 \
      -o "$WORK/p_$o.json" --mat "$WORK/p_$o.mat" 2>"$WORK/err" || { cat "$WORK/err"; exit 1; }
  done
  # lsim: a 0.01 degree quintic move in 1 s of the Table 1 link without cables
  # (a clamped hub, payload at the tip) on 20 elements, simulated on the full
  # FE model at dt = 5e-5 s, beside the motion-driven plant of the same mesh
  # (6 modes, static correction) driven by the move's hub acceleration.  The
  # move is small enough to be linear: simulate's w_tip at 0.02 degrees is
  # twice that at 0.01 to 3e-9 of its peak, so the nonlinear part at 0.01
  # degrees is about 2e-9 of the response; what is left is the time
  # discretisation (average acceleration's period error, (omega dt)^2/12 per
  # radian: 1.2e-7 of the peak at dt = 5e-5, 4.8e-7 at 1e-4, as measured), so
  # the tolerance is 1e-6 of the peak.
  # (20 elements put the FE frequencies 2e-4 from the exact ones: the modes' check
  # is relaxed to 1e-3; simulate and the plant share the mesh, which is what is
  # compared)
  sed -e 's/^elements = 100/elements = 20/' -e 's/^modes = 5/&\ntolerance = 1e-3/' \
    "$HERE/../../meshes/steel_nocable.ini" >"$WORK/small.ini"
  cat >>"$WORK/small.ini" <<'INI'
[motion]
profile  = quintic
angle    = 0.01
duration = 1
start    = 0.2
[simulate]
t_end = 3.5
INI
  # (--history hht: the plain average-acceleration history whose error the
  # figures here describe; simulate's default, Richardson's, is closer still)
  "$BIN" simulate "$WORK/small.ini" --dt 5e-5 --history hht --out "$WORK/h.csv" \
    >/dev/null 2>"$WORK/err" ||
    { cat "$WORK/err"; exit 1; }
  "$BIN" statespace "$WORK/small.ini" --input hub_acceleration --output tip_deflection \
    --modes 6 --zeta 0 -o "$WORK/m.json" --mat "$WORK/m.mat" 2>"$WORK/err" ||
    { cat "$WORK/err"; exit 1; }
  # the same move of Table 1 with its cables pre-tensioned (0.3 N): both stay taut
  # (the least tension is 0.29989 N), so simulate's tension-only cables of true
  # length act as the plant's linearised ones (w_tip at 0.02 degrees is twice
  # that at 0.01 to 1e-9 of the peak).  The cables stiffen the link and a
  # faster mode carries more of the tip's motion: the step's error is 2.6e-5
  # of the peak at dt = 5e-5 s, 6.7e-6 at half of it; the two histories
  # extrapolate it away (Richardson, the order checked) to 3.8e-7 measured.
  sed -e 's/^elements = 100 .*/elements = 20/' -e 's/^modes = 5/&\ntolerance = 1e-3/' \
    -e 's/^D = 0.1 .*/&\npretension = 0.3/' "$HERE/../../meshes/steel_cable.ini" >"$WORK/cab.ini"
  sed -n '/^\[motion\]/,$p' "$WORK/small.ini" >>"$WORK/cab.ini"
  for dt in 5e-5 2.5e-5; do
    "$BIN" simulate "$WORK/cab.ini" --dt $dt --history hht --out "$WORK/hc$dt.csv" \
      >/dev/null 2>"$WORK/err" ||
      { cat "$WORK/err"; exit 1; }
  done
  "$BIN" statespace "$WORK/cab.ini" --input hub_acceleration --output tip_deflection \
    --modes 6 --zeta 0 -o "$WORK/mc.json" --mat "$WORK/mc.mat" 2>"$WORK/err" ||
    { cat "$WORK/err"; exit 1; }
  octave --no-gui --quiet --eval "bode_files = {'r_hub_angle.json', 'p_hub_angle.mat'; \
    'r_tip_position.json', 'p_tip_position.mat'; 'r_tip_deflection.json', 'p_tip_deflection.mat'}; \
    lsim_files = {'m.mat', 'h.csv', 0.01, 1, 0.2, ''; \
                  'mc.mat', 'hc5e-5.csv', 0.01, 1, 0.2, 'hc2.5e-5.csv'}; lsim_tol = 1e-6; \
    source('$HERE/../octave/check_response.m')" 2>"$WORK/oerr"
  rc2=$?
  grep -v "execution_exception" "$WORK/oerr" >&2
  [ $rc -eq 0 ] && [ $rc2 -eq 0 ]
  exit $?
fi

# the plant's frequencies against modal's, the poles' 2 pi f in A
"$BIN" statespace "$WORK/free.ini" --input hub_torque --output hub_angle,tip_position \
  -o "$WORK/free.json" 2>"$WORK/err"
rc=$?
"$BIN" modal "$WORK/free.ini" --format json >"$WORK/free_modal.json"
if [ $rc -eq 0 ] && python3 - "$WORK/free.json" "$WORK/free_modal.json" <<'PY'
import json, math, sys
p, m = (json.load(open(f)) for f in sys.argv[1:3])
assert len(p["modes"]) == 6 and p["modes"][0]["rigid"]
for a, b in zip(p["modes"], m["modes"]):
    if b["fe_hz"] == 0:
        assert a["hz"] == 0
    else:
        assert abs(a["hz"] / b["fe_hz"] - 1) < 1e-9, (a, b)
        i = 2 * (a["mode"] - 1)
        assert abs(p["A"][i][i + 1] / (2 * math.pi * b["fe_hz"]) - 1) < 1e-9
assert len(p["A"]) == 12 and len(p["C"]) == 2 and p["outputs"][1]["name"] == "tip_position"
assert p["inputs"][0] == {"name": "hub_torque", "unit": "N m"}
PY
then pass "free hub: the plant's frequencies are modal's (1e-9)"; else fail "free hub frequencies" "$(cat "$WORK/err")"; fi

# the cantilever's static gain: L^3/(3 EI) = 0.405633802816901... m/N
"$BIN" statespace "$WORK/cantilever.ini" --input tip_force --output tip_deflection,root_moment \
  -o "$WORK/c.json" 2>"$WORK/err"
rc=$?
"$BIN" statespace "$WORK/cantilever.ini" --input tip_force --output tip_deflection,root_moment \
  --no-static-correction -o "$WORK/n.json" 2>"$WORK/nerr"
rc2=$?
if [ $rc -eq 0 ] && [ $rc2 -eq 0 ] && python3 - "$WORK/c.json" "$WORK/n.json" <<'PY'
import json, sys
c, n = (json.load(open(f)) for f in sys.argv[1:3])
w, L = 0.6 ** 3 / (3 * 0.1775), 0.6
g = c["static_gain"]
assert abs(g["reduced"][0] / w - 1) < 1e-10 and abs(g["full"][0] / w - 1) < 1e-10, g
assert abs(g["reduced"][1] / L - 1) < 1e-10, g
assert g["max_rel_error"] < 1e-10 and g["max_rel_error_uncorrected"] > 1e-4, g
h = n["static_gain"]
assert not h["static_correction"] and h["max_rel_error"] == h["max_rel_error_uncorrected"] > 1e-4
assert n["D"] == [[0], [0]], n["D"]
print("cantilever: DC error %.2e with the correction, %.2e without" % (g["max_rel_error"], h["max_rel_error"]))
PY
then pass "cantilever tip force: L^3/(3 EI) and L to 1e-10, uncorrected error > 0"
else fail "cantilever static gain" "$(cat "$WORK/err" "$WORK/nerr")"; fi
if grep -q "without the static correction" "$WORK/err"; then pass "stderr reports the uncorrected error"
else fail "stderr report" "$(cat "$WORK/err")"; fi

# CSV beside a .mat, both land
"$BIN" statespace --input hub_acceleration --output tip_deflection,tip_acceleration --format csv \
  --zeta 0.01,0.02,0.03,0.04,0.05 -o "$WORK/p.csv" --mat "$WORK/p.mat" 2>"$WORK/err"
rc=$?
if [ $rc -eq 0 ] && [ -s "$WORK/p.mat" ] && head -c 6 "$WORK/p.mat" | grep -q MATLAB &&
  grep -q '^A,1,2,omega1_eta1,eta1_dot,' "$WORK/p.csv" && grep -q '^zeta,5,1,mode5,,0.05' "$WORK/p.csv"
then pass "CSV and .mat written (motion-driven, per-mode zeta)"; else fail "CSV and .mat" "rc $rc $(cat "$WORK/err")"; fi

# modes the tool cannot vouch for (FE against exact beyond the tolerance, as
# modal reports them): exit 3, the plant still written, its status check_failed
"$BIN" statespace "$WORK/cantilever.ini" --elements 50 --input tip_force --output tip_deflection \
  -o "$WORK/c50.json" 2>"$WORK/err"
rc=$?
if [ $rc -eq 3 ] && grep -q '"status":.*"check_failed"' "$WORK/c50.json" &&
  grep -q "FE and exact frequencies differ by 1.6.e-06 > tolerance 1e-06" "$WORK/err"
then pass "a coarse mesh's modes: exit 3, the plant written as check_failed"
else fail "coarse mesh" "rc $rc: $(cat "$WORK/err")"; fi

# bad input: exit 2, the option named, nothing written
bad() {
  desc=$1 text=$2
  shift 2
  rm -f "$WORK/bad.json" "$WORK/bad.mat"
  "$BIN" statespace "$@" -o "$WORK/bad.json" --mat "$WORK/bad.mat" >"$WORK/out" 2>"$WORK/err"
  rc=$?
  if [ $rc -ne 2 ]; then fail "$desc" "exit $rc, expected 2: $(cat "$WORK/err")"
  elif ! grep -qF -e "$text" "$WORK/err"; then fail "$desc" "stderr lacks '$text': $(cat "$WORK/err")"
  elif [ -e "$WORK/bad.json" ] || [ -e "$WORK/bad.mat" ] || [ -s "$WORK/out" ]; then fail "$desc" "an output was written"
  else pass "$desc"; fi
}
bad "unknown input" "--input expects hub_torque, hub_acceleration or tip_force, got 'torque'" \
  --input torque --output tip_deflection
bad "unknown output" "--output expects hub_angle" --input tip_force --output tip_deflection,tip
bad "hub_angle of a clamped hub" "--output hub_angle: a clamped hub has no hub angle" \
  --input tip_force --output hub_angle
bad "tip_position of the motion-driven link" "--output tip_position" \
  --input hub_acceleration --output tip_position
bad "hub_torque on a clamped hub" "--input hub_torque needs a hub that turns" \
  --input hub_torque --output tip_deflection
bad "hub_acceleration on a free hub" "--input hub_acceleration is the motion-driven setting" \
  "$WORK/free.ini" --input hub_acceleration --output tip_deflection
bad "... names the deck's [hub] line" "free.ini:11: [hub] is here" \
  "$WORK/free.ini" --input hub_acceleration --output tip_deflection
bad "a point the link has not" "--output point[2].deflection: the link has 0 points" \
  --input tip_force --output "point[2].deflection"
bad "point[0]" "--output expects" --input tip_force --output "point[0].deflection"
bad "--zeta list of the wrong length" "--zeta expects one ratio or one per kept mode (5), got 2" \
  --input tip_force --output tip_deflection --zeta 0.1,0.2
bad "--zeta negative" "--zeta expects damping ratios in [0, 10], got '-0.1'" \
  --input tip_force --output tip_deflection --zeta -0.1
bad "--zeta nan" "--zeta expects damping ratios in [0, 10], got 'nan'" \
  --input tip_force --output tip_deflection --zeta nan
bad "--zeta for a rigid mode" "--zeta: mode 1 is the free hub's rigid rotation" \
  "$WORK/free.ini" --input hub_torque --output hub_angle --zeta 0.1,0,0,0,0,0
bad "--modes beyond the DOFs" "--modes expects 1.." --input tip_force --output tip_deflection \
  --elements 2 --modes 7
bad "no --input" "--input is required" --output tip_deflection
bad "no --output" "--output is required" --input tip_force
bad "--mat without .mat" "--mat expects a .mat file" --input tip_force --output tip_deflection \
  --mat "$WORK/x.txt"
bad "--format text" "--format expects json or csv" --input tip_force --output tip_deflection \
  --format text

fm_cli_done

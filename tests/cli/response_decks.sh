#!/bin/sh
# response_decks.sh -- issue 14's acceptance of the reduced model against the
# exact response: 10 modes (400 elements) within 1 % of the exact magnitude up
# to half the 10th frequency, for three decks: Table 1 (meshes/steel_cable.ini,
# clamped, and meshes/steel_cable_motor.ini, on the motor), the stepped link
# with a point mass on a spring (meshes/stepped_link.ini) and the pre-tensioned
# link on a compliant hub (meshes/pretensioned_hub.ini).
#
# The reference is flexmodal's exact response (the dynamic stiffness of the
# distributed link; no modes, no mesh), on 1000 log-spaced points of the
# default band.  Undamped, both responses are real (phase 0 or 180 degrees):
# where one changes sign with no natural frequency between two points it
# passes through a zero (an antiresonance).  There the relative magnitude
# error | |G_r| - |G_e| | / |G_e| is unbounded however good the model is: a
# zero moved by delta gives about delta / |f - f_z|, which a finer grid only
# makes larger.  So the test states two things:
#   - every exact zero in the band has a reduced zero within 5e-4 of it
#     (5e-4 relative; located by linear interpolation between the grid points,
#     whose spacing is 0.6 %: both are interpolated on the same grid; the
#     shifts are printed; the largest, 1.04e-4, is the compliant hub's tip
#     position near 81 Hz), and no reduced zero is unmatched;
#   - outside +-2 % of the exact zeros the magnitude error is below 1 % at every
#     point (a shift of 1e-4 alone accounts for 0.5 % at 2 %).
# Also printed: the maximum error over all points (the tool's max_error, near
# the zeros included) for the reader.  Then `response --plot`: the figure
# (PNG, SVG) lands beside -o; onto the deck, onto -o's file or with bad input
# it is refused (exit 2) and nothing lands.
#
# usage: tests/cli/response_decks.sh PATH/TO/flexmodal PATH/TO/meshes
set -u
HERE=$(cd "$(dirname "$0")" && pwd) || exit 1
. "$HERE/lib.sh"
fm_cli_setup rd "$@"
for c in steel_cable:tip_force:tip_deflection steel_cable:tip_force:root_moment \
  steel_cable_motor:hub_torque:hub_angle steel_cable_motor:hub_torque:tip_position \
  stepped_link:tip_force:tip_deflection "stepped_link:tip_force:point[1].deflection" \
  pretensioned_hub:hub_torque:hub_angle pretensioned_hub:hub_torque:tip_position \
  pretensioned_hub:tip_force:tip_deflection; do
  d=${c%%:*} rest=${c#*:} i=${rest%%:*} o=${rest#*:}
  N=$((N + 1))
  "$BIN" response "$MESHES/$d.ini" --input "$i" --output "$o" --modes 10 --elements 400 \
    --points 1000 --format json -o "$WORK/r.json" 2>"$WORK/err"
  rc=$?
  "$BIN" modal "$MESHES/$d.ini" --modes 14 --elements 400 --format json >"$WORK/m.json" \
    2>>"$WORK/err"
  rc2=$?
  if [ $rc -eq 0 ] && [ $rc2 -eq 0 ] && python3 - "$WORK/r.json" "$WORK/m.json" "$c" <<'PY'
import json, math, sys
r, m = (json.load(open(f)) for f in sys.argv[1:3])
name = sys.argv[3]
nat = [q["fe_hz"] for q in m["modes"]]
band = r["band_hz"]
pts = r["points"]
def signed(mag, ph):
    assert abs(math.sin(math.radians(ph))) < 1e-9, (name, ph)  # undamped: real
    return mag * math.cos(math.radians(ph))
hz = [p["hz"] for p in pts]
ge = [signed(p["exact_mag"], p["exact_phase_deg"]) if p["exact_mag"] is not None else None
      for p in pts]
gr = [signed(p["reduced_mag"], p["reduced_phase_deg"]) for p in pts]
def zeros(g):
    z = []
    for k in range(len(hz) - 1):
        a, b = g[k], g[k + 1]
        if a is None or b is None or hz[k + 1] >= band or a * b > 0:
            continue
        if any(hz[k] <= f <= hz[k + 1] for f in nat):
            continue  # a pole between the points
        z.append(hz[k] + (hz[k + 1] - hz[k]) * a / (a - b))
    return z
ze, zr = zeros(ge), zeros(gr)
shifts = []
for f in ze:
    near = min(zr, key=lambda x: abs(x - f)) if zr else math.inf
    shifts.append(abs(near / f - 1))
ok = len(ze) == len(zr) and all(s < 5e-4 for s in shifts)
away = [p["rel_error"] for p, f in zip(pts, hz)
        if f < band and p["rel_error"] is not None and all(abs(f / z - 1) > 0.02 for z in ze)]
worst = max(away)
ok = ok and worst < 0.01
print("   %s: %d exact zeros below %.4g Hz, %d reduced; largest zero shift %.2e; max error "
      "away from them %.2e (1e-2), over all points %.2e"
      % (name, len(ze), band, len(zr), max(shifts, default=0.0), worst, r["max_error"]))
sys.exit(0 if ok else 1)
PY
  then echo "ok $N - $c: 10 modes within 1 % of the exact magnitude away from the zeros, zeros to 5e-4"
  else FAILED=$((FAILED + 1)); echo "not ok $N - $c: rc $rc/$rc2 $(cat "$WORK/err")"; fi
done

# --plot: the figure lands with the other outputs (PNG, SVG); as every --plot,
# it is refused on an input (the deck), on the file -o names, and when the run
# is refused for bad input nothing lands
"$BIN" response "$MESHES/steel_cable_motor.ini" --input hub_torque --output hub_angle \
  --points 50 --plot "$WORK/b.png" --format json -o "$WORK/b.json" 2>"$WORK/err"
rc=$?
if [ $rc -eq 0 ] && [ "$(head -c 4 "$WORK/b.png" | tail -c 3)" = PNG ] && [ -s "$WORK/b.json" ] &&
  [ -z "$(find "$WORK" -name '*.tmp.*')" ]; then pass "--plot b.png beside -o b.json"
else fail "--plot png" "rc $rc $(cat "$WORK/err")"; fi
"$BIN" response "$MESHES/stepped_link.ini" --input tip_force --output tip_deflection \
  --points 50 --plot "$WORK/b.svg" >"$WORK/out" 2>"$WORK/err"
rc=$?
if [ $rc -eq 0 ] && grep -q '<svg' "$WORK/b.svg" && [ -s "$WORK/out" ]; then pass "--plot b.svg"
else fail "--plot svg" "rc $rc $(cat "$WORK/err")"; fi
cp "$MESHES/steel_cable_motor.ini" "$WORK/deck.png"
cp "$WORK/deck.png" "$WORK/deck.keep"
"$BIN" response "$WORK/deck.png" --input hub_torque --output hub_angle --points 5 \
  --plot "$WORK/deck.png" >"$WORK/out" 2>"$WORK/err"
rc=$?
if [ $rc -eq 2 ] && cmp -s "$WORK/deck.png" "$WORK/deck.keep" && [ ! -s "$WORK/out" ]; then
  pass "--plot onto the deck: exit 2, the deck kept ($(head -1 "$WORK/err"))"
else fail "--plot onto the deck" "rc $rc $(cat "$WORK/err")"; fi
"$BIN" response "$MESHES/steel_cable_motor.ini" --input hub_torque --output hub_angle \
  --points 5 --plot "$WORK/same.png" -o "$WORK/same.png" 2>"$WORK/err"
rc=$?
if [ $rc -eq 2 ] && [ ! -e "$WORK/same.png" ] && grep -q "name the same file" "$WORK/err"; then
  pass "--plot and -o the same file: exit 2, nothing written"
else fail "--plot = -o" "rc $rc $(cat "$WORK/err")"; fi
for bad in "--plot $WORK/x.txt:--plot expects a .png or .svg" \
  "--output tip:--output expects" "--from 10 --to 1:--from"; do
  args=${bad%%:*} msg=${bad#*:}
  rm -f "$WORK/x.png"
  # shellcheck disable=SC2086
  "$BIN" response "$MESHES/steel_cable_motor.ini" --input hub_torque --output hub_angle \
    $args --plot "$WORK/x.png" >"$WORK/out" 2>"$WORK/err"
  rc=$?
  if [ $rc -eq 2 ] && [ ! -e "$WORK/x.png" ] && [ ! -s "$WORK/out" ] && grep -qF -e "$msg" "$WORK/err"
  then pass "$args: exit 2, no figure"
  else fail "$args" "rc $rc $(cat "$WORK/err")"; fi
done

fm_cli_done

#!/bin/sh
# zeros_table.sh -- the convergence tables of docs/zeros.md, generated:
# the reduced model's zeros against the exact ones as --modes grows, on the
# torque-driven Table 1 link (jm = 1e-4 kg m^2).
#   non-collocated: hub_torque -> tip_position without cables (the real
#     right-half-plane zero +sigma);
#   collocated: hub_torque -> hub_angle with cables (the first three
#     clamped-hub frequencies).
# Exit 3 (checks_ok false: the highest kept modes' FE frequencies differ from
# the exact ones by more than the deck's 1e-6) is accepted and shown.
# usage: docs/zeros_table.sh PATH/TO/flexmodal [MESHES_DIR]
set -eu
BIN=$1
MESHES=${2:-$(dirname "$0")/../meshes}
WORK=$(mktemp -d "${TMPDIR:-/tmp}/flexmodal-zt.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
{ cat "$MESHES/steel_nocable.ini"; printf '[hub]\ntype = free\njm = 1e-4\n'; } >"$WORK/nc.ini"
{ cat "$MESHES/steel_cable.ini"; printf '[hub]\ntype = free\njm = 1e-4\n'; } >"$WORK/c.ini"
for m in 2 4 8 16 32; do
  "$BIN" response "$WORK/nc.ini" --input hub_torque --output tip_position --modes $m \
    --from 1 --to 1 --points 1 --format json -o "$WORK/nc$m.json" 2>/dev/null || [ $? -eq 3 ]
  "$BIN" response "$WORK/c.ini" --input hub_torque --output hub_angle --modes $m \
    --from 1 --to 1 --points 1 --format json -o "$WORK/c$m.json" 2>/dev/null || [ $? -eq 3 ]
done
python3 - "$WORK" <<'PY'
import json, sys
w = sys.argv[1]
print("hub_torque -> tip_position, Table 1 without cables, jm = 1e-4 kg m^2, 100 elements:\n")
print("| modes | exact sigma (1/s) | reduced sigma (1/s) | relative error | checks_ok |")
print("|---:|---:|---:|---:|:---:|")
for m in (2, 4, 8, 16, 32):
    r = json.load(open(f"{w}/nc{m}.json"))
    z = [p for p in r["zeros"] if p["exact"]["re"] > 0][0]
    print(f"| {m} | {z['exact']['re']:.10f} | {z['reduced']['re']:.10f} | {z['rel_diff']:.2e} | {r['checks_ok']} |")
print("\nhub_torque -> hub_angle, Table 1 with cables, jm = 1e-4 kg m^2, 100 elements"
      " (relative error of the reduced zero nearest each clamped-hub frequency):\n")
print("| modes | zero 1 | zero 2 | zero 3 | checks_ok |")
print("|---:|---:|---:|---:|:---:|")
for m in (2, 4, 8, 16, 32):
    r = json.load(open(f"{w}/c{m}.json"))
    e = [f"{p['rel_diff']:.2e}" if p["rel_diff"] is not None else "-" for p in r["zeros"][:3]]
    e += ["-"] * (3 - len(e))
    print(f"| {m} | " + " | ".join(e) + f" | {r['checks_ok']} |")
PY

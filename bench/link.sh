#!/usr/bin/env bash
# link.sh -- time `flexmodal modal` on extended decks (hyperfine, medians of 15
# runs) with peak memory, and write bench/results_link.md.
# usage: bash bench/link.sh [build/flexmodal]
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${1:-build/flexmodal}
out=bench/results_link.md
cases=(
  "stepped_link, 3 x 100 elements (600 DOFs)|meshes/stepped_link.ini"
  "steel_cable_rig, 100 elements (301 DOFs)|meshes/steel_cable_rig.ini"
  "stepped_link, 3 x 1000 elements (6000 DOFs)|meshes/stepped_link.ini --elements 1000"
  "steel_cable_rig, 3000 elements, 8 modes (9001 DOFs)|meshes/steel_cable_rig.ini --elements 3000 --modes 8"
  "steel_cable_rig, 40000 elements (120001 DOFs)|meshes/steel_cable_rig.ini --elements 40000"
)
{
  echo "# modal on extended decks"
  echo
  echo "Machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'),"
  echo "$(awk '/MemTotal/ {printf "%.0f GiB", $2/1048576}' /proc/meminfo); $(date -u +%Y-%m-%d)."
  echo "Whole process (FE start on <= 300 elements, refinement on the statics operator, exact dynamic stiffness, buckling check, counts): median of 15 hyperfine runs."
  echo
  echo "| case | whole [ms] | max rel. FE vs exact | peak RSS [MB] |"
  echo "|---|---:|---:|---:|"
} >"$out"
for c in "${cases[@]}"; do
  name=${c%%|*} args=${c#*|}
  json=$(mktemp)
  # shellcheck disable=SC2086
  hyperfine -N -r 15 -w 1 --export-json "$json" "$BIN modal $args" >/dev/null 2>&1
  med=$(python3 -c "import json; print('%.1f' % (1e3*json.load(open('$json'))['results'][0]['median']))")
  # shellcheck disable=SC2086
  err=$("$BIN" modal $args --format json | python3 -c "import json,sys; print('%.1e' % json.load(sys.stdin)['checks']['max_rel_diff'])")
  # shellcheck disable=SC2086
  rss=$( { /usr/bin/time -f '%M' "$BIN" modal $args >/dev/null; } 2>&1 | tail -1)
  echo "| $name | $med | $err | $(python3 -c "print('%.1f' % ($rss/1024))") |" >>"$out"
  rm -f "$json"
done
cat "$out"

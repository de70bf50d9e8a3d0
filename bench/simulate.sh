#!/usr/bin/env bash
# simulate.sh -- time `flexmodal simulate` (hyperfine, medians of 15 runs) and
# its peak memory (/usr/bin/time), and write bench/results_simulate.md.
# usage: bash bench/simulate.sh [build/flexmodal]
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${1:-build/flexmodal}
out=bench/results_simulate.md
cases=(
  "steel_cable, 40 el, full FE, 10 s free|--elements 40"
  "steel_cable, 40 el, 10-mode basis, 10 s free|--elements 40 --basis 10 --resolve-modes 5"
  "steel_cable, 100 el, full FE|--elements 100"
  "steel_cable, 400 el, full FE|--elements 400"
  "steel_nocable, 40 el, full FE|meshes/steel_nocable.ini --elements 40"
)
{
  echo "# simulate timings"
  echo
  echo "Machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'),"
  echo "$(awk '/MemTotal/ {printf "%.0f GiB", $2/1048576}' /proc/meminfo); $(date -u +%Y-%m-%d)."
  echo "The paper's move (quintic 0 -> 90 deg in 1 s) then 10 s held (t_end = 11 s), default step."
  echo "Whole process: median of 15 hyperfine runs (2 warm-up); integration alone from the JSON (wall_s)."
  echo
  echo "| case | steps | dt [s] | whole [ms] | integration [ms] | peak RSS [MB] |"
  echo "|---|---:|---:|---:|---:|---:|"
} >"$out"
for c in "${cases[@]}"; do
  name=${c%%|*} args=${c#*|}
  json=$(mktemp)
  # shellcheck disable=SC2086
  hyperfine -N -r 15 -w 2 --export-json "$json" "$BIN simulate $args" >/dev/null 2>&1
  med=$(python3 -c "import json,sys; print('%.1f' % (1e3*json.load(open('$json'))['results'][0]['median']))")
  # shellcheck disable=SC2086
  run=$("$BIN" simulate $args --format json)
  steps=$(python3 -c "import json,sys; d=json.loads(sys.argv[1]); print(d['run']['steps'], '%.3g' % d['run']['dt_s'], '%.1f' % (1e3*d['run']['wall_s']))" "$run")
  # shellcheck disable=SC2086
  rss=$( { /usr/bin/time -f '%M' "$BIN" simulate $args >/dev/null; } 2>&1 | tail -1)
  set -- $steps
  echo "| $name | $1 | $2 | $med | $3 | $(python3 -c "print('%.1f' % ($rss/1024))") |" >>"$out"
  rm -f "$json"
done
cat "$out"

#!/usr/bin/env bash
# simulate.sh -- time `flexmodal simulate` (hyperfine -w 2 -r 10, the whole
# process, medians) and its peak memory (/usr/bin/time %M), and write
# bench/results_simulate.md.  With a second binary (a build of an older
# commit) each case is timed with both, side by side.
# usage: bash bench/simulate.sh [build/flexmodal [OLD_BINARY]]
#   RUNS (default 10): hyperfine runs per case; OLD_RUNS (default RUNS) for
#   the old binary, whose slow cases may take fewer.
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${1:-build/flexmodal}
OLD=${2:-}
RUNS=${RUNS:-10}
OLD_RUNS=${OLD_RUNS:-$RUNS}
out=bench/results_simulate.md
cases=(
  "steel_cable.ini, the default run (100 el, full FE, rtol 2e-3)|meshes/steel_cable.ini"
  "steel_cable.ini, 10-mode basis|meshes/steel_cable.ini --basis 10"
  "paper's link, 40 el, full FE|--elements 40"
  "paper's link, 40 el, 10-mode basis, resolve 5|--elements 40 --basis 10 --resolve-modes 5"
  "steel_nocable.ini, 40 el, full FE|meshes/steel_nocable.ini --elements 40"
)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# median whole-process time in ms of BIN ARGS... (RUNS runs)
median() {
  local runs=$1 bin=$2
  shift 2
  hyperfine -N -r "$runs" -w 2 --export-json "$tmp/h.json" "$bin simulate $*" >/dev/null 2>&1
  python3 -c "import json; print('%.0f' % (1e3*json.load(open('$tmp/h.json'))['results'][0]['median']))"
}
rss() { # peak RSS in MB
  local bin=$1
  shift
  /usr/bin/time -f '%M' -o "$tmp/rss" "$bin" simulate "$@" >/dev/null 2>&1
  python3 -c "print('%.1f' % (int(open('$tmp/rss').read().split()[-1])/1024))"
}
{
  echo "# simulate timings"
  echo
  echo "Machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'),"
  echo "$(awk '/MemTotal/ {printf "%.0f GiB", $2/1048576}' /proc/meminfo); $(date -u +%Y-%m-%d)."
  echo "Load average at the start: $(cut -d' ' -f1-3 /proc/loadavg) (the machine is shared: medians"
  echo "under load run up to 2x the unloaded figure; user time is the steadier measure)."
  echo "The paper's move (quintic 0 -> 90 deg in 1 s) then 10 s held (t_end = 11 s); the CLI's"
  echo "defaults (rtol 2e-3, Richardson history).  Whole process: median of $RUNS hyperfine runs"
  echo "(2 warm-up$([ -n "$OLD" ] && echo "; the old binary $OLD_RUNS")); integration alone from the JSON (wall_s)."
  echo
  if [ -n "$OLD" ]; then
    echo "| case | steps | dt [s] | whole, old [ms] | whole [ms] | integration [ms] | peak RSS old / new [MB] |"
    echo "|---|---:|---:|---:|---:|---:|---:|"
  else
    echo "| case | steps | dt [s] | whole [ms] | integration [ms] | peak RSS [MB] |"
    echo "|---|---:|---:|---:|---:|---:|"
  fi
} >"$out"
for c in "${cases[@]}"; do
  name=${c%%|*} args=${c#*|}
  # shellcheck disable=SC2086
  med=$(median "$RUNS" "$BIN" $args)
  # shellcheck disable=SC2086
  "$BIN" simulate $args --format json -o "$tmp/run.json" 2>/dev/null
  read -r steps dt wall < <(python3 -c "import json; d=json.load(open('$tmp/run.json'))['run']; print(d['steps'], '%.4g' % d['dt_s'], '%.0f' % (1e3*d['wall_s']))")
  # shellcheck disable=SC2086
  mem=$(rss "$BIN" $args)
  if [ -n "$OLD" ]; then
    # shellcheck disable=SC2086
    omed=$(median "$OLD_RUNS" "$OLD" $args)
    # shellcheck disable=SC2086
    omem=$(rss "$OLD" $args)
    echo "| $name | $steps | $dt | $omed | $med | $wall | $omem / $mem |" >>"$out"
  else
    echo "| $name | $steps | $dt | $med | $wall | $mem |" >>"$out"
  fi
done
echo "wrote $out"

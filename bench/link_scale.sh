#!/usr/bin/env bash
# link_scale.sh -- issue 12's scale benchmark: 10 modes at 10^6 elements of the
# all-features deck (meshes/all_features.ini) against the paper's link
# (meshes/steel_cable.ini) in the same run, and the extended decks at 4 x 10^4
# elements; wall time (median of RUNS runs, default 3), peak RSS (largest of
# them), FE against the exact (or analytic) solution and the Sturm count.
# Writes bench/results_link_scale.md.
# usage: bash bench/link_scale.sh [build/flexmodal]
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${1:-build/flexmodal}
RUNS=${RUNS:-3}
out=bench/results_link_scale.md
cases=(
  "paper's link (steel_cable), 10^6 elements, 10 modes|meshes/steel_cable.ini --elements 1000000 --modes 10"
  "all_features, 2 x 500,000 elements, 10 modes|meshes/all_features.ini --elements 500000 --modes 10"
  "stepped_link, 3 x 333,334 elements, 10 modes|meshes/stepped_link.ini --elements 333334 --modes 10"
  "all_features, 2 x 20,000 elements, 5 modes|meshes/all_features.ini --elements 20000"
  "steel_cable_rig, 40,000 elements, 5 modes|meshes/steel_cable_rig.ini --elements 40000"
)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
{
  echo "# modal at scale: the extended link against the paper's"
  echo
  echo "Machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'),"
  echo "$(awk '/MemTotal/ {printf "%.0f GiB", $2/1048576}' /proc/meminfo); $(date -u +%Y-%m-%d); load average at start $(cut -d' ' -f1 /proc/loadavg)."
  echo "Whole process, median of $RUNS runs; peak RSS the largest; \`bash bench/link_scale.sh\`."
  echo
  echo "| case | DOFs | whole [s] | peak RSS [MB] | max rel. FE vs exact | Sturm (FE / exact) |"
  echo "|---|---:|---:|---:|---:|---|"
} >"$out"
for c in "${cases[@]}"; do
  name=${c%%|*} args=${c#*|}
  : >"$tmp/t"
  for _ in $(seq "$RUNS"); do
    # shellcheck disable=SC2086
    /usr/bin/time -f '%e %M' -o "$tmp/one" "$BIN" modal $args --format json >"$tmp/json"
    cat "$tmp/one" >>"$tmp/t"
  done
  read -r med rss < <(sort -n "$tmp/t" | awk '{t[NR]=$1; if ($2>m) m=$2} END {print t[int((NR+1)/2)], m}')
  python3 - "$tmp/json" "$name" "$med" "$rss" >>"$out" <<'EOF'
import json, sys
d = json.load(open(sys.argv[1]))
s = d["sturm"]
count = (f"{s['fe_count']} / {s['wittrick_williams_count']}" if "fe_count" in s
         else f"{s['count']} / {s['expected']} (analytic)")
print(f"| {sys.argv[2]} | {d['model']['dofs']:,} | {float(sys.argv[3]):.2f} | "
      f"{int(sys.argv[4]) / 1024:.0f} | {d['checks']['max_rel_diff']:.1e} | {count} |")
EOF
done
cat "$out"

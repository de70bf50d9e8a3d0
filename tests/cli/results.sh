#!/bin/sh
# results.sh -- what the fit, gap and modal commands print, as a user reads
# it, held against independent values: REFERENCE.md's recomputed
# frequencies, Sect. 6's measurements, the PNG format; and the messages and
# exit codes of the inputs they refuse (FILE:LINE and what was expected).
#
# usage: tests/cli/results.sh PATH/TO/flexmodal [PATH/TO/meshes]
#
# Everything is written inside a mktemp -d directory.  Output is TAP-like
# ("ok N - what" / "not ok N - what: why"); exit 1 when a case failed.
# POSIX sh and awk only.
set -u

if [ $# -lt 1 ] || [ $# -gt 2 ]; then
  echo "usage: $0 PATH/TO/flexmodal [PATH/TO/meshes]" >&2
  exit 2
fi
BIN=$1
case $BIN in /*) ;; *) BIN=$(pwd)/$BIN ;; esac
HERE=$(cd "$(dirname "$0")" && pwd) || exit 1
MESHES=${2:-$HERE/../../meshes}
[ -x "$BIN" ] || { echo "Bail out! $BIN is not an executable" >&2; exit 1; }

W=$(mktemp -d "${TMPDIR:-/tmp}/flexmodal-res.XXXXXX") || exit 1
trap 'rm -rf "$W"' EXIT
trap 'exit 130' INT TERM HUP
: >"$W/empty"

N=0 FAILED=0
pass() { N=$((N + 1)); echo "ok $N - $1"; }
fail() { N=$((N + 1)); FAILED=$((FAILED + 1)); echo "not ok $N - $1: $2"; }
WHY=
why() { WHY="${WHY:+$WHY; }$1"; }
verdict() {
  if [ -n "$WHY" ]; then fail "$1" "$WHY; stderr: $(tr '\n' '|' <"$W/err" | cut -c1-300)"
  else pass "$1"; fi
  WHY=
}
run() {
  timeout 300 "$BIN" "$@" <"$W/empty" >"$W/out" 2>"$W/err"
  RC=$?
}
want_rc() { [ "$RC" -eq "$1" ] || why "exit $RC, expected $1"; }
said() { grep -qF -e "$1" "$W/err" || why "stderr lacks \"$1\""; }
quiet() { [ -s "$W/out" ] && why "stdout not empty ($(wc -c <"$W/out") bytes)"; }
# within A B REL: |A/B - 1| <= REL (awk; an empty A fails)
within() {
  awk -v a="$1" -v b="$2" -v r="$3" 'BEGIN { d = a / b - 1; if (d < 0) d = -d;
    exit !(a != "" && d <= r) }'
}

# ------------------------------------------------------------ refusals
run modal "$W/none.ini"
want_rc 2
said "flexmodal: $W/none.ini: cannot read deck: No such file or directory"
quiet
verdict "modal: a deck that does not exist is exit 2, named"

printf 'kind,case,mode,value,source\nexperiment,steel_cable,1,2.42,Sect. 6\nexperiment,steel_cable\n' \
  >"$W/short.csv"
run gap --reference "$W/short.csv"
want_rc 2
said "flexmodal: $W/short.csv:3: expected kind,case,mode,value,..."
quiet
verdict "gap: a short reference row is exit 2 at its FILE:LINE"

printf 'kind,case,mode,value\nexperiment,copper_cable,2,-6.06\n' >"$W/neg.csv"
run gap --reference "$W/neg.csv" -o "$W/gap.txt"
want_rc 2
said "flexmodal: $W/neg.csv:2: '-6.06' is not a frequency > 0"
quiet
[ -e "$W/gap.txt" ] && why "gap.txt was written"
verdict "gap: a negative measured frequency is exit 2 at its FILE:LINE, nothing written"

# ------------------------------------------------------------ fit at a bound
# REFERENCE.md's f1, f2 of Table 1 with cables are the deck's own model with
# no pre-tension: the fit of t0 in [0, 0.2] N lands on its lower bound 0,
# says so, and reproduces both (1e-6).
run fit "$MESHES/steel_cable.ini" --measured 2.724224,6.935316 --param t0:0:0.2 --restarts 1 \
  --format csv
want_rc 0
said "warning: t0 is at its lower bound 0 N"
T0=$(awk -F, '$1 == "param" && $2 == "t0" { print $4 "," $9 }' "$W/out")
[ "$T0" = "0,lower" ] || why "t0 row gives estimate,at_bound '$T0', want '0,lower'"
for m in 1:2.724224 2:6.935316; do
  FE=$(awk -F, -v m="${m%%:*}" '$1 == "mode" && $10 == m { print $12 }' "$W/out")
  within "$FE" "${m#*:}" 1e-6 || why "mode ${m%%:*}: FE '$FE' Hz vs REFERENCE.md ${m#*:}"
done
verdict "fit: t0 at its lower bound reproduces REFERENCE.md's f1, f2 (CSV)"

# ------------------------------------------------------------ gap as CSV, and its figure
run gap --format csv -o "$W/gap.csv" --plot "$W/gap.png"
want_rc 0
quiet
for c in steel_nocable:1.044648:1.28 steel_cable:2.724224:2.42 copper_nocable:0.761520:0.87 \
  copper_cable:2.003453:1.71; do
  name=${c%%:*} rest=${c#*:}
  F1=$(awk -F, -v c="$name" '$1 == c && $2 == "paper" { print $5 }' "$W/gap.csv" 2>"$W/junk")
  M1=$(awk -F, -v c="$name" '$1 == c && $2 == "paper" { print $12 }' "$W/gap.csv" 2>"$W/junk")
  within "$F1" "${rest%%:*}" 1e-6 || why "$name: paper row f1 '$F1' vs REFERENCE.md ${rest%%:*}"
  [ "$M1" = "${rest#*:}" ] || why "$name: measured f1 '$M1', Sect. 6 ${rest#*:}"
done
# (a label may hold a comma: exact_ok is counted from the end)
ROWS=$(awk -F, 'NR > 1 && $(NF - 2) != 1 { bad++ } END { print bad + 0 }' "$W/gap.csv" 2>"$W/junk")
[ "$ROWS" = 0 ] || why "$ROWS row(s) with FE and exact apart"
# the PNG signature, then the IHDR width and height (1400 x 1000)
SIG=$(od -An -tx1 -N24 "$W/gap.png" 2>"$W/junk" | tr -d ' \n')
case $SIG in
  89504e470d0a1a0a0000000d4948445200000578000003e8) ;;
  *) why "gap.png does not start as a 1400 x 1000 PNG: $SIG" ;;
esac
verdict "gap: CSV paper rows and measurements, and a 1400 x 1000 PNG"

# ------------------------------------------------------------ an extended deck as CSV
run modal "$MESHES/stepped_link.ini" --format csv
want_rc 0
HDR=$(head -n 1 "$W/out")
[ "$HDR" = "mode,rigid,fe_hz,exact_hz,rel_diff,scaled_residual" ] || why "header '$HDR'"
NM=$(awk -F, 'NR > 1 { n++ } END { print n + 0 }' "$W/out")
[ "$NM" = 5 ] || why "$NM mode rows, the deck asks for 5"
BAD=$(awk -F, 'NR > 1 { d = $3 / $4 - 1; if (d < 0) d = -d; if (d > 1e-6) print $1 }' "$W/out")
[ -z "$BAD" ] || why "modes $BAD: FE and the exact solution differ by more than 1e-6"
verdict "modal: the stepped link's CSV, FE within 1e-6 of the exact solution"

# ------------------------------------------------------------ identify: the band (issue 17 review)
# 2.42 Hz (zeta 1 %, amplitude 0.5) and a strong 20 Hz (zeta 0.5 %, amplitude 2), 400 Hz for
# 10 s, uniform noise of rms 0.003: with --fmax 10 the 20 Hz mode is fitted and not reported
# (and the output says so); 2.42 Hz is found as without the band, to 1e-4 of the truth.
awk 'BEGIN { srand(17); pi = atan2(0, -1); print "t,y";
  for (i = 0; i < 4000; i++) { t = i / 400;
    w1 = 2 * pi * 2.42; s1 = 0.01 * w1 / sqrt(1 - 0.0001);
    w2 = 2 * pi * 20; s2 = 0.005 * w2 / sqrt(1 - 0.000025);
    y = 0.5 * exp(-s1 * t) * cos(w1 * t + 0.3) + 2 * exp(-s2 * t) * cos(w2 * t - 0.7) \
        + 0.003 * sqrt(12) * (rand() - 0.5);
    printf "%.6f,%.10g\n", t, y } }' >"$W/band.csv"
run identify "$W/band.csv"
F0=$(awk '$1 == "1" && NF >= 8 { print $3 }' "$W/out")
run identify "$W/band.csv" --fmax 10
want_rc 0
grep -qF "reported 0 .. 10 Hz, 1 mode fitted outside it and not reported" "$W/out" ||
  why "no line saying the 20 Hz mode was fitted and not reported"
F1=$(awk '$1 == "1" && NF >= 8 { print $3 }' "$W/out")
within "$F1" 2.42 1e-4 || why "mode 1 at '$F1' Hz, want 2.42 within 1e-4"
within "$F1" "$F0" 1e-9 || why "mode 1 at '$F1' Hz with the band, '$F0' without"
NR2=$(awk '$1 == "2" && NF >= 8' "$W/out" | wc -l)
[ "$NR2" -eq 0 ] || why "a second mode is reported"
verdict "identify --fmax 10: the 20 Hz mode fitted, not reported; 2.42 Hz as without the band"
run identify "$W/band.csv" --fmax 10 --format json
want_rc 0
grep -Eq '"modes_fitted_not_reported":[[:space:]]*1,?$' "$W/out" || why "JSON band count is not 1"
NC=$(grep -c '"component":' "$W/out")
[ "$NC" -eq 1 ] || why "$NC JSON components, want 1"
verdict "identify --format json: one component, the band's count"

echo "1..$N"
[ "$FAILED" -eq 0 ]

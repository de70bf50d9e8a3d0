#!/bin/sh
# bad_input.sh -- bad-input regression suite for the flexmodal command line.
#
# usage: tests/cli/bad_input.sh PATH/TO/flexmodal [PATH/TO/meshes]
#
# Every case runs the binary once and checks
#   1. the exact exit status (0 ok, 1 internal/I/O error, 2 bad input deck or
#      command line, 3 numerical check failed; a signal or a timeout fails),
#   2. that stderr contains the expected text; deck errors must carry
#      "flexmodal: FILE:LINE: message" with the right line,
#   3. that nothing was written to stdout,
#   4. for runs with -o OUT, that no OUT and no OUT.tmp.* is left behind.
# Output is TAP-like: "ok N - what" / "not ok N - what: why"; the exit status
# is 1 when any case failed.  POSIX sh (dash) only.
#
# Decks live in tests/cli/decks/ (one per case); binary or huge ones (NUL
# bytes, a 10,000-character line, BOM, CRLF) are generated in a temp dir.
set -u

if [ $# -lt 1 ] || [ $# -gt 2 ]; then
  echo "usage: $0 PATH/TO/flexmodal [PATH/TO/meshes]" >&2
  exit 2
fi
BIN=$1
case $BIN in /*) ;; *) BIN=$(pwd)/$BIN ;; esac
HERE=$(cd "$(dirname "$0")" && pwd) || exit 1
DECKS=$HERE/decks
MESHES=${2:-$HERE/../../meshes}
if [ ! -x "$BIN" ] || [ -d "$BIN" ]; then
  echo "Bail out! $BIN is not an executable" >&2
  exit 1
fi
if [ ! -d "$DECKS" ] || [ ! -d "$MESHES" ]; then
  echo "Bail out! missing $DECKS or $MESHES" >&2
  exit 1
fi

WORK=$(mktemp -d "${TMPDIR:-/tmp}/flexmodal-bad.XXXXXX") || exit 1
trap 'rm -rf "$WORK"' EXIT
trap 'exit 130' INT TERM HUP

TIMEOUT=
if command -v timeout >/dev/null 2>&1; then TIMEOUT="timeout 120"; fi

N=0
FAILED=0
SKIPPED=0
IN=/dev/null   # stdin of the next run (reset after each case)
OUTF=          # -o target of the next run that must not exist afterwards

pass() { N=$((N + 1)); echo "ok $N - $1"; }
skip() { N=$((N + 1)); SKIPPED=$((SKIPPED + 1)); echo "ok $N - $1 # SKIP $2"; }
fail() { N=$((N + 1)); FAILED=$((FAILED + 1)); echo "not ok $N - $1: $2"; }

# One line of what the program said, for failure messages.
said() {
  tr '\n' '|' <"$WORK/err" | cut -c1-240
}

# run ARGS...: run the binary; sets RC, leaves $WORK/out and $WORK/err.
run() {
  $TIMEOUT "$BIN" "$@" <"$IN" >"$WORK/out" 2>"$WORK/err"
  RC=$?
}

# why_rc WANT: the complaint about RC, empty when it is WANT.
why_rc() {
  if [ "$RC" -eq "$1" ]; then
    WHY=
  elif [ -n "$TIMEOUT" ] && [ "$RC" -eq 124 ]; then
    WHY="timed out (120 s), expected exit $1"
  elif [ "$RC" -gt 128 ]; then
    WHY="crashed (signal $((RC - 128))), expected exit $1"
  else
    WHY="exit $RC, expected $1"
  fi
}

add_why() { WHY="${WHY:+$WHY; }$1"; }

# check_out PATH: complain if PATH or a PATH.tmp.* leftover exists.
check_out() {
  if [ -e "$1" ] || [ -L "$1" ]; then add_why "output file $1 was left behind"; fi
  for t in "$1".tmp.*; do
    if [ -e "$t" ]; then add_why "temporary $t was left behind"; fi
  done
}

# expect DESC RC TEXT ARGS...: the four checks (TEXT may be empty).
expect() {
  e_desc=$1 e_rc=$2 e_text=$3
  shift 3
  run "$@"
  why_rc "$e_rc"
  if [ -n "$e_text" ] && ! grep -qF -e "$e_text" "$WORK/err"; then
    add_why "stderr lacks \"$e_text\""
  fi
  if [ -s "$WORK/out" ]; then add_why "stdout not empty ($(wc -c <"$WORK/out") bytes)"; fi
  if [ -n "$OUTF" ]; then check_out "$OUTF"; fi
  if [ -n "$WHY" ]; then fail "$e_desc" "$WHY; stderr: $(said)"; else pass "$e_desc"; fi
  IN=/dev/null
  OUTF=
}

# deck DESC NAME LINE MESSAGE [ARGS...]: tests/cli/decks/NAME.ini must be
# refused with exit 2 and "flexmodal: PATH:LINE: MESSAGE".
deck() {
  d_desc=$1 d_path=$DECKS/$2.ini d_line=$3 d_msg=$4
  shift 4
  expect "$d_desc" 2 "flexmodal: $d_path:$d_line: $d_msg" modal "$d_path" "$@"
}

# same, with -o OUT: also nothing may be written there.
deck_o() {
  o_desc=$1 o_name=$2 o_line=$3 o_msg=$4
  shift 4
  OUTF=$WORK/out-$N.txt
  deck "$o_desc (with -o)" "$o_name" "$o_line" "$o_msg" -o "$OUTF" "$@"
}

# A valid deck in the work dir, copied from the source tree.
GOOD=$WORK/good.ini
cp "$MESHES/steel_cable.ini" "$GOOD" || exit 1

# ---------------------------------------------------------------- the file
deck "empty file" empty 1 "empty deck"
deck "only comments" comments_only 3 "empty deck"
if [ -c /dev/null ]; then
  expect "/dev/null as the deck" 2 "flexmodal: /dev/null:1: empty deck" modal /dev/null
fi

printf '\211PNG\r\n\032\n\377\376\375junk\001\002\003\n' >"$WORK/junk.bin"
expect "binary junk (no NUL)" 2 "flexmodal: $WORK/junk.bin:1: " modal "$WORK/junk.bin"
expect "the program binary as the deck" 2 "flexmodal: $BIN:1: binary data (NUL byte)" \
  modal "$BIN"
printf '[link]\nlength = 0.6\nEI = 0.1775\000\nrho = 0.164\n' >"$WORK/nul.ini"
expect "NUL byte in line 3" 2 "flexmodal: $WORK/nul.ini:3: binary data (NUL byte)" \
  modal "$WORK/nul.ini"
printf '[link]\nlength = 0.6\n# \000 in a comment\nEI = 0.1775\nrho = 0.164\n' >"$WORK/nulc.ini"
expect "NUL byte inside a comment" 2 "flexmodal: $WORK/nulc.ini:3: binary data (NUL byte)" \
  modal "$WORK/nulc.ini"

mkdir "$WORK/adir"
expect "a directory as the deck" 2 "flexmodal: $WORK/adir: is a directory" modal "$WORK/adir"
expect "a missing deck" 2 "flexmodal: $WORK/missing.ini: cannot read deck" \
  modal "$WORK/missing.ini"
cp "$GOOD" "$WORK/unreadable.ini"
chmod 000 "$WORK/unreadable.ini"
if [ -r "$WORK/unreadable.ini" ]; then
  skip "an unreadable deck" "running with permission to read mode 000 files"
else
  expect "an unreadable deck" 2 "flexmodal: $WORK/unreadable.ini: cannot read deck" \
    modal "$WORK/unreadable.ini"
fi

long=x
for _ in 1 2 3 4 5 6 7 8 9 10 11 12 13; do long=$long$long; done # 8192
long=$long$(printf '%1808s' '' | tr ' ' y)                   # 10000
{ printf '[link]\nlength = 0.6\n'; printf '# %s\n' "$long"; printf 'EI = 0.1775\nrho = 0.164\n'; } \
  >"$WORK/long.ini"
expect "a 10,000-character line" 2 "flexmodal: $WORK/long.ini:3: line longer than" \
  modal "$WORK/long.ini"
l199=$(printf '%198s' '' | tr ' ' z) # '#' + 198 = 199 characters: the limit
l200=${l199}z
{ printf '[link]\n'; printf '#%s\n' "$l200"; printf 'length = 0.6\nEI = 0.1775\nrho = 0.164\n'; } \
  >"$WORK/l200.ini"
expect "a 200-character line (limit + 1)" 2 "flexmodal: $WORK/l200.ini:2: line longer than" \
  modal "$WORK/l200.ini"
{ printf '[link]\nlength = 0.6\nEI = 0.1775\nrho = 0.164\n'; printf '#%s' "$l200"; } \
  >"$WORK/l200-eof.ini"
expect "an over-long last line without newline" 2 \
  "flexmodal: $WORK/l200-eof.ini:5: line longer than" modal "$WORK/l200-eof.ini"

IN=$DECKS/dup_key.ini
expect "bad deck on stdin ('-')" 2 "flexmodal: <stdin>:5: duplicate key 'rho'" modal -

# ------------------------------------------------------------ the grammar
deck "key before any section" before_section 2 "'length' appears before any [section] header"
deck "duplicate key" dup_key 5 "duplicate key 'rho' in [link] (first set at line 4)"
deck "duplicate section" dup_section 16 "duplicate section [link] (first at line 1)"
deck "duplicate section, other case" dup_section_case 16 "duplicate section [link]"
deck "unknown section [cabel], did you mean" typo_cabel 10 \
  "unknown section [cabel]; did you mean [cable]?"
deck "unknown section [fluid], list" unknown_section_far 14 \
  "unknown section [fluid]; expected one of [link], [payload], [cable], [mesh], [analysis]"
deck "unknown key lenght, did you mean" typo_lenght 2 \
  "unknown key 'lenght' in [link]; did you mean 'length'?"
deck "unknown key colour, list" unknown_key_far 7 \
  "unknown key 'colour' in [payload]; known keys: mass, inertia"
deck "k in [link]" wrong_section_k 4 "'k' belongs in [cable] or [point], not [link]"
deck "EI in [analysis]" wrong_section_EI 19 "'EI' belongs in [link] or [segment], not [analysis]"
deck "malformed header [link" header_unclosed 1 "section header without closing ']'"
deck "text after a section header" header_trailing_text 6 \
  "unexpected text after section header [payload]"
deck "a line with no '='" no_equals 13 "expected 'key = value'"
deck "first error wins (no '=' on line 3, bad value on 5)" first_error_wins 3 \
  "expected 'key = value'"
deck "bad solver word" bad_solver 19 "'solver' must be auto, dense or sparse, got 'fast'"
deck "empty solver" empty_solver 19 "'solver' has no value"
deck "key without value" novalue_length 2 "'length' has no value"

# UTF-8 byte order mark: accepting the deck or refusing it at line 1 are both
# fine; reporting the [link] that is there as missing is not.
{ printf '\357\273\277'; grep -v '^#' "$GOOD"; } >"$WORK/bom.ini"
run modal "$WORK/bom.ini"
if [ "$RC" -eq 0 ] && [ ! -s "$WORK/err" ]; then
  pass "UTF-8 BOM before [link]"
elif [ "$RC" -eq 2 ] && grep -qF "$WORK/bom.ini:1: " "$WORK/err" &&
  ! grep -q 'missing required section' "$WORK/err" && [ ! -s "$WORK/out" ]; then
  pass "UTF-8 BOM before [link]"
else
  fail "UTF-8 BOM before [link]" "exit $RC, expected 0 (accepted) or 2 at line 1; stderr: $(said)"
fi

# ------------------------------------------------------- required keys
deck "missing length" missing_length 1 "[link] needs 'length' (m)"
deck "rho without EI" rho_without_EI 1 "[link] has 'rho' but not 'EI'"
deck "EI without rho" EI_without_rho 1 "[link] has 'EI' but not 'rho'"
for k in E density width thickness; do
  deck "material form without $k" "mat_missing_$k" 2 "[link] material form needs '$k'"
done
deck "both property forms" both_forms 5 \
  "give either EI and rho, or E, density, width and thickness, not both"
deck "neither property form" neither_form 2 \
  "[link] needs EI and rho, or E, density, width and thickness"
deck "missing [link] section" no_link 7 "missing required section [link]"
deck "[cable] with k but no D" cable_k_no_D 10 "[cable] needs 'D'"
deck "[cable] with D but no k" cable_D_no_k 10 "[cable] needs 'k'"
deck "empty [cable] section" cable_empty 7 "[cable] needs 'k'"

# ------------------------------------------------------------- values
deck "non-numeric length" nonnum_length 2 "'length' expects a number in m, got 'abc'"
deck "number with a unit after it" trailing_junk_EI 3 \
  "'EI' expects a number in N m^2, got '0.1775 Nm'"
deck "thousands separator" comma_k 11 "'k' expects a number in N/m, got '3,700'"
deck "EI = nan" nan_EI 3 "'EI' must be a finite number, got 'nan'"
deck "rho = inf" inf_rho 4 "'rho' must be a finite number, got 'inf'"
deck "length = -inf" neginf_length 2 "'length' must be a finite number, got '-inf'"
deck "EI = 1e999" huge_EI 3 "'EI' must be a finite number, got '1e999'"
deck "mass = nan" nan_mass 7 "'mass' must be a finite number, got 'nan'"
deck "tolerance = 1e-999 (underflows to 0)" underflow_tolerance 19 "'tolerance' must be > 0"
for kv in length:2 EI:3 rho:4 k:11 D:12 tolerance:19 E:4 density:5 width:6 thickness:7; do
  k=${kv%:*} n=${kv#*:}
  deck "$k negative" "neg_$k" "$n" "'$k' must be > 0, got -2"
  deck "$k zero" "zero_$k" "$n" "'$k' must be > 0, got 0"
done
deck "payload mass negative" neg_mass 7 "'mass' must be >= 0, got -2"
deck "payload inertia negative" neg_inertia 8 "'inertia' must be >= 0, got -2"
deck "elements negative" neg_elements 15 "'elements' must be a whole number >= 1, got -2"
deck "elements = 0" elements_0 15 "'elements' must be a whole number >= 1, got 0"
deck "elements = 1.5" elements_1.5 15 "'elements' must be a whole number >= 1, got 1.5"
deck "elements = 10^12" elements_1e12 15 \
  "'elements' = 1000000000000 is too large: at most 10000000 (that mesh would need"
deck "elements one over the limit" elements_over_max 15 \
  "'elements' = 10000001 is too large: at most 10000000 (that mesh would need"
deck "modes negative" neg_modes 18 "'modes' must be a whole number >= 1, got -2"
deck "modes = 0" modes_0 18 "'modes' must be a whole number >= 1, got 0"
deck "modes = 2.5" modes_2.5 18 "'modes' must be a whole number >= 1, got 2.5"
deck "modes over the limit" modes_over_max 18 "'modes' = 100001 is too large: at most 100000"
deck "derived EI underflows to 0" derived_EI_zero 2 "EI must be finite and > 0"
deck "derived EI overflows to inf" derived_EI_inf 2 "EI must be finite and > 0"
deck "deck asks more modes than DOFs" modes_gt_dofs 11 ""
deck "element scales out of range for LAPACK" scales_out_of_range 2 "the model's scales are out of range"

# ----------------------------------------------------- the extended link
# xbad DESC NAME LINE MESSAGE TEXT: the deck TEXT (printf %b), as
# $WORK/x_NAME.ini, refused by modal with "PATH:LINE: MESSAGE".
xbad() {
  x_desc=$1 x_path=$WORK/x_$2.ini x_line=$3 x_msg=$4
  printf '%b' "$5" >"$x_path"
  expect "extended: $x_desc" 2 "flexmodal: $x_path:$x_line: $x_msg" modal "$x_path"
}
XL='[link]\nlength = 0.6\nEI = 0.1775\nrho = 0.164\n'      # lines 1-4
XS='[segment]\nlength = 0.3\nEI = 0.1775\nrho = 0.164\n'   # 4 lines each
xbad "axial = flexible without EA or material" axflex 5 \
  "axial = flexible needs [link] 'EA' (N) or the material form" "${XL}axial = flexible\n"
xbad "EA with axial = rigid" axrigid 6 \
  "'EA' makes the link axially flexible, but [link] has axial = rigid (line 5)" \
  "${XL}axial = rigid\nEA = 4e6\n"
xbad "axial not rigid/flexible" axword 5 "'axial' must be rigid or flexible, got 'soft'" \
  "${XL}axial = soft\n"
xbad "EA negative" eaneg 5 "'EA' must be > 0, got -1" "${XL}EA = -1\n"
xbad "[link] EA with two segments" eamulti 2 \
  "[link] 'EA' applies to a link of one segment; with 2 [segment]s give 'EA' in each" \
  "[link]\nEA = 4e6\n${XS}${XS}"
xbad "EA in [link] and in its one segment" eaboth 7 "'EA' is given both here and in [link] (line 2)" \
  "[link]\nEA = 4e6\n${XS}EA = 3e6\n"
xbad "segment without EA under axial = flexible" segnoea 8 \
  "[segment] at line 8 needs 'EA' (N) or the material form (E, density, width, thickness): [link] axial = flexible (line 2)" \
  "[link]\naxial = flexible\n${XS}EA = 1e6\n${XS}"
xbad "[link] EI and length beside segments (the first line)" linklen 6 \
  "'EI' in [link] and [segment] sections: describe the link either in [link] or in [segment]s" \
  "${XS}[link]\nEI = 1\nlength = 0.6\n"
xbad "segment without length" seglen 12 "[segment] at line 12 needs 'length' (m)" \
  "${XS}${XS}# the third\n[link]\naxial = rigid\n[segment]\nEI = 1\nrho = 1\n"
xbad "segment with both forms" segboth 5 \
  "give either EI and rho, or E, density, width and thickness, not both" \
  "[segment]\nlength = 0.3\nEI = 0.1775\nrho = 0.164\nE = 207e9\n"
xbad "segment material form without thickness" segmat 1 \
  "[segment] at line 1 material form needs 'thickness' (m) too" \
  "[segment]\nlength = 0.3\nE = 207e9\ndensity = 7850\nwidth = 0.02\n"
xbad "segment with neither form" segnone 5 \
  "[segment] at line 5 needs EI and rho, or E, density, width and thickness" \
  "${XS}[segment]\nlength = 0.3\n"
xbad "duplicate key in a segment" segdup 9 "duplicate key 'rho' in [segment] (first set at line 8)" \
  "${XS}${XS}rho = 1\n"
xbad "segment elements = 0" segel0 5 "'elements' must be a whole number >= 1, got 0" \
  "${XS}elements = 0\n"
xbad "segments over the element limit" segelmax 10 \
  "the segments up to this one have 12000000 elements in all: at most 10000000" \
  "${XS}elements = 6000000\n${XS}elements = 6000000\n"
t=; i=0
while [ $i -lt 33 ]; do t="$t$XS"; i=$((i + 1)); done
xbad "33 segments" seg33 129 "more than 32 [segment] sections" "$t"
xbad "a segment's derived EI underflows" segunder 5 "segment 2: length, EI and rho must be finite and > 0" \
  "${XS}[segment]\nlength = 0.3\nE = 1e-90\ndensity = 1\nwidth = 1e-90\nthickness = 1e-90\n"
xbad "point without x" ptx 5 "[point] at line 5 needs 'x' (m, from the root)" \
  "${XL}[point]\nmass = 0.005\n"
xbad "point beyond the tip" ptbeyond 6 "'x' = 0.7 m lies beyond the tip: the link is 0.6 m long" \
  "${XL}[point]\nx = 0.7\nmass = 0.005\n"
xbad "point with nothing on it" ptzero 5 \
  "[point] at line 5 needs 'mass' (kg), 'inertia' (kg m^2) or 'k' (N/m) > 0" \
  "${XL}[point]\nx = 0.3\nk = 0\n"
xbad "point at x = 0" ptx0 6 "'x' must be > 0, got 0" "${XL}[point]\nx = 0\nmass = 1\n"
xbad "point mass negative" ptneg 7 "'mass' must be >= 0, got -0.1" \
  "${XL}[point]\nx = 0.3\nmass = -0.1\n"
xbad "duplicate key in a point" ptdup 8 "duplicate key 'k' in [point] (first set at line 7)" \
  "${XL}[point]\nx = 0.3\nk = 1\nk = 2\n"
t=$XL; i=0
while [ $i -lt 33 ]; do t="$t[point]\nx = 0.3\nk = 1\n"; i=$((i + 1)); done
xbad "33 points" pt33 101 "more than 32 [point] sections" "$t"
xbad "typo in [point]" pttypo 7 "unknown key 'mas' in [point]; did you mean 'mass'?" \
  "${XL}[point]\nx = 0.3\nmas = 1\n"
xbad "free hub with kt" hubfree 7 "'kt' does not apply to type = free (a free hub has kt = 0)" \
  "${XL}[hub]\ntype = free\nkt = 50\n"
xbad "clamped hub with jm" hubclamp 7 "'jm' does not apply to type = clamped" \
  "${XL}[hub]\ntype = clamped\njm = 1e-4\n"
xbad "compliant hub without kt" hubcompl 5 "[hub] type = compliant needs 'kt' (N m/rad)" \
  "${XL}[hub]\ntype = compliant\njm = 1e-4\n"
xbad "hub inertia alone" hubjm 6 "'jm' needs a hub that turns: give 'kt' (N m/rad) or type = free" \
  "${XL}[hub]\njm = 1e-4\n"
xbad "hub kt = 0" hubkt0 6 "'kt' must be > 0, got 0" "${XL}[hub]\nkt = 0\n"
xbad "hub type not a known word" hubtype 6 "'type' must be clamped, compliant or free, got 'pinned'" \
  "${XL}[hub]\ntype = pinned\n"
xbad "duplicate [hub]" hubdup 7 "duplicate section [hub] (first at line 5)" \
  "${XL}[hub]\nkt = 5\n[Hub]\n"
xbad "jm in [link]" jmlink 5 "'jm' belongs in [hub], not [link]" "${XL}jm = 1e-4\n"
xbad "payload offset not finite" offnan 6 "'offset_y' must be a finite number, got 'nan'" \
  "${XL}[payload]\noffset_y = nan\n"
xbad "payload offset with a unit" offunit 6 "'offset_x' expects a number in m, got '5 mm'" \
  "${XL}[payload]\noffset_x = 5 mm\n"
xbad "pretension beyond k l0 with segments" pretseg 12 \
  "'pretension' = 3000 N stretches each cable by more than its own length" \
  "${XS}${XS}[cable]\nk = 3700\nD = 0.1\npretension = 3000\n"

# --------------------------------------------------------- command line
expect "no command" 2 "usage: flexmodal COMMAND"
expect "unknown command" 2 "flexmodal: unknown command 'frobnicate'" frobnicate
expect "unknown long option" 2 "flexmodal modal: unknown option '--frobnicate'" modal --frobnicate
expect "unknown short option" 2 "flexmodal modal: unknown option '-x'" modal -x
expect "value given to --no-cable" 2 "'--no-cable=1'" modal --no-cable=1
expect "--modes without a value" 2 "flexmodal modal: --modes needs a value" modal --modes
expect "-o without a value" 2 "flexmodal modal: -o needs a value" modal -o
expect "--modes abc" 2 "--modes expects a whole number in 1..100000, got 'abc'" modal --modes abc
expect "--modes 0" 2 "--modes expects a whole number in 1..100000, got '0'" modal --modes 0
expect "--modes=2.5" 2 "--modes expects a whole number in 1..100000, got '2.5'" modal --modes=2.5
expect "--modes ''" 2 "--modes expects a whole number in 1..100000, got ''" modal --modes ''
expect "--elements -3" 2 "--elements expects a whole number in 1..10000000, got '-3'" \
  modal --elements -3
expect "--elements 1e12" 2 "--elements expects a whole number in 1..10000000, got '1e12'" \
  modal --elements 1e12
expect "--format xml" 2 "--format expects text, json or csv, got 'xml'" modal --format xml
expect "--solver foo" 2 "--solver expects auto, dense or sparse, got 'foo'" modal --solver foo
expect "--tol 0" 2 "--tol expects a finite number > 0, got '0'" modal --tol 0
expect "--tol nan" 2 "--tol expects a finite number > 0, got 'nan'" modal --tol nan
expect "--tol inf" 2 "--tol expects a finite number > 0, got 'inf'" modal --tol inf
expect "--tol -1e-6" 2 "--tol expects a finite number > 0, got '-1e-6'" modal --tol -1e-6
expect "two deck arguments" 2 "flexmodal modal: one deck at most" modal "$GOOD" "$GOOD"
expect "more modes than DOFs (--elements 1 --modes 5)" 2 "modes must be in 1..2" \
  modal --elements 1 --modes 5

# ------------------------------------------------- numerical failure paths
# expect_num DESC TEXT ARGS...: a numerical check fails: exit 3, TEXT on
# stderr, and the result still written (it records the failure).
expect_num() {
  n_desc=$1 n_text=$2
  shift 2
  run "$@"
  why_rc 3
  grep -qF -e "$n_text" "$WORK/err" || add_why "stderr lacks \"$n_text\""
  grep -qF -e "numerical checks failed" "$WORK/err" || add_why "no 'numerical checks failed'"
  [ -s "$WORK/out" ] || add_why "no result written"
  if [ -n "$WHY" ]; then fail "$n_desc" "$WHY; stderr: $(said)"; else pass "$n_desc"; fi
  IN=/dev/null
}
expect_num "FE vs analytic beyond --tol (4 elements)" "> tolerance 1e-06" modal --elements 4
expect_num "refinement capped (--max-iter 0)" "eigensolver did not reach its tolerance" \
  modal --elements 1000 --max-iter 0
expect_num "residual check (--residual-max 1e-9)" "scaled residual" modal --residual-max 1e-9
expect_num "tolerance failure in JSON" "> tolerance" modal --elements 4 --format json
run modal --elements 4 --relax
if [ "$RC" -eq 0 ] && grep -qF "(--relax: exit 0)" "$WORK/err"; then pass "--relax turns exit 3 into 0"
else fail "--relax turns exit 3 into 0" "exit $RC; stderr: $(said)"; fi
expect "--max-iter -1" 2 "--max-iter expects a whole number" modal --max-iter -1
expect "--residual-max 0" 2 "--residual-max expects a finite number > 0" modal --residual-max 0

expect "a mesh the machine cannot hold, refused before allocating" 2 "need about" \
  modal --elements 10000000 --modes 100000
# ---------------------------------------------------------------- studies
expect "sweep without --param" 2 "--param is required" sweep
expect "sweep, unknown parameter" 2 "unknown parameter 'Q'" sweep --param Q
expect "sweep, --from without --to" 2 "give both --from and --to" sweep --param Mp --from 0
expect "sweep, --from/--to with two parameters" 2 "need a single --param" sweep --param Mp,K --from 0 --to 1
expect "sweep, --log from 0" 2 "--log needs 0 < from < to" sweep --param Mp --from 0 --to 1 --log
expect "sweep, negative payload mass" 2 "mp = -1" sweep --param mp --from -1 --to 1
expect "converge, --to below --from" 2 "is below --from" converge --from 64 --to 8
expect "converge, more modes than the first mesh has" 2 "modes must be in 1..2" converge --from 1 --modes 5
expect "converge, extended deck, more modes than the first mesh has (refused before the exact solution)" 2 \
  "flexmodal: modes must be in 1..8 for a first mesh of 3 elements" \
  converge "$MESHES/stepped_link.ini" --from 3 --to 3 --modes 2000
sed 's/^pretension = 0.3 /pretension = 5.2 /' "$MESHES/steel_cable_rig.ini" >"$WORK/buckled_rig.ini"
expect "converge, pre-tension that buckles the link: bad input, as modal says" 2 \
  "buckles the link" converge "$WORK/buckled_rig.ini" --from 10 --to 20
printf '[link]\nlength = 0.6\nEI = 0.1775\nrho = 0.164\n' >"$WORK/nocable_link.ini"
expect "sweep K on a deck without cables" 2 \
  "flexmodal: sweeping K needs a deck with a [cable] section" \
  sweep "$WORK/nocable_link.ini" --param K --from 1 --to 10
expect "--plot into a missing directory" 1 "/nonexistent/x.png: cannot create output" converge --to 16 --plot /nonexistent/x.png
expect "--plot with a bad extension" 2 "--plot expects a .png or .svg file" converge --plot out.jpg
expect "shapes, --out not a directory" 2 "--out needs an existing directory" shapes --out /nonexistent
expect "validate, missing reference file" 2 "cannot read the paper's reference data" validate --reference /nonexistent.csv
expect "validate takes no deck" 2 "takes no deck" validate "$GOOD"
expect "unknown command" 2 "unknown command 'modall'" modall

# --------------------------------------------------------------- -o OUT
OUTF=$WORK/o-bad-deck.txt
expect "bad deck with -o leaves no output" 2 "$DECKS/dup_key.ini:5: duplicate key" \
  modal "$DECKS/dup_key.ini" -o "$OUTF"
deck_o "elements = 10^12" elements_1e12 15 "'elements' = 1000000000000 is too large"
OUTF=$WORK/o-bad-flag.txt
expect "bad flag after -o leaves no output" 2 "--format expects" modal -o "$OUTF" --format xml
OUTF=$WORK/o-dofs.txt
expect "more modes than DOFs with -o leaves no output" 2 "modes must be in 1..2" \
  modal --elements 1 --modes 5 -o "$OUTF"
run modal "$GOOD" -o "$WORK/nodir/out.txt"
why_rc 1
grep -qF "$WORK/nodir/out.txt: cannot create output" "$WORK/err" ||
  add_why "stderr lacks \"$WORK/nodir/out.txt: cannot create output\""
if [ -s "$WORK/out" ]; then add_why "stdout not empty"; fi
if [ -e "$WORK/nodir" ]; then add_why "$WORK/nodir was created"; fi
for t in "$WORK"/nodir*; do
  if [ -e "$t" ]; then add_why "$t was left behind"; fi
done
if [ -n "$WHY" ]; then
  fail "-o into a missing directory" "$WHY; stderr: $(said)"
else
  pass "-o into a missing directory"
fi

mkdir "$WORK/odir"
run modal "$GOOD" -o "$WORK/odir"
why_rc 1
grep -qF "$WORK/odir: cannot write output" "$WORK/err" ||
  add_why "stderr lacks \"$WORK/odir: cannot write output\""
if [ -s "$WORK/out" ]; then add_why "stdout not empty"; fi
if [ ! -d "$WORK/odir" ] || [ -n "$(ls -A "$WORK/odir")" ]; then add_why "$WORK/odir was changed"; fi
for t in "$WORK/odir".tmp.*; do
  if [ -e "$t" ]; then add_why "temporary $t was left behind"; fi
done
if [ -n "$WHY" ]; then
  fail "-o naming an existing directory" "$WHY; stderr: $(said)"
else
  pass "-o naming an existing directory"
fi

# -o naming the input deck, spelled four ways: must be refused, deck unchanged.
cp "$GOOD" "$WORK/orig.ini"
mkdir "$WORK/sub"
ln -s "$WORK/good.ini" "$WORK/link.ini"
ln "$WORK/good.ini" "$WORK/hard.ini" 2>/dev/null || cp "$GOOD" "$WORK/hard.ini"
for spelling in "$GOOD" "$WORK/sub/../good.ini" "$WORK/link.ini" "$WORK/hard.ini"; do
  run modal "$GOOD" -o "$spelling"
  why_rc 2
  grep -qF "refusing to overwrite an input file" "$WORK/err" ||
    add_why "stderr lacks \"refusing to overwrite an input file\""
  if [ -s "$WORK/out" ]; then add_why "stdout not empty"; fi
  cmp -s "$GOOD" "$WORK/orig.ini" || add_why "the deck was changed"
  [ -L "$WORK/link.ini" ] || add_why "the symlink was replaced"
  for t in "$spelling".tmp.* "$GOOD".tmp.*; do
    if [ -e "$t" ]; then add_why "temporary $t was left behind"; fi
  done
  if [ -n "$WHY" ]; then
    fail "-o is the input deck ($spelling)" "$WHY; stderr: $(said)"
  else
    pass "-o is the input deck ($spelling)"
  fi
  cp "$WORK/orig.ini" "$GOOD"
done

printf 'previous result\n' >"$WORK/keep.txt"
run modal "$DECKS/neg_k.ini" -o "$WORK/keep.txt"
why_rc 2
if [ "$(cat "$WORK/keep.txt")" != "previous result" ]; then add_why "existing output was changed"; fi
for t in "$WORK/keep.txt".tmp.*; do
  if [ -e "$t" ]; then add_why "temporary $t was left behind"; fi
done
if [ -n "$WHY" ]; then
  fail "failed run leaves an existing -o file untouched" "$WHY; stderr: $(said)"
else
  pass "failed run leaves an existing -o file untouched"
fi

if [ -c /dev/full ]; then
  $TIMEOUT "$BIN" modal "$GOOD" </dev/null >/dev/full 2>"$WORK/err"
  RC=$?
  why_rc 1
  grep -qF "cannot write to standard output" "$WORK/err" ||
    add_why "stderr lacks \"cannot write to standard output\""
  if [ -n "$WHY" ]; then fail "stdout is /dev/full" "$WHY; stderr: $(said)"; else pass "stdout is /dev/full"; fi
else
  skip "stdout is /dev/full" "no /dev/full"
fi

# ---------------------------------------------------- positive controls
run modal
why_rc 0
if [ ! -s "$WORK/out" ]; then add_why "no output"; fi
if [ -s "$WORK/err" ]; then add_why "stderr not empty"; fi
if [ -n "$WHY" ]; then fail "control: default deck" "$WHY; stderr: $(said)"; else pass "control: default deck"; fi

nmesh=0
for m in "$MESHES"/*.ini; do
  [ -f "$m" ] || continue
  nmesh=$((nmesh + 1))
  o=$WORK/mesh-$nmesh.txt
  run modal "$m" -o "$o"
  why_rc 0
  if [ -s "$WORK/out" ]; then add_why "stdout not empty with -o"; fi
  if [ -s "$WORK/err" ]; then add_why "stderr not empty"; fi
  if [ ! -f "$o" ]; then
    add_why "no $o"
  else
    # complete: a row per mode up to the one the deck asks for, the verdict
    # lines (tolerance, then Sturm check) last (an extended deck may add one
    # note after them), and a final newline
    modes=$(sed -n 's/^[[:space:]]*modes[[:space:]]*=[[:space:]]*\([0-9][0-9]*\).*/\1/p' "$m")
    modes=${modes:-5}
    rows=$(grep -c '^ *[0-9][0-9]* ' "$o")
    [ "$rows" -eq "$modes" ] || add_why "$rows mode rows, expected $modes"
    tail -n 3 "$o" | grep -A1 '^FE and \(analytic\|exact .*\) agree .*: OK$' |
      tail -n 1 | grep -q '^Sturm check: .*: none missed$' ||
      add_why "the tolerance verdict (OK), then the Sturm verdict, are not at the end"
    [ "$(tail -c 1 "$o" | od -An -c | tr -d ' ')" = '\n' ] || add_why "no final newline"
  fi
  for t in "$o".tmp.*; do
    if [ -e "$t" ]; then add_why "temporary $t was left behind"; fi
  done
  if [ -n "$WHY" ]; then
    fail "control: $(basename "$m") with -o" "$WHY; stderr: $(said)"
  else
    pass "control: $(basename "$m") with -o"
  fi
done
if [ "$nmesh" -eq 0 ]; then fail "control: decks in meshes/" "no *.ini in $MESHES"; fi

if command -v python3 >/dev/null 2>&1; then
  run modal --format json
  why_rc 0
  if [ -n "$WHY" ] || ! python3 -m json.tool <"$WORK/out" >/dev/null 2>&1; then
    add_why "output is not valid JSON"
    fail "control: --format json parses" "$WHY; stderr: $(said)"
  else
    pass "control: --format json parses"
  fi
else
  skip "control: --format json parses" "no python3"
fi

expect_ok() { # DESC ARGS...: exit 0, stderr empty, something on stdout
  k_desc=$1
  shift
  run "$@"
  why_rc 0
  if [ ! -s "$WORK/out" ]; then add_why "no output"; fi
  if [ -s "$WORK/err" ]; then add_why "stderr not empty"; fi
  if [ -n "$WHY" ]; then fail "$k_desc" "$WHY; stderr: $(said)"; else pass "$k_desc"; fi
}
expect_ok "control: material-form deck" modal "$DECKS/valid_material.ini"
{ printf '[link]\n'; printf '#%s\n' "$l199"; printf 'length = 0.6\nEI = 0.1775\nrho = 0.164\n'; } \
  >"$WORK/l199.ini"
expect_ok "control: a 199-character line is accepted" modal "$WORK/l199.ini"
sed 's/$/\r/' "$GOOD" >"$WORK/crlf.ini"
expect_ok "control: CRLF line ends" modal "$WORK/crlf.ini"
expect_ok "control: modal --help" modal --help

# ------------------------------------------------------------- identify
# Tables are generated here: SIG (t, d_rtp: a damped 5 Hz sinusoid at 200 Hz,
# 800 rows, header on line 2) and variants broken at a known line.
SIG=$WORK/identify_sig.csv
awk 'BEGIN { print "# a damped 5 Hz sinusoid"; print "t,theta,d_rtp";
  for (i = 0; i < 800; i++) { t = i / 200; printf "%.4f,0,%.9g\n", t, exp(-0.5 * t) * cos(31.4159265 * t) } }' \
  >"$SIG"
idbad() { # DESC LINE MESSAGE FILE [ARGS...]: exit 2, "flexmodal: FILE:LINE: MESSAGE"
  i_desc=$1 i_line=$2 i_msg=$3 i_file=$4
  shift 4
  expect "identify: $i_desc" 2 "flexmodal: $i_file:$i_line: $i_msg" identify "$i_file" "$@"
}
expect "identify: a missing file" 2 "flexmodal: $WORK/nope.csv: cannot read table" \
  identify "$WORK/nope.csv"
expect "identify: a directory" 2 "flexmodal: $WORK/adir: is a directory" identify "$WORK/adir"
: >"$WORK/identify_empty.csv"
idbad "an empty file" 1 "empty table" "$WORK/identify_empty.csv"
printf '# comment\nt,d_rtp\n' >"$WORK/identify_header.csv"
idbad "header only" 2 "header but no data rows" "$WORK/identify_header.csv"
sed '40s/,0,.*/,0,abc/' "$SIG" >"$WORK/identify_nonnum.csv"
idbad "non-numeric field" 40 "field 3 ('d_rtp') is not a number: 'abc'" "$WORK/identify_nonnum.csv"
sed '41s/,0,.*//' "$SIG" >"$WORK/identify_fields.csv"
idbad "wrong field count" 41 "1 field, expected 3 (t, theta, d_rtp)" "$WORK/identify_fields.csv"
sed '50s/,0,/,nan,/' "$SIG" >"$WORK/identify_nan.csv"
idbad "nan field" 50 "field 2 ('theta') is not a finite number: 'nan'" "$WORK/identify_nan.csv"
sed '100s/^[^,]*,/0.1,/' "$SIG" >"$WORK/identify_decreasing.csv"
idbad "time going back" 100 "time 0.1 is not after 0.48 on line 99: identify needs strictly increasing" \
  "$WORK/identify_decreasing.csv"
sed '200s/^[^,]*,/0.9865,/' "$SIG" >"$WORK/identify_jitter.csv"
idbad "non-uniform time" 200 "time step 0.0065 s (from line 199) differs from the mean step 0.005 s by more than 0.1 %: identify needs uniform sampling" \
  "$WORK/identify_jitter.csv"
printf 't,y\n0,1\n0.1,\0002\n' >"$WORK/identify_nul.csv"
idbad "NUL byte" 3 "binary data (NUL byte)" "$WORK/identify_nul.csv"
{ printf 't,y\n0,1\n'; printf '0,%s\n' "$long"; } >"$WORK/identify_long.csv"
idbad "a 10,000-character line" 3 "line longer than 4096 characters" "$WORK/identify_long.csv"
printf 't,y,T\n0,1,2\n' >"$WORK/identify_dup.csv"
idbad "duplicate column name" 1 "duplicate column name 'T'" "$WORK/identify_dup.csv"
head -n 12 "$SIG" >"$WORK/identify_short.csv"
expect "identify: too few samples" 2 "10 samples between t = 0 and 0.045 s, identify needs at least 16" \
  identify "$WORK/identify_short.csv"
expect "identify: unknown --column" 2 "no signal column 'zz'; the columns are: t, theta, d_rtp" \
  identify "$SIG" --column zz
expect "identify: unknown --time" 2 "no time column 'clock'; the columns are: t, theta, d_rtp" \
  identify "$SIG" --time clock
expect "identify: a constant column" 2 "column 'theta': the signal is constant" \
  identify "$SIG" --column theta
awk 'BEGIN { print "t,y"; for (i = 0; i < 4000; i++) printf "%.6f,0.3\n", i / 400 }' \
  >"$WORK/identify_const03.csv"
expect "identify: a constant 0.3 (the mean's rounding is no signal)" 2 \
  "column 'y': the signal is constant (0.3): nothing to identify" identify "$WORK/identify_const03.csv"
expect "identify: --lags beyond 2000 (an O(L^3) SVD)" 2 \
  "flexmodal identify: --lags expects a whole number in 8..2000, got '20000'" \
  identify "$SIG" --lags 20000
expect "identify: --from beyond the end" 2 "--from 20 s is beyond the end of the record (t = 0 .. 3.995 s)" \
  identify "$SIG" --from 20
expect "identify: --from above --to" 2 "--from 2 must be below --to 1" identify "$SIG" --from 2 --to 1
expect "identify: --from 3.95 leaves too few samples" 2 "identify needs at least 16" \
  identify "$SIG" --from 3.95
expect "identify: no FILE" 2 "flexmodal identify: which FILE.csv?" identify
expect "identify: two FILEs" 2 "flexmodal identify: one FILE.csv" identify "$SIG" "$SIG"
expect "identify: --peaks 0" 2 "--peaks expects a whole number in 1..16, got '0'" identify "$SIG" --peaks 0
expect "identify: --peaks 17" 2 "--peaks expects a whole number in 1..16, got '17'" identify "$SIG" --peaks 17
expect "identify: --fmax -1" 2 "--fmax expects a finite number > 0" identify "$SIG" --fmax -1
expect "identify: --fmin abc" 2 "--fmin expects a finite number, got 'abc'" identify "$SIG" --fmin abc
expect "identify: --format xml" 2 "--format expects text, json or csv, got 'xml'" identify "$SIG" --format xml
expect "identify: unknown option" 2 "flexmodal identify: unknown option '--frobnicate'" identify "$SIG" --frobnicate
expect "identify: --plot .jpg" 2 "--plot expects a .png or .svg file" identify "$SIG" --plot x.jpg
# the pencil method's options (issue 17)
expect "identify: --method svd" 2 "--method expects pencil or fft, got 'svd'" identify "$SIG" --method svd
expect "identify: --trend cubic" 2 "--trend expects offset, linear or quadratic, got 'cubic'" identify "$SIG" --trend cubic
expect "identify: --order 7 (odd)" 2 "--order expects an even order (poles come in conjugate pairs), got '7'" identify "$SIG" --order 7
expect "identify: --order 200" 2 "--order expects a whole number in 4..120, got '200'" identify "$SIG" --order 200
expect "identify: --lags 2" 2 "--lags expects a whole number in 8..2000, got '2'" identify "$SIG" --lags 2
expect "identify: --lags beyond n/2" 2 "column 'd_rtp': lags = 1000, expected 0 (automatic) or 8..400 (n / 2)" identify "$SIG" --lags 1000
expect "identify: --stab-freq 0" 2 "--stab-freq expects a relative tolerance in 1e-12..0.5, got '0'" identify "$SIG" --stab-freq 0
expect "identify: --stab-damp x" 2 "--stab-damp expects a relative tolerance in 1e-12..5, got 'x'" identify "$SIG" --stab-damp x
expect "identify: --stab-orders 1" 2 "--stab-orders expects a whole number in 2..60, got '1'" identify "$SIG" --stab-orders 1
expect "identify: --stab-orders above order/2" 2 "stab_orders = 30, expected 2..20 (max_order / 2)" identify "$SIG" --stab-orders 30
expect "identify: --snr-min -1" 2 "--snr-min expects a number in 0..1e6, got '-1'" identify "$SIG" --snr-min -1
expect "identify: --column twice" 2 "--column names 'd_rtp' twice" identify "$SIG" --column d_rtp,d_rtp
expect "identify: --column the time" 2 "--column 't' is the time column" identify "$SIG" --column d_rtp,t
expect "identify: --column empty list" 2 "--column names no column" identify "$SIG" --column ,
expect "identify: --method fft with two columns" 2 "2 channels: the FFT method identifies one" identify "$SIG" --column d_rtp,theta --method fft
OUTF=$WORK/identify-out.txt
idbad "bad table with -o leaves no output" 40 "field 3 ('d_rtp') is not a number" "$WORK/identify_nonnum.csv" -o "$OUTF"
OUTF=$WORK/identify-out.png
expect "identify: bad --column with --plot leaves no figure" 2 "no signal column 'zz'" \
  identify "$SIG" --column zz --plot "$OUTF"
run identify "$SIG" -o "$SIG"
why_rc 2
grep -qF "refusing to overwrite an input file" "$WORK/err" || add_why "stderr lacks \"refusing to overwrite\""
if [ -n "$WHY" ]; then fail "identify: -o is the input table" "$WHY; stderr: $(said)"; else pass "identify: -o is the input table"; fi
expect "identify: no peak in --fmin..--fmax (exit 3)" 3 "no spectral peak between" \
  identify "$SIG" --fmin 40 --fmax 90 --method fft
expect "identify: no stable pole in --fmin..--fmax (exit 3)" 3 "no mode: no pole between 40 and 90 Hz is stable" \
  identify "$SIG" --fmin 40 --fmax 90
# pure Gaussian noise (400 Hz, 10 s): no mode, exit 3, and the message says so
awk 'BEGIN { srand(17); print "t,y"; for (i = 0; i < 4000; i++) { u = rand(); v = rand();
  printf "%.4f,%.9g\n", i / 400, sqrt(-2 * log(1 - u)) * cos(6.283185307 * v) } }' >"$WORK/noise.csv"
expect "identify: pure noise reports no mode (exit 3)" 3 "column 'y': no mode: " identify "$WORK/noise.csv"
expect "identify: pure noise, --snr-min 0 still no stable pole in 1 .. 190 Hz (exit 3)" 3 "no mode: " \
  identify "$WORK/noise.csv" --fmin 1 --fmax 190 --snr-min 0 --stab-orders 8
run identify "$SIG" --fmin 40 --fmax 90 --relax
if [ "$RC" -eq 0 ] && grep -qF "(--relax: exit 0)" "$WORK/err"; then pass "identify: --relax turns exit 3 into 0"
else fail "identify: --relax turns exit 3 into 0" "exit $RC; stderr: $(said)"; fi
run identify "$SIG"
why_rc 0
grep -q '^ *1  *[0-9.]*  *4\.99999999[0-9]*  .* 0\.01591' "$WORK/out" ||
  add_why "no component at 5 Hz (4.99999999), zeta 0.01591 in the table"
grep -q '^status: ok$' "$WORK/out" || add_why "no 'status: ok'"
if [ -s "$WORK/err" ]; then add_why "stderr not empty"; fi
if [ -n "$WHY" ]; then fail "control: identify a damped 5 Hz sinusoid" "$WHY; stderr: $(said)"
else pass "control: identify a damped 5 Hz sinusoid"; fi
IN=$SIG
expect_ok "control: identify - (stdin) --format csv" identify - --format csv
IN=$SIG
expect_ok "control: identify --format json" identify - --format json --from 0.5 --to 3
expect_ok "control: identify --help" identify --help
# two sensors of one decay: one set of poles, a residue per column, in every format
awk 'BEGIN { print "t,tip,root"; for (i = 0; i < 2000; i++) { t = i / 200; e = exp(-0.5 * t);
  printf "%.4f,%.9g,%.9g\n", t, e * cos(31.4159265 * t) + 0.01 * t * t, -0.25 * e * cos(31.4159265 * t + 0.5) + 2 } }' \
  >"$WORK/two.csv"
run identify "$WORK/two.csv" --column tip,root --trend quadratic --format json
why_rc 0
grep -q '"columns":\s*\[\s*"tip",\s*"root"\s*\]' "$WORK/out" || add_why "no columns [tip, root] in the JSON"
grep -q '"model":\s*"quadratic"' "$WORK/out" || add_why "no quadratic trend model in the JSON"
[ "$(grep -c '"phase_se_rad"' "$WORK/out")" -eq 2 ] || add_why "not 2 residues in the JSON"
grep -q '"stabilization"' "$WORK/out" || add_why "no stabilization diagram in the JSON"
if [ -n "$WHY" ]; then fail "control: identify two columns --format json" "$WHY; stderr: $(said)"
else pass "control: identify two columns --format json"; fi
run identify "$WORK/two.csv" --column tip --column root --format csv
why_rc 0
head -1 "$WORK/out" | grep -q ',amp_2,amp_se_2,phase_rad_2,phase_se_rad_2$' || add_why "CSV header lacks column 2's residue"
grep -q '^1,4\.99999' "$WORK/out" || add_why "no 5 Hz component in the CSV"
if [ -n "$WHY" ]; then fail "control: identify two columns --format csv" "$WHY; stderr: $(said)"
else pass "control: identify two columns --format csv"; fi
run identify "$WORK/two.csv" --column tip,root --trend offset --order 20 --lags 60 --stab-freq 1e-3 --stab-damp 0.01 --stab-orders 4 --snr-min 5
why_rc 0
grep -q '^residues: amplitude' "$WORK/out" || add_why "no residue table in the text"
grep -q 'L = 60 lags' "$WORK/out" || add_why "--lags 60 not used"
grep -q 'f within 0.1 %, zeta within 1 % + 0.001, over 4 orders' "$WORK/out" || add_why "the criteria are not the options'"
if [ -n "$WHY" ]; then fail "control: identify two columns, every pencil option" "$WHY; stderr: $(said)"
else pass "control: identify two columns, every pencil option"; fi
run identify "$SIG" --plot "$WORK/stab.png"
why_rc 0
[ "$(head -c 4 "$WORK/stab.png" | od -An -c | tr -d ' ')" = "211PNG" ] || add_why "no PNG written"
[ "$(wc -c <"$WORK/stab.png")" -gt 20000 ] || add_why "PNG of $(wc -c <"$WORK/stab.png") bytes, want a figure (> 20000)"
if [ -n "$WHY" ]; then fail "control: identify --plot draws the stabilization diagram" "$WHY; stderr: $(said)"
else pass "control: identify --plot draws the stabilization diagram"; fi

# ------------------------------------------------------------- simulate
# sdeck NAME TEXT: the good deck plus TEXT, as $WORK/sim_NAME.ini (the good
# deck has 20 lines, so TEXT's first line is line 21).
sdeck() {
  { cat "$GOOD"; printf '%b' "$2"; } >"$WORK/sim_$1.ini"
}
# sbad DESC NAME LINE MESSAGE TEXT [ARGS...]: that deck refused by simulate.
sbad() {
  s_desc=$1 s_name=$2 s_line=$3 s_msg=$4 s_text=$5
  shift 5
  sdeck "$s_name" "$s_text"
  expect "simulate: $s_desc" 2 "flexmodal: $WORK/sim_$s_name.ini:$s_line: $s_msg" \
    simulate "$WORK/sim_$s_name.ini" "$@"
}
GL=$(wc -l <"$GOOD")
L1=$((GL + 1)) L2=$((GL + 2)) L3=$((GL + 3))
sbad "unknown profile" prof $L2 "'profile' must be quintic, cycloidal, table or hold, got 'wobble'" \
  '[motion]\nprofile = wobble\n'
sbad "zero duration" dur0 $L2 "'duration' must be > 0" '[motion]\nduration = 0\n'
sbad "negative start" start $L2 "'start' must be >= 0" '[motion]\nstart = -1\n'
sbad "table profile without a table" notab $L2 "profile = table needs 'table = FILE.csv'" \
  '[motion]\nprofile = table\n'
sbad "a table without profile = table" tabnoprof $L2 "'table' needs profile = table" \
  '[motion]\ntable = hub.csv\n'
sbad "angle with a table" tabangle $L3 "'angle' does not apply to profile = table" \
  '[motion]\nprofile = table\nangle = 90\ntable = hub.csv\n'
sbad "duration with hold" holddur $L3 "'duration' does not apply to profile = hold" \
  '[motion]\nprofile = hold\nduration = 2\n'
sbad "typo in [damping]" damptypo $L2 "unknown key 'alpha_n' in [damping]; did you mean 'alpha_m'?" \
  '[damping]\nalpha_n = 1\n'
sbad "modal ratio without a basis" ratiofull $L2 "modal damping 'ratio' needs a modal basis" \
  '[damping]\nratio = 0.02\n'
sbad "ratio >= 1" ratio1 $L2 "'ratio' is a damping ratio: it must be < 1" \
  '[damping]\nratio = 1.5\n[simulate]\nbasis = 5\n'
sbad "negative Rayleigh beta" betaneg $L2 "'beta_k' must be >= 0" '[damping]\nbeta_k = -1e-4\n'
sbad "HHT alpha out of range" hht $L2 "'alpha' (HHT) must lie in [-1/3, 0], got 0.2" \
  '[simulate]\nalpha = 0.2\n'
sbad "basis beyond the DOFs" basis $L2 "'basis' = 1000 modes: at most 200" \
  '[simulate]\nbasis = 1000\n'
sbad "centrifugal not yes/no" centri $L2 "'centrifugal' must be yes or no, got 'maybe'" \
  '[simulate]\ncentrifugal = maybe\n'
sbad "compression not on/off" comp $L2 "'compression' must be on or off, got 'maybe'" \
  '[simulate]\ncompression = maybe\n'
sbad "initial tip beyond small deflections" w0 $L2 "'initial_tip' = 0.5 m is beyond 10 %" \
  '[simulate]\ninitial_tip = 0.5\n'
sbad "zero time step" dt0 $L2 "'dt' must be > 0" '[simulate]\ndt = 0\n'
sbad "rtol of 1 or more" rtol1 $L2 "'rtol' is a relative rms error of the history: it must lie in (0, 1), got 2" \
  '[simulate]\nrtol = 2\n'
sbad "zero rtol" rtol0 $L2 "'rtol' must be > 0" '[simulate]\nrtol = 0\n'
sbad "rtol and dt both" rtoldt $L3 "'rtol' chooses the time step, 'dt' (line $L2) fixes it: give one of them" \
  '[simulate]\ndt = 1e-3\nrtol = 1e-3\n'
expect "simulate: --rtol 0" 2 "--rtol" simulate "$GOOD" --rtol 0
expect "simulate: --dt and --rtol both" 2 "--dt fixes the step, --rtol chooses it: give one of them" \
  simulate "$GOOD" --dt 1e-3 --rtol 1e-3
expect "simulate: --history neither" 2 "--history takes richardson or hht, got 'rk4'" \
  simulate "$GOOD" --history rk4
sbad "t_end not a number" tend $L2 "'t_end' expects a number in s, got 'ten'" \
  '[simulate]\nt_end = ten\n'
sed 's/^D = 0.1 .*/D = 0.1\npretension = 5000/' "$GOOD" >"$WORK/sim_pret.ini"
PL=$(grep -n '^pretension' "$WORK/sim_pret.ini" | cut -d: -f1)
expect "simulate: pre-tension beyond the cable's length" 2 \
  "flexmodal: $WORK/sim_pret.ini:$PL: 'pretension' = 5000 N stretches each cable" \
  simulate "$WORK/sim_pret.ini"
grep -v '^\[cable\]\|^k =\|^D =' "$GOOD" >"$WORK/sim_nocab.ini"
printf '[simulate]\nt_end = 2\n' >>"$WORK/sim_nocab.ini"
expect "simulate: --pretension without cables" 2 "'pretension' needs cables" \
  simulate "$WORK/sim_nocab.ini" --pretension 1

# the motion table, relative to the deck's directory, errors at ITS lines
TAB=$WORK/hub.csv
sdeck tab '[motion]\nprofile = table\ntable = hub.csv\n[simulate]\nt_end = 2\n'
tbad() {
  t_desc=$1 t_line=$2 t_msg=$3 t_body=$4
  printf '%b' "$t_body" >"$TAB"
  expect "simulate: motion table, $t_desc" 2 "flexmodal: $TAB:$t_line: $t_msg" \
    simulate "$WORK/sim_tab.ini"
}
rm -f "$TAB"
expect "simulate: motion table missing" 2 "flexmodal: $TAB: cannot read table" \
  simulate "$WORK/sim_tab.ini"
tbad "times not increasing" 4 "times must increase strictly" 't,theta\n0,0\n0.5,45\n0.5,60\n1,90\n'
tbad "no theta column" 1 "a motion table needs columns 't' (s) and 'theta' (degrees)" \
  't,angle\n0,0\n1,90\n'
tbad "one row" 2 "a motion table needs at least 2 rows" 't,theta\n0,0\n'
tbad "a word for a number" 3 "field 2 ('theta') is not a number: 'half'" 't,theta\n0,0\n0.5,half\n1,90\n'
tbad "a missing field" 3 "" 't,theta\n0,0\n0.5\n1,90\n'
tbad "negative time" 2 "time -1 s is negative" 't,theta\n-1,0\n1,90\n'

# command-line values
expect "simulate: --dt negative" 2 "--dt expects" simulate "$GOOD" --dt -1
expect "simulate: --t-end zero" 2 "--t-end expects" simulate "$GOOD" --t-end 0
expect "simulate: --alpha out of range" 2 "--alpha expects a number in [-1/3, 0]" \
  simulate "$GOOD" --alpha 0.5
expect "simulate: --basis beyond 400" 2 "--basis expects" simulate "$GOOD" --basis 999
expect "simulate: --pretension not a number" 2 "--pretension expects a force" \
  simulate "$GOOD" --pretension x
expect "simulate: --modes is not an option here" 2 "" simulate "$GOOD" --modes 3
expect "simulate: too many steps" 2 "steps: at most" simulate "$GOOD" --dt 1e-9 --t-end 1
OUTF=$WORK/sim-same.csv
expect "simulate: --out equal to -o" 2 "(--out) and $OUTF (-o) name the same file" \
  simulate "$GOOD" --out "$OUTF" -o "$OUTF"
OUTF=$WORK/sim-hist.csv
expect "simulate: bad deck with --out leaves no history" 2 "'duration' must be > 0" \
  simulate "$WORK/sim_dur0.ini" --out "$OUTF"
OUTF=$WORK/sim-fig.png
expect "simulate: bad deck with --plot leaves no figure" 2 "'duration' must be > 0" \
  simulate "$WORK/sim_dur0.ini" --plot "$OUTF"
expect "simulate: --out onto the deck" 2 "refusing to overwrite an input file" \
  simulate "$GOOD" --t-end 2 --out "$GOOD"

# controls: a good run, its history read back by identify
printf 't,theta\n0,0\n0.25,10\n0.5,45\n0.75,80\n1,90\n' >"$TAB"
run simulate "$WORK/sim_tab.ini" --elements 20 --t-end 4 --out "$WORK/hist.csv"
why_rc 0
grep -q '^motion   table of 5 points' "$WORK/out" || add_why "no table motion in the summary"
[ -s "$WORK/hist.csv" ] || add_why "no history written"
if [ -n "$WHY" ]; then fail "control: simulate with a motion table" "$WHY; stderr: $(said)"
else pass "control: simulate with a motion table"; fi
run identify "$WORK/hist.csv" --from 1
why_rc 0
grep -q '^status: ok$' "$WORK/out" || add_why "identify did not report status ok"
if [ -n "$WHY" ]; then fail "control: identify reads simulate's history" "$WHY; stderr: $(said)"
else pass "control: identify reads simulate's history"; fi
expect_ok "control: simulate --help" simulate --help

# simulate takes every deck through the extended link; what its turning-frame
# equations cannot hold is refused at the deck line that asks for it
expect_ok "simulate takes a stepped link" simulate "$MESHES/stepped_link.ini" --t-end 3 \
  --compression on
# [simulate] compression = on is --compression on (the same history to the
# digit), and the flag overrides the deck key
sdeck compon '[simulate]\ncompression = on\n'
run simulate "$WORK/sim_compon.ini" --elements 20 --t-end 1.5 --format csv --relax
why_rc 0
cp "$WORK/out" "$WORK/hist_key.csv"
grep -q 'compresses the link' "$WORK/err" && add_why "the deck key left the compression off"
run simulate "$WORK/good.ini" --elements 20 --t-end 1.5 --format csv --compression on --relax
[ "$RC" -eq 0 ] || add_why "--compression on: exit $RC"
cmp -s "$WORK/out" "$WORK/hist_key.csv" || add_why "the deck key's history differs from --compression on's"
run simulate "$WORK/sim_compon.ini" --elements 20 --t-end 1.5 --compression off --relax
[ "$RC" -eq 0 ] || add_why "--compression off over the key: exit $RC"
grep -q "the cables' compression off" "$WORK/out" || add_why "--compression off did not override the deck key"
if [ -n "$WHY" ]; then fail "simulate: [simulate] compression = on is --compression on" "$WHY; stderr: $(said)"
else pass "simulate: [simulate] compression = on is --compression on"; fi
sdeck freehub '[hub]\ntype = free\njm = 1e-4\n[simulate]\nt_end = 2\n'
FH=$(grep -n '^\[hub\]' "$WORK/sim_freehub.ini" | cut -d: -f1)
expect "simulate refuses a free hub at [hub]" 2 \
  "flexmodal: $WORK/sim_freehub.ini:$FH: hub: a free hub (kt = 0) cannot follow a prescribed [motion]" \
  simulate "$WORK/sim_freehub.ini"
# the motor (issue 15, part 2): [hub] friction, [control], [motor]; every bad
# key at its line, a torque table's bad rows at the table's line
L4=$((GL + 4)) L5=$((GL + 5)) L6=$((GL + 6))
sbad "friction on a clamped hub" frclamp $L3 "'friction' does not apply to type = clamped" \
  '[hub]\ntype = clamped\nfriction = 0.1\n'
sbad "friction on a hub that does not turn" frnone $L2 "'friction' needs a hub that turns" \
  '[hub]\nfriction = 0.1\n'
sbad "negative friction" frneg $L3 "'friction' must be >= 0" '[hub]\ntype = free\nfriction = -1\n'
sbad "[control] on a clamped hub" ctlclamp $L1 "[control] drives the hub with a motor torque: it needs [hub] type = free (the hub here is clamped)" \
  '[control]\nkp = 1\n'
sbad "[control] on a compliant hub" ctlcomp $L3 "[control] drives the hub with a motor torque: it needs [hub] type = free (the hub here is compliant, held by kt)" \
  '[hub]\nkt = 50\n[control]\nkp = 1\n'
sbad "[control] without kp" ctlnokp $L4 "[control] needs 'kp' (N m/rad)" \
  '[hub]\ntype = free\njm = 1e-4\n[control]\nkd = 0.1\n'
sbad "kp = 0" ctlkp0 $L5 "'kp' must be > 0" '[hub]\ntype = free\njm = 1e-4\n[control]\nkp = 0\n'
sbad "negative kd" ctlkd $L6 "'kd' must be >= 0" \
  '[hub]\ntype = free\njm = 1e-4\n[control]\nkp = 1\nkd = -0.1\n'
sbad "tip_gain not a number" ctlkw $L6 "'tip_gain'" \
  '[hub]\ntype = free\njm = 1e-4\n[control]\nkp = 1\ntip_gain = lots\n'
sbad "moment_gain not a number" ctlkm $L6 "'moment_gain'" \
  '[hub]\ntype = free\njm = 1e-4\n[control]\nkp = 1\nmoment_gain = inf\n'
sbad "unknown key in [control]" ctltypo $L5 "unknown key 'kq' in [control]" \
  '[hub]\ntype = free\njm = 1e-4\n[control]\nkq = 1\n'
sbad "torque_limit alone" motlim $L5 "[motor] needs 'torque = FILE.csv' (open loop) or a [control] section: 'torque_limit' alone drives nothing" \
  '[hub]\ntype = free\njm = 1e-4\n[motor]\ntorque_limit = 0.1\n'
sbad "zero torque_limit" motlim0 $((GL + 7)) "'torque_limit' must be > 0" \
  '[hub]\ntype = free\njm = 1e-4\n[control]\nkp = 1\n[motor]\ntorque_limit = 0\n'
sbad "a torque table and [control] both" motboth $((GL + 7)) "'torque' (an open-loop torque table) and [control] (line $L4) both drive the motor" \
  '[hub]\ntype = free\njm = 1e-4\n[control]\nkp = 1\n[motor]\ntorque = tq.csv\n'
sbad "[motion] with a torque table" motmotion $L1 "[motion] does not apply to an open-loop torque table" \
  '[motion]\nangle = 10\n[hub]\ntype = free\njm = 1e-4\n[motor]\ntorque = tq.csv\n'
TQ=$WORK/tq.csv
sdeck tq '[hub]\ntype = free\njm = 1e-4\n[motor]\ntorque = tq.csv\ntorque_limit = 0.05\n[simulate]\nt_end = 1\n'
qbad() {
  q_desc=$1 q_line=$2 q_msg=$3 q_body=$4
  printf '%b' "$q_body" >"$TQ"
  expect "simulate: torque table, $q_desc" 2 "flexmodal: $TQ:$q_line: $q_msg" \
    simulate "$WORK/sim_tq.ini"
}
rm -f "$TQ"
expect "simulate: torque table missing" 2 "flexmodal: $TQ: cannot read table" \
  simulate "$WORK/sim_tq.ini"
qbad "times not increasing" 4 "times must increase strictly" 't,torque\n0,0.01\n0.5,0.01\n0.5,0\n1,0\n'
qbad "no torque column" 1 "a torque table needs columns 't' (s) and 'torque' (N m)" \
  't,tau\n0,0\n1,0.01\n'
qbad "one row" 2 "a torque table needs at least 2 rows" 't,torque\n0,0.01\n'
qbad "a word for a number" 3 "field 2 ('torque') is not a number: 'some'" 't,torque\n0,0\n0.5,some\n1,0\n'
qbad "negative time" 2 "time -1 s is negative" 't,torque\n-1,0\n1,0.01\n'
# controls: the torque table and the PD deck run, print the motor's figures
printf 't,torque\n0,0\n0.1,0.01\n0.3,-0.01\n0.4,0\n' >"$TQ"
run simulate "$WORK/sim_tq.ini" --elements 20 --out "$WORK/tq_hist.csv"
why_rc 0
grep -q '^motor    torque table of 4 points over \[0, 0.4\] s' "$WORK/out" || add_why "no torque table in the summary"
grep -q '^  peak torque                    0\.0099[89][0-9]* N m at t = 0\.1 s\|^  peak torque                    0\.01 N m at t = 0\.1 s' "$WORK/out" ||
  add_why "peak torque not the table's 0.01 N m at t = 0.1 s (to the step)"
head -3 "$WORK/tq_hist.csv" | grep -q ',torque,theta_ref,tau_p,tau_d,tau_i,tau_w,tau_m$' || add_why "no controller columns in the history"
if [ -n "$WHY" ]; then fail "control: simulate with a torque table" "$WHY; stderr: $(said)"
else pass "control: simulate with a torque table"; fi
run simulate "$MESHES/pd_motor.ini" --elements 20 --t-end 2
why_rc 0
grep -q '^  tracking error, peak in move' "$WORK/out" || add_why "no tracking error"
grep -q '^  saturation time                0 s' "$WORK/out" || add_why "no saturation time"
if [ -n "$WHY" ]; then fail "control: simulate meshes/pd_motor.ini" "$WHY; stderr: $(said)"
else pass "control: simulate meshes/pd_motor.ini"; fi

# shapes of every deck: the extended link's vectors, u and the hub rotation in the CSV
for d in stepped_link steel_cable_rig; do
  expect_ok "shapes takes $d.ini" shapes "$MESHES/$d.ini"
done
expect_ok "shapes of the rig: u and the hub rotation" shapes "$MESHES/steel_cable_rig.ini" --modes 2 --format csv
head -1 "$WORK/out" | grep -qx 's,w1,slope1,u1,w2,slope2,u2' ||
  fail "shapes of the rig: CSV columns" "header: $(head -1 "$WORK/out")"
expect "shapes: more modes than an extended mesh has" 2 \
  "flexmodal: 40 modes asked of a model with 34 DOFs" \
  shapes "$MESHES/steel_cable_rig.ini" --elements 11 --modes 40
# every study takes every deck: converge on the extended link's pipeline
for d in stepped_link steel_cable_rig; do
  expect_ok "converge takes $d.ini" converge "$MESHES/$d.ini" --to 512
done
expect "converge: first mesh above --to on a stepped link" 2 \
  "the first mesh has 3 elements (at least one per segment, 3 segments), above --to 2" \
  converge "$MESHES/stepped_link.ini" --from 1 --to 2
# sweep: any deck quantity by name, on any deck
for d in stepped_link steel_cable_rig; do
  expect_ok "sweep takes $d.ini" sweep "$MESHES/$d.ini" --param payload.mass --steps 3
done
expect_ok "sweep: a buckling pre-tension is a row, not a failure" \
  sweep --param cable.pretension --from 0 --to 6 --steps 3
grep -q 'buckled: the pre-tension is above the critical 5.0051 N' "$WORK/out" ||
  fail "sweep: the buckled row says so" "stdout: $(head -c 300 "$WORK/out")"
expect "sweep: unknown deck quantity" 2 \
  "flexmodal sweep: unknown parameter 'hub.foo': expected Mp, Gamma_p, K, mp, Jp, k, D, EI, rho, L, hub.kt" \
  sweep --param hub.foo
expect "sweep: index beyond the deck's segments" 2 \
  "flexmodal sweep: 'segment[4].EI': the deck has 3 [segment] sections" \
  sweep "$MESHES/stepped_link.ini" --param 'segment[4].EI'
expect "sweep: Mp of a stepped link" 2 \
  "flexmodal sweep: 'Mp' is defined for a uniform link, and this deck has 3 segments" \
  sweep "$MESHES/stepped_link.ini" --param Mp
expect "sweep: hub.jm of a clamped hub" 2 \
  "flexmodal sweep: sweeping hub.jm needs a hub that turns ([hub] kt or type = free)" \
  sweep --param hub.jm --from 0 --to 1
expect "sweep: a point swept beyond the tip" 2 \
  "flexmodal: point[1].x = 0.7: point 1: position must be in (0, L = 0.6] m (got 0.7)" \
  sweep "$MESHES/stepped_link.ini" --param 'point[1].x' --from 0.1 --to 0.7 --steps 3
expect "sweep: a negative hub spring" 2 \
  "flexmodal: hub.kt = -1: hub stiffness kt must be >= 0 or infinite (got -1)" \
  sweep "$MESHES/steel_cable_rig.ini" --param hub.kt --from -1 --to 1
expect "sweep: no default range for a clamped hub's kt" 2 \
  "flexmodal: hub.kt is infinite (a clamped hub) in the deck, which gives no default range: give --from and --to" \
  sweep --param hub.kt
# the extended model once stopped at 20,000 elements (round-off of K); its
# statics operator has no such limit: 30,000 elements run clean
expect_ok "extended model at 30000 elements, no limit, no warning" \
  modal "$MESHES/steel_cable_rig.ini" --elements 30000
OL=$(grep -n '^offset_y' "$MESHES/steel_cable_rig.ini" | cut -d: -f1)
expect "simulate refuses an offset across the axis at offset_y" 2 \
  "flexmodal: $MESHES/steel_cable_rig.ini:$OL: payload offset_y = 0.005 m puts the payload's centre off the link's axis" \
  simulate "$MESHES/steel_cable_rig.ini"
grep -v '^offset_y' "$MESHES/steel_cable_rig.ini" >"$WORK/sim_axial.ini"
AL=$(grep -n '^EA' "$WORK/sim_axial.ini" | cut -d: -f1)
expect "simulate refuses an axially flexible link at EA" 2 \
  "flexmodal: $WORK/sim_axial.ini:$AL: axial: an axially flexible link" \
  simulate "$WORK/sim_axial.ini"

# fit and gap
expect "fit: --measured missing" 2 "--measured is required" fit "$GOOD" --param t0
expect "fit: --param missing" 2 "--param is required" fit "$GOOD" --measured 2.42
expect "fit: unknown --param name" 2 "unknown parameter 'tension'" \
  fit "$GOOD" --measured 2.42,8.6 --param tension
expect "fit: bounds lo >= hi" 2 "bounds 100:10, need lo < hi" \
  fit "$GOOD" --measured 2.42,8.6 --param kt:100:10
expect "fit: bounds not numbers" 2 "expects NAME or NAME:LO:HI" \
  fit "$GOOD" --measured 2.42,8.6 --param kt:1
expect "fit: more --modes than --measured" 2 "more --modes (3) than --measured (2)" \
  fit "$GOOD" --measured 2.42,8.6 --modes 1,2,3 --param t0
expect "fit: negative frequency" 2 "--measured expects frequencies > 0 in Hz, got '-8.6'" \
  fit "$GOOD" --measured 2.42,-8.6 --param t0
expect "fit: mode number 0" 2 "--modes expects mode numbers 1..512, got '0'" \
  fit "$GOOD" --measured 2.42 --modes 0 --param t0
expect "fit: mode given twice" 2 "mode 1 given twice" \
  fit "$GOOD" --measured 2.42,8.6 --modes 1,1 --param t0
expect "fit: --param twice" 2 "--param t0 given twice" \
  fit "$GOOD" --measured 2.42,8.6 --param t0 --param t0
expect "fit: --sigma zero" 2 "--sigma expects" fit "$GOOD" --measured 2.42 --param t0 --sigma 0
expect "fit: kt lower bound 0 in log space" 2 "its lower bound 0 must be > 0" \
  fit "$GOOD" --measured 2.42 --param kt:0:100
expect "fit: t0 on a link without cables" 2 "t0 needs a link with cables" \
  fit "$MESHES/steel_nocable.ini" --measured 1.28 --param t0
OUTF=$WORK/fit-out.txt
expect "fit: bad deck with -o leaves no file" 2 "flexmodal: $DECKS/empty.ini:1: empty deck" \
  fit "$DECKS/empty.ini" --measured 2.42 --param kt -o "$OUTF"
OUTF=$WORK/fit-nid.txt
run fit "$GOOD" --measured 2.42 --param t0 --param kt --restarts 1 -o "$OUTF"
why_rc 3
grep -q "not identifiable: fewer measurements (1) than unknowns (2)" "$WORK/err" ||
  add_why "no not-identifiable message"
grep -q "NOT IDENTIFIABLE" "$OUTF" 2>/dev/null || add_why "report does not flag it"
if [ -n "$WHY" ]; then fail "fit: one measurement, two unknowns: exit 3, flagged" "$WHY; stderr: $(said)"
else pass "fit: one measurement, two unknowns: exit 3, flagged"; fi
OUTF=
expect "gap: takes no deck" 2 "takes no deck" gap "$GOOD"
expect "gap: bad --format" 2 "--format expects text, json or csv" gap --format xml
expect "gap: missing reference" 2 "$WORK/none.csv: cannot open the reference data" \
  gap --reference "$WORK/none.csv"
expect "gap: --plot not png/svg" 2 "--plot expects a .png or .svg file" gap --plot x.pdf
expect_ok "control: fit --help" fit --help
expect_ok "control: gap --help" gap --help

# The deck is named as the user named it: the bundled default as
# "steel_cable.ini (bundled)", never by the machine's absolute path (issue 11),
# in text and JSON, for every command that names its deck.
names_ok() { # DESC ARGS...: exit 0 or 3, the bundled name, no absolute deck path
  d=$1
  shift
  run "$@"
  WHY=
  [ "$RC" -eq 0 ] || [ "$RC" -eq 3 ] || add_why "exit $RC"
  grep -q 'steel_cable\.ini (bundled)' "$WORK/out" || add_why "no 'steel_cable.ini (bundled)'"
  if grep -q '/[^ "]*meshes/steel_cable\.ini' "$WORK/out" "$WORK/err"; then
    add_why "absolute path: $(grep -o '/[^ "]*meshes/steel_cable\.ini' "$WORK/out" "$WORK/err" | head -1)"
  fi
  if [ -n "$WHY" ]; then fail "$d" "$WHY; stderr: $(said)"; else pass "$d"; fi
}
for fmt in text json; do
  names_ok "default deck named as bundled: modal ($fmt)" modal --format $fmt
  names_ok "default deck named as bundled: converge ($fmt)" converge --to 64 --format $fmt
  names_ok "default deck named as bundled: sweep ($fmt)" sweep --param K --steps 3 --format $fmt
  names_ok "default deck named as bundled: shapes ($fmt)" shapes --format $fmt
  names_ok "default deck named as bundled: simulate ($fmt)" \
    simulate --elements 20 --t-end 2 --format $fmt
  names_ok "default deck named as bundled: fit ($fmt)" \
    fit --measured 2.7,7 --param kt --restarts 0 --search-elements 8 --format $fmt
done
( cd "$MESHES/.." && "$BIN" modal meshes/steel_cable.ini --format json ) >"$WORK/out" 2>"$WORK/err"
if grep -q '"deck":[[:space:]]*"meshes/steel_cable.ini"' "$WORK/out"; then
  pass "a relative deck stays relative in the JSON"
else fail "a relative deck stays relative in the JSON" "$(grep '"deck"' "$WORK/out")"; fi
"$BIN" modal - <"$MESHES/steel_cable.ini" >"$WORK/out" 2>"$WORK/err"
if head -1 "$WORK/out" | grep -q 'modal analysis of <stdin>$'; then
  pass "deck '-' is named <stdin>"
else fail "deck '-' is named <stdin>" "$(head -1 "$WORK/out")"; fi

# ------------------------------------ silent or misleading results (issue 13, 7-14)
# 10: one exit policy: shapes fails its FE-analytic tolerance as modal does
expect_num "shapes: FE vs analytic beyond the tolerance (4 elements) is exit 3" \
  "> tolerance 1e-06" shapes --elements 4
run shapes --elements 4 --relax
if [ "$RC" -eq 0 ] && grep -qF "(--relax: exit 0)" "$WORK/err"; then pass "shapes --relax turns exit 3 into 0"
else fail "shapes --relax turns exit 3 into 0" "exit $RC; stderr: $(said)"; fi
# 11: reference data without rows (a regular empty file, never a device)
: >"$WORK/ref-empty.csv"
expect "validate, empty reference file" 2 "$WORK/ref-empty.csv:1: no reference data (empty file)" \
  validate --reference "$WORK/ref-empty.csv"
printf '# comments\nkind,case,mode,value,source,note\n\n' >"$WORK/ref-rowless.csv"
expect "validate, reference file without data rows" 2 \
  "$WORK/ref-rowless.csv:3: no reference data (only comments and headers)" \
  validate --reference "$WORK/ref-rowless.csv"
# 12: no parameter is not an empty sweep
expect "sweep --param , (no name)" 2 "--param ',' has an empty name" sweep --param ,
expect "sweep --param Mp, (trailing comma)" 2 "--param 'Mp,' has an empty name" sweep --param Mp,
expect "sweep --param Mp,,K (empty name)" 2 "--param 'Mp,,K' has an empty name" sweep --param Mp,,K

# 7: --every thins the history only: the summary is the one of every step
run simulate --elements 20 --t-end 6
grep -v '^steps' "$WORK/out" >"$WORK/every1.txt"
run simulate --elements 20 --t-end 6 --every 150
grep -v '^steps' "$WORK/out" >"$WORK/every150.txt"
if [ "$RC" -eq 0 ] && [ -s "$WORK/every1.txt" ] && cmp -s "$WORK/every1.txt" "$WORK/every150.txt"; then
  pass "simulate --every 150: the summary of every step"
else fail "simulate --every 150: the summary of every step" "exit $RC; $(diff "$WORK/every1.txt" "$WORK/every150.txt" | head -4 | tr '\n' '|')"; fi
run simulate --elements 20 --t-end 6 --every 200
if [ "$RC" -eq 0 ]; then pass "simulate --every 200: still identified (exit 0)"
else fail "simulate --every 200: still identified (exit 0)" "exit $RC; stderr: $(said)"; fi
# 8: a failed energy balance is exit 3; a move shorter than the step is refused
motion_deck() { # NAME BASE LINES...: BASE deck + a [motion] section; sets MD, MLINE
  MD=$WORK/$1.ini
  cp "$MESHES/$2.ini" "$MD"
  shift 2
  printf '\n[motion]\n' >>"$MD"
  MLINE=$(($(wc -l <"$MD") + 1))
  for l in "$@"; do printf '%s\n' "$l" >>"$MD"; done
}
motion_deck short steel_cable "duration = 0.002"
# (--history hht: the plain HHT run at the default step, which cannot resolve
# the move; under error control, the default, the step is halved instead
# until the 6th history, and the unmet tolerance is the exit 3)
expect_num "simulate: 0.002 s move, energy balance off by 1.2 is exit 3" \
  "energy balance |E - E0 - W + D| = " simulate "$MD" --elements 20 --t-end 4 --history hht
expect_num "simulate: 0.002 s move under error control, rtol not met is exit 3" \
  "exceeds rtol = 0.002 after 5 halvings of dt" simulate "$MD" --elements 20 --t-end 4
motion_deck shorter steel_cable "duration = 1e-9"
expect "simulate: a move shorter than the step (1e-9 s)" 2 \
  "flexmodal: $MD:$MLINE: motion 'duration' = 1e-09 s is shorter than the time step" \
  simulate "$MD" --elements 20
# 9: a state that stops being finite stops the run
motion_deck huge steel_nocable "angle = 1e6"
OUTF=$WORK/huge-hist.csv
expect "simulate: angle = 1e6 diverges (exit 3, nothing written)" 3 "diverged at t = " \
  simulate "$MD" --elements 20 --out "$WORK/huge-hist.csv"
printf 't,theta\n0,0\n1,1e300\n2,1e300\n' >"$WORK/tab1e300.csv"
motion_deck tab steel_cable "profile = table" "table = tab1e300.csv"
expect "simulate: a table row 1,1e300 diverges (exit 3)" 3 "diverged at t = " \
  simulate "$MD" --elements 20
motion_deck big steel_nocable "angle = 1.9e4"
run simulate "$MD" --elements 20 --t-end 1.5 --history hht # the default step: no divergence
if grep -q "^flexmodal: warning: the tip deflects .* of the link length: beyond the small deflections this linear beam model assumes$" "$WORK/err" &&
  ! grep -q "inf\|nan" "$WORK/out"; then
  pass "simulate: a 1e145 m deflection warned in full, no inf/nan"
else fail "simulate: a 1e145 m deflection warned in full, no inf/nan" "exit $RC; stderr: $(said)"; fi
# 14: identification does not depend on the signal's scale
for sc in 1e-200 1e200; do
  awk -v s="$sc" 'BEGIN { print "t,y"; for (i = 0; i < 2000; i++) { t = i / 100;
    printf "%.6f,%.17g\n", t, s * exp(-0.2 * t) * cos(2 * 3.141592653589793 * 2.7 * t) } }' \
    >"$WORK/scaled.csv"
  run identify "$WORK/scaled.csv" --format csv
  if [ "$RC" -eq 0 ] && grep -Eq ",(2\.7000|2\.69999999)" "$WORK/out"; then pass "identify: a damped sine of amplitude $sc (2.7 Hz)"
  else fail "identify: a damped sine of amplitude $sc (2.7 Hz)" "exit $RC; stderr: $(said); out: $(head -3 "$WORK/out" | tr '\n' '|')"; fi
done

# Every warning once, in one format: "flexmodal: warning: ..." on stderr only.
warn_once() { # DESC PATTERN ARGS...
  d=$1 pat=$2
  shift 2
  run "$@"
  WHY=
  c=$(grep -c "$pat" "$WORK/err")
  [ "$c" -eq 1 ] || add_why "$c lines on stderr match '$pat'"
  grep -q "^flexmodal: warning: .*$pat" "$WORK/err" || add_why "not 'flexmodal: warning: ...'"
  ! grep -q "$pat" "$WORK/out" || add_why "the warning is also on stdout"
  ! grep -qi "warning" "$WORK/out" || add_why "a warning on stdout"
  if [ -n "$WHY" ]; then fail "$d" "$WHY; stderr: $(said)"; else pass "$d"; fi
}
warn_once "modal: mesh finer than helps, warned once" "finer than helps" \
  modal --elements 200000 --modes 3
warn_once "simulate: no cables, deflection beyond 5 % of L, warned once" "of the link length" \
  simulate "$MESHES/steel_nocable.ini" --elements 20 --t-end 2
warn_once "simulate: the taut cable's compression left out at T0 = 0, warned once" "compresses the link" \
  simulate --elements 20 --t-end 1.5
warn_once "fit: kt at its bound, warned once" "is at its upper bound" \
  fit "$MESHES/steel_nocable.ini" --measured 1.28 --param kt --restarts 0 --search-elements 8

# Issue 13, items 15-21: the readers.  Runs that used to hang or eat memory
# run under a 20 s timeout and a 2 GB address-space cap (a subshell), so a
# regression fails here instead of hurting the machine.
# An AddressSanitizer build reserves terabytes of address space for its shadow
# memory and cannot start under ulimit -v: there the cap is ASan's own RSS limit,
# and the cases that test the memory check under ulimit -v ("20: ...") are skipped
# (the main build runs them).
ASAN_BIN=0
if nm "$BIN" 2>/dev/null | grep -q ' __asan_init$'; then ASAN_BIN=1; fi
capped() { # DESC RC TEXT ARGS...: as expect, under timeout 20 and ulimit -v
  c_desc=$1 c_rc=$2 c_text=$3
  shift 3
  if [ "$ASAN_BIN" = 1 ]; then
    case $c_desc in
      20:*) skip "$c_desc" "AddressSanitizer build: no ulimit -v"; IN=/dev/null; return ;;
    esac
    ( ASAN_OPTIONS="${ASAN_OPTIONS:-}:hard_rss_limit_mb=2000" \
      exec timeout "${CAP_T:-20}" "$BIN" "$@" ) <"$IN" >"$WORK/out" 2>"$WORK/err"
  else
    ( ulimit -v 2000000; exec timeout "${CAP_T:-20}" "$BIN" "$@" ) <"$IN" >"$WORK/out" 2>"$WORK/err"
  fi
  RC=$?
  why_rc "$c_rc"
  if [ "$RC" -eq 124 ]; then WHY="timed out (${CAP_T:-20} s), expected exit $c_rc"; fi
  if [ -n "$c_text" ] && ! grep -qF -e "$c_text" "$WORK/err"; then
    add_why "stderr lacks \"$c_text\""
  fi
  if [ -s "$WORK/out" ]; then add_why "stdout not empty"; fi
  if [ -n "$WHY" ]; then fail "$c_desc" "$WHY; stderr: $(said)"; else pass "$c_desc"; fi
  IN=/dev/null
}
# 15: the deck reader stops at its first error
capped "15: modal /dev/zero is refused at once (NUL byte, line 1)" 2 \
  "flexmodal: /dev/zero:1: binary data (NUL byte)" modal /dev/zero
printf '[link]\nlength = 0.6\n[oops\n' >"$WORK/oops_head"
IN=$WORK/oops_fifo
rm -f "$IN"
if mkfifo "$IN"; then
  ( cat "$WORK/oops_head"; yes 'x = 1' ) >"$IN" 2>"$WORK/yes_err" &
  capped "15: an error, then endless lines: refused at the error" 2 \
    "flexmodal: <stdin>:3: section header without closing ']'" modal -
  wait
else skip "15: an error, then endless lines" "no mkfifo"; IN=/dev/null; fi
IN=$WORK/comments_fifo
rm -f "$IN"
if mkfifo "$IN"; then
  ( yes '# a comment' ) >"$IN" 2>"$WORK/yes_err" &
  capped "15: endless comments: refused at 1 MiB" 2 \
    "the deck is larger than 1048576 bytes" modal -
  wait
else skip "15: endless comments" "no mkfifo"; IN=/dev/null; fi
if truncate -s 1G "$WORK/zeros.ini"; then
  CAP_T=3
  capped "15: a 1 GB file of zeros is refused at once (3 s)" 2 \
    "flexmodal: $WORK/zeros.ini:1: binary data (NUL byte)" modal "$WORK/zeros.ini"
  CAP_T=20
  rm -f "$WORK/zeros.ini"
else skip "15: a 1 GB file of zeros" "no truncate"; fi
printf '[link]\nlength = 0.6\nEI = 0.1775\000\nrho = 0.164\n' >"$WORK/nul3.ini"
capped "15: a NUL byte is an error at its line" 2 \
  "flexmodal: $WORK/nul3.ini:3: binary data (NUL byte)" modal "$WORK/nul3.ini"
# 16: tables: limits, and reading stops at the first error
capped "16: identify /dev/zero is refused at once" 2 \
  "flexmodal: /dev/zero:1: binary data (NUL byte)" identify /dev/zero
{ cat "$GOOD"; printf '[motion]\nprofile = table\ntable = /dev/zero\n'; } >"$WORK/tzero.ini"
capped "16: [motion] table = /dev/zero is refused at once" 2 \
  "flexmodal: /dev/zero:1: binary data (NUL byte)" simulate "$WORK/tzero.ini"
{ printf 't,y\n0,1\n'; head -c 3000000 /dev/zero | tr '\0' '7'; } >"$WORK/longline.csv"
capped "16: a 3 MB table line is refused at its line" 2 \
  "flexmodal: $WORK/longline.csv:3: line longer than 4096 characters" identify "$WORK/longline.csv"
# 17: section names are trimmed
sed 's/^\[link\]/[ link ]/' "$GOOD" >"$WORK/sp_both.ini"
sed 's/^\[link\]/[link ]/' "$GOOD" >"$WORK/sp_right.ini"
expect_ok "17: [ link ] is [link]" modal "$WORK/sp_both.ini"
expect_ok "17: [link ] is [link]" modal "$WORK/sp_right.ini"
# 18: one number grammar: decimal only
sed 's/^length = .*/length = 0x1p-1/' "$GOOD" >"$WORK/hexlen.ini"
HL=$(grep -n '^length' "$WORK/hexlen.ini" | cut -d: -f1)
expect "18: a hex float in a deck is refused" 2 \
  "flexmodal: $WORK/hexlen.ini:$HL: 'length' expects a number in m, got '0x1p-1'" \
  modal "$WORK/hexlen.ini"
expect "18: a hex number in an option is refused" 2 \
  "--elements expects a whole number in" modal --elements 0x10
expect "18: a hex float in --t-end is refused" 2 "got '0x1p1'" simulate --t-end 0x1p1
expect "18: inf in an option is refused" 2 "got 'inf'" simulate --t-end inf
printf 't,y\n0,1\n0x1p-2,2\n' >"$WORK/hex.csv"
expect "18: a hex float in a table is refused" 2 \
  "flexmodal: $WORK/hex.csv:3: field 1 ('t') is not a number: '0x1p-2'" identify "$WORK/hex.csv"
# 19: FILE:LINE for a buckling refusal; digits that show the difference
sed 's/^D = 0.1 .*/D = 0.1\npretension = 300/' "$GOOD" >"$WORK/buckle.ini"
BL=$(grep -n '^pretension' "$WORK/buckle.ini" | cut -d: -f1)
expect "19: a buckling refusal names the pretension line" 2 \
  "flexmodal: $WORK/buckle.ini:$BL: pre-tension T0 = 300 N buckles the link" modal "$WORK/buckle.ini"
{ cat "$GOOD"; printf '[point]\nx = 0.6000000001\nmass = 0.01\n'; } >"$WORK/xtip.ini"
XL=$(grep -n '^x = ' "$WORK/xtip.ini" | cut -d: -f1)
expect "19: x just beyond the tip is printed with the digits that show it" 2 \
  "flexmodal: $WORK/xtip.ini:$XL: 'x' = 0.6000000001 m lies beyond the tip: the link is 0.6 m long" \
  modal "$WORK/xtip.ini"
{ cat "$GOOD"; printf '[damping]\nratio = 1.0000000001\n[simulate]\nbasis = 4\n'; } >"$WORK/ratio.ini"
expect "19: a ratio just over 1 is shown with its digits" 2 \
  "'ratio' is a damping ratio: it must be < 1, got 1.0000000001" simulate "$WORK/ratio.ini" --t-end 1
# 20: memory checked before allocating, in every command
capped "20: simulate --elements 10000000 is refused up front" 2 \
  "10000000 elements in a simulation need about" simulate --elements 10000000 --t-end 0.1
capped "20: modal of an extended deck checks memory too" 2 \
  "need about" modal "$MESHES/stepped_link.ini" --elements 3000000 --modes 3
capped "20: modal checks memory under ulimit -v" 2 \
  "3000000 elements and 3 modes need about" modal --elements 3000000 --modes 3
# 21: a user's text is quoted with control bytes and invalid UTF-8 escaped
printf '[link]\nlength = \033]0:pwned\007\264\334x\n' >"$WORK/esc.ini"
run modal "$WORK/esc.ini"
WHY=
why_rc 2
grep -qF "got '\\x1b]0:pwned\\x07\\xb4\\xdcx'" "$WORK/err" || add_why "no escaped quote"
if LC_ALL=C grep -q "$(printf '[\001-\010\013-\037\177\200-\377]')" "$WORK/err"; then
  add_why "raw control or high bytes on stderr"
fi
if [ -n "$WHY" ]; then fail "21: control bytes and invalid UTF-8 escaped in a deck message" "$WHY; stderr: $(said)"
else pass "21: control bytes and invalid UTF-8 escaped in a deck message"; fi
{ printf '[link]\n'; printf 'length = %s\n' "$(printf 'y%.0s' $(seq 1 150))"; } >"$WORK/longval.ini"
expect "21: a long quote is cut" 2 "got 'yyyyyyyyyy" modal "$WORK/longval.ini"
if grep -q "$(printf 'y%.0s' $(seq 1 100))" "$WORK/err" || ! grep -qF "...'" "$WORK/err"; then
  fail "21: the long quote ends in ..." "$(said)"; else pass "21: the long quote ends in ..."; fi
printf 't,\033[2Jy\n0,1\n1,2\n' >"$WORK/esc.csv"
expect "21: a table's column name with ESC is refused, escaped" 2 \
  "flexmodal: $WORK/esc.csv:1: column 2's name '\\x1b[2Jy' has control characters" \
  identify "$WORK/esc.csv"
expect "21: an option value is quoted" 2 "got '\\x1b[2J'" modal --format "$(printf '\033[2J')"
expect "21: an unknown command is quoted" 2 "unknown command '\\x1b[2J'" "$(printf '\033[2J')"

echo "# $N cases, $((N - FAILED - SKIPPED)) passed, $SKIPPED skipped, $FAILED failed"
[ "$FAILED" -eq 0 ]

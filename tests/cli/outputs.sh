#!/bin/bash
# outputs.sh -- what flexmodal's outputs do to what they land on (issue 13,
# "Outputs", items 1-6): devices and FIFOs written into, never replaced; the
# mode, owner and symlinks of what is overwritten kept; no temporary
# surviving a signal; collisions among outputs and inputs refused before the
# work; one command's outputs landing together or not at all.
#
# usage: tests/cli/outputs.sh PATH/TO/flexmodal [PATH/TO/meshes]
#
# Every device and FIFO is made inside a mktemp -d directory (mknod, mkfifo);
# nothing here writes to the machine's /dev.  Cases that need mknod or root
# print "# SKIP" and do not count as passed.  Output is TAP-like; exit 1 when
# a case failed.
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

W=$(mktemp -d "${TMPDIR:-/tmp}/flexmodal-out.XXXXXX") || exit 1
KIDS=
trap 'for k in $KIDS; do kill "$k" 2>"$W/junk"; done; rm -rf "$W"' EXIT
# the figures for devices and FIFOs are staged under TMPDIR: a private one
export TMPDIR=$W/tmp
mkdir "$TMPDIR" || exit 1
trap 'exit 130' INT TERM HUP

N=0 FAILED=0 SKIPPED=0
pass() { N=$((N + 1)); echo "ok $N - $1"; }
skip() { N=$((N + 1)); SKIPPED=$((SKIPPED + 1)); echo "ok $N - $1 # SKIP $2"; }
fail() { N=$((N + 1)); FAILED=$((FAILED + 1)); echo "not ok $N - $1: $2"; }
WHY=
why() { WHY="${WHY:+$WHY; }$1"; }
# verdict DESC: pass or fail on WHY, then reset it
verdict() {
  if [ -n "$WHY" ]; then fail "$1" "$WHY; stderr: $(tr '\n' '|' <"$W/err" | cut -c1-300)"
  else pass "$1"; fi
  WHY=
}
# run ARGS...: the binary with stdout and stderr in $W/out, $W/err; RC
run() {
  timeout 120 "$BIN" "$@" <"$W/empty" >"$W/out" 2>"$W/err"
  RC=$?
}
want_rc() { [ "$RC" -eq "$1" ] || why "exit $RC, expected $1"; }
said() { grep -qF -e "$1" "$W/err" || why "stderr lacks \"$1\""; }
no_tmp() { # no temporary left in directory $1
  local t
  for t in "$1"/*.tmp.* "$TMPDIR"/*; do
    if [ -e "$t" ]; then why "temporary $t left behind"; fi
  done
}
is_char() { [ -c "$1" ] || why "$1 is no longer a character device ($(stat -c %F "$1" 2>&1))"; }
is_fifo() { [ -p "$1" ] || why "$1 is no longer a FIFO ($(stat -c %F "$1" 2>&1))"; }
absent() { if [ -e "$1" ] || [ -L "$1" ]; then why "$1 was written"; fi; }

: >"$W/empty"
GOOD=$W/good.ini
cp "$MESHES/steel_cable.ini" "$GOOD" || exit 1
# a short simulate deck whose motion comes from a table next to it
printf 't,theta\n0,0\n0.25,10\n0.5,45\n0.75,80\n1,90\n' >"$W/tab.csv"
{ cat "$GOOD"; printf '[motion]\nprofile = table\ntable = tab.csv\n[simulate]\nt_end = 2\n'; } \
  >"$W/sim_tab.ini"
run modal "$GOOD"
cp "$W/out" "$W/modal.txt"

MKNOD=1
mknod "$W/probe" c 1 3 2>"$W/junk" && [ -c "$W/probe" ] || MKNOD=0
rm -f "$W/probe"
ROOT=0
[ "$(id -u)" -eq 0 ] && ROOT=1

# ------------------------------------------------- 1. devices and FIFOs
if [ $MKNOD -eq 1 ]; then
  D=$W/dev && mkdir "$D" && mknod "$D/null" c 1 3 && mknod "$D/full" c 1 7 &&
    mknod "$D/null.png" c 1 3 && mknod "$D/blk" b 7 0
  run modal "$GOOD" -o "$D/null"
  want_rc 0; is_char "$D/null"; no_tmp "$D"
  [ -s "$W/out" ] && why "stdout not empty"
  verdict "1: modal -o a null device (mknod c 1 3) writes into it, exit 0"
  run modal "$GOOD" -o "$D/full"
  want_rc 1; said "$D/full: cannot write output: No space left on device"; is_char "$D/full"
  no_tmp "$D"
  verdict "1: modal -o a full device (mknod c 1 7): ENOSPC is exit 1, the device stays"
  run converge --to 16 --modes 2 --plot "$D/null.png"
  want_rc 0; is_char "$D/null.png"; no_tmp "$D"
  verdict "1: converge --plot a device named .png writes into it"
  run simulate "$GOOD" --t-end 2 --out "$D/null"
  want_rc 0; is_char "$D/null"; no_tmp "$D"
  verdict "1: simulate --out a null device writes into it"
  run modal "$GOOD" -o "$D/blk"
  want_rc 2; said "refusing to write into a block device"
  [ -b "$D/blk" ] || why "$D/blk is no longer a block device"
  verdict "1: -o a block device is refused (exit 2), the node stays"
else
  for c in "modal -o null device" "modal -o full device" "converge --plot device" \
    "simulate --out device" "-o block device"; do
    skip "1: $c" "mknod refused here"
  done
fi
mkfifo "$W/fifo1"
cat "$W/fifo1" >"$W/got1" &
KIDS="$KIDS $!"
run modal "$GOOD" -o "$W/fifo1"
want_rc 0; is_fifo "$W/fifo1"
sleep 0.2
cmp -s "$W/got1" "$W/modal.txt" || why "the FIFO's reader got $(wc -c <"$W/got1") bytes, not modal's $(wc -c <"$W/modal.txt")"
verdict "1: modal -o a FIFO: the reader gets the result, the FIFO stays"
mkfifo "$W/fifo2.png"
cat "$W/fifo2.png" >"$W/got2" &
KIDS="$KIDS $!"
run converge --to 16 --modes 2 --plot "$W/fifo2.png"
want_rc 0; is_fifo "$W/fifo2.png"
sleep 0.2
head -c 4 "$W/got2" | od -An -c | grep -q 'P   N   G' || why "the FIFO's reader got no PNG"
verdict "1: converge --plot a FIFO: the reader gets the PNG"

ln -s /proc/self/fd/1 "$W/self-stdout"
timeout 120 "$BIN" modal "$GOOD" -o "$W/self-stdout" <"$W/empty" 2>"$W/err" | cat >"$W/got3"
RC=${PIPESTATUS[0]}
want_rc 0
[ -L "$W/self-stdout" ] || why "the link to /proc/self/fd/1 was replaced"
cmp -s "$W/got3" "$W/modal.txt" || why "the pipe got $(wc -c <"$W/got3") bytes, not modal's $(wc -c <"$W/modal.txt")"
verdict "1: -o a link to /proc/self/fd/1 (a pipe) writes into the pipe"

# ------------------------------------------------- 2. mode, owner, symlinks
echo old >"$W/m600.txt" && chmod 600 "$W/m600.txt"
run modal "$GOOD" -o "$W/m600.txt"
want_rc 0
[ "$(stat -c %a "$W/m600.txt")" = 600 ] || why "mode became $(stat -c %a "$W/m600.txt")"
cmp -s "$W/m600.txt" "$W/modal.txt" || why "content not the result"
verdict "2: an existing 0600 output stays 0600"
if [ $ROOT -eq 1 ]; then
  echo old >"$W/owned.txt" && chown 65534:65534 "$W/owned.txt" && chmod 640 "$W/owned.txt"
  run modal "$GOOD" -o "$W/owned.txt"
  want_rc 0
  [ "$(stat -c %u:%g:%a "$W/owned.txt")" = 65534:65534:640 ] ||
    why "owner:group:mode became $(stat -c %u:%g:%a "$W/owned.txt")"
  verdict "2: an existing output keeps its owner and group (root)"
else
  skip "2: an existing output keeps its owner" "not root"
fi
echo old >"$W/real.txt"
ln -s real.txt "$W/link.txt"
run modal "$GOOD" -o "$W/link.txt"
want_rc 0
[ -L "$W/link.txt" ] || why "the symlink was replaced by a file"
cmp -s "$W/real.txt" "$W/modal.txt" || why "the link's target does not hold the result"
verdict "2: -o a symlink writes to its target, the link stays"
ln -s sub/new.txt "$W/dangling.txt" && mkdir "$W/sub"
run modal "$GOOD" -o "$W/dangling.txt"
want_rc 0
[ -L "$W/dangling.txt" ] || why "the symlink was replaced by a file"
cmp -s "$W/sub/new.txt" "$W/modal.txt" || why "the link's target was not created with the result"
verdict "2: -o a dangling symlink creates its target, the link stays"
echo old >"$W/fig-real.png"
ln -s fig-real.png "$W/fig-link.png"
run converge --to 16 --modes 2 --plot "$W/fig-link.png"
want_rc 0
[ -L "$W/fig-link.png" ] || why "the symlink was replaced"
head -c 4 "$W/fig-real.png" | od -An -c | grep -q 'P   N   G' || why "the target holds no PNG"
no_tmp "$W"
verdict "2: --plot a symlink draws into its target"

# ------------------------------------------------- 3. signals
# sig_case SIG CODE: simulate --out h.csv -o FIFO with no reader blocks in
# the commit while h.csv's temporary exists: the signal must remove it.
sig_case() {
  local sig=$1 code=$2 d=$W/sig$1 pid i
  mkdir "$d" && mkfifo "$d/fifo"
  set -m # a job of its own: a background job would otherwise ignore SIGINT
  "$BIN" simulate "$GOOD" --t-end 2 --out "$d/h.csv" -o "$d/fifo" <"$W/empty" >"$W/out" 2>"$W/err" &
  pid=$!
  set +m
  KIDS="$KIDS $pid"
  for i in $(seq 300); do
    ls "$d"/h.csv.tmp.* >"$W/junk" 2>&1 && break
    kill -0 "$pid" 2>"$W/junk" || break
    sleep 0.1
  done
  ls "$d"/h.csv.tmp.* >"$W/junk" 2>&1 || why "no temporary seen while waiting for the FIFO"
  kill -"$sig" "$pid" 2>"$W/junk"
  wait "$pid"
  RC=$?
  want_rc "$code"; no_tmp "$d"; absent "$d/h.csv"; is_fifo "$d/fifo"
  verdict "3: SIG$sig while the outputs are staged leaves no temporary, exit $code"
}
sig_case TERM 143
sig_case INT 130
# SIGXFSZ: a file size limit hit while the history's temporary is written
mkdir "$W/fsz"
{ (ulimit -c 0; ulimit -f 512; exec "$BIN" simulate "$GOOD" --t-end 4 --out "$W/fsz/h.csv" <"$W/empty" >"$W/out" 2>"$W/err"); } 2>"$W/junk"
RC=$?
want_rc 153; no_tmp "$W/fsz"; absent "$W/fsz/h.csv"
verdict "3: SIGXFSZ while writing the history's temporary leaves no temporary"
# the issue's run: a long simulate interrupted during the computation
mkdir "$W/long"
set -m
"$BIN" simulate "$GOOD" --elements 10 --t-end 200 --out "$W/long/h.csv" <"$W/empty" >"$W/out" 2>"$W/err" &
pid=$!
set +m
KIDS="$KIDS $pid"
sleep 1
kill -INT "$pid"
wait "$pid"
RC=$?
want_rc 130; no_tmp "$W/long"; absent "$W/long/h.csv"
verdict "3: control: SIGINT during simulate --elements 10 --t-end 200 --out h.csv leaves nothing"

# ------------------------------------------------- 4. collisions, before the work
# col DESC FILE... -- ARGS: exit 2 with "name the same file", FILEs not written
col() {
  local desc=$1 files=() f
  shift
  while [ "$1" != -- ]; do files+=("$1"); shift; done
  shift
  local t0=$SECONDS
  run "$@"
  want_rc 2; said "name the same file"
  for f in "${files[@]}"; do absent "$f"; done
  no_tmp "$W"
  [ $((SECONDS - t0)) -le 3 ] || why "took $((SECONDS - t0)) s: the work was done before the check"
  verdict "4: $desc"
}
col "converge -o a.png --plot a.png: nothing written" "$W/a.png" -- \
  converge --to 4096 -o "$W/a.png" --plot "$W/a.png"
ln -s s.png "$W/s-link.png"
col "sweep -o and --plot through a dangling symlink" "$W/s.png" -- \
  sweep --param Mp --steps 200 -o "$W/s.png" --plot "$W/s-link.png"
echo keep >"$W/e.csv" && ln "$W/e.csv" "$W/e2.csv"
run simulate "$GOOD" --elements 10 --t-end 200 --out "$W/e.csv" -o "$W/e2.csv"
want_rc 2; said "name the same file"
[ "$(cat "$W/e.csv")" = keep ] || why "e.csv was overwritten"
verdict "4: simulate --out and -o hard links of one file: exit 2 before the run, unchanged"
col "shapes --plot x.png -o x.png" "$W/x.png" -- shapes --elements 800 --plot "$W/x.png" -o "$W/x.png"
col "gap --plot g.png -o g.png" "$W/g.png" -- gap --plot "$W/g.png" -o "$W/g.png"
col "validate --plot v.png --plot-materials v.png" "$W/v.png" -- \
  validate --plot "$W/v.png" --plot-materials "$W/sub/../v.png"
col "identify --plot i.png -o i.png" "$W/i.png" -- identify "$W/tab.csv" --plot "$W/i.png" -o "$W/i.png"
echo keep >"$W/so.txt"
timeout 120 "$BIN" simulate "$GOOD" --t-end 2 --out "$W/so.txt" <"$W/empty" >>"$W/so.txt" 2>"$W/err"
RC=$?
want_rc 2; said "name the same file"
[ "$(cat "$W/so.txt")" = keep ] || why "so.txt was changed"
verdict "4: simulate --out FILE with standard output appended to FILE: exit 2"

# ------------------------------------------------- 5. inputs besides the deck
cp "$W/tab.csv" "$W/tab.orig"
run simulate "$W/sim_tab.ini" -o "$W/tab.csv"
want_rc 2; said "refusing to overwrite an input file"; said "[motion] table"
cmp -s "$W/tab.csv" "$W/tab.orig" || why "the motion table was overwritten"
verdict "5: simulate -o the deck's [motion] table is refused"
ln -s tab.csv "$W/tab-link.csv"
run simulate "$W/sim_tab.ini" --out "$W/tab-link.csv"
want_rc 2; said "refusing to overwrite an input file"
cmp -s "$W/tab.csv" "$W/tab.orig" || why "the motion table was overwritten"
[ -L "$W/tab-link.csv" ] || why "the link was replaced"
verdict "5: simulate --out a symlink to the [motion] table is refused"
cp -r "$MESHES" "$W/meshes"
cp "$W/meshes/steel_cable.ini" "$W/steel_cable.orig"
run gap --meshes "$W/meshes" -o "$W/meshes/steel_cable.ini"
want_rc 2; said "refusing to overwrite an input file"; said "--meshes deck"
cmp -s "$W/meshes/steel_cable.ini" "$W/steel_cable.orig" || why "the deck was overwritten"
verdict "5: gap --meshes D -o D/steel_cable.ini is refused"
ln "$W/meshes/copper_cable.ini" "$W/cc-hard.ini"
run validate --meshes "$W/meshes" --plot-materials "$W/cc-hard.ini.png" -o "$W/cc-hard.ini"
want_rc 2; said "refusing to overwrite an input file"
cmp -s "$W/meshes/copper_cable.ini" "$MESHES/copper_cable.ini" || why "the deck was overwritten"
absent "$W/cc-hard.ini.png"
verdict "5: validate -o a hard link of a --meshes deck is refused"
cp "$MESHES/../tests/data/paper_reference.csv" "$W/ref.csv" 2>"$W/junk" ||
  cp "$HERE/../data/paper_reference.csv" "$W/ref.csv"
cp "$W/ref.csv" "$W/ref.orig"
run gap --reference "$W/ref.csv" --plot "$W/gp.png" -o "$W/sub/../ref.csv"
want_rc 2; said "refusing to overwrite an input file"; absent "$W/gp.png"
cmp -s "$W/ref.csv" "$W/ref.orig" || why "the reference data was overwritten"
verdict "5: gap -o the --reference file is refused"
mkdir "$W/sh"
run shapes --out "$W/sh" -o "$W/sh/shapes.csv"
want_rc 2; said "name the same file"
[ -z "$(ls -A "$W/sh")" ] || why "$W/sh holds $(ls "$W/sh")"
verdict "5: shapes --out sh -o sh/shapes.csv is refused, nothing written"

# ------------------------------------------------- 6. together or not at all
if [ $MKNOD -eq 1 ]; then
  run simulate "$GOOD" --t-end 2 --out "$W/h6.csv" --plot "$W/h6.png" -o "$D/full"
  want_rc 1; said "No space left on device"; absent "$W/h6.csv"; absent "$W/h6.png"; no_tmp "$W"
  verdict "6: simulate: -o fails (ENOSPC), so --out and --plot do not land"
  mkdir "$W/sh6"
  run shapes --out "$W/sh6" -o "$D/full"
  want_rc 1
  [ -z "$(ls -A "$W/sh6")" ] || why "$W/sh6 holds $(ls "$W/sh6")"
  verdict "6: shapes: -o fails, so --out DIR gets none of its three files"
  echo old >"$W/h6b.csv"
  run simulate "$GOOD" --t-end 2 --out "$W/h6b.csv" -o "$D/full"
  want_rc 1
  [ "$(cat "$W/h6b.csv")" = old ] || why "the old history was replaced"
  verdict "6: simulate: -o fails, an existing --out file keeps its old content"
else
  for c in "simulate -o fails" "shapes -o fails" "simulate -o fails, old --out kept"; do
    skip "6: $c" "mknod refused here"
  done
fi
mkdir "$W/sh6c" "$W/sh6c/shapes.vtk"
touch "$W/sh6c/shapes.vtk/x"
run shapes --out "$W/sh6c" -o "$W/sh6c.txt"
want_rc 1; said "shapes.vtk"; absent "$W/sh6c.txt"; absent "$W/sh6c/shapes.csv"
absent "$W/sh6c/shapes.json"
verdict "6: shapes: DIR/shapes.vtk cannot be written, so nothing lands"

echo "# $N cases, $((N - FAILED - SKIPPED)) passed, $SKIPPED skipped, $FAILED failed"
[ "$FAILED" -eq 0 ]

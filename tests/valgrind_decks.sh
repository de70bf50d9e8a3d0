#!/bin/sh
# valgrind_decks.sh -- run the CLI on every deck in meshes/ (and on a sliced,
# a dense and a failing run) under valgrind memcheck: zero errors, zero
# definite or indirect leaks.  usage: valgrind_decks.sh FLEXMODAL MESHES
set -u
BIN=$1
MESHES=$2
if ! command -v valgrind >/dev/null 2>&1; then
  echo "valgrind not installed: skipped"
  exit 77
fi
VG="valgrind -q --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite,indirect"
fail=0
check() {
  what=$1
  want=$2
  shift 2
  $VG "$BIN" "$@" >/dev/null 2>"${TMPDIR:-/tmp}/vg.$$"
  rc=$?
  if [ "$rc" -ne "$want" ] || grep -q '^==' "${TMPDIR:-/tmp}/vg.$$"; then
    echo "not ok - $what: exit $rc (want $want)"
    sed -n '1,20p' "${TMPDIR:-/tmp}/vg.$$"
    fail=1
  else
    echo "ok - $what"
  fi
  rm -f "${TMPDIR:-/tmp}/vg.$$"
}
for deck in "$MESHES"/*.ini; do
  check "$(basename "$deck")" 0 modal "$deck" --format json
done
check "160 modes by slicing" 0 modal --elements 250 --modes 160 --tol 1
check "dense solver" 0 modal --solver dense
check "tolerance failure" 3 modal --elements 4
check "simulate, full FE, cables" 0 simulate --elements 10 --t-end 2 --dt 2e-3
check "simulate, modal basis" 0 simulate --elements 10 --basis 4 --t-end 2 --dt 2e-3 --format json
check "simulate, no frequency (exit 3)" 3 simulate --elements 10 --t-end 1.05
check "fit (two unknowns)" 0 fit "$MESHES/steel_cable.ini" --measured 2.6,8.0 --param t0 --param kt --restarts 2
check "gap study" 0 gap --meshes "$MESHES"
check "bad deck" 2 modal "$MESHES/../tests/cli/decks/nan_EI.ini"
exit $fail

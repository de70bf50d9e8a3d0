# lib.sh -- what the CLI test scripts share; sourced, after HERE is set:
#   HERE=$(cd "$(dirname "$0")" && pwd) || exit 1
#   . "$HERE/lib.sh"
#   fm_cli_setup NAME "$@"
# fm_cli_setup NAME BIN [MESHES]: BIN made absolute (the scripts cd into the
# work directory) and checked, MESHES (default: the repository's), WORK a
# fresh directory removed on exit; pass/fail/skip print TAP lines and count
# them; fm_cli_done prints the plan and exits 0 only when nothing failed.

fm_cli_setup() {
  if [ $# -lt 2 ]; then
    echo "usage: $0 PATH/TO/flexmodal [PATH/TO/meshes]" >&2
    exit 2
  fi
  case $2 in /*) BIN=$2 ;; *) BIN=$PWD/$2 ;; esac
  if [ ! -x "$BIN" ] || [ -d "$BIN" ]; then
    echo "Bail out! $BIN is not an executable" >&2
    exit 1
  fi
  MESHES=${3:-$HERE/../../meshes}
  WORK=$(mktemp -d "${TMPDIR:-/tmp}/flexmodal-$1.XXXXXX") || exit 1
  trap 'rm -rf "$WORK"' EXIT
  trap 'exit 130' INT TERM HUP
  N=0 FAILED=0 SKIPPED=0
}

pass() { N=$((N + 1)); echo "ok $N - $1"; }
fail() { N=$((N + 1)); FAILED=$((FAILED + 1)); echo "not ok $N - $1: $2"; }
skip() { N=$((N + 1)); SKIPPED=$((SKIPPED + 1)); echo "ok $N - $1 # SKIP $2"; }

fm_cli_done() {
  echo "1..$N"
  [ "$FAILED" -eq 0 ]
}

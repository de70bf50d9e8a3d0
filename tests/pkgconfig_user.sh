#!/usr/bin/env bash
# pkgconfig_user.sh -- a user's program, built as the README's "Library use" says,
# against an install of this build: it compiles with `pkg-config --static flexmodal`,
# holds one BLAS/LAPACK build (tests/blas_once.sh), and prints the Table 1
# frequencies within the deck's tolerance (1e-6) of the exact ones it prints beside.
#   bash tests/pkgconfig_user.sh BUILD_DIR SOURCE_DIR [EXTRA_CFLAGS]
set -euo pipefail
build=$1
src=$2
extra=${3:-}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" >/dev/null
# the README's example program: the first ```c block after "## Library use"
awk '/^## Library use/{lib=1} lib && /^```c$/{on=1; next} on && /^```$/{exit} on' \
  "$src/README.md" >"$tmp/my.c"
[ -s "$tmp/my.c" ] || { echo "FAIL: no C example under '## Library use' in README.md"; exit 1; }
libdir=$(find "$tmp/prefix" -name flexmodal.pc -printf '%h\n' | head -n 1)
# shellcheck disable=SC2046
cc $extra "$tmp/my.c" $(PKG_CONFIG_PATH=$libdir pkg-config --cflags --libs --static flexmodal) \
  -o "$tmp/my"
if readelf -d "$tmp/my" | grep -E 'RPATH|RUNPATH'; then
  echo "FAIL: the user's program carries a run path"
  exit 1
fi
bash "$src/tests/blas_once.sh" "$tmp/my"
"$tmp/my" >"$tmp/out"
cat "$tmp/out"
# lines "J FE Hz (exact AN)": five modes, each within 1e-6 of its exact value
awk '{ fe = $2; an = $5; sub(/\)/, "", an); d = (fe - an) / an; if (d < 0) d = -d;
       if (d > 1e-6) { print "FAIL: mode " $1 " rel diff " d " > 1e-6"; bad = 1 } n++ }
     END { if (n != 5) { print "FAIL: " n " modes, expected 5"; bad = 1 } exit bad }' "$tmp/out"
echo "ok: the README's library example links through pkg-config and runs on one BLAS"

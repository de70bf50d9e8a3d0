#!/usr/bin/env bash
# blas_once.sh -- every binary the build makes runs on exactly one BLAS/LAPACK build.
#
#   bash tests/blas_once.sh [--plugin PLUGIN.so] BINARY...
#
# For each BINARY: the shared objects the dynamic loader would load for it (ld.so --list,
# as ldd; LD_LIBRARY_PATH is honoured), together with those of the plotting plugin that
# every flexmodal program may dlopen, each resolved to its real path; and whether the
# binary carries a BLAS linked in statically (a defined dgemm_ in its symbol table).
# A BLAS/LAPACK/OpenBLAS implementation is identified by its directory (Debian keeps one
# build per directory: openblas-serial, openblas-pthread, openblas-openmp; the netlib
# reference's blas/ and lapack/ count as one).  A binary fails when it holds more than one
# build.  This shares no code with the library's own check (io/blas.c), on purpose.
# Exit 0: all binaries hold at most one build; 1: some binary holds two or more.
set -uo pipefail

plugin=""
if [ "${1:-}" = --plugin ]; then
  plugin=$2
  shift 2
fi
[ $# -gt 0 ] || { echo "usage: $0 [--plugin PLUGIN.so] BINARY..." >&2; exit 2; }

# real paths of the shared objects the loader resolves for $1, one per line
loaded() {
  ldd "$1" 2>/dev/null | sed -n 's/^[[:space:]]*[^[:space:]]* => \(\/[^ ]*\) (0x[0-9a-f]*)$/\1/p' |
    xargs -r readlink -f
}

# REPLY: the build a real path belongs to, or "" when it is no BLAS/LAPACK implementation
build_of() {
  local base=${1##*/} dir=${1%/*}
  REPLY=""
  case $base in
    liblapacke*|libtmglib*) return ;;
    libblas.*|libblas64*|liblapack.*|liblapack64*|libopenblas*|libblis*|libmkl_*|libatlas.*|\
    libsatlas.*|libtatlas.*|libflexiblas*|libcblas.*|libf77blas.*) ;;
    *) return ;;
  esac
  case ${dir##*/} in
    blas|lapack) REPLY="${dir%/*}/{blas,lapack}" ;;
    *) REPLY=$dir ;;
  esac
}

status=0
plugin_objs=""
[ -n "$plugin" ] && plugin_objs=$(loaded "$plugin")
for bin in "$@"; do
  declare -A builds=()
  syms=$(nm "$bin" 2>/dev/null)
  if grep -qE '^[0-9a-f]+ [TW] dgemm_$' <<< "$syms"; then
    builds["linked into $(basename "$bin")"]="static"
  fi
  while read -r obj; do
    [ -n "$obj" ] || continue
    build_of "$obj"
    [ -n "$REPLY" ] && builds["$REPLY"]+="${obj##*/} "
  done <<< "$(loaded "$bin"; printf '%s\n' "$plugin_objs")"
  n=${#builds[@]}
  line=""
  for b in "${!builds[@]}"; do line+="$b: ${builds[$b]}; "; done
  if [ "$n" -eq 1 ]; then
    echo "ok    $(basename "$bin"): one BLAS/LAPACK build ($line)"
  elif [ "$n" -eq 0 ]; then
    echo "ok    $(basename "$bin"): no BLAS/LAPACK"
  else
    echo "FAIL  $(basename "$bin"): $n BLAS/LAPACK builds in one process: $line"
    status=1
  fi
  unset builds
done
exit $status

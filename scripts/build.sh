#!/usr/bin/env bash
# Configures (once) and builds mesotile into build/. Release by default; -Werror when CI is set.
# Extra arguments are build targets (default: everything).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${MESOTILE_BUILD_DIR:-$root/build}
werror=OFF
[[ -n "${CI:-}" ]] && werror=ON
if [[ ! -f "$build/build.ninja" ]]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=${MESOTILE_BUILD_TYPE:-Release} \
    -DMESOTILE_WERROR=$werror ${MESOTILE_CMAKE_ARGS:-} >"$build.configure.log" 2>&1 ||
    { cat "$build.configure.log" >&2; exit 1; }
fi
targets=()
for t in "$@"; do targets+=(--target "$t"); done
cmake --build "$build" "${targets[@]}"

#!/usr/bin/env bash
# The README's test command: installs what is missing, builds from scratch if needed, runs every
# test with ctest (unit: no GL; gl and frame: headless EGL on Mesa llvmpipe). Exits non-zero on
# any failure. Extra arguments go to ctest (for example: -L unit).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/deps.sh"
start=$(date +%s)
"$root/scripts/build.sh"
echo "mesotile: build took $(( $(date +%s) - start )) s"
build=${MESOTILE_BUILD_DIR:-$root/build}
start=$(date +%s)
status=0
(cd "$build" && ctest --output-on-failure -j "$(nproc)" "$@") || status=$?
echo "mesotile: tests took $(( $(date +%s) - start )) s"
exit $status

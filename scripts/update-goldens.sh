#!/usr/bin/env bash
# Promotes the actual images of the frame tests to goldens. Run the tests first; look at each
# build/tests/GROUP/actual/NAME.actual.png (and its .diff.png) yourself; then promote the ones
# you checked by name, or all with --all. GROUP is frame (default) or game (--group game).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
group=frame
if [[ "${1:-}" == "--group" ]]; then
  group=${2:?--group needs frame or game}
  shift 2
fi
[[ "$group" == frame || "$group" == game ]] || { echo "unknown group '$group': frame or game" >&2; exit 2; }
actual_dir=${MESOTILE_BUILD_DIR:-$root/build}/tests/$group/actual
golden_dir=$root/tests/$group/golden
[[ -d "$actual_dir" ]] || { echo "no actual images in $actual_dir: run scripts/test.sh first" >&2; exit 1; }
names=()
if [[ "${1:-}" == "--all" ]]; then
  for f in "$actual_dir"/*.actual.png; do names+=("$(basename "$f" .actual.png)"); done
elif [[ $# -gt 0 ]]; then
  names=("$@")
else
  echo "usage: scripts/update-goldens.sh [--group frame|game] NAME... | --all   (actual images: $actual_dir)" >&2
  ls "$actual_dir" >&2
  exit 2
fi
mkdir -p "$golden_dir"
for n in "${names[@]}"; do
  src=$actual_dir/$n.actual.png
  [[ -f "$src" ]] || { echo "no actual image $src" >&2; exit 1; }
  tmp=$(mktemp "$golden_dir/.$n.XXXXXX.png")
  cp "$src" "$tmp" && mv "$tmp" "$golden_dir/$n.png"
  echo "promoted $golden_dir/$n.png"
done

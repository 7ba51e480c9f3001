#!/usr/bin/env bash
# The README's main job: installs what is missing, builds, renders the default scene headless
# into out/ and prints where the images are.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/deps.sh"
"$root/scripts/build.sh" mesotile-capture mesotile-atlases
build=${MESOTILE_BUILD_DIR:-$root/build}
mkdir -p "$root/out"
image=$(env -u DISPLAY "$build/bin/mesotile-capture" --size 1280x720 --msaa 4 --out "$root/out/default-scene.png" \
  --depth "$root/out/default-scene-depth.exr")
echo "mesotile: rendered the default scene: $image"
echo "mesotile: depth (EXR, metres along the view): $root/out/default-scene-depth.exr"

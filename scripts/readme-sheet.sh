#!/usr/bin/env bash
# The README's opening sheet (issue 13): a close, grazing view of a deep material, where
# silhouettes, depth and self-shadows differ between the modes, with enlarged crops.
# Writes docs/images/comparison-grazing.png: top row reference | vdm | pom | normal at 640x360,
# bottom row the same 160x90 region of each (the upper silhouette and the lit flank) enlarged 4x
# (nearest neighbour, so the pixels are the ones rendered). Needs build/bin/mesotile-capture
# (scripts/build.sh mesotile-capture) and oiiotool (openimageio-tools, scripts/deps.sh).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${MESOTILE_BUILD_DIR:-$root/build}
out=${1:-$root/docs/images/comparison-grazing.png}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
view=(--gltf "$root/assets/meshes/torus.glb" --material "$root/materials/pebbles.toml" --orbit 75,4,2.2 --light 20,20 --size 640x360)
crop=160x90+120+60  # WxH+X+Y of each full panel
panels=() crops=()
for mode in reference vdm pom normal; do
  "$build/bin/mesotile-capture" "${view[@]}" --mode "$mode" --out "$work/$mode.png" >/dev/null
  oiiotool "$work/$mode.png" --cut "$crop" --resize:filter=box 640x360 -o "$work/$mode-crop.png"
  panels+=("$work/$mode.png") crops+=("$work/$mode-crop.png")
done
oiiotool "${panels[@]}" "${crops[@]}" --mosaic:pad=4 4x2 -o "$work/sheet.png"
mkdir -p "$(dirname "$out")"
mv "$work/sheet.png" "$out"
echo "$out"

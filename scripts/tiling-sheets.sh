#!/usr/bin/env bash
# The pictures of docs/TILING.md: per model, the model's own UVs (uv mode) against engine-made tile
# coordinates (auto mode), in vdm and in the tile view, from three sides (orbit azimuths 30, 150
# and 270 degrees). One sheet per model in docs/images/tiling/MODEL.png: rows uv-vdm, auto-vdm,
# uv-tile, auto-tile; columns the three sides. Models without UVs (Box) get a grey uv row.
# Usage: scripts/tiling-sheets.sh [OUT_DIR]   (needs ../shared/assets; mesotile-capture built)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${MESOTILE_BUILD_DIR:-$root/build}
shared=$root/../shared/assets/models
out=${1:-$root/docs/images/tiling}
if [[ ! -d "$shared" ]]; then
  echo "tiling-sheets: ../shared/assets/models is absent: the sheets show third-party models" >&2
  exit 1
fi
"$root/scripts/build.sh" mesotile-capture mesotile-atlases >/dev/null
mkdir -p "$out"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
size=320x240
# model file | material | tile size (metres: about a twelfth of the model's length) | orbit
# distance (scene units: 2.4 bounding-sphere radii)
models=(
  "spot/spot_triangulated.gltf bricks 0.15 3.2"
  "geosphere.gltf weave 3.0 82"
  "torusknot.gltf bricks 4.0 94"
  "ClearcoatWicker.glb weave 0.08 2.1"
  "Fox.glb bricks 12.0 210"
  "Box.glb bricks 0.25 2.1"  # bricks: symmetry 2, so its hard edges are cut (docs/TILING.md, "Hard edges")
)
for entry in "${models[@]}"; do
  read -r file material tile distance <<<"$entry"
  name=$(basename "${file%.*}")
  name=${name%_triangulated}
  panels=()
  for row in "uv vdm" "auto vdm" "uv tile" "auto tile"; do
    read -r tiling mode <<<"$row"
    for az in 30 150 270; do
      panel="$work/$name-$tiling-$mode-$az.png"
      if ! "$build/bin/mesotile-capture" --gltf "$shared/$file" --material "$root/materials/$material.toml" \
          --tiling "$tiling" --tile-size "$tile" --mode "$mode" --orbit "$az,20,$distance" --size "$size" \
          --out "$panel" 2>>"$work/log.txt" >/dev/null; then
        oiiotool --create "$size" 3 --fill:color=0.25,0.25,0.25 "0,0,${size/x/,}" -o "$panel"  # no UVs: refused
      fi
      panels+=("$panel")
    done
  done
  oiiotool "${panels[@]}" --mosaic:pad=4 3x4 -o "$out/$name.png"
  echo "tiling-sheets: $out/$name.png"
done

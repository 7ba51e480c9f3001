#!/usr/bin/env bash
# The pictures of docs/TILING.md: per model, the model's own UVs (uv mode) against engine-made tile
# coordinates (auto mode), in vdm and in the tile view, from three sides (orbit azimuths 30, 150
# and 270 degrees). One sheet per model in docs/images/tiling/MODEL.png: rows uv-vdm, auto-vdm,
# uv-tile, auto-tile; columns the three sides. Models without UVs (Box) get a grey uv row. The
# shared models (../shared/assets, skipped with a message when absent), then the generated meshes
# (assets/meshes) as sheets named generated-MESH.png.
# Usage: scripts/tiling-sheets.sh [OUT_DIR]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${MESOTILE_BUILD_DIR:-$root/build}
shared=$root/../shared/assets/models
out=${1:-$root/docs/images/tiling}
"$root/scripts/build.sh" mesotile-capture mesotile-atlases >/dev/null
mkdir -p "$out"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
size=320x240
# model file | material | tile size (metres) | orbit distance (scene units: 2.4 bounding-sphere
# radii) | sheet name. Shared models: a tile about a twelfth of the model's length. Generated
# meshes: the tile their UVs give with the material's repeat (median metres per UV unit over
# repeat, as the fidelity cases take it), so both rows show the same density.
models=()
if [[ -d "$shared" ]]; then
  models+=(
    "$shared/spot/spot_triangulated.gltf bricks 0.15 3.2 spot"
    "$shared/geosphere.gltf weave 3.0 82 geosphere"
    "$shared/torusknot.gltf bricks 4.0 94 torusknot"
    "$shared/ClearcoatWicker.glb weave 0.08 2.1 ClearcoatWicker"
    "$shared/Fox.glb bricks 12.0 210 Fox"
    "$shared/Box.glb bricks 0.25 2.1 Box"  # bricks: symmetry 2, so its hard edges are cut (docs/TILING.md, "Hard edges")
  )
else
  echo "tiling-sheets: ../shared/assets/models is absent: only the generated meshes' sheets" >&2
fi
meshes=$root/assets/meshes
models+=(
  "$meshes/uv_sphere.glb bricks 0.66 4.16 generated-uv_sphere"
  "$meshes/torus.glb bricks 0.36 4.66 generated-torus"
  "$meshes/torus_knot.glb weave 0.14 5.2 generated-torus_knot"
  "$meshes/genus2.glb pebbles 0.11 2.78 generated-genus2"
  "$meshes/capsule.glb pebbles 0.26 2.94 generated-capsule"
  "$meshes/rounded_box.glb rivets 0.38 3.15 generated-rounded_box"
)
for entry in "${models[@]}"; do
  read -r file material tile distance name <<<"$entry"
  panels=()
  for row in "uv vdm" "auto vdm" "uv tile" "auto tile"; do
    read -r tiling mode <<<"$row"
    for az in 30 150 270; do
      panel="$work/$name-$tiling-$mode-$az.png"
      if ! "$build/bin/mesotile-capture" --gltf "$file" --material "$root/materials/$material.toml" \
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

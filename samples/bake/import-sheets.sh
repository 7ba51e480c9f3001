#!/usr/bin/env bash
# The contact sheets of docs/MATERIALS.md "Importing a texture set": each shared texture folder
# imported by `mesotile-bake --import`, then drawn on the generated sphere with one map more per
# column, so that each column against the one before is that map's before and after:
#   1 base colour only (no albedo, a flat normal map, no relief: mode normal)
#   2 + albedo         3 + normal map (mode normal: normal mapping, still no relief)
#   4 + height         (mode vdm: the relief, silhouettes and self-shadows)
# One row per folder (Bricks102, Ground054, crate, facade) in docs/images/materials/imported.png;
# and docs/images/materials/model-look.png: Spot with the bricks tiling material, with its own
# paint on a flat height field, and with materials/model-look/bricks.toml (paint and relief).
# Usage: samples/bake/import-sheets.sh [OUT_DIR]   (needs ../shared/assets; mesotile-bake and
# mesotile-capture built in $MESOTILE_BUILD_DIR, default build/)
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${MESOTILE_BUILD_DIR:-$root/build}
shared=$root/../shared/assets
out=${1:-$root/docs/images/materials}
if [[ ! -d "$shared/textures" ]]; then
  echo "import-sheets: ../shared/assets is absent: the sheets show third-party textures" >&2
  exit 1
fi
mkdir -p "$out"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export MESOTILE_ATLAS_DIR=${MESOTILE_ATLAS_DIR:-$work/atlas}  # the variants' atlases and tilings stay out of the build's
size=256x192
sphere=$root/assets/meshes/uv_sphere.glb
capture() {  # material mode out [extra capture options]
  local material=$1 mode=$2 panel=$3
  shift 3
  "$build/bin/mesotile-capture" --material "$material" --mode "$mode" --size "$size" --light 40,35 --out "$panel" "$@" \
    2>>"$work/log.txt" >/dev/null
}
oiiotool --create 4x4 3 --fill:color=0.5,0.5,1.0 0,0,4,4 -o "$work/flat_normal.png"
oiiotool --create 4x4 1 --fill:color=1 0,0,4,4 -o "$work/flat_height.png"
panels=()
# folder | tile size on the sphere (metres: a few tiles around its 6.3 m, the facade's small tiles
# still several pixels wide)
for entry in "Bricks102 1.0" "Ground054 0.7" "crate 0.7" "facade 1.6"; do
  read -r folder tile <<<"$entry"
  name=$(echo "$folder" | tr 'A-Z' 'a-z')
  "$build/bin/mesotile-bake" --import "$shared/textures/$folder" --name "$name-sheet" --tile-size "$tile" \
    --out "$work/$name.toml" 2>>"$work/log.txt"
  # The variants, as the file written but for the maps left out (paths relative to $work).
  grep -v '^normal_map\|^normal_convention' "$work/$name.toml" | sed "s/^name = .*/name = \"$name-sheet-albedo\"/" \
    | sed 's/^\[textures\]/[textures]\nnormal_map = "flat_normal.png"/' >"$work/$name-albedo.toml"
  grep -v '^albedo' "$work/$name-albedo.toml" | sed "s/^name = .*/name = \"$name-sheet-base\"/" >"$work/$name-base.toml"
  view=(--gltf "$sphere" --tiling auto --orbit 30,20,3.1)  # the unit sphere filling most of the panel
  capture "$work/$name-base.toml" normal "$work/$name-1.png" "${view[@]}"
  capture "$work/$name-albedo.toml" normal "$work/$name-2.png" "${view[@]}"
  capture "$work/$name.toml" normal "$work/$name-3.png" "${view[@]}"
  capture "$work/$name.toml" vdm "$work/$name-4.png" "${view[@]}"
  panels+=("$work/$name-1.png" "$work/$name-2.png" "$work/$name-3.png" "$work/$name-4.png")
done
oiiotool "${panels[@]}" --mosaic:pad=4 4x4 -o "$out/imported.png"
echo "import-sheets: $out/imported.png"

spot=$shared/models/spot/spot_triangulated.gltf
sed "s#^height_map = .*#height_map = \"$work/flat_height.png\"#; s/^name = .*/name = \"spot-paint-flat\"/" \
  "$root/materials/model-look/bricks.toml" >"$work/paint.toml"
look=()
for az in 40 220; do
  capture "$root/materials/bricks.toml" vdm "$work/spot-bricks-$az.png" --gltf "$spot" --tiling auto --tile-size 0.15 --orbit "$az,20,3.2"
  capture "$work/paint.toml" vdm "$work/spot-paint-$az.png" --gltf "$spot" --orbit "$az,20,3.2"
  capture "$root/materials/model-look/bricks.toml" vdm "$work/spot-look-$az.png" --gltf "$spot" --orbit "$az,20,3.2"
  look+=("$work/spot-bricks-$az.png" "$work/spot-paint-$az.png" "$work/spot-look-$az.png")
done
oiiotool "${look[@]}" --mosaic:pad=4 3x2 -o "$out/model-look.png"
echo "import-sheets: $out/model-look.png"

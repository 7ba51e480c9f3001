#!/usr/bin/env bash
# The README's main job: installs what is missing, builds the game, the capture tool and the baked
# materials (cached: unchanged materials never rebake), then
#  - with a display: starts mesotile-game on the default scene (assets/scenes/gallery.toml);
#    extra arguments go to the game (for example: scripts/run.sh assets/scenes/weave-torus.toml);
#  - without one (or with MESOTILE_HEADLESS=1): renders the default scene headless into out/: a
#    turntable of frames (out/turntable/frame-NNN.png) and one comparison sheet
#    (out/comparison.png: reference | vdm | pom | normal), and prints where they are.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/deps.sh"
"$root/scripts/build.sh" mesotile-game mesotile-capture mesotile-atlases
build=${MESOTILE_BUILD_DIR:-$root/build}

if [[ -n "${DISPLAY:-}" && -z "${MESOTILE_HEADLESS:-}" ]]; then
  echo "mesotile: starting the game on the default scene (controls: README.md, docs/GAME.md)"
  exec "$build/bin/mesotile-game" "$@"
fi

out=$root/out
frames=${MESOTILE_TURNTABLE_FRAMES:-12}
mkdir -p "$out/turntable"
rm -f "$out"/turntable/frame-*.png
start=$(date +%s)
# 1280x720 turntable around the gallery from its "overview" camera (vdm, shadow map on), then the
# sheet from the "closeup" camera at 640x360 a panel. The reference (real displaced geometry, OpenSubdiv-refined) is the
# slow panel: its meshes are built on first use, at most 400k triangles an object here.
env -u DISPLAY "$build/bin/mesotile-game" --headless --size 1280x720 --frames "$frames" --path turntable \
  --every-frame "$out/turntable" --camera overview --sheet-camera closeup --sheet "$out/comparison.png" --sheet-size 640x360 \
  --reference-triangles 400000 2> "$out/run.log" | tail -n 1
echo "mesotile: rendered in $(( $(date +%s) - start )) s (log: $out/run.log)"
echo "mesotile: turntable ($frames frames, 1280x720, vdm): $out/turntable/frame-000.png ... frame-$(printf %03d $((frames - 1))).png"
echo "mesotile: comparison sheet (reference | vdm | pom | normal): $out/comparison.png"

#!/usr/bin/env bash
# Installs the Debian 12 packages mesotile needs, when any is missing; silent when all are there.
# See ../shared/docs/PLATFORM.md for what each gives. Then the Khronos glTF-Validator (npm package
# gltf-validator, pinned) into build/tools/ (MESOTILE_TOOLS_DIR), for the test that validates
# every glTF file the engine writes (tests/tools/, scripts/gltf-validate.js); silent when there.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)

packages=(
  cmake ninja-build g++ pkg-config
  libopenmesh-dev libosd-dev libglfw3-dev libglm-dev libopenimageio-dev openimageio-tools
  libtinygltf-dev libepoxy-dev libtomlplusplus-dev libeigen3-dev libsuitesparse-dev libopenblas0-pthread libcli11-dev libtbb-dev libimgui-dev
  libgtest-dev libgmock-dev googletest libbenchmark-dev
  libegl-mesa0 libgl1-mesa-dri libegl-dev libgl-dev
  xvfb xauth
  clang libclang-rt-14-dev nlohmann-json3-dev libstb-dev libhwy-dev
)

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$p")
done
# node and npm run the glTF-Validator. Checked as commands, not as Debian packages: a machine with
# NodeSource's nodejs (which bundles npm and conflicts with Debian's npm) already has both, and
# asking apt for Debian's npm there would fail.
command -v node >/dev/null || missing+=(nodejs)
command -v npm >/dev/null || missing+=(npm)

install_validator() {
  # Pinned: a new validator release can add checks, and a test must not start failing by itself.
  local version=2.0.0-dev.3.10
  local tools=${MESOTILE_TOOLS_DIR:-$root/build/tools}
  local pkg=$tools/node_modules/gltf-validator
  if grep -qs "\"version\": *\"$version\"" "$pkg/package.json" && [[ -f "$pkg/gltf_validator.dart.js" ]]; then return 0; fi
  echo "mesotile: installing gltf-validator $version (npm) into $tools"
  mkdir -p "$tools"
  local log
  log=$(mktemp)
  # --no-save / --no-package-lock: the folder holds only node_modules, nothing to keep in git.
  if ! npm install --prefix "$tools" --no-audit --no-fund --no-save --no-package-lock --no-update-notifier --loglevel=error \
      "gltf-validator@$version" >"$log" 2>&1; then
    echo "mesotile: error: npm could not install gltf-validator@$version into $tools" >&2
    tail -n 20 "$log" >&2
    echo "mesotile: full log: $log (npm needs https://registry.npmjs.org)" >&2
    exit 1
  fi
  rm -f "$log"
}

if [[ ${#missing[@]} -eq 0 ]]; then
  install_validator
  exit 0
fi

echo "mesotile: installing ${#missing[@]} missing Debian packages: ${missing[*]}"
sudo=()
if [[ $(id -u) -ne 0 ]]; then
  if command -v sudo >/dev/null; then sudo=(sudo); else
    echo "mesotile: error: packages missing and not root (no sudo): ${missing[*]}" >&2
    echo "mesotile: run as root: apt-get install --no-install-recommends ${missing[*]}" >&2
    exit 1
  fi
fi
log=$(mktemp)
if ! { "${sudo[@]}" apt-get update -q && DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"; } >"$log" 2>&1; then
  echo "mesotile: error: apt-get failed while installing: ${missing[*]}" >&2
  tail -n 20 "$log" >&2
  echo "mesotile: full log: $log" >&2
  exit 1
fi
rm -f "$log"
echo "mesotile: packages installed"
install_validator

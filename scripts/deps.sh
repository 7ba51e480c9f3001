#!/usr/bin/env bash
# Installs the Debian 12 packages mesotile needs, when any is missing; silent when all are there.
# See ../shared/docs/PLATFORM.md for what each gives.
set -euo pipefail

packages=(
  cmake ninja-build g++ pkg-config
  libopenmesh-dev libosd-dev libglfw3-dev libglm-dev libopenimageio-dev openimageio-tools
  libtinygltf-dev libepoxy-dev libtomlplusplus-dev libeigen3-dev libcli11-dev libtbb-dev libimgui-dev
  libgtest-dev libgmock-dev googletest libbenchmark-dev
  libegl-mesa0 libgl1-mesa-dri libegl-dev libgl-dev
  xvfb xauth
  clang libclang-rt-14-dev nlohmann-json3-dev libstb-dev
)

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$p")
done
[[ ${#missing[@]} -eq 0 ]] && exit 0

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

#!/usr/bin/env bash
# Installs every Debian package the build, the tests and the checks need.
# Idempotent: packages already present are left alone; safe to run again.
set -euo pipefail

build_packages=(
  build-essential cmake ninja-build pkg-config git python3 python3-glad
  libeigen3-dev libsuitesparse-dev libspectra-dev liblemon-dev libnanoflann-dev
  libopenmesh-dev libtinygltf-dev nlohmann-json3-dev libcli11-dev libstb-dev
  libglfw3-dev libglm-dev libimgui-dev libosmesa6-dev libegl-dev libgl-dev
  libgtest-dev libgmock-dev libbenchmark-dev
)
# Needed only by the tests and checks (real glTF clients, a display for the GLFW path,
# sanitizers and the fuzzers).
test_packages=(
  xvfb xauth blender python3-numpy nodejs clang libclang-rt-14-dev clang-format
)

want=("${build_packages[@]}")
if [[ "${1:-}" != "--build-only" ]]; then
  want+=("${test_packages[@]}")
fi

missing=()
for pkg in "${want[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$pkg")
  fi
done

if ((${#missing[@]})); then
  sudo_cmd=()
  if [[ $(id -u) -ne 0 ]]; then sudo_cmd=(sudo); fi
  echo "installing: ${missing[*]}"
  "${sudo_cmd[@]}" apt-get -o DPkg::Lock::Timeout=300 update
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get -o DPkg::Lock::Timeout=300 \
    install -y --no-install-recommends "${missing[@]}"
fi

# npm is not a Debian package on machines whose nodejs comes from NodeSource; the
# validator is installed by scripts/install-node-tools.sh into the build tree.

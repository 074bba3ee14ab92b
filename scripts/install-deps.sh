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

if [[ "${1:-}" == "--build-only" ]]; then
  exit 0
fi

# npm: NodeSource's nodejs (as on the CI machines) includes it and conflicts with Debian's
# npm package; Debian's own nodejs does not include it. So install Debian's npm only when
# no npm works.
if ! npm --version >/dev/null 2>&1; then
  sudo_cmd=()
  if [[ $(id -u) -ne 0 ]]; then sudo_cmd=(sudo); fi
  echo "installing: npm"
  "${sudo_cmd[@]}" apt-get -o DPkg::Lock::Timeout=300 update
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get -o DPkg::Lock::Timeout=300 \
    install -y --no-install-recommends npm
fi

# The glTF validator for the client checks (tests/gltf/node_modules, pinned by its lock).
"$(dirname "$0")/install-node-tools.sh"

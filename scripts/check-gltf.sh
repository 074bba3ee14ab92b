#!/usr/bin/env bash
# Checks rig files with real glTF clients: the Khronos validator (errors and warnings) and
# Blender's importer against the pipeline's own skinning of the rig read back from the file
# (first, middle and last frame, within 1e-4 of the bounding-box diagonal).
#   scripts/check-gltf.sh [--allow-warnings] FILE.glb...
# Uses the release build (BSC_BUILD_DIR to use another); builds the checker if needed.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${BSC_BUILD_DIR:-$root/build/release}"
if (($# == 0)); then
  echo "usage: scripts/check-gltf.sh [--allow-warnings] FILE.glb..." >&2
  exit 2
fi
"$root/scripts/install-node-tools.sh"
if [[ ! -f "$build/build.ninja" && ! -f "$build/Makefile" ]]; then
  cmake --preset release -S "$root" >/dev/null
fi
cmake --build "$build" --target bsc-gltf-check -j 2 >/dev/null
exec "$build/tests/bsc-gltf-check" "$@"

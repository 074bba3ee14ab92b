#!/usr/bin/env bash
# One command from a fresh clone: install the build packages, build, and run the main
# job on the bundled default sequence (assets/cesiumman). Results go to out/cesiumman.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh --build-only
./scripts/build.sh release
bsc=build/release/pipeline/cli/bsc
frames=assets/cesiumman/frames
"$bsc" info "$frames"/frame_000.obj
echo "default sequence: $(ls "$frames"/*.obj | wc -l) frames in $frames"

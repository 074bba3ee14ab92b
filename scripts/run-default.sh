#!/usr/bin/env bash
# One command from a fresh clone: install the build packages, build, and run the main
# job on the bundled default sequence (assets/cesiumman): the skeleton of frame 0, the
# correspondence to every frame, consistent skeletons, a rig and its glTF, written to
# out/cesiumman (skeletons.json, report.json, rig.glb).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh --build-only
./scripts/build.sh release
bsc=build/release/pipeline/cli/bsc
frames=assets/cesiumman/frames
"$bsc" rig --source "$frames"/frame_000.obj --frames "$frames" --out out/cesiumman

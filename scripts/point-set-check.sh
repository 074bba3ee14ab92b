#!/usr/bin/env bash
# Point-set targets on the crane (issue 10; not part of CI): every STEP-th frame (default: all) as points
# (faces dropped, order shuffled, half the points removed), `bsc rig` on them and on the
# same full meshes (source frame 0), then both rigs compared (joints, bone-length CV,
# skinning RMSE on the full meshes). Needs a release build.
#   scripts/point-set-check.sh [STEP] [WORKDIR]
set -euo pipefail
cd "$(dirname "$0")/.."
step="${1:-1}"
work="${2:-$(mktemp -d)}"
data=../shared/data/vlasic-crane
bsc=build/release/pipeline/cli/bsc
cmake --build build/release --target bsc >/dev/null
python3 scripts/point_set_check/make_points.py "$data" "$work" $(seq 0 "$step" 174)
for kind in mesh points; do
  "$bsc" rig --quiet --threads "${THREADS:-2}" --source "$data/mesh_0000.obj" --frames "$work/$kind" \
    --out "$work/rig_$kind" | head -1
done
python3 scripts/point_set_check/compare.py "$bsc" "$work/rig_mesh" "$work/rig_points" "$work/mesh" "$data/mesh_0000.obj"

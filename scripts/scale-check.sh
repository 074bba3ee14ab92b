#!/usr/bin/env bash
# Scale check (not part of CI: minutes and gigabytes): Loop-subdivides the crane's first
# frame into a large mesh (ITERATIONS, default 4: 2.56M vertices, 5.12M faces) and runs
# `bsc info`, `bsc skeleton` and `bsc correspond` on it under /usr/bin/time -v, printing
# exit code, wall time and peak memory of each. Needs a release build.
#   scripts/scale-check.sh [ITERATIONS] [WORKDIR]
set -euo pipefail
cd "$(dirname "$0")/.."
iterations="${1:-4}"
work="${2:-$(mktemp -d)}"
crane=../shared/data/vlasic-crane/mesh_0000.obj
bsc=build/release/pipeline/cli/bsc
cmake --build build/release --target bsc bsc-subdivide >/dev/null
mesh="$work/crane_x$iterations.obj"
[[ -f "$mesh" ]] || build/release/tests/bsc-subdivide "$crane" "$mesh" "$iterations"
ls -la "$mesh"
measure() {
  local name="$1"
  shift
  local log="$work/$name.time"
  set +e
  /usr/bin/time -v "$@" >"$work/$name.out" 2>"$log"
  local code=$?
  set -e
  printf '%-34s exit %d  wall %s  peak %s MB\n' "$name" "$code" \
    "$(grep 'Elapsed (wall' "$log" | awk '{print $NF}')" \
    "$(($(grep 'Maximum resident' "$log" | awk '{print $NF}') / 1024))"
  grep -h '^bsc' "$log" | head -2 || true
}
measure "info" "$bsc" info "$mesh"
measure "skeleton (default limit)" "$bsc" skeleton "$mesh" --out "$work/s.json"
measure "correspond (default limit)" "$bsc" correspond "$mesh" "$mesh" --out "$work/m.txt"
measure "skeleton --max-vertices 100" "$bsc" skeleton "$mesh" --out "$work/s.json" --max-vertices 100

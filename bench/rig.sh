#!/usr/bin/env bash
# The whole `bsc rig` job, load to files written (issue 6's speed figure): runs it RUNS times
# back to back and prints each run's wall time (measured here), the process's CPU time and
# peak memory (report.json), then their medians. Compare only runs made together: this
# kind of machine's speed drifts by 10-40 % within an hour.
#   bench/rig.sh [--runs N] [--bsc PATH] [SOURCE FRAMES [bsc rig options...]]
# Without SOURCE and FRAMES: the crane (../shared/data/vlasic-crane, frame 0 as the source)
# when it is there, else the bundled walk (assets/cesiumman/frames).
set -euo pipefail
cd "$(dirname "$0")/.."
runs=3
bsc=build/release/pipeline/cli/bsc
while (($#)); do
  case "$1" in
    --runs) runs="$2"; shift 2 ;;
    --bsc) bsc="$2"; shift 2 ;;
    -h|--help) sed -n '2,8p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) break ;;
  esac
done
if (($# >= 2)); then
  source_mesh="$1" frames="$2"; shift 2
elif [[ -d ../shared/data/vlasic-crane ]]; then
  source_mesh=../shared/data/vlasic-crane/mesh_0000.obj frames=../shared/data/vlasic-crane
else
  source_mesh=assets/cesiumman/frames/frame_000.obj frames=assets/cesiumman/frames
fi
if [[ ! -x "$bsc" ]]; then
  echo "bench/rig.sh: $bsc not found (build first: scripts/build.sh release, or pass --bsc)" >&2
  exit 2
fi
if ! [[ "$runs" =~ ^[1-9][0-9]*$ ]]; then
  echo "bench/rig.sh: --runs wants a positive count, not '$runs'" >&2
  exit 2
fi
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
echo "bsc rig --source $source_mesh --frames $frames $*: $runs run(s)"
results=()
for ((k = 1; k <= runs; ++k)); do
  start=$(date +%s.%N)
  "$bsc" rig --quiet --source "$source_mesh" --frames "$frames" --out "$out/run$k" "$@" >/dev/null
  end=$(date +%s.%N)
  line=$(python3 - "$out/run$k/report.json" "$start" "$end" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
print("%.2f %.2f %.1f" % (float(sys.argv[3]) - float(sys.argv[2]), r["process_cpu_seconds"],
                          r["process_peak_memory_mb"]))
PY
)
  read -r wall cpu peak <<<"$line"
  printf 'run %d: wall %8.2f s  cpu %8.2f s  peak %8.1f MB\n' "$k" "$wall" "$cpu" "$peak"
  results+=("$line")
done
printf '%s\n' "${results[@]}" | python3 -c '
import statistics, sys
rows = [list(map(float, l.split())) for l in sys.stdin if l.strip()]
med = [statistics.median(c) for c in zip(*rows)]
print("median: wall %8.2f s  cpu %8.2f s  peak %8.1f MB" % tuple(med))'

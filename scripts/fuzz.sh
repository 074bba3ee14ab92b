#!/usr/bin/env bash
# Builds the libFuzzer targets (the "fuzz" preset: clang, ASan + UBSan) and runs each for
# SECONDS (default 60), one per core at a time, on a seed corpus from tests/data; fails on
# any crash, leak, timeout or sanitizer report. Findings are kept in build/fuzz/findings/<target>/.
#   scripts/fuzz.sh [SECONDS] [TARGET...]     (targets: fuzz_mesh_obj ... fuzz_rig_gltf)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
shift || true
targets=("$@")
if ((${#targets[@]} == 0)); then
  targets=(fuzz_mesh_obj fuzz_mesh_off fuzz_mesh_ply fuzz_mesh_stl fuzz_mesh_xyz fuzz_mesh_header
           fuzz_skeleton fuzz_skeletons_json fuzz_rig_gltf)
fi

cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j "$(nproc)"

build="$PWD/build/fuzz"
shared=../shared/data
# Seeds per target: the bad corpus and small good files of the target's format.
seed_files() {
  case "$1" in
    fuzz_mesh_obj) ls tests/data/bad/*.obj 2>/dev/null | grep -v a_directory
                   ls assets/cesiumman/frames/frame_000.obj 2>/dev/null ;;
    fuzz_mesh_off) ls tests/data/bad/*.off ;;
    fuzz_mesh_ply) ls tests/data/bad/*.ply ;;
    fuzz_mesh_stl) ls tests/data/bad/*.stl ;;
    fuzz_mesh_xyz) ls tests/data/bad/*.xyz ;;
    fuzz_mesh_header) ;;  # seeded below (a format byte before each file)
    fuzz_skeleton) ls tests/data/bad/skeleton_*.json; ls "$shared"/cesiumman/source_skeleton.json 2>/dev/null ;;
    fuzz_skeletons_json) ls tests/data/bad/skeleton_*.json ;;
    fuzz_rig_gltf) ls tests/data/gltf/*.glb "$shared"/cesiumman/CesiumMan.glb 2>/dev/null ;;
  esac
}

# Small generated seeds of each format (valid files), so the fuzzers start from real syntax.
generate_seeds() {
  local dir="$1" target="$2"
  case "$target" in
    fuzz_mesh_off) printf 'OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n' >"$dir/tetra.off" ;;
    fuzz_mesh_ply) printf 'ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n' >"$dir/tetra.ply" ;;
    fuzz_mesh_stl) printf 'solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n' >"$dir/tri.stl" ;;
    fuzz_mesh_obj) printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n' >"$dir/tetra.obj" ;;
    fuzz_mesh_xyz) printf '0 0 0\n1 0 0 0 0 1\n# c\n0 1 0\n' >"$dir/points.xyz" ;;
    fuzz_mesh_header)
      local k=0
      for f in tests/data/bad/*.off tests/data/bad/*.ply tests/data/bad/*.stl; do
        case "$f" in *.off) b='\x00' ;; *.ply) b='\x01' ;; *) b='\x02' ;; esac
        { printf "$b"; head -c 4096 "$f"; } >"$dir/h$k"; k=$((k + 1))
      done ;;
    fuzz_skeletons_json) printf '{"joints":[{"name":"a","parent":-1},{"name":"b","parent":0}],"source":[[0,0,0],[0,1,0]],"frames":[{"file":"f","positions":[[0,0,0],[0,1,1]]}]}\n' >"$dir/s.json" ;;
  esac
}

# One target's run; its one-line result goes to findings/<target>/result.
run_target() {
  local target="$1" corpus="$build/corpus/$1" findings="$build/findings/$1"
  mkdir -p "$corpus" "$findings"
  rm -f "$findings/result"
  while read -r f; do
    [[ -f "$f" ]] && cp "$f" "$corpus/seed_$(basename "$f")"
  done < <(seed_files "$target")
  generate_seeds "$corpus" "$target"
  local log="$findings/fuzz.log" max_len=65536
  [[ "$target" == fuzz_rig_gltf ]] && max_len=$((1024 * 1024))
  # -rss_limit_mb: the readers must stay within memory on any input; -timeout: none may
  # take more than 10 s on one input.
  if (cd "$findings" && "$build/tests/fuzz/$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
        -max_len="$max_len" -print_final_stats=1 "$corpus" >"fuzz.log" 2>&1); then
    local runs
    runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo '?')
    echo "$target: $runs executions, 0 crashes" >"$findings/result"
  else
    echo "FAILED" >"$findings/result"
  fi
}

# A libFuzzer process runs on one core: the targets run side by side, one per core, each
# for its full SECONDS.
parallel="$(nproc)"
for target in "${targets[@]}"; do
  while (($(jobs -rp | wc -l) >= parallel)); do wait -n || true; done
  echo "== $target: ${seconds}s"
  run_target "$target" &
done
wait
status=0
summary=()
for target in "${targets[@]}"; do
  findings="$build/findings/$target"
  if [[ "$(cat "$findings/result" 2>/dev/null)" == "$target: "* ]]; then
    summary+=("$(cat "$findings/result")")
  else
    status=1
    summary+=("$target: FAILED (see $findings/fuzz.log; reproducer in $findings)")
    # The sanitizer's report with its stack when there is one, else the log's end.
    if grep -q '^==[0-9]*==ERROR' "$findings/fuzz.log" 2>/dev/null; then
      sed -n '/^==[0-9]*==ERROR/,$p' "$findings/fuzz.log" | head -60
    else
      tail -40 "$findings/fuzz.log" 2>/dev/null || true
    fi
  fi
done
printf '%s\n' "${summary[@]}"
exit $status

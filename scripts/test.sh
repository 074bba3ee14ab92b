#!/usr/bin/env bash
# One command from a fresh clone: install every package the build and the tests need,
# build, and run the whole test suite. CI (.ci/run) calls exactly this. Phases:
#   1. release build + every test (ctest --preset release)
#   2. debug-asan build (AddressSanitizer + UndefinedBehaviorSanitizer; the pipeline and its
#      tests, not the OpenGL viewer) + every test not labelled "slow" (nor the three largest
#      real-data cases: see asan_exclude below)
#   3. tsan build of the tests labelled "threads" + those tests under ThreadSanitizer
#   4. the fuzzers, BSC_FUZZ_SECONDS (default 6) each (scripts/fuzz.sh): a bounded run that
#      keeps CI under 30 minutes; longer runs: scripts/fuzz.sh 600
# For local use: BSC_TEST_SANITIZERS=0 skips phases 2 and 3, BSC_TEST_FUZZ=0 skips phase 4
# (CI runs them all). Each phase's time is printed at the end.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="$(nproc)"
times=()
phase_start=$SECONDS
end_phase() {
  times+=("$(printf '%-28s %5d s' "$1" $((SECONDS - phase_start)))")
  phase_start=$SECONDS
}
report_times() { printf 'phase times:\n'; printf '  %s\n' "${times[@]}"; }
trap report_times EXIT

./scripts/install-deps.sh
end_phase "install"
./scripts/build.sh release
end_phase "release build"
ctest --preset release -j "$jobs"
end_phase "release tests"

if [[ "${BSC_TEST_SANITIZERS:-1}" != 0 ]]; then
  ./scripts/build.sh debug-asan
  end_phase "asan+ubsan build"
  # Besides the "slow" label: the largest real-data cases, whose code paths the smaller
  # cases of the same files cover under the sanitizers (the release phase runs them all),
  # and the Blender checks, whose time is Blender's own (not instrumented).
  asan_exclude='RigJob\.GivenCesiumSkeleton|RigJob\.ExtractedSkeletonRigs|Correspondence\.CranePoseAndItsDecimatedCopy|PointCloudCrane\.MeshSource'
  asan_exclude+='|CraneSihks\.|CliGeometry\.CraneFrameHasOneLinePerFileVertex|GltfBlender\.'
  # halt_on_error: a UBSan report fails the test (it is built with -fno-sanitize-recover).
  ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0}" \
    UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1" \
    ctest --preset debug-asan -j "$jobs" -LE slow -E "$asan_exclude" --timeout 1500
  end_phase "asan+ubsan tests"

  # Only the threaded tests (tests/test_*threads*.cpp, grouped in these two executables by
  # tests/CMakeLists.txt) and what they need, under ThreadSanitizer.
  cmake --preset tsan >/dev/null
  cmake --build --preset tsan -j "$jobs" --target test_threads test_viewer_threads
  end_phase "tsan build"
  TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1" ctest --preset tsan -j "$jobs" --timeout 1500
  end_phase "tsan tests"
fi

if [[ "${BSC_TEST_FUZZ:-1}" != 0 ]]; then
  ./scripts/fuzz.sh "${BSC_FUZZ_SECONDS:-6}"
  end_phase "fuzz"
fi

#!/usr/bin/env bash
# One command from a fresh clone: install every package the build and the tests need,
# build, and run the whole test suite. CI (.ci/run) calls exactly this.
#   BSC_TEST_SANITIZERS=0 skips the sanitizer passes (they run by default).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
./scripts/build.sh release
ctest --preset release -j "$(nproc)"

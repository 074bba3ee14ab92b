// The benchmarks run with the allocator tuned as the `bsc` executable tunes it (allocator.h),
// so per-stage figures are the ones a pipeline run sees. Set BSC_BENCH_DEFAULT_MALLOC=1 to
// measure with glibc's defaults instead.
#include <cstdlib>

#include "allocator.h"

namespace {
[[maybe_unused]] const bool tuned = [] {
  if (std::getenv("BSC_BENCH_DEFAULT_MALLOC")) return false;
  bsc::keep_freed_memory_for_reuse();
  return true;
}();
}  // namespace

// The benchmarks run with the process tuned as the `bsc` executable tunes it
// (process_tuning.h), so per-stage figures are the ones a pipeline run sees. Set
// BSC_BENCH_DEFAULT_MALLOC=1 to measure with glibc's allocator defaults instead.
#include <cstdlib>

#include "process_tuning.h"

namespace {
[[maybe_unused]] const bool tuned = [] {
  bsc::limit_blas_to_one_thread();
  if (std::getenv("BSC_BENCH_DEFAULT_MALLOC")) return false;
  bsc::keep_freed_memory_for_reuse();
  return true;
}();
}  // namespace

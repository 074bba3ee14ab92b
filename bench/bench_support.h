#pragma once
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

namespace bsc::bench {

// `../shared/data/<relative>`, or an empty path (and the benchmark skipped) when absent.
inline std::filesystem::path shared_data(benchmark::State& state, const std::string& relative) {
  const std::filesystem::path p = std::filesystem::path(BSC_SHARED_DIR) / "data" / relative;
  if (!std::filesystem::exists(p)) {
    state.SkipWithError(("../shared/data/" + relative + " is absent").c_str());
    return {};
  }
  return p;
}

}  // namespace bsc::bench

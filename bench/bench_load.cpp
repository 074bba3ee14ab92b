// Loading a whole pose sequence (read + validate), serial and on every core.
#include <thread>

#include "bench_support.h"
#include "sequence.h"

namespace {

void BM_LoadCraneSequence(benchmark::State& state) {
  const auto dir = bsc::bench::shared_data(state, "vlasic-crane");
  if (dir.empty()) return;
  const auto files = bsc::expand_sequence({dir.string()});
  double bytes = 0;
  for (const auto& f : files) bytes += static_cast<double>(std::filesystem::file_size(f));
  for (auto _ : state) {
    auto frames = bsc::load_sequence(files, {}, static_cast<int>(state.range(0)));
    benchmark::DoNotOptimize(frames.data());
  }
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(files.size()), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["MB/s"] = benchmark::Counter(bytes / 1e6, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["frames"] = static_cast<double>(files.size());
}
BENCHMARK(BM_LoadCraneSequence)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

}  // namespace

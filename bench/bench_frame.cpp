// One target frame against a prepared source (issue: per frame at 10k vertices,
// everything but loading, one core): the frame's features, the correspondence, the
// transfer and the bone transforms (process_frame), on crane frames spread over the
// sequence. And all 174 crane pairs on both cores (frames already loaded).
#include <atomic>
#include <memory>
#include <mutex>

#include "bench_support.h"
#include "job.h"
#include "parallel.h"
#include "sequence.h"
#include "validation.h"

namespace {

struct CraneJob {
  std::shared_ptr<const bsc::SourceResult> source;
  std::vector<std::string> files;
  std::vector<bsc::Mesh> meshes;  // every frame but the source
};

const CraneJob* crane_job(benchmark::State& state) {
  static std::unique_ptr<CraneJob> job;
  static std::mutex mutex;
  std::lock_guard lock(mutex);
  if (!job) {
    const auto dir = bsc::bench::shared_data(state, "vlasic-crane");
    if (dir.empty()) return nullptr;
    job = std::make_unique<CraneJob>();
    const auto files = bsc::expand_sequence({dir.string()});
    const bsc::CancelToken cancel;
    job->source = bsc::prepare_source(files.front(), bsc::JobOptions{}, cancel);
    for (size_t k = 1; k < files.size(); ++k) {
      job->files.push_back(files[k]);
      job->meshes.push_back(bsc::load_mesh(files[k]).mesh);
    }
  }
  return job.get();
}

// One frame per iteration, cycling through every 10th frame; single-threaded.
void BM_ProcessFrame(benchmark::State& state) {
  const auto* job = crane_job(state);
  if (!job) return;
  bsc::JobOptions options;
  options.threads = 1;
  const bsc::CancelToken cancel;
  size_t k = 0;
  for (auto _ : state) {
    const auto r = bsc::process_frame(*job->source, static_cast<int>(k), job->files[k],
                                      job->meshes[k], options, cancel);
    if (!r->ok()) state.SkipWithError(r->error.c_str());
    benchmark::DoNotOptimize(r->map.data());
    k = (k + 10) % job->meshes.size();
  }
}
BENCHMARK(BM_ProcessFrame)->Unit(benchmark::kMillisecond)->Iterations(17);

// Every pair, frames shared between the threads (as `bsc rig` runs them).
void BM_AllCranePairs(benchmark::State& state) {
  const auto* job = crane_job(state);
  if (!job) return;
  bsc::JobOptions options;
  options.threads = static_cast<int>(state.range(0));
  const bsc::CancelToken cancel;
  for (auto _ : state) {
    std::atomic<int> failed{0};
    bsc::parallel_for(static_cast<int>(job->meshes.size()), options.threads, [&](int k) {
      const auto r =
          bsc::process_frame(*job->source, k, job->files[k], job->meshes[k], options, cancel);
      if (!r->ok()) ++failed;
    });
    if (failed) state.SkipWithError("a frame failed");
  }
  state.counters["pairs"] = static_cast<double>(job->meshes.size());
}
BENCHMARK(BM_AllCranePairs)->Arg(2)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace

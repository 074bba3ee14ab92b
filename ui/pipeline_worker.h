#pragma once
// The viewer's pipeline thread: prepares the source, then processes every frame (in
// parallel), publishing each result the moment it is ready. The UI thread only takes
// snapshots (a short lock, never a wait on the pipeline) and starts or cancels runs.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "job.h"

namespace bsc::viewer {

// One run of the pipeline: the source, the frames and every stage's options.
struct RunRequest {
  std::string source;
  std::vector<std::string> frames;  // files, in sequence order
  JobOptions job;                   // job.threads: frame workers (0: every core but one)
  LoadOptions frame_load = [] {
    LoadOptions o;
    o.allow_point_set = true;  // targets may be point sets
    return o;
  }();
  int first_frame = 0;  // processed first (the frame on screen), then onwards, wrapping
};

// True when the source must be prepared again (its file or an option it depends on
// changed); otherwise a new run reuses the prepared source and re-runs frames only.
bool source_options_differ(const RunRequest& a, const RunRequest& b);

// Frame workers for a request: job.threads, or every core but one (at least one).
int frame_worker_count(const JobOptions& job);

enum class FrameState : uint8_t { Pending, Running, Ready, Failed };

enum class RunState : uint8_t { Idle, Running, Finished, Cancelled, Failed };
const char* to_string(RunState state);

struct WorkerStatus {
  uint64_t generation = 0;  // which start() this describes
  RunState state = RunState::Idle;
  std::string error;         // why the run failed (Failed)
  bool input_error = false;  // the failure was bad input (an unusable source file)
  bool source_reused = false;
  // Every source stage reported in this run, in the order they started, each with its
  // latest progress.
  std::vector<StageProgress> stages;
  int frames_total = 0;
  int frames_ready = 0;  // processed, including failed ones
  int frames_failed = 0;
  double source_ms = 0;  // wall time preparing the source in this run
  double frames_ms = 0;  // wall time of the frame stage so far
  int threads = 0;       // frame workers of this run
  bool active() const { return state == RunState::Running; }
};

class PipelineWorker {
 public:
  PipelineWorker();
  ~PipelineWorker();  // cancels the run and joins the thread
  PipelineWorker(const PipelineWorker&) = delete;
  PipelineWorker& operator=(const PipelineWorker&) = delete;

  // Starts a run of `request`, cancelling any run in progress; returns at once. Results of
  // the previous run are dropped (they belong to other options).
  void start(RunRequest request);
  // Asks the current run to stop; returns at once. Frames already published stay.
  void cancel();
  // Blocks until no run is queued or running, or the timeout passes; true when idle. For
  // headless drivers and tests, never for the UI loop.
  bool wait_until_idle(std::chrono::milliseconds timeout) const;

  // Snapshots for the UI thread.
  WorkerStatus status() const;
  std::shared_ptr<const SourceResult> source() const;
  std::shared_ptr<const FrameResult> frame(int index) const;  // null until ready
  std::vector<FrameState> frame_states() const;
  std::vector<std::shared_ptr<const FrameResult>> frames() const;  // null where not ready
  int frame_count() const;
  // Increases with every publication (source, frame, status): redraw when it changes.
  uint64_t version() const;

 private:
  void thread_main();
  void run(const RunRequest& request, uint64_t generation, const CancelToken& cancel);
  void process_one(const RunRequest& request, const SourceResult& source, int index,
                   uint64_t generation, const CancelToken& cancel);
  bool current(uint64_t generation) const { return generation == generation_; }  // lock held

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  mutable std::condition_variable idle_;
  bool stop_ = false;
  bool busy_ = false;  // a run is executing on the thread
  std::optional<RunRequest> pending_;
  uint64_t generation_ = 0;              // of the newest start()
  std::shared_ptr<CancelToken> cancel_;  // of the newest start()

  // Published results (guarded by mutex_).
  std::shared_ptr<const SourceResult> source_;
  std::vector<std::shared_ptr<const FrameResult>> frames_;
  std::vector<FrameState> states_;
  WorkerStatus status_;
  uint64_t version_ = 0;

  // Worker thread only: what the published source was prepared from.
  std::optional<RunRequest> prepared_from_;
  std::shared_ptr<const SourceResult> prepared_;

  std::thread thread_;  // last: starts after everything above exists
};

}  // namespace bsc::viewer

#include "pipeline_worker.h"

#include <algorithm>
#include <numeric>

#include "errors.h"
#include "point_set_target.h"
#include "stopwatch.h"

namespace bsc::viewer {
namespace {

bool same_load_options(const LoadOptions& a, const LoadOptions& b) {
  return a.repair == b.repair && a.allow_point_set == b.allow_point_set &&
         a.keep_largest_component == b.keep_largest_component;
}

}  // namespace

bool source_options_differ(const RunRequest& a, const RunRequest& b) {
  return a.source != b.source || a.job.source_skeleton_file != b.job.source_skeleton_file ||
         a.job.matching_vertices != b.job.matching_vertices || a.job.cap_holes != b.job.cap_holes ||
         !same_load_options(a.job.load, b.job.load);
}

int frame_worker_count(const JobOptions& job) {
  if (job.threads > 0) return job.threads;
  return std::max(1, resolve_thread_count(0) - 1);  // one core stays with the UI
}

const char* to_string(RunState state) {
  switch (state) {
    case RunState::Idle:
      return "idle";
    case RunState::Running:
      return "running";
    case RunState::Finished:
      return "finished";
    case RunState::Cancelled:
      return "cancelled";
    case RunState::Failed:
      return "failed";
  }
  return "?";
}

PipelineWorker::PipelineWorker() : thread_([this] { thread_main(); }) {}

PipelineWorker::~PipelineWorker() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
    pending_.reset();
    if (cancel_) cancel_->cancel();
  }
  wake_.notify_all();
  thread_.join();
}

void PipelineWorker::start(RunRequest request) {
  {
    std::lock_guard lock(mutex_);
    if (cancel_) cancel_->cancel();
    cancel_ = std::make_shared<CancelToken>();
    ++generation_;
    // From now on snapshots describe the new run (the old one can no longer publish).
    const int count = static_cast<int>(request.frames.size());
    frames_.assign(count, nullptr);
    states_.assign(count, FrameState::Pending);
    WorkerStatus s;
    s.generation = generation_;
    s.state = RunState::Running;
    s.frames_total = count;
    s.threads = std::max(1, std::min(frame_worker_count(request.job), std::max(count, 1)));
    status_ = s;
    pending_ = std::move(request);
    ++version_;
  }
  wake_.notify_all();
}

void PipelineWorker::cancel() {
  std::lock_guard lock(mutex_);
  if (cancel_) cancel_->cancel();
  if (pending_) {  // not started yet: nothing will run
    pending_.reset();
    status_.state = RunState::Cancelled;
    ++version_;
    idle_.notify_all();
  }
}

bool PipelineWorker::wait_until_idle(std::chrono::milliseconds timeout) const {
  std::unique_lock lock(mutex_);
  return idle_.wait_for(lock, timeout, [&] { return !busy_ && !pending_; });
}

WorkerStatus PipelineWorker::status() const {
  std::lock_guard lock(mutex_);
  return status_;
}

std::shared_ptr<const SourceResult> PipelineWorker::source() const {
  std::lock_guard lock(mutex_);
  return source_;
}

std::shared_ptr<const FrameResult> PipelineWorker::frame(int index) const {
  std::lock_guard lock(mutex_);
  if (index < 0 || index >= static_cast<int>(frames_.size())) return nullptr;
  return frames_[index];
}

std::vector<FrameState> PipelineWorker::frame_states() const {
  std::lock_guard lock(mutex_);
  return states_;
}

std::vector<std::shared_ptr<const FrameResult>> PipelineWorker::frames() const {
  std::lock_guard lock(mutex_);
  return frames_;
}

int PipelineWorker::frame_count() const {
  std::lock_guard lock(mutex_);
  return static_cast<int>(states_.size());
}

uint64_t PipelineWorker::version() const {
  std::lock_guard lock(mutex_);
  return version_;
}

void PipelineWorker::thread_main() {
  for (;;) {
    RunRequest request;
    uint64_t generation = 0;
    std::shared_ptr<CancelToken> cancel;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || pending_; });
      if (stop_) return;
      request = std::move(*pending_);
      pending_.reset();
      generation = generation_;
      cancel = cancel_;
      busy_ = true;
    }
    run(request, generation, *cancel);
    {
      std::lock_guard lock(mutex_);
      busy_ = false;
      ++version_;
    }
    idle_.notify_all();
  }
}

void PipelineWorker::run(const RunRequest& request, uint64_t generation,
                         const CancelToken& cancel) {
  const int count = static_cast<int>(request.frames.size());
  const int threads = std::max(1, std::min(frame_worker_count(request.job), std::max(count, 1)));
  auto finish = [&](RunState state, const std::string& error, bool input_error) {
    std::lock_guard lock(mutex_);
    if (!current(generation)) return;  // a newer start() owns the status now
    status_.state = state;
    status_.error = error;
    status_.input_error = input_error;
    ++version_;
  };

  // Source: reused when nothing it depends on changed.
  const auto source_start = StageClock::now();
  std::shared_ptr<const SourceResult> source;
  const bool reuse =
      prepared_ && prepared_from_ && !source_options_differ(*prepared_from_, request);
  try {
    if (reuse) {
      source = prepared_;
    } else {
      {
        std::lock_guard lock(mutex_);
        if (current(generation)) {
          source_ = nullptr;
          ++version_;
        }
      }
      prepared_ = nullptr;
      prepared_from_.reset();
      auto progress = [&](const StageProgress& p) {
        std::lock_guard lock(mutex_);
        if (!current(generation)) return;
        auto it = std::find_if(status_.stages.begin(), status_.stages.end(),
                               [&](const StageProgress& s) { return s.stage == p.stage; });
        if (it == status_.stages.end())
          status_.stages.push_back(p);
        else
          *it = p;
        ++version_;
      };
      source = prepare_source(request.source, request.job, cancel, progress);
      prepared_ = source;
      prepared_from_ = request;
    }
  } catch (const Cancelled&) {
    finish(RunState::Cancelled, {}, false);
    return;
  } catch (const InputError& e) {
    finish(RunState::Failed, e.what(), true);
    return;
  } catch (const std::exception& e) {
    finish(RunState::Failed, std::string("internal error: ") + e.what(), false);
    return;
  }
  {
    std::lock_guard lock(mutex_);
    if (!current(generation)) return;
    source_ = source;
    status_.source_reused = reuse;
    status_.source_ms = ms_since(source_start);
    ++version_;
  }

  // Frames, starting at the one on screen.
  std::vector<int> order(count);
  const int first = count > 0 ? std::clamp(request.first_frame, 0, count - 1) : 0;
  for (int k = 0; k < count; ++k) order[k] = (first + k) % count;
  const auto frames_start = StageClock::now();
  try {
    parallel_for(count, threads, [&](int k) {
      if (cancel.cancelled()) return;
      process_one(request, *source, order[k], generation, cancel);
      std::lock_guard lock(mutex_);
      if (current(generation)) status_.frames_ms = ms_since(frames_start);
    });
  } catch (const std::exception& e) {  // process_one handles everything it expects
    finish(RunState::Failed, std::string("internal error: ") + e.what(), false);
    return;
  }
  finish(cancel.cancelled() ? RunState::Cancelled : RunState::Finished, {}, false);
}

void PipelineWorker::process_one(const RunRequest& request, const SourceResult& source, int index,
                                 uint64_t generation, const CancelToken& cancel) {
  const std::string& file = request.frames[index];
  {
    std::lock_guard lock(mutex_);
    if (!current(generation)) return;
    states_[index] = FrameState::Running;
    ++version_;
  }
  std::shared_ptr<const FrameResult> result;
  try {
    const bool points_allowed = request.frame_load.allow_point_set || request.job.frames_as_points;
    LoadedMesh loaded = points_allowed ? load_target(file, request.frame_load, request.job.frames_as_points)
                                       : load_mesh(file, request.frame_load);
    result = process_frame(source, index, file, std::move(loaded.mesh), request.job, cancel);
  } catch (const Cancelled&) {
    std::lock_guard lock(mutex_);
    if (current(generation)) {
      states_[index] = FrameState::Pending;
      ++version_;
    }
    return;
  } catch (const std::exception& e) {
    // A bad frame is recorded and skipped; the others go on.
    auto failed = std::make_shared<FrameResult>();
    failed->index = index;
    failed->file = file;
    failed->error =
        dynamic_cast<const InputError*>(&e) ? e.what() : std::string("internal error: ") + e.what();
    result = failed;
  }
  std::lock_guard lock(mutex_);
  if (!current(generation)) return;
  frames_[index] = result;
  states_[index] = result->ok() ? FrameState::Ready : FrameState::Failed;
  ++status_.frames_ready;
  if (!result->ok()) ++status_.frames_failed;
  ++version_;
}

}  // namespace bsc::viewer

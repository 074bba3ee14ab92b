// The worker / UI handoff: frames are published as they finish while another thread takes
// snapshots; restarts and cancels never leave stale or partial results; only what depends
// on a changed option runs again. (Label "threads": run under ThreadSanitizer too.)
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <thread>

#include "mesh_io.h"
#include "pipeline_worker.h"
#include "test_support.h"
#include "voxel_shapes.h"

namespace bsc::viewer {
namespace {

using namespace std::chrono_literals;

// Frame i is a five-limbed star scaled by 1 + i, so every result can be traced to its file.
// (A sphere has no features: the correspondence rightly refuses it.)
const Mesh& star_shape() {
  static const Mesh star = test::star(5, 4);
  return star;
}

std::vector<std::string> write_frames(const test::TempDir& dir, int count,
                                      const std::string& prefix = "f") {
  std::vector<std::string> files;
  for (int i = 0; i < count; ++i) {
    files.push_back((dir / (prefix + std::to_string(i) + ".obj")).string());
    Mesh scaled = star_shape();
    scaled.V *= 1.0 + i;
    write_obj(files.back(), scaled);
  }
  return files;
}

// The frame's scale relative to the star.
double radius_of(const Mesh& m) { return m.V.row(0).norm() / star_shape().V.row(0).norm(); }

RunRequest request_for(const std::vector<std::string>& frames, int threads) {
  RunRequest r;
  r.source = frames.front();
  r.frames = frames;
  r.job.threads = threads;
  return r;
}

TEST(ViewerWorker, PublishesEveryFrameWhileTheUiThreadTakesSnapshots) {
  test::TempDir dir;
  const auto frames = write_frames(dir, 6);
  PipelineWorker worker;
  worker.start(request_for(frames, 3));
  // The "UI thread": snapshots as fast as it can; a published frame never changes.
  std::vector<const FrameResult*> seen(frames.size(), nullptr);
  std::vector<std::shared_ptr<const FrameResult>> keep;
  int last_ready = 0;
  for (auto start = std::chrono::steady_clock::now();
       std::chrono::steady_clock::now() - start < 60s;) {
    const WorkerStatus status = worker.status();
    const auto states = worker.frame_states();
    EXPECT_GE(status.frames_ready, last_ready);
    last_ready = status.frames_ready;
    for (int i = 0; i < static_cast<int>(states.size()); ++i) {
      const auto f = worker.frame(i);
      if (!f) continue;
      if (seen[i]) {
        EXPECT_EQ(seen[i], f.get()) << "frame " << i << " was replaced";
      }
      seen[i] = f.get();
      keep.push_back(f);
    }
    if (!status.active() && status.generation > 0) break;
  }
  ASSERT_TRUE(worker.wait_until_idle(60s));
  const WorkerStatus status = worker.status();
  EXPECT_EQ(status.state, RunState::Finished);
  EXPECT_EQ(status.frames_ready, 6);
  EXPECT_EQ(status.frames_failed, 0);
  EXPECT_EQ(status.threads, 3);
  ASSERT_TRUE(worker.source());
  for (int i = 0; i < 6; ++i) {
    const auto f = worker.frame(i);
    ASSERT_TRUE(f) << i;
    EXPECT_TRUE(f->ok()) << f->error;
    EXPECT_EQ(f->index, i);
    EXPECT_EQ(f->file, frames[i]);
    EXPECT_NEAR(radius_of(*f->mesh), 1.0 + i, 1e-6)
        << "frame " << i << " holds another file's mesh";
  }
  for (auto s : worker.frame_states()) EXPECT_EQ(s, FrameState::Ready);
}

TEST(ViewerWorker, FrameOptionsRerunFramesOnlySourceOptionsEverything) {
  test::TempDir dir;
  // Three runs under ThreadSanitizer: three frames are enough to tell reuse from rerun.
  const auto frames = write_frames(dir, 3);
  PipelineWorker worker;
  RunRequest r = request_for(frames, 2);
  worker.start(r);
  ASSERT_TRUE(worker.wait_until_idle(60s));
  const auto first_source = worker.source();
  const auto first_frame = worker.frame(2);
  ASSERT_TRUE(first_source && first_frame);
  // Each source stage's progress is kept, finished.
  const auto stages = worker.status().stages;
  ASSERT_FALSE(stages.empty());
  for (const auto& stage : stages) {
    EXPECT_FALSE(stage.stage.empty());
    EXPECT_EQ(stage.done, stage.total) << stage.stage;
  }

  r.frame_load.allow_point_set = !r.frame_load.allow_point_set;  // a frame option
  EXPECT_FALSE(source_options_differ(request_for(frames, 2), r));
  worker.start(r);
  ASSERT_TRUE(worker.wait_until_idle(60s));
  EXPECT_EQ(worker.source(), first_source) << "a frame option must not prepare the source again";
  EXPECT_TRUE(worker.status().source_reused);
  EXPECT_TRUE(worker.status().stages.empty()) << "a reused source runs no stage";
  ASSERT_TRUE(worker.frame(2));
  EXPECT_NE(worker.frame(2), first_frame) << "frames must run again";

  r.job.load.keep_largest_component = !r.job.load.keep_largest_component;  // a source option
  EXPECT_TRUE(source_options_differ(request_for(frames, 2), r));
  worker.start(r);
  ASSERT_TRUE(worker.wait_until_idle(60s));
  EXPECT_NE(worker.source(), first_source);
  EXPECT_FALSE(worker.status().source_reused);

  RunRequest other_source = r;
  other_source.source = frames[1];
  EXPECT_TRUE(source_options_differ(r, other_source));
  RunRequest open_holes = r;  // a holed source is capped for matching: a source option too
  open_holes.job.cap_holes = !open_holes.job.cap_holes;
  EXPECT_TRUE(source_options_differ(r, open_holes));
}

TEST(ViewerWorker, CancelStopsTheRunAndNothingIsPublishedAfterwards) {
  test::TempDir dir;
  // Many frames (links to one file) on one worker: far more work than the test waits for.
  const auto one = write_frames(dir, 1, "base");
  std::vector<std::string> frames;
  for (int i = 0; i < 3000; ++i) {
    const auto link = dir / ("link" + std::to_string(i) + ".obj");
    std::filesystem::create_symlink(one[0], link);
    frames.push_back(link.string());
  }
  PipelineWorker worker;
  worker.start(request_for(frames, 1));
  while (worker.status().frames_ready < 1) std::this_thread::sleep_for(1ms);
  worker.cancel();
  ASSERT_TRUE(worker.wait_until_idle(30s)) << "cancel did not stop the run";
  const WorkerStatus status = worker.status();
  EXPECT_EQ(status.state, RunState::Cancelled);
  EXPECT_LT(status.frames_ready, 3000);
  const auto states = worker.frame_states();
  std::this_thread::sleep_for(100ms);
  EXPECT_EQ(worker.frame_states(), states) << "frames were published after the run stopped";
  EXPECT_EQ(worker.status().frames_ready, status.frames_ready);
  for (auto s : states) EXPECT_NE(s, FrameState::Running);
}

TEST(ViewerWorker, RestartMidRunKeepsOnlyTheNewRunsResults) {
  test::TempDir dir;
  const auto old_frames = write_frames(dir, 40, "old");
  const auto new_frames = write_frames(dir, 3, "new");
  PipelineWorker worker;
  worker.start(request_for(old_frames, 2));
  while (worker.status().frames_ready < 2) std::this_thread::sleep_for(1ms);
  worker.start(request_for(new_frames, 2));  // returns at once; the old run is cancelled
  ASSERT_TRUE(worker.wait_until_idle(60s));
  EXPECT_EQ(worker.status().state, RunState::Finished);
  EXPECT_EQ(worker.frame_count(), 3);
  for (int i = 0; i < 3; ++i) {
    const auto f = worker.frame(i);
    ASSERT_TRUE(f);
    EXPECT_EQ(f->file, new_frames[i]);
  }
  EXPECT_EQ(worker.source()->file, new_frames[0]);
}

TEST(ViewerWorker, BadFramesAreRecordedAndABadSourceFailsTheRun) {
  test::TempDir dir;
  auto frames = write_frames(dir, 5);
  test::write_text(frames[3], "this is not a mesh\n");
  PipelineWorker worker;
  worker.start(request_for(frames, 2));
  ASSERT_TRUE(worker.wait_until_idle(60s));
  WorkerStatus status = worker.status();
  EXPECT_EQ(status.state, RunState::Finished);
  EXPECT_EQ(status.frames_failed, 1);
  EXPECT_EQ(worker.frame_states()[3], FrameState::Failed);
  ASSERT_TRUE(worker.frame(3));
  EXPECT_NE(worker.frame(3)->error.find(frames[3]), std::string::npos) << worker.frame(3)->error;
  EXPECT_TRUE(worker.frame(4)->ok());

  RunRequest bad_source = request_for(frames, 2);
  bad_source.source = frames[3];
  worker.start(bad_source);
  ASSERT_TRUE(worker.wait_until_idle(60s));
  status = worker.status();
  EXPECT_EQ(status.state, RunState::Failed);
  EXPECT_TRUE(status.input_error);
  EXPECT_NE(status.error.find(frames[3]), std::string::npos);
  EXPECT_FALSE(worker.source());
}

TEST(ViewerWorker, StartCancelAndDestroyFromSeveralThreadsNeverHang) {
  test::TempDir dir;
  const auto frames = write_frames(dir, 3);
  for (int round = 0; round < 2; ++round) {
    PipelineWorker worker;
    std::atomic<bool> stop{false};
    std::thread poller([&] {
      while (!stop) {
        (void)worker.status();
        (void)worker.frames();
        (void)worker.source();
        // Not a busy spin: on two cores it would starve the run it polls.
        std::this_thread::sleep_for(100us);
      }
    });
    for (int i = 0; i < 5; ++i) {
      worker.start(request_for(frames, 2));
      std::this_thread::sleep_for(std::chrono::milliseconds(2 * i));
      if (i % 2) worker.cancel();
    }
    // After the storm, the last start wins and completes.
    ASSERT_TRUE(worker.wait_until_idle(60s));
    worker.start(request_for(frames, 2));
    ASSERT_TRUE(worker.wait_until_idle(60s));
    EXPECT_EQ(worker.status().state, RunState::Finished);
    EXPECT_EQ(worker.status().frames_ready, 3);
    worker.start(request_for(frames, 2));  // destroyed while running: cancels and joins
    stop = true;
    poller.join();
  }
}

TEST(ViewerWorker, WorkerCountLeavesACoreForTheUi) {
  JobOptions job;
  job.threads = 3;
  EXPECT_EQ(frame_worker_count(job), 3);
  job.threads = 0;
  EXPECT_EQ(frame_worker_count(job), std::max(1, resolve_thread_count(0) - 1));
}

}  // namespace
}  // namespace bsc::viewer

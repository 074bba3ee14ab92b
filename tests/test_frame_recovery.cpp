// Frames whose own correspondence failed are found again by tracking from a finished
// neighbour (temporal_consistency.h recover_failed_frames): on consecutive frames of the
// bundled walk (which share the source's connectivity: the true map is the identity), a
// frame marked failed comes back with a map close to the truth; one that never loaded
// stays skipped.
#include <gtest/gtest.h>

#include <filesystem>

#include "job.h"
#include "temporal_consistency.h"
#include "test_support.h"
#include "validation.h"

namespace bsc {
namespace {

namespace fs = std::filesystem;

std::string walk_frame(int k) {
  char name[32];
  std::snprintf(name, sizeof(name), "frame_%03d.obj", k);
  return (test::source_dir() / "assets" / "cesiumman" / "frames" / name).string();
}

// A copy of `frame` as process_frame leaves a frame whose correspondence threw.
std::shared_ptr<const FrameResult> as_failed(const FrameResult& frame) {
  auto failed = std::make_shared<FrameResult>();
  failed->index = frame.index;
  failed->file = frame.file;
  failed->mesh = frame.mesh;
  failed->error = frame.file + ": no consistent base-point matching";
  return failed;
}

TEST(FrameRecovery, FailedFramesAreFoundFromTheirNeighbours) {
  JobOptions options;
  options.threads = 2;
  const CancelToken cancel;
  const auto source = prepare_source(walk_frame(0), options, cancel);
  ASSERT_TRUE(source && source->skeleton.size() > 0);
  std::vector<std::shared_ptr<const FrameResult>> frames, found;
  for (int k = 0; k < 6; ++k) {
    const std::string file = walk_frame(k + 10);
    found.push_back(process_frame(*source, k, file, load_mesh(file).mesh, options, cancel));
    ASSERT_TRUE(found.back()->ok()) << found.back()->error;
  }
  frames = found;
  // The first frame (only a next neighbour), two in a row, and one that never loaded.
  frames[0] = as_failed(*found[0]);
  frames[2] = as_failed(*found[2]);
  frames[3] = as_failed(*found[3]);
  auto unloaded = std::make_shared<FrameResult>(*as_failed(*found[5]));
  unloaded->mesh = std::make_shared<const Mesh>();
  frames[5] = unloaded;

  const auto recovered = recover_failed_frames(*source, frames, options, cancel);
  EXPECT_EQ(recovered, (std::vector<int>{0, 2, 3}));
  for (int k : {0, 2, 3}) {
    ASSERT_TRUE(frames[k]->ok()) << frames[k]->error;
    const Mesh& target = *frames[k]->mesh;
    ASSERT_EQ(frames[k]->map.size(), static_cast<size_t>(target.num_vertices()));
    double error = 0;
    for (int i = 0; i < target.num_vertices(); ++i)
      error += (target.V.row(frames[k]->map[i]) - target.V.row(i)).norm();
    error /= target.num_vertices() * std::sqrt(surface_area(target.V, target.F));
    EXPECT_LT(error, 0.03) << "frame " << k << ": mean distance from the true image " << error;
    EXPECT_EQ(frames[k]->joints.rows(), found[k]->joints.rows());
  }
  EXPECT_FALSE(frames[5]->ok()) << "a frame without geometry cannot be recovered";
}

}  // namespace
}  // namespace bsc

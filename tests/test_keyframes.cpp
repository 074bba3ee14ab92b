// Keyframes (JobOptions::keyframe_stride, `bsc rig --keyframes N`): every Nth frame found on
// its own, the frames between registered from the keyframes' rig posed between them. On the
// bundled walk in order, the frames between keyframes must be posed and the rig stay close
// to the one without keyframes; with the same frames shuffled, keyframes are unrelated
// poses, and whatever is posed must still come out right.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "test_support.h"

namespace bsc {
namespace {

namespace fs = std::filesystem;

struct RigRun {
  nlohmann::json report, evaluation;
};

RigRun rig(const fs::path& source, const std::vector<std::string>& frames, const fs::path& out,
           int keyframes) {
  std::vector<std::string> args = {
      "rig",      "--quiet",       "--keep-order", "--keyframes", std::to_string(keyframes),
      "--source", source.string(), "--out",        out.string(),  "--frames"};
  args.insert(args.end(), frames.begin(), frames.end());
  const auto r = test::run_bsc(args, 600);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  std::vector<std::string> eval = {"eval-rig", out.string(), "--json", "--keep-order", "--truth"};
  eval.insert(eval.end(), frames.begin(), frames.end());
  const auto e = test::run_bsc(eval, 300);
  EXPECT_EQ(e.exit_code, 0) << e.err;
  return {nlohmann::json::parse(test::read_text(out / "report.json")),
          nlohmann::json::parse(e.out)};
}

bool posed(const nlohmann::json& frame) {
  return frame["symmetry"].get<std::string>().rfind("posed between keyframes", 0) == 0;
}

double rmse(const RigRun& run) {
  return run.evaluation["skinning_rmse_percent_of_diagonal"].get<double>();
}

TEST(Keyframes, FramesBetweenKeyframesArePosedInOrderAndStillRightShuffled) {
  const fs::path dir_in = test::source_dir() / "assets" / "cesiumman" / "frames";
  std::vector<std::string> ordered;
  for (int i = 0; i < 24; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%03d.obj", i);
    ordered.push_back((dir_in / name).string());
  }
  ASSERT_TRUE(fs::exists(ordered.back()));
  std::vector<std::string> shuffled;
  for (int i = 0; i < 24; ++i) shuffled.push_back(ordered[(7 * i + 3) % 24]);
  const fs::path source = ordered.front();
  test::TempDir dir;

  const RigRun plain = rig(source, ordered, dir / "plain", 0);
  const RigRun in_order = rig(source, ordered, dir / "in_order", 4);
  const RigRun plain_shuffled = rig(source, shuffled, dir / "plain_shuffled", 0);
  const RigRun keyed_shuffled = rig(source, shuffled, dir / "keyed_shuffled", 4);
  std::cout << "[ info ] skinning RMSE (% of the diagonal): in order " << rmse(plain)
            << ", with keyframes " << rmse(in_order) << "; shuffled " << rmse(plain_shuffled)
            << ", with keyframes " << rmse(keyed_shuffled) << "\n";

  // In order: keyframes 0, 4, ..., 20 and the last are found on their own; every other
  // frame is posed between its two keyframes, and the first rig round is then not needed.
  const auto& frames = in_order.report["frames"];
  ASSERT_EQ(frames.size(), 24u);
  const std::set<int> keys = {0, 4, 8, 12, 16, 20, 23};
  int posed_count = 0;
  for (int i = 0; i < 24; ++i) {
    if (keys.count(i)) {
      EXPECT_FALSE(posed(frames[i])) << "keyframe " << i;
    } else {
      posed_count += posed(frames[i]);
    }
  }
  EXPECT_GE(posed_count, 15) << "of the 17 frames between keyframes";
  EXPECT_TRUE(in_order.report["job_timings_ms"].contains("frames: keyframe rig"));
  EXPECT_FALSE(in_order.report["job_timings_ms"].contains("rig round 1: registration"));
  for (const RigRun* run : {&in_order, &keyed_shuffled}) {
    EXPECT_EQ(run->report["quality"]["skipped_frames"].get<int>(), 0);
    EXPECT_TRUE(run->evaluation["same_joints_and_parents_in_every_frame"].get<bool>());
    EXPECT_EQ(run->evaluation["inside_rate"].get<double>(), 1.0);
  }
  // Posing trades a little accuracy for speed: the rig stays near the one without.
  EXPECT_LT(rmse(in_order), 1.6 * rmse(plain));
  // Shuffled, a frame is posed only where it truly sits between its keyframes' poses: no
  // frame comes out far worse than without keyframes.
  EXPECT_LT(rmse(keyed_shuffled), 1.25 * rmse(plain_shuffled));
  EXPECT_LT(keyed_shuffled.evaluation["skinning_rmse_worst_frame_percent"].get<double>(),
            1.5 * plain_shuffled.evaluation["skinning_rmse_worst_frame_percent"].get<double>());
}

}  // namespace
}  // namespace bsc

// A rig round (JobOptions::rig_rounds, `bsc rig --rig-rounds`): every frame registered
// again from the assembled rig's skinned source, then the rig assembled again. On the
// bundled walk (every frame shares the source's connectivity, so the truth is known) the
// round must bring the rig closer to the true frames than the run without it.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "job.h"
#include "test_support.h"
#include "validation.h"

namespace bsc {
namespace {

namespace fs = std::filesystem;

struct RoundRun {
  nlohmann::json report, evaluation;
};

RoundRun rig_with_rounds(const fs::path& frames, const fs::path& out, int rounds) {
  const auto r = test::run_bsc(
      {"rig", "--quiet", "--rig-rounds", std::to_string(rounds), "--source",
       (frames / "frame_000.obj").string(), "--frames", frames.string(), "--out", out.string()},
      600);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const auto e =
      test::run_bsc({"eval-rig", out.string(), "--truth", frames.string(), "--json"}, 300);
  EXPECT_EQ(e.exit_code, 0) << e.err;
  return {nlohmann::json::parse(test::read_text(out / "report.json")),
          nlohmann::json::parse(e.out)};
}

// The default number of rounds (JobOptions::rig_rounds) against none. One round alone need
// not do it with the walk's extracted skeleton: 0.510 -> 0.522 %, then 0.427 % after the
// second (2026-12-22; with its given skeleton 0.384 -> 0.286 -> 0.257 %).
TEST(RigRounds, ARoundFromTheRigBringsTheBundledWalkCloserToTheTruth) {
  const fs::path frames = test::source_dir() / "assets" / "cesiumman" / "frames";
  test::TempDir dir;
  const int rounds = JobOptions{}.rig_rounds;
  ASSERT_GE(rounds, 1);
  const RoundRun none = rig_with_rounds(frames, dir / "none", 0);
  const RoundRun one = rig_with_rounds(frames, dir / "one", rounds);
  const double rmse_none = none.evaluation["skinning_rmse_percent_of_diagonal"].get<double>();
  const double rmse_one = one.evaluation["skinning_rmse_percent_of_diagonal"].get<double>();
  std::cout << "[ info ] skinning RMSE (% of the diagonal): no rig round " << rmse_none << ", "
            << rounds << " rounds " << rmse_one << "\n";
  EXPECT_LT(rmse_one, rmse_none);
  EXPECT_TRUE(one.evaluation["same_joints_and_parents_in_every_frame"].get<bool>());
  EXPECT_EQ(one.evaluation["inside_rate"].get<double>(), 1.0);
  // The round is reported as a phase of its own, and no frame was lost to it.
  EXPECT_TRUE(one.report["job_timings_ms"].contains("rig round 1: registration"));
  EXPECT_FALSE(none.report["job_timings_ms"].contains("rig round 1: registration"));
  EXPECT_EQ(one.report["quality"]["skipped_frames"].get<int>(), 0);
}

// From the second round on, a round is kept only when its rig fits its maps more closely
// than the last kept rig fitted its own, and the first round that does not ends the rounds
// (JobOptions::rig_rounds). The report lists each assembly's fit, so the rule can be
// checked from outside whichever way the walk's rounds go.
TEST(RigRounds, ARoundThatFitsNoCloserIsUndoneAndEndsTheRounds) {
  const fs::path frames = test::source_dir() / "assets" / "cesiumman" / "frames";
  test::TempDir dir;
  const int asked = 4;
  const RoundRun run = rig_with_rounds(frames, dir / "four", asked);
  const auto& q = run.report["quality"];
  const int made = q["rig_rounds_run"].get<int>();
  const int kept = q["rig_rounds_kept"].get<int>();
  const auto fits = q["rig_round_fit_rmse"].get<std::vector<double>>();
  std::cout << "[ info ] rounds made " << made << ", kept " << kept << ", fits";
  for (double f : fits) std::cout << " " << f;
  std::cout << "\n";
  ASSERT_GE(made, 1);
  ASSERT_LE(made, asked);
  ASSERT_EQ(fits.size(), static_cast<size_t>(made) + 1);  // the first rig's, then each round's
  ASSERT_GE(kept, 1);  // the first round is not judged: its maps are made differently
  ASSERT_LE(kept, made);
  for (int r = 2; r <= kept; ++r) EXPECT_LT(fits[r], fits[r - 1]) << "round " << r << " kept";
  if (kept < made) {
    // Exactly one round was undone, and it fitted no closer than the one before it.
    EXPECT_EQ(made, kept + 1);
    EXPECT_GE(fits[made], fits[kept]);
  } else {
    EXPECT_EQ(made, asked);
  }
  // The rig written is the last kept round's.
  EXPECT_DOUBLE_EQ(q["skinning_fit_rmse"].get<double>(), fits[kept]);
  EXPECT_EQ(q["skipped_frames"].get<int>(), 0);
  EXPECT_EQ(run.evaluation["inside_rate"].get<double>(), 1.0);
}

// A round's new results share each frame's mesh with the results they replace (the mesh is
// read only), so keeping a round's frames for its undo costs no copies of the meshes.
TEST(RigRounds, ARoundSharesEachFramesMeshWithItsEarlierResult) {
  JobOptions options;
  options.threads = 2;
  const CancelToken cancel;
  const fs::path dir = test::source_dir() / "assets" / "cesiumman" / "frames";
  const auto source = prepare_source((dir / "frame_000.obj").string(), options, cancel);
  ASSERT_TRUE(source && source->skeleton.size() > 0);
  std::vector<std::shared_ptr<const FrameResult>> frames;
  for (int k : {4, 8, 12, 16}) {
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%03d.obj", k);
    const std::string file = (dir / name).string();
    frames.push_back(process_frame(*source, k, file, load_mesh(file).mesh, options, cancel));
    ASSERT_TRUE(frames.back()->ok()) << frames.back()->error;
  }
  const Rig rig = assemble_rig(*source, frames, options);
  const auto round = register_frames_to_rig(*source, rig, frames, options, cancel);
  ASSERT_EQ(round.size(), frames.size());
  int replaced = 0;
  for (size_t k = 0; k < frames.size(); ++k) {
    ASSERT_TRUE(round[k]->ok()) << round[k]->error;
    if (round[k] == frames[k]) continue;  // kept as it was (its new map aligned worse)
    ++replaced;
    EXPECT_TRUE(round[k]->placed_by_rig);
    EXPECT_EQ(round[k]->mesh.get(), frames[k]->mesh.get()) << "frame " << k << " copied its mesh";
  }
  EXPECT_GT(replaced, 0);
}

}  // namespace
}  // namespace bsc

// `bsc rig` end to end and `bsc eval-rig` on it: the bundled walk (every frame shares the
// source's connectivity, so the truth is known) gives one skeleton for every frame, inside
// every frame, a rig that reproduces the frames; with the given CesiumMan skeleton (from
// ../shared) the transferred joints land on the ground-truth joints.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "gltf_import.h"
#include "mesh_io.h"
#include "test_support.h"
#include "validation.h"

namespace bsc {
namespace {

namespace fs = std::filesystem;

fs::path bundled_frames() { return test::source_dir() / "assets" / "cesiumman" / "frames"; }

// Every third frame of the bundled walk, linked into a directory of their own.
fs::path some_frames(const test::TempDir& dir) {
  const fs::path frames = dir / "frames";
  fs::create_directories(frames);
  for (int k = 0; k < 24; k += 3) {
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%03d.obj", k);
    fs::create_symlink(bundled_frames() / name, frames / name);
  }
  return frames;
}

nlohmann::json evaluate(const fs::path& out, const fs::path& truth,
                        const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args = {"eval-rig", out.string(), "--truth", truth.string(), "--json"};
  args.insert(args.end(), extra.begin(), extra.end());
  const auto r = test::run_bsc(args, 300);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return nlohmann::json::parse(r.out);
}

TEST(RigJob, BundledWalkGivesOneConsistentSkeletonAndARigThatReproducesIt) {
  test::TempDir dir;
  const fs::path frames = some_frames(dir);
  const fs::path out = dir / "out";
  const auto r = test::run_bsc({"rig", "--quiet", "--source", (frames / "frame_000.obj").string(),
                                "--frames", frames.string(), "--out", out.string()},
                               600);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* file : {"skeletons.json", "report.json", "rig.glb"})
    EXPECT_TRUE(fs::exists(out / file)) << file;
  const auto skeletons = nlohmann::json::parse(test::read_text(out / "skeletons.json"));
  const size_t joints = skeletons["joints"].size();
  ASSERT_GE(joints, 15u);
  ASSERT_EQ(skeletons["frames"].size(), 8u);
  for (const auto& frame : skeletons["frames"]) ASSERT_EQ(frame["positions"].size(), joints);
  // rig.glb's skin: the skeleton's joints in the same order, then its helper bones.
  const Rig rig = import_rig_gltf(out / "rig.glb");
  ASSERT_EQ(rig.skeleton.skeleton_size(), static_cast<int>(joints));
  EXPECT_GT(rig.skeleton.size(), static_cast<int>(joints)) << "helper bones by default";
  for (size_t j = 0; j < joints; ++j) {
    EXPECT_EQ(rig.skeleton.joints[j].name, skeletons["joints"][j]["name"].get<std::string>());
    EXPECT_EQ(rig.skeleton.joints[j].parent, skeletons["joints"][j]["parent"].get<int>());
  }

  // The transferred joints (group centroids carried through the map) are inside every frame.
  const auto report = nlohmann::json::parse(test::read_text(out / "report.json"));
  EXPECT_EQ(report["quality"]["transfer_inside_rate"].get<double>(), 1.0);
  EXPECT_EQ(report["quality"]["skipped_frames"].get<int>(), 0);
  // Cost figures for bench/rig.sh: the process's CPU time and peak memory so far. Loading
  // the walk's 24 frames alone takes more than a megabyte.
  EXPECT_GT(report["process_cpu_seconds"].get<double>(), 0.0);
  EXPECT_GT(report["process_peak_memory_mb"].get<double>(), 1.0);

  const auto e = evaluate(out, frames);
  EXPECT_TRUE(e["same_joints_and_parents_in_every_frame"].get<bool>());
  EXPECT_LT(e["bone_length_cv_mean"].get<double>(), 0.1);
  // The written joints are the rig's: articulated, with the joints the fit left outside
  // pulled in towards their transfer (joints_inside.h).
  EXPECT_EQ(e["inside_rate"].get<double>(), 1.0);
  // The source frame itself is reproduced exactly; every frame within a few percent.
  EXPECT_LT(e["skinning_rmse_percent_per_frame"][0].get<double>(), 0.05);
  EXPECT_LT(e["skinning_rmse_percent_of_diagonal"].get<double>(), 3.0);

  // --regions: the same error split along and across the surface and over the skeleton's
  // regions (each a joint of skeletons.json), whose shares add up to the whole.
  const auto with_regions = evaluate(out, frames, {"--regions"});
  const auto& regions = with_regions["regions"];
  const double rmse = with_regions["skinning_rmse_percent_of_diagonal"].get<double>();
  EXPECT_NEAR(std::hypot(regions["normal_percent"].get<double>(),
                         regions["tangential_percent"].get<double>()),
              rmse, 1e-6 * rmse);
  EXPECT_LT(regions["after_rigid_fit_percent"].get<double>(), rmse);
  double vertex_share = 0, error_share = 0;
  for (const auto& r : regions["by_region"]) {
    const std::string joint = r["joint"].get<std::string>();
    EXPECT_TRUE(std::any_of(skeletons["joints"].begin(), skeletons["joints"].end(),
                            [&](const auto& j) { return j["name"] == joint; }))
        << joint;
    vertex_share += r["vertex_share"].get<double>();
    error_share += r["error_share"].get<double>();
  }
  EXPECT_NEAR(vertex_share, 1.0, 1e-9);
  EXPECT_NEAR(error_share, 1.0, 1e-9);
  // Without truth frames there is nothing to split: a usage error.
  EXPECT_EQ(test::run_bsc({"eval-rig", out.string(), "--regions"}, 60).exit_code, 2);
}

// The whole bundled walk with the skeleton extracted from its frame 0 (no ../shared
// needed: the frames share one connectivity, so they are their own truth). The extraction
// places knees, shoulders and neck at this body's own landmarks and carries ring cores
// from the joints where they end up: skinning RMSE 0.578 % (0.66-0.71 % for the same
// frames upside down or in millimetres: the bound leaves room for such draws), against
// 0.957 % when the knee was the hip's corner, the shoulders a quarter of the arm out and
// the neck in the head, 0.775 % with the knees alone.
TEST(RigJob, ExtractedSkeletonRigsTheBundledWalkClosely) {
  test::TempDir dir;
  const fs::path out = dir / "out";
  const auto r =
      test::run_bsc({"rig", "--quiet", "--source", (bundled_frames() / "frame_000.obj").string(),
                     "--frames", bundled_frames().string(), "--out", out.string()},
                    600);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto e = evaluate(out, bundled_frames(), {});
  std::cout << "[ info ] skinning RMSE " << e["skinning_rmse_percent_of_diagonal"].get<double>()
            << " % of the diagonal, bone-length CV max " << e["bone_length_cv_max"].get<double>()
            << "\n";
  EXPECT_LT(e["skinning_rmse_percent_of_diagonal"].get<double>(), 0.75);
  EXPECT_LT(e["bone_length_cv_max"].get<double>(), 0.05);
  EXPECT_EQ(e["inside_rate"].get<double>(), 1.0);
}

TEST(RigJob, GivenCesiumSkeletonLandsOnTheTrueJoints) {
  BSC_REQUIRE_SHARED(skeleton, "cesiumman/source_skeleton.json");
  BSC_REQUIRE_SHARED(truth_joints, "cesiumman/ground_truth_joints.json");
  test::TempDir dir;
  const fs::path out = dir / "out";
  const auto r = test::run_bsc(
      {"rig", "--quiet", "--source", (bundled_frames() / "frame_000.obj").string(), "--frames",
       bundled_frames().string(), "--source-skeleton", skeleton.string(), "--out", out.string()},
      600);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto skeletons = nlohmann::json::parse(test::read_text(out / "skeletons.json"));
  ASSERT_EQ(skeletons["joints"].size(), 19u);
  EXPECT_EQ(skeletons["joints"][0]["name"],
            nlohmann::json::parse(test::read_text(skeleton))["joints"][0]["name"]);
  const auto e = evaluate(out, bundled_frames(), {"--joints", truth_joints.string()});
  std::cout << "[ info ] joint error " << e["joint_error_body_height_mean"].get<double>() * 100
            << " % of the body height, skinning RMSE "
            << e["skinning_rmse_percent_of_diagonal"].get<double>() << " % of the diagonal\n";
  EXPECT_LE(e["joint_error_body_height_mean"].get<double>(), 0.02);  // the bound
  EXPECT_GE(e["inside_rate"].get<double>(), 0.95);
  // The height is the extent along --up (y unless told): the same errors in another unit.
  const auto along_z =
      evaluate(out, bundled_frames(), {"--joints", truth_joints.string(), "--up", "z"});
  const Eigen::Vector3d extent =
      bounding_box(load_mesh(bundled_frames() / "frame_000.obj").mesh.V).extent();
  EXPECT_NEAR(e["body_height"].get<double>(), extent.y(), 1e-9);
  EXPECT_NEAR(along_z["body_height"].get<double>(), extent.z(), 1e-9);
  EXPECT_NEAR(along_z["joint_error_body_height_mean"].get<double>() * extent.z(),
              e["joint_error_body_height_mean"].get<double>() * extent.y(), 1e-9);
  EXPECT_EQ(
      test::run_bsc({"eval-rig", out.string(), "--joints", truth_joints.string(), "--up", "w"}, 60)
          .exit_code,
      2);
}

}  // namespace
}  // namespace bsc

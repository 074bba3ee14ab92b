// The exported glTF checked by real clients: the Khronos glTF validator (0 errors and 0
// warnings on our files) and Blender's importer (one armature with every skin joint, one
// action spanning every frame, and the deformed mesh equal to the pipeline's own linear
// blend skinning within 1e-4 of the bounding-box diagonal at the first, middle and last
// frame). Skips with a message when node/the validator or blender are absent.
//
// BSC_GLTF_CHECK_DIR=DIR (environment of ctest, or the CMake cache variable of that name) also runs
// both checks on every .glb in DIR, comparing Blender with the rig read back from the file.
#include <gtest/gtest.h>

#include <cstdlib>

#include "gltf_bones.h"
#include "gltf_clients.h"
#include "gltf_export.h"
#include "gltf_import.h"
#include "synthetic_rig.h"
#include "test_support.h"

namespace bsc {
namespace {

constexpr double kMaxBlenderDeviation = 1e-4;  // of the bounding-box diagonal

#define BSC_REQUIRE_VALIDATOR() \
  if (const auto why = test::gltf_validator_unavailable()) GTEST_SKIP() << *why
#define BSC_REQUIRE_BLENDER() \
  if (const auto why = test::blender_unavailable()) GTEST_SKIP() << *why

struct Case {
  std::string name;
  Rig rig;
};

std::vector<Case> synthetic_rigs() {
  std::vector<Case> cases;
  cases.push_back({"single_bone", test::single_bone_rig(30)});
  cases.push_back({"capsule_chain", test::capsule_chain_rig(6, 48, 30)});
  cases.push_back(
      {"posed_capsule_tree_chain", test::capsule_tree_rig(test::chain_skeleton(7), 40, 24)});
  cases.push_back(
      {"tree_127_joints", test::capsule_tree_rig(test::binary_tree_skeleton(7), 20, 30, 3, 6)});
  cases.push_back(
      {"tree_255_joints", test::capsule_tree_rig(test::binary_tree_skeleton(8), 10, 30, 2, 5)});
  return cases;
}

void expect_valid(const std::filesystem::path& file, bool allow_warnings = false) {
  const auto report = test::run_gltf_validator(file);
  auto bytes = std::filesystem::file_size(file);
  if (file.extension() == ".gltf")
    bytes += std::filesystem::file_size(std::filesystem::path(file).replace_extension(".bin"));
  std::cout << "[validator] " << file.filename().string() << " (" << bytes
            << " bytes): " << report.summary << '\n';
  EXPECT_EQ(report.errors, 0) << report.issues;
  if (!allow_warnings) {
    EXPECT_EQ(report.warnings, 0) << report.issues;
  }
}

// Blender imports the file; its armature, action and deformed mesh must match `rig`.
void expect_blender_matches(const std::filesystem::path& file, const Rig& rig) {
  const auto frames = test::check_frames(rig);
  std::vector<double> times;
  for (int k : frames) times.push_back(k / rig.fps);
  const auto report = test::run_blender_check(file, times);

  EXPECT_EQ(report.armatures, 1);
  EXPECT_EQ(report.meshes, 1);
  EXPECT_EQ(static_cast<int>(report.bones.size()),
            rig.skeleton.size() + static_cast<int>(bone_layout(rig).ends.size()));
  EXPECT_EQ(report.vertices, rig.bind_mesh.num_vertices())
      << "Blender merged, split or dropped vertices";
  if (!rig.frames.empty()) {
    ASSERT_TRUE(report.has_action);
    // The importer keys glTF time t at frame t * scene fps: frames 0 .. (K-1)/fps * scene fps.
    EXPECT_NEAR(report.frame_start, 0, 1e-4);
    EXPECT_NEAR(report.frame_end, (rig.frames.size() - 1) / rig.fps * report.scene_fps, 1e-3);
    EXPECT_EQ(report.keys_min, static_cast<int>(rig.frames.size()));
    EXPECT_EQ(report.keys_max, static_cast<int>(rig.frames.size()));
  }
  const auto deviation = test::blender_deviation(rig, frames, report);
  double worst = 0;
  std::cout << "[blender] " << file.filename().string() << ": " << report.bones.size() << " bones, "
            << report.vertices << " vertices, scene " << report.scene_fps << " fps, "
            << report.seconds << " s;"
            << " max deviation / bbox diagonal at frames";
  for (size_t f = 0; f < frames.size(); ++f) {
    std::cout << ' ' << frames[f] << ": " << deviation[f];
    worst = std::max(worst, deviation[f]);
  }
  std::cout << " (action frames " << report.frame_start << ".." << report.frame_end << ")\n";
  EXPECT_LE(worst, kMaxBlenderDeviation);
  if (rig.frames.size() >=
      2) {  // the comparison sees the motion: the neighbouring frame is far off
    std::vector<int> neighbours;
    for (int k : frames)
      neighbours.push_back(k + 1 < static_cast<int>(rig.frames.size()) ? k + 1 : k - 1);
    for (double d : test::blender_deviation(rig, neighbours, report))
      EXPECT_GT(d, 10 * kMaxBlenderDeviation);
  }
}

TEST(GltfValidator, SyntheticRigsHaveNoErrorsOrWarnings) {
  BSC_REQUIRE_VALIDATOR();
  test::TempDir dir;
  for (const auto& c : synthetic_rigs()) {
    SCOPED_TRACE(c.name);
    export_rig_gltf(c.rig, dir / (c.name + ".glb"));
    expect_valid(dir / (c.name + ".glb"));
  }
  const Rig chain = test::capsule_chain_rig(6, 48, 30);
  export_rig_gltf(chain, dir / "chain as gltf.gltf");  // JSON + external .bin (a URI with a space)
  expect_valid(dir / "chain as gltf.gltf");
  Rig large = test::single_bone_rig(2);  // 70,225 vertices: 32-bit indices
  large.bind_mesh = test::grid(264, 2.0);
  large.weights.joints.setZero(large.bind_mesh.num_vertices(), kMaxInfluences);
  large.weights.weights.setZero(large.bind_mesh.num_vertices(), kMaxInfluences);
  large.weights.weights.col(0).setOnes();
  export_rig_gltf(large, dir / "large_mesh.glb");
  expect_valid(dir / "large_mesh.glb");
  Rig points = test::single_bone_rig(3);  // a point set: POINTS, no NORMAL
  points.bind_mesh.F.resize(0, 3);
  export_rig_gltf(points, dir / "points.glb");
  expect_valid(dir / "points.glb");
  export_rig_gltf(test::single_bone_rig(0), dir / "no_frames.glb");
  expect_valid(dir / "no_frames.glb");
  export_rig_gltf(test::single_bone_rig(1), dir / "one_frame.glb");
  expect_valid(dir / "one_frame.glb");
}

TEST(GltfValidator, BrokenFilesAreReported) {
  // The check itself can fail: a GLB cut short is an error for the validator.
  BSC_REQUIRE_VALIDATOR();
  test::TempDir dir;
  export_rig_gltf(test::capsule_chain_rig(3, 4), dir / "rig.glb");
  const std::string bytes = test::read_text(dir / "rig.glb");
  test::write_text(dir / "cut.glb", bytes.substr(0, bytes.size() - 64));
  EXPECT_GT(test::run_gltf_validator(dir / "cut.glb").errors, 0);
}

TEST(GltfBlender, SyntheticRigsDeformAsThePipelineSkins) {
  BSC_REQUIRE_BLENDER();
  test::TempDir dir;
  for (const auto& c : synthetic_rigs()) {
    SCOPED_TRACE(c.name);
    export_rig_gltf(c.rig, dir / (c.name + ".glb"));
    expect_blender_matches(dir / (c.name + ".glb"), c.rig);
  }
  const Rig chain = test::capsule_chain_rig(6, 48, 30);
  export_rig_gltf(chain, dir / "chain.gltf");
  expect_blender_matches(dir / "chain.gltf", chain);
}

TEST(GltfBlender, BonesRunFromJointToChildAndLeavesEndAtTheirTips) {
  BSC_REQUIRE_BLENDER();
  test::TempDir dir;
  const Rig rig = test::capsule_tree_rig(test::chain_skeleton(5), 2, 24);
  export_rig_gltf(rig, dir / "chain.glb");
  const auto report = test::run_blender_check(dir / "chain.glb", {});
  const BoneLayout layout = bone_layout(rig);
  const double scale = bounding_box(rig.bind_mesh.V).diagonal();
  for (int j = 0; j < rig.skeleton.size(); ++j) {
    const auto& joint = rig.skeleton.joints[j];
    const auto bone =
        std::find_if(report.bones.begin(), report.bones.end(),
                     [&](const test::BlenderBone& b) { return b.name == joint.name; });
    ASSERT_NE(bone, report.bones.end()) << joint.name;
    const auto children = rig.skeleton.children()[j];
    const Eigen::Vector3d tip =
        children.empty() ? layout.ends[0].position : rig.skeleton.joints[children[0]].position;
    EXPECT_LE((bone->head - test::gltf_to_blender(joint.position)).norm(), 1e-5 * scale)
        << joint.name;
    EXPECT_LE((bone->tail - test::gltf_to_blender(tip)).norm(), 1e-5 * scale) << joint.name;
  }
}

// Every .glb in BSC_GLTF_CHECK_DIR: validator (errors and warnings) and Blender against the
// pipeline's skinning of the rig read back from the file.
TEST(GltfClients, EveryGlbInCheckDirectory) {
  const char* env = std::getenv("BSC_GLTF_CHECK_DIR");
  const std::string dir = env ? env : "";
  if (dir.empty())
    GTEST_SKIP() << "set BSC_GLTF_CHECK_DIR to a directory of .glb files to check them";
  BSC_REQUIRE_VALIDATOR();
  BSC_REQUIRE_BLENDER();
  int checked = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
    if (entry.path().extension() != ".glb") continue;
    SCOPED_TRACE(entry.path().string());
    expect_valid(entry.path());
    expect_blender_matches(entry.path(), import_rig_gltf(entry.path()));
    ++checked;
  }
  EXPECT_GT(checked, 0) << "no .glb in " << dir;
}

}  // namespace
}  // namespace bsc

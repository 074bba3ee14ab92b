// The viewer's data plumbing without OpenGL: pipeline results to engine arrays (skinning
// matrices, colour transfer), the synthetic stand-in rig, scripts, options, timing summary.
#include <gtest/gtest.h>

#include <glm/gtc/quaternion.hpp>

#include "errors.h"
#include "frame_loop.h"
#include "scene_data.h"
#include "script.h"
#include "synthetic_rig.h"
#include "test_support.h"
#include "viewer_options.h"

namespace bsc::viewer {
namespace {

TEST(ViewerScene, SkinningMatricesReproduceTheRigsSkinning) {
  Rig rig;
  rig.bind_mesh = test::capsule(1.0, 0.2, 8, 12);
  rig.skeleton.joints = {{"a", -1, {0, 0, 0}}, {"b", 0, {0, 0.6, 0}}};
  const int n = rig.bind_mesh.num_vertices();
  rig.weights.joints = Eigen::Matrix<int, Eigen::Dynamic, kMaxInfluences>::Zero(n, kMaxInfluences);
  rig.weights.weights =
      Eigen::Matrix<double, Eigen::Dynamic, kMaxInfluences>::Zero(n, kMaxInfluences);
  for (int i = 0; i < n; ++i) {
    const double t = std::clamp(rig.bind_mesh.V(i, 1), 0.0, 1.0);
    rig.weights.joints(i, 1) = 1;
    rig.weights.weights(i, 0) = 1 - t;
    rig.weights.weights(i, 1) = t;
  }
  std::vector<RigidTransform> global(2);
  global[0].rotation = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ());
  global[0].translation = {0.1, 0.2, 0.3};
  global[1].rotation = Eigen::AngleAxisd(-1.1, Eigen::Vector3d(1, 1, 0).normalized());
  global[1].translation = {0.0, 0.9, -0.2};
  const Vertices expected = skin_vertices(rig, global);
  const auto m = skinning_matrices(rig.skeleton, global);
  ASSERT_EQ(m.size(), 2u);
  for (int i = 0; i < n; ++i) {
    const glm::vec4 v(rig.bind_mesh.V(i, 0), rig.bind_mesh.V(i, 1), rig.bind_mesh.V(i, 2), 1.0);
    const glm::vec4 blended = static_cast<float>(rig.weights.weights(i, 0)) * (m[0] * v) +
                              static_cast<float>(rig.weights.weights(i, 1)) * (m[1] * v);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(blended[k], expected(i, k), 1e-5);
    const Eigen::Vector3d cpu =
        skin_vertex(rig.bind_mesh.V.row(i).transpose(), i, rig.weights, rig.skeleton, global);
    EXPECT_NEAR((cpu - expected.row(i).transpose()).norm(), 0.0, 1e-12);
  }
  EXPECT_TRUE(can_skin(rig.skeleton, rig.weights, n, global));
  EXPECT_FALSE(can_skin(rig.skeleton, rig.weights, n + 1, global));
  EXPECT_FALSE(can_skin(rig.skeleton, rig.weights, n, {global[0]}));
  const auto q = posed_joints(global);
  EXPECT_FLOAT_EQ(q[1].y, 0.9f);
}

TEST(ViewerScene, CorrespondenceColoursTravelThroughTheMap) {
  Vertices V(3, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 2, 0;
  const auto colors = position_colors(V);
  ASSERT_EQ(colors.size(), 9u);
  for (float c : colors) {
    EXPECT_GE(c, 0.0f);
    EXPECT_LE(c, 1.0f);
  }
  EXPECT_GT(colors[3], colors[0]);  // vertex 1 is further along x
  EXPECT_GT(colors[7], colors[1]);  // vertex 2 is further along y
  // Source 0 -> target 1, sources 1 and 2 -> target 0, nothing -> target 2; an out-of-range
  // entry is ignored.
  const std::vector<int> map = {1, 0, 0};
  const glm::vec3 grey(0.3f);
  const auto moved = transfer_colors(colors, map, 3, grey);
  for (int k = 0; k < 3; ++k) {
    EXPECT_FLOAT_EQ(moved[3 + k], colors[k]);
    EXPECT_FLOAT_EQ(moved[k], 0.5f * (colors[3 + k] + colors[6 + k]));
    EXPECT_FLOAT_EQ(moved[6 + k], grey[k]);
  }
  const auto identity = transfer_colors(colors, {0, 1, 7}, 3, grey);
  for (int k = 0; k < 6; ++k) EXPECT_FLOAT_EQ(identity[k], colors[k]);
  EXPECT_FLOAT_EQ(identity[6], grey[0]);
}

TEST(ViewerScene, FieldRangeIgnoresNonFiniteValues) {
  Eigen::VectorXf f(4);
  f << 2.0f, std::numeric_limits<float>::quiet_NaN(), -1.0f, std::numeric_limits<float>::infinity();
  EXPECT_EQ(field_range(f), std::make_pair(-1.0f, 2.0f));
  Eigen::VectorXf constant = Eigen::VectorXf::Constant(3, 5.0f);
  const auto [lo, hi] = field_range(constant);
  EXPECT_LT(lo, 5.0f);
  EXPECT_GT(hi, 5.0f);
  EXPECT_EQ(field_range(Eigen::VectorXf()), std::make_pair(0.0f, 1.0f));
}

TEST(ViewerScene, SyntheticRigIsAValidRigWithManyJoints) {
  Rig rig;
  rig.bind_mesh = test::capsule(1.8, 0.25, 40, 24);
  SyntheticRig synthetic = make_synthetic_rig(rig.bind_mesh, 128);
  rig.skeleton = synthetic.skeleton;
  rig.weights = synthetic.weights;
  EXPECT_EQ(rig.skeleton.size(), 128);
  for (double t : {0.0, 0.4, 1.7}) rig.frames.push_back({"", synthetic_pose(rig.skeleton, t)});
  EXPECT_EQ(validate_rig(rig), "");
  // The pose is rigid along the tree: each child's joint is where its parent carries it.
  const auto& pose = rig.frames[1].global;
  for (const Joint& j : rig.skeleton.joints) {
    if (j.parent < 0) continue;
    const RigidTransform& p = pose[j.parent];
    const Eigen::Vector3d carried =
        p.rotation * (j.position - rig.skeleton.joints[j.parent].position) + p.translation;
    EXPECT_NEAR((carried - pose[&j - rig.skeleton.joints.data()].translation).norm(), 0.0, 1e-9);
  }
  // It moves: some joint is displaced at t = 0.4.
  double moved = 0;
  for (int j = 0; j < rig.skeleton.size(); ++j)
    moved = std::max(moved, (pose[j].translation - rig.skeleton.joints[j].position).norm());
  EXPECT_GT(moved, 0.01);
  EXPECT_THROW(make_synthetic_rig(test::cube(), 100), std::invalid_argument);
}

TEST(ViewerScript, ParsesCommandsAndRejectsBadOnes) {
  const auto commands =
      parse_script(" wait 3; scrub 5 ;run;cancel; wait-idle; mode overlay; open a b; quit ");
  ASSERT_EQ(commands.size(), 8u);
  EXPECT_EQ(commands[0].name, "wait");
  EXPECT_EQ(commands[0].args, std::vector<std::string>{"3"});
  EXPECT_EQ(commands[6].args, (std::vector<std::string>{"a", "b"}));
  EXPECT_TRUE(parse_script("").empty());
  EXPECT_THROW(parse_script("jump 3"), InputError);
  EXPECT_THROW(parse_script("wait"), InputError);
  EXPECT_THROW(parse_script("wait -1"), InputError);
  EXPECT_THROW(parse_script("scrub x"), InputError);
  EXPECT_THROW(parse_script("mode sideways"), std::invalid_argument);
}

TEST(ViewerBench, MedianAndNearestRankP99) {
  std::vector<double> ms;
  for (int i = 1; i <= 100; ++i) ms.push_back(i);
  const FrameTimes t = summarize_frame_times(ms);
  EXPECT_DOUBLE_EQ(t.median_ms, 50.5);
  EXPECT_DOUBLE_EQ(t.p99_ms, 99.0);
  EXPECT_DOUBLE_EQ(summarize_frame_times({7.0}).p99_ms, 7.0);
  EXPECT_DOUBLE_EQ(summarize_frame_times({}).median_ms, 0.0);
}

int parse(std::vector<std::string> args, ViewerOptions& o) {
  args.insert(args.begin(), "bsc-viewer");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  const int code = parse_viewer_options(static_cast<int>(argv.size()), argv.data(), o);
  testing::internal::GetCapturedStdout();
  testing::internal::GetCapturedStderr();
  return code;
}

TEST(ViewerOptionsTest, SizeModesAndHeadlessActions) {
  ViewerOptions o;
  EXPECT_EQ(parse({"--headless", "--screenshot", "x.png", "--size", "640x360", "--frame", "3"}, o),
            -1);
  EXPECT_EQ(o.width, 640);
  EXPECT_EQ(o.height, 360);
  EXPECT_EQ(o.frame, 3);
  auto code = [](std::vector<std::string> args) {
    ViewerOptions fresh;
    return parse(std::move(args), fresh);
  };
  EXPECT_EQ(code({"--size", "640"}), 2);
  EXPECT_EQ(code({"--size", "0x0"}), 2);
  EXPECT_EQ(code({"--headless"}), 2);             // nothing to do
  EXPECT_EQ(code({"--screenshot", "x.png"}), 2);  // screenshots are headless
  EXPECT_EQ(code({"--headless-api", "vulkan", "--headless", "--bench", "3"}), 2);
  EXPECT_EQ(code({"--bench-while-running"}), 2);
  EXPECT_EQ(code({"--help"}), 0);
  ViewerOptions q;
  EXPECT_EQ(parse({"--no-vsync", "--mode", "overlay", "--synthetic-rig", "24"}, q), -1);
  EXPECT_FALSE(q.vsync);
  EXPECT_EQ(q.mode, "overlay");
  EXPECT_EQ(q.synthetic_rig, 24);
}

TEST(ViewerOptionsTest, RunRequestFromFramesAndDefaults) {
  test::TempDir dir;
  for (int i : {10, 2, 1}) write_obj(dir / ("p" + std::to_string(i) + ".obj"), test::icosphere(1));
  ViewerOptions o;
  o.frames = {dir.path().string()};
  o.threads = 1;
  RunRequest r = resolve_run_request(o, "/nowhere/bsc-viewer");
  ASSERT_EQ(r.frames.size(), 3u);
  EXPECT_EQ(std::filesystem::path(r.frames[2]).filename(), "p10.obj");
  EXPECT_EQ(r.source, r.frames[0]);
  EXPECT_EQ(r.job.threads, 1);
  o.frame = 3;
  EXPECT_THROW(resolve_run_request(o, "/nowhere/bsc-viewer"), InputError);
  o.frame = 0;
  o.source = (dir / "missing.obj").string();
  EXPECT_THROW(resolve_run_request(o, "/nowhere/bsc-viewer"), InputError);
  o.source = dir.path().string();
  EXPECT_THROW(resolve_run_request(o, "/nowhere/bsc-viewer"), InputError);
  // The bundled default is found from the source tree when nothing is given.
  const RunRequest d = resolve_run_request(ViewerOptions{}, "/nowhere/bsc-viewer");
  EXPECT_EQ(d.frames.size(), 24u);
  EXPECT_EQ(std::filesystem::path(d.source).filename(), "frame_000.obj");
}

}  // namespace
}  // namespace bsc::viewer

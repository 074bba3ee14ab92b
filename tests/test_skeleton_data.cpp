// The source skeleton on real scans: the crane person (baggy clothes) in four poses and
// CesiumMan. Skipped when ../shared/data is absent. The crane sequence shares one vertex
// order, so the identity is the true correspondence: the tests use it only to check that
// names land on the same body parts in every pose, never inside the method.
#include <gtest/gtest.h>

#include <map>
#include <set>

#include "joint_skeleton.h"
#include "skeleton.h"
#include "source_skeleton.h"
#include "test_support.h"
#include "validation.h"
#include "winding_number.h"

namespace bsc {
namespace {

struct Extracted {
  LoadedMesh mesh;
  SourceSkeleton skeleton;
};

Extracted extract(const std::filesystem::path& file) {
  Extracted e;
  e.mesh = load_mesh(file);
  e.skeleton = extract_source_skeleton(e.mesh.mesh);
  return e;
}

int joint(const Skeleton& s, const std::string& name) {
  for (int j = 0; j < s.size(); ++j)
    if (s.joints[j].name == name) return j;
  return -1;
}

// The person-level checks every frame must pass.
void expect_person(const Extracted& e, const std::string& what) {
  const Skeleton& s = e.skeleton.skeleton;
  ASSERT_TRUE(validate_hierarchy(s.parents()).empty()) << what;
  EXPECT_TRUE(e.skeleton.human) << what;
  EXPECT_GE(s.size(), 15) << what;
  EXPECT_LE(s.size(), 30) << what;
  const auto degree = joint_degrees(s);
  std::set<std::string> ends;
  for (int j = 0; j < s.size(); ++j)
    if (degree[j] == 1) ends.insert(s.joints[j].name);
  EXPECT_EQ(ends, (std::set<std::string>{"head", "hand_l", "hand_r", "foot_l", "foot_r"})) << what;
  for (const char* name : {"pelvis", "chest", "neck", "shoulder_l", "elbow_l", "wrist_l", "shoulder_r", "elbow_r",
                           "wrist_r", "hip_l", "knee_l", "ankle_l", "hip_r", "knee_r", "ankle_r"})
    EXPECT_GE(joint(s, name), 0) << what << ": no " << name;
  EXPECT_EQ(s.joints[s.topological_order().front()].name, "pelvis") << what;
  const Eigen::VectorXd w = winding_numbers(e.mesh.mesh.V, e.mesh.mesh.F, s.positions());
  for (int j = 0; j < s.size(); ++j) EXPECT_TRUE(is_inside(w[j])) << what << ": " << s.joints[j].name << " outside";
  // The limb chains are in anatomical order from the trunk.
  for (const char* side : {"_l", "_r"}) {
    const std::string sd = side;
    EXPECT_EQ(s.joints[joint(s, "hand" + sd)].parent, joint(s, "wrist" + sd));
    EXPECT_EQ(s.joints[joint(s, "wrist" + sd)].parent, joint(s, "elbow" + sd));
    EXPECT_EQ(s.joints[joint(s, "elbow" + sd)].parent, joint(s, "shoulder" + sd));
    EXPECT_EQ(s.joints[joint(s, "foot" + sd)].parent, joint(s, "ankle" + sd));
    EXPECT_EQ(s.joints[joint(s, "ankle" + sd)].parent, joint(s, "knee" + sd));
    EXPECT_EQ(s.joints[joint(s, "knee" + sd)].parent, joint(s, "hip" + sd));
  }
  ASSERT_EQ(static_cast<int>(e.skeleton.vertex_joint.size()), e.mesh.mesh.num_vertices());
}

// Fraction of the vertices of `name`'s group in `a` that are in the same-named group in b
// (identity correspondence: evaluation only).
double overlap(const Extracted& a, const Extracted& b, const std::string& name_a, const std::string& name_b) {
  const int ja = joint(a.skeleton.skeleton, name_a), jb = joint(b.skeleton.skeleton, name_b);
  int both = 0, in_a = 0;
  for (size_t v = 0; v < a.skeleton.vertex_joint.size(); ++v) {
    if (a.skeleton.vertex_joint[v] != ja) continue;
    ++in_a;
    both += b.skeleton.vertex_joint[v] == jb;
  }
  return in_a > 0 ? static_cast<double>(both) / in_a : 0.0;
}

const Extracted& crane(int frame) {
  static std::map<int, Extracted> cache;
  auto it = cache.find(frame);
  if (it == cache.end()) {
    char name[64];
    std::snprintf(name, sizeof name, "vlasic-crane/mesh_%04d.obj", frame);
    it = cache.emplace(frame, extract(*test::shared_data(name))).first;
  }
  return it->second;
}

TEST(CraneSkeleton, FrameZeroIsAPersonWithTheLeftHandOnTheLeft) {
  BSC_REQUIRE_SHARED(file, "vlasic-crane/mesh_0000.obj");
  const Extracted& e = crane(0);
  expect_person(e, "crane frame 0");
  // From the data: in frame 0 the person faces -x (the nose and the toes point to -x, y is
  // up), so the person's left is up x forward = y x (-x) = +z.
  const Skeleton& s = e.skeleton.skeleton;
  for (const char* part : {"hand", "wrist", "elbow", "shoulder", "hip", "knee", "ankle", "foot"}) {
    const std::string p = part;
    EXPECT_GT(s.joints[joint(s, p + "_l")].position.z(), s.joints[joint(s, p + "_r")].position.z()) << p;
  }
  // A second cue, independent of the method's: the tip of the nose is the head vertex
  // sticking out farthest along -x; and the toes stick out farther along -x than the heels.
  double nose_x = 1e9, head_x = 0;
  int head_vertices = 0;
  const auto& V = e.mesh.mesh.V;
  for (int v = 0; v < V.rows(); ++v)
    if (V(v, 1) > 1.6) nose_x = std::min(nose_x, V(v, 0)), head_x += V(v, 0), ++head_vertices;
  EXPECT_LT(nose_x, head_x / head_vertices - 0.08);  // the face is on the -x side of the head
}

TEST(CraneSkeleton, OtherPosesArePeopleWithTheSameSides) {
  BSC_REQUIRE_SHARED(file, "vlasic-crane/mesh_0150.obj");
  const Extracted& reference = crane(0);
  for (int frame : {30, 80, 150}) {
    const Extracted& e = crane(frame);
    const std::string what = "crane frame " + std::to_string(frame);
    expect_person(e, what);
    // Same names on the same body parts as in frame 0 (checked through the true,
    // identity correspondence): a left/right swap would put hand_l on the other hand.
    for (const char* part : {"hand", "foot", "elbow", "knee"})
      for (const char* side : {"_l", "_r"}) {
        const std::string name = std::string(part) + side;
        const std::string other = std::string(part) + (std::string(side) == "_l" ? "_r" : "_l");
        EXPECT_GT(overlap(reference, e, name, name), 0.3) << what << " " << name;
        EXPECT_LT(overlap(reference, e, name, other), 0.05) << what << " " << name;
      }
  }
}

TEST(CesiumManSkeleton, FrameZeroIsAPersonMatchingTheTrueSides) {
  BSC_REQUIRE_SHARED(file, "cesiumman/frames/frame_000.obj");
  BSC_REQUIRE_SHARED(truth_file, "cesiumman/source_skeleton.json");
  const Extracted e = extract(file);
  expect_person(e, "cesiumman frame 0");
  // The true skeleton's left arm and leg end joints are nearer our _l ends than our _r.
  const Skeleton truth = read_skeleton(truth_file);
  const Skeleton& s = e.skeleton.skeleton;
  const std::map<std::string, std::string> truth_of = {{"hand_l", "Skeleton_arm_joint_L__2_"},
                                                       {"hand_r", "Skeleton_arm_joint_R__3_"},
                                                       {"foot_l", "leg_joint_L_5"},
                                                       {"foot_r", "leg_joint_R_5"}};
  for (const auto& [ours, theirs] : truth_of) {
    const Eigen::Vector3d t = truth.joints[joint(truth, theirs)].position;
    const std::string mirror = ours.substr(0, ours.size() - 1) + (ours.back() == 'l' ? "r" : "l");
    EXPECT_LT((s.joints[joint(s, ours)].position - t).norm(), (s.joints[joint(s, mirror)].position - t).norm())
        << ours;
  }
}

// CesiumMan's leg paths start above its hips, so each path's first corner is a hip. The
// knee is the bend below it: within 6 cm of the true knee (4 % of the height; 15 cm up the
// thigh when the knee's chords reached the hip's corner), and the hips within 10 cm. Its
// shoulders sit close to the spine, where each arm's path leaves it: within 7 cm (10-11 cm
// when they were placed a quarter of the arm path out). Its neck is narrow below a large
// head: within 8 cm of the true upper neck joint (18 cm, inside the head, at 45 % of the
// way from the chest to the head's end).
TEST(CesiumManSkeleton, KneesHipsShouldersAndNeckLieNearTheTrueOnes) {
  BSC_REQUIRE_SHARED(file, "cesiumman/frames/frame_000.obj");
  BSC_REQUIRE_SHARED(truth_file, "cesiumman/source_skeleton.json");
  const Extracted e = extract(file);
  const Skeleton truth = read_skeleton(truth_file);
  const Skeleton& s = e.skeleton.skeleton;
  const std::map<std::string, std::pair<std::string, double>> truth_of = {
      {"knee_l", {"leg_joint_L_2", 0.06}},
      {"knee_r", {"leg_joint_R_2", 0.06}},
      {"hip_l", {"leg_joint_L_1", 0.10}},
      {"hip_r", {"leg_joint_R_1", 0.10}},
      {"shoulder_l", {"Skeleton_arm_joint_L__4_", 0.07}},
      {"shoulder_r", {"Skeleton_arm_joint_R", 0.07}},
      {"neck", {"Skeleton_neck_joint_2", 0.08}}};
  for (const auto& [ours, theirs] : truth_of) {
    ASSERT_GE(joint(s, ours), 0) << ours;
    const Eigen::Vector3d t = truth.joints[joint(truth, theirs.first)].position;
    EXPECT_LT((s.joints[joint(s, ours)].position - t).norm(), theirs.second) << ours;
  }
}

TEST(CesiumManSkeleton, GivenSkeletonKeepsItsJointsAndGetsGroups) {
  BSC_REQUIRE_SHARED(file, "cesiumman/frames/frame_000.obj");
  BSC_REQUIRE_SHARED(truth_file, "cesiumman/source_skeleton.json");
  const LoadedMesh mesh = load_mesh(file);
  const Skeleton truth = read_skeleton(truth_file);
  const SourceSkeleton s = fit_given_skeleton(mesh.mesh, truth);
  ASSERT_EQ(s.skeleton.size(), truth.size());
  for (int j = 0; j < truth.size(); ++j) {
    EXPECT_EQ(s.skeleton.joints[j].name, truth.joints[j].name);
    EXPECT_EQ(s.skeleton.joints[j].parent, truth.joints[j].parent);
    EXPECT_EQ(s.skeleton.joints[j].position, truth.joints[j].position);
  }
  ASSERT_EQ(static_cast<int>(s.vertex_joint.size()), mesh.mesh.num_vertices());
  // Hand vertices (the far end of each arm) go to that arm's last joint, not the other's.
  const int left_hand = joint(truth, "Skeleton_arm_joint_L__2_"), right_hand = joint(truth, "Skeleton_arm_joint_R__3_");
  int right = 0, wrong = 0;
  for (int v = 0; v < mesh.mesh.num_vertices(); ++v) {
    const Eigen::Vector3d p = mesh.mesh.V.row(v).transpose();
    if ((p - truth.joints[left_hand].position).norm() < 0.05) {
      right += s.vertex_joint[v] == left_hand;
      wrong += s.vertex_joint[v] == right_hand;
    }
  }
  EXPECT_GT(right, 0);
  EXPECT_EQ(wrong, 0);
  // Every core is a ring around its joint: its centroid is near the joint (within the
  // limb's thickness; the true joints are not all centred in the surface).
  const double height = bounding_box(mesh.mesh.V).extent().y();
  for (int j = 0; j < truth.size(); ++j) {
    if (s.joint_groups[j].empty()) continue;
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int v : s.joint_groups[j]) c += mesh.mesh.V.row(v).transpose();
    c /= static_cast<double>(s.joint_groups[j].size());
    EXPECT_LT((c - truth.joints[j].position).norm(), 0.05 * height) << truth.joints[j].name;
  }
}

}  // namespace
}  // namespace bsc

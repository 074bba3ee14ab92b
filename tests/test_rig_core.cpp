// Rig building blocks: Procrustes, skeleton transfer, bone regions, skinning weights,
// bone transforms — on a synthetic articulated body with known joints.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <numeric>
#include <random>

#include "bone_transforms.h"
#include "helper_bones.h"
#include "job.h"
#include "joint_pivots.h"
#include "joints_inside.h"
#include "procrustes.h"
#include "rig.h"
#include "rig_refine.h"
#include "skinning.h"
#include "test_support.h"
#include "transfer.h"

namespace bsc {
namespace {

Eigen::Matrix3d axis_angle(double degrees, Eigen::Vector3d axis) {
  return Eigen::AngleAxisd(degrees * M_PI / 180.0, axis.normalized()).toRotationMatrix();
}

TEST(Procrustes, RecoversARotationIncludingTwist) {
  // Points around a bone along y: a twist about y is only visible through them.
  const Mesh tube = test::capsule(1.0, 0.2, 6, 16);
  const Eigen::Matrix3d R = axis_angle(35, {0, 1, 0}) * axis_angle(20, {1, 0, 0.3});
  const Eigen::Vector3d t(0.3, -1.0, 2.0);
  Vertices B = (tube.V * R.transpose()).rowwise() + t.transpose();
  Eigen::Vector3d ca, cb;
  const Eigen::Matrix3d found = best_rotation_about_centroids(tube.V, B, {}, &ca, &cb);
  EXPECT_LT((found - R).norm(), 1e-9);
  EXPECT_LT((cb - (R * ca + t)).norm(), 1e-9);
  // A reflection is never returned.
  Vertices mirrored = tube.V;
  mirrored.col(0) *= -1;
  EXPECT_GT(best_rotation_about_centroids(tube.V, mirrored, {}, nullptr, nullptr).determinant(),
            0.99);
}

// A three-joint chain along y inside a capsule; the upper half bends at the middle joint.
struct Arm {
  Mesh mesh;
  Skeleton skeleton;
  std::vector<int> vertex_joint;
};

Arm make_arm() {
  Arm arm;
  arm.mesh = test::capsule(2.0, 0.15, 8, 24);
  for (int j = 0; j < 3; ++j) {
    Joint joint;
    joint.name = "j";
    joint.name += std::to_string(j);
    joint.parent = j - 1;
    joint.position = Eigen::Vector3d(0, 1.0 * j, 0);
    arm.skeleton.joints.push_back(joint);
  }
  for (int i = 0; i < arm.mesh.num_vertices(); ++i) {
    const double y = arm.mesh.V(i, 1);
    arm.vertex_joint.push_back(y < 0.5 ? 0 : (y < 1.5 ? 1 : 2));
  }
  return arm;
}

// Bends everything above y = 1 by `bend` about z through the middle joint, then twists
// it about its own axis by `twist`.
Vertices pose_arm(const Vertices& V, const Eigen::Matrix3d& upper) {
  Vertices out = V;
  const Eigen::Vector3d pivot(0, 1, 0);
  for (int i = 0; i < V.rows(); ++i)
    if (V(i, 1) > 1.0) out.row(i) = (upper * (V.row(i).transpose() - pivot) + pivot).transpose();
  return out;
}

TEST(Transfer, RigidMotionMovesJointsExactly) {
  const Arm arm = make_arm();
  const Eigen::Matrix3d R = axis_angle(70, {1, 2, 3});
  const Eigen::Vector3d t(1, 2, 3);
  const Vertices moved = (arm.mesh.V * R.transpose()).rowwise() + t.transpose();
  std::vector<int> identity(arm.mesh.num_vertices());
  std::iota(identity.begin(), identity.end(), 0);
  const auto groups = joint_groups(arm.skeleton, arm.mesh.V, arm.vertex_joint);
  const Vertices source_joints = transfer_joints(groups, identity, arm.mesh.V);
  const Vertices target_joints = transfer_joints(groups, identity, moved);
  for (int j = 0; j < 3; ++j)
    EXPECT_LT(
        (target_joints.row(j).transpose() - (R * source_joints.row(j).transpose() + t)).norm(),
        1e-9);
}

// Joints placed off their group's centroid (a given skeleton, an end joint inside its
// extremity) keep their place relative to the surface: back exactly on the source
// itself, moved rigidly with a rigidly moved frame; the plain centroid would not.
TEST(Transfer, OffCentreJointsKeepTheirOffsetFromTheirGroup) {
  Arm arm = make_arm();
  for (auto& joint : arm.skeleton.joints) joint.position += Eigen::Vector3d(0.05, 0.0, -0.03);
  std::vector<int> identity(arm.mesh.num_vertices());
  std::iota(identity.begin(), identity.end(), 0);
  const auto groups = joint_groups(arm.skeleton, arm.mesh.V, arm.vertex_joint);
  const Vertices same = transfer_joints(arm.skeleton, arm.mesh.V, groups, identity, arm.mesh.V);
  const Eigen::Matrix3d R = axis_angle(70, {1, 2, 3});
  const Eigen::Vector3d t(1, 2, 3);
  const Vertices moved = (arm.mesh.V * R.transpose()).rowwise() + t.transpose();
  const Vertices carried = transfer_joints(arm.skeleton, arm.mesh.V, groups, identity, moved);
  const Vertices centroids = transfer_joints(groups, identity, arm.mesh.V);
  for (int j = 0; j < 3; ++j) {
    const Eigen::Vector3d p = arm.skeleton.joints[j].position;
    EXPECT_LT((same.row(j).transpose() - p).norm(), 1e-9);
    EXPECT_LT((carried.row(j).transpose() - (R * p + t)).norm(), 1e-9);
    EXPECT_GT((centroids.row(j).transpose() - p).norm(), 0.05);
  }
}

TEST(Transfer, BentArmJointsLandNearTheTrueJoints) {
  Arm arm = make_arm();
  // Groups as rings around each joint (the joint-to-surface map a skeleton stage gives).
  for (int i = 0; i < arm.mesh.num_vertices(); ++i) {
    const double y = arm.mesh.V(i, 1);
    arm.vertex_joint[i] = std::abs(y - 1.0) < 0.1 ? 1 : (y < 1.0 ? 0 : 2);
  }
  const Eigen::Matrix3d upper = axis_angle(60, {0, 0, 1});
  const Vertices posed = pose_arm(arm.mesh.V, upper);
  std::vector<int> identity(arm.mesh.num_vertices());
  std::iota(identity.begin(), identity.end(), 0);
  const auto groups = joint_groups(arm.skeleton, arm.mesh.V, arm.vertex_joint);
  const Vertices joints = transfer_joints(groups, identity, posed);
  // The middle joint's ring straddles the bend: its centroid stays within a fraction of
  // the limb radius of the true joint.
  EXPECT_LT((joints.row(1).transpose() - Eigen::Vector3d(0, 1, 0)).norm(), 0.3 * 0.15);
}

TEST(Transfer, OutliersInAGroupDoNotDragTheJoint) {
  Vertices ring(40, 3);
  for (int i = 0; i < 40; ++i) ring.row(i) << std::cos(i * 0.157), 0.0, std::sin(i * 0.157);
  ring.row(3) << 50, 50, 50;  // a mis-mapped vertex
  ring.row(7) << -40, 10, 0;
  Eigen::Vector3d inlier_mean = Eigen::Vector3d::Zero();
  for (int i = 0; i < 40; ++i) {
    if (i != 3 && i != 7) inlier_mean += ring.row(i).transpose() / 38.0;
  }
  EXPECT_LT((robust_centroid(ring, 2.5) - inlier_mean).norm(), 1e-12);
  EXPECT_GT(ring.colwise().mean().norm(), 1.0);
}

TEST(Skinning, WeightsSumToOneWithAtMostFourAndBlendAtBorders) {
  const Arm arm = make_arm();
  const auto region = bone_regions(arm.mesh.V, arm.skeleton, arm.vertex_joint);
  // Below the middle joint the first bone drives, above it the second.
  for (int i = 0; i < arm.mesh.num_vertices(); ++i) {
    const double y = arm.mesh.V(i, 1);
    if (y < 0.9) {
      EXPECT_EQ(region[i], 0) << y;
    }
    if (y > 1.1 && y < 1.9) {
      EXPECT_EQ(region[i], 1) << y;
    }
  }
  const SkinWeights w = skin_weights_by_diffusion(arm.mesh.V, arm.mesh.F, region, 3);
  int blended = 0;
  for (int i = 0; i < w.num_vertices(); ++i) {
    EXPECT_NEAR(w.weights.row(i).sum(), 1.0, 1e-12);
    EXPECT_GE(w.weights.row(i).minCoeff(), 0.0);
    int nonzero = 0;
    for (int k = 0; k < kMaxInfluences; ++k) nonzero += w.weights(i, k) > 0;
    EXPECT_LE(nonzero, 4);
    if (std::abs(arm.mesh.V(i, 1) - 1.0) < 0.02 && nonzero >= 2) ++blended;
  }
  EXPECT_GT(blended, 0) << "weights must blend across the region border";
  // Smoothness: far from a border a vertex is driven by its own bone alone (almost).
  for (int i = 0; i < w.num_vertices(); ++i)
    if (std::abs(arm.mesh.V(i, 1) - 0.5) < 0.05) {
      EXPECT_GT(w.weights.row(i).maxCoeff(), 0.95);
    }
}

TEST(BoneTransforms, RecoverBendAndTwistAndReproduceThePose) {
  const Arm arm = make_arm();
  const Eigen::Matrix3d upper =
      axis_angle(50, {0, 0, 1}) * axis_angle(40, {0, 1, 0});  // bend after twist
  const Vertices posed = pose_arm(arm.mesh.V, upper);
  const auto region = bone_regions(arm.mesh.V, arm.skeleton, arm.vertex_joint);
  Vertices joints = arm.skeleton.positions();
  joints.row(2) = (upper * Eigen::Vector3d(0, 1, 0) + Eigen::Vector3d(0, 1, 0)).transpose();
  const auto global = bone_transforms(arm.skeleton, arm.mesh.V, posed, region, joints);
  EXPECT_LT((global[0].rotation.toRotationMatrix() - Eigen::Matrix3d::Identity()).norm(), 1e-6);
  EXPECT_LT((global[1].rotation.toRotationMatrix() - upper).norm(), 1e-6);
  Rig rig;
  rig.bind_mesh = arm.mesh;
  rig.skeleton = arm.skeleton;
  Eigen::MatrixXd onehot = Eigen::MatrixXd::Zero(arm.mesh.num_vertices(), 3);
  for (int i = 0; i < arm.mesh.num_vertices(); ++i) onehot(i, region[i]) = 1;
  rig.weights = top_influences(onehot);
  EXPECT_EQ(validate_rig(rig), "");
  const Vertices skinned = skin_vertices(rig, global);
  EXPECT_LT((skinned - posed).rowwise().norm().maxCoeff(), 1e-6);
  // Local transforms recompose to the globals.
  const auto local = local_transforms(rig.skeleton, global);
  const RigidTransform g2 = global[1] * local[2];
  EXPECT_LT((g2.translation - global[2].translation).norm(), 1e-9);
}

// The arm's ground-truth rig: its skeleton with smooth (diffusion) weights.
Rig smooth_arm_rig(const Arm& arm, const std::vector<int>& region) {
  Rig rig;
  rig.bind_mesh = arm.mesh;
  rig.skeleton = arm.skeleton;
  rig.weights = skin_weights_by_diffusion(arm.mesh.V, arm.mesh.F, region, 3, {.smoothing = 0.08});
  return rig;
}

// The arm bent by `bend` about its middle joint: the global transforms of its three joints.
std::vector<RigidTransform> bent_arm_pose(const Arm& arm, const Eigen::Matrix3d& bend) {
  std::vector<RigidTransform> g(3);
  for (int j = 0; j < 3; ++j) g[j].translation = arm.skeleton.joints[j].position;
  g[1].rotation = Eigen::Quaterniond(bend);
  g[2].rotation = g[1].rotation;
  g[2].translation = bend * Eigen::Vector3d(0, 1, 0) + Eigen::Vector3d(0, 1, 0);
  return g;
}

TEST(RigRefine, FitsSmoothlyBlendedPosesFromRigidWeights) {
  // Ground truth: the arm skinned with smooth weights, bent into several poses. The
  // refinement starts from one-hot weights and per-region Procrustes transforms.
  const Arm arm = make_arm();
  const auto region = bone_regions(arm.mesh.V, arm.skeleton, arm.vertex_joint);
  const Rig truth = smooth_arm_rig(arm, region);
  std::vector<RigFitFrame> frames;
  std::vector<Vertices> truth_positions;
  for (int t = 0; t < 6; ++t) {
    const auto g =
        bent_arm_pose(arm, axis_angle(15.0 * t, {0, 0, 1}) * axis_angle(10.0 * t, {0, 1, 0}));
    truth_positions.push_back(skin_vertices(truth, g));
    RigFitFrame f;
    f.targets = truth_positions.back();
    f.joints.resize(3, 3);
    for (int j = 0; j < 3; ++j) f.joints.row(j) = g[j].translation.transpose();
    f.global = bone_transforms(arm.skeleton, arm.mesh.V, f.targets, region, f.joints);
    frames.push_back(f);
  }
  Eigen::MatrixXd onehot = Eigen::MatrixXd::Zero(arm.mesh.num_vertices(), 3);
  for (int i = 0; i < arm.mesh.num_vertices(); ++i) onehot(i, region[i]) = 1;
  SkinWeights weights = top_influences(onehot);
  RigRefineOptions options;
  options.iterations = 4;
  options.weight_prior = 0.05;
  const auto history = refine_rig(arm.mesh.V, arm.skeleton, weights, frames, options);
  ASSERT_EQ(history.size(), 5u);
  EXPECT_LT(history.back(), 0.25 * history.front()) << history.front() << " -> " << history.back();
  for (size_t k = 1; k < history.size(); ++k) EXPECT_LE(history[k], history[k - 1] * 1.001);
  for (int i = 0; i < weights.num_vertices(); ++i)
    EXPECT_NEAR(weights.weights.row(i).sum(), 1.0, 1e-9);
}

// The same capture moved far from the origin gets the same refined weights and the same
// fit (the weight fit sees offsets and the body's size, not absolute positions).
TEST(RigRefine, MovingTheCaptureAwayFromTheOriginChangesNothing) {
  const Arm arm = make_arm();
  const auto region = bone_regions(arm.mesh.V, arm.skeleton, arm.vertex_joint);
  const Rig truth = smooth_arm_rig(arm, region);
  auto refine = [&](const Eigen::Vector3d& shift, SkinWeights& weights) {
    Vertices V = arm.mesh.V.rowwise() + shift.transpose();
    Skeleton skeleton = arm.skeleton;
    for (auto& j : skeleton.joints) j.position += shift;
    std::vector<RigFitFrame> frames;
    for (int t = 0; t < 6; ++t) {
      const auto g =
          bent_arm_pose(arm, axis_angle(15.0 * t, {0, 0, 1}) * axis_angle(10.0 * t, {0, 1, 0}));
      RigFitFrame f;
      f.targets = skin_vertices(truth, g).rowwise() + shift.transpose();
      f.joints.resize(3, 3);
      for (int j = 0; j < 3; ++j) f.joints.row(j) = (g[j].translation + shift).transpose();
      f.global = bone_transforms(skeleton, V, f.targets, region, f.joints);
      frames.push_back(f);
    }
    Eigen::MatrixXd onehot = Eigen::MatrixXd::Zero(V.rows(), 3);
    for (int i = 0; i < V.rows(); ++i) onehot(i, region[i]) = 1;
    weights = top_influences(onehot);
    RigRefineOptions options;
    options.iterations = 4;
    return refine_rig(V, skeleton, weights, frames, options);
  };
  SkinWeights here, there;
  const auto history_here = refine(Eigen::Vector3d::Zero(), here);
  const auto history_there = refine(Eigen::Vector3d(30, -20, 5), there);
  ASSERT_EQ(history_here.size(), history_there.size());
  for (size_t k = 0; k < history_here.size(); ++k)
    EXPECT_NEAR(history_here[k], history_there[k], 1e-6 * history_here.front()) << k;
  auto dense = [](const SkinWeights& w, int i) {
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    for (int k = 0; k < kMaxInfluences; ++k) d[w.joints(i, k)] += w.weights(i, k);
    return d;
  };
  double largest = 0;
  for (int i = 0; i < here.num_vertices(); ++i)
    largest = std::max(largest, (dense(here, i) - dense(there, i)).cwiseAbs().maxCoeff());
  EXPECT_LT(largest, 1e-6);
}

// Two of eight frames with wrong targets (a failed map): counted less in the weight fit,
// they bend the fitted weights away from the truth less.
TEST(RigRefine, FramesWithWrongTargetsAreOutweighedInTheWeightFit) {
  const Arm arm = make_arm();
  const auto region = bone_regions(arm.mesh.V, arm.skeleton, arm.vertex_joint);
  const Rig truth = smooth_arm_rig(arm, region);
  const int n = arm.mesh.num_vertices();
  std::mt19937 rng(8);
  std::normal_distribution<double> noise(0.0, 0.15);
  std::vector<RigFitFrame> frames;
  for (int t = 0; t < 8; ++t) {
    const auto g =
        bent_arm_pose(arm, axis_angle(12.0 * t, {0, 0, 1}) * axis_angle(8.0 * t, {0, 1, 0}));
    RigFitFrame f;
    f.targets = skin_vertices(truth, g);
    if (t == 2 || t == 5)
      for (int i = 0; i < n; ++i)
        for (int d = 0; d < 3; ++d) f.targets(i, d) += noise(rng);
    f.joints.resize(3, 3);
    for (int j = 0; j < 3; ++j) f.joints.row(j) = g[j].translation.transpose();
    f.global = g;
    frames.push_back(f);
  }
  auto dense = [&](const SkinWeights& w) {
    Eigen::MatrixXd D = Eigen::MatrixXd::Zero(n, 3);
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < kMaxInfluences; ++k) D(i, w.joints(i, k)) += w.weights(i, k);
    return D;
  };
  auto weight_error = [&](double ratio) {
    std::vector<RigFitFrame> fit = frames;
    Eigen::MatrixXd onehot = Eigen::MatrixXd::Zero(n, 3);
    for (int i = 0; i < n; ++i) onehot(i, region[i]) = 1;
    SkinWeights weights = top_influences(onehot);
    RigRefineOptions options;
    options.iterations = 3;
    options.outlier_frame_ratio = ratio;
    refine_rig(arm.mesh.V, arm.skeleton, weights, fit, options);
    return (dense(weights) - dense(truth.weights)).norm() / std::sqrt(static_cast<double>(n));
  };
  const double plain = weight_error(0), weighted = weight_error(2.0);
  EXPECT_LT(weighted, 0.7 * plain) << plain << " " << weighted;
}

// Targets pushed off the surface along its normals: the closest-surface-point share pulls
// the fit back onto the surface, found by the walk along the surface's edges or by the
// k-d tree alike.
TEST(RigRefine, TheSurfaceShareUndoesOffSurfaceNoiseByWalkOrTree) {
  const Arm arm = make_arm();
  const auto region = bone_regions(arm.mesh.V, arm.skeleton, arm.vertex_joint);
  const Rig truth = smooth_arm_rig(arm, region);
  std::mt19937 rng(4);
  std::uniform_int_distribution<int> sign(0, 1);
  std::vector<Mesh> surfaces;
  std::vector<RigFitFrame> frames;
  for (int t = 0; t < 5; ++t) {
    const auto g = bent_arm_pose(arm, axis_angle(20.0 * t, {0, 0, 1}));
    Mesh surface;
    surface.V = skin_vertices(truth, g);
    surface.F = arm.mesh.F;
    surfaces.push_back(surface);
    RigFitFrame f;
    const auto normals = vertex_normals(surface.V, surface.F);
    f.targets = surface.V;
    for (int i = 0; i < surface.num_vertices(); ++i)
      f.targets.row(i) += (sign(rng) ? 0.03 : -0.03) * normals.row(i);
    f.joints.resize(3, 3);
    for (int j = 0; j < 3; ++j) f.joints.row(j) = g[j].translation.transpose();
    frames.push_back(f);
  }
  // Skinning RMSE against the noise-free surfaces after refining with `options`.
  auto error_after = [&](RigRefineOptions options) {
    std::vector<RigFitFrame> fit = frames;
    for (size_t t = 0; t < fit.size(); ++t) {
      fit[t].surface = &surfaces[t];
      fit[t].global =
          bone_transforms(arm.skeleton, arm.mesh.V, fit[t].targets, region, fit[t].joints);
    }
    SkinWeights weights = truth.weights;
    options.iterations = 4;
    refine_rig(arm.mesh.V, arm.skeleton, weights, fit, options);
    Rig rig = truth;
    rig.weights = weights;
    double squared = 0;
    int count = 0;
    for (size_t t = 0; t < fit.size(); ++t) {
      squared += (skin_vertices(rig, fit[t].global) - surfaces[t].V).squaredNorm();
      count += surfaces[t].num_vertices();
    }
    return std::sqrt(squared / count);
  };
  RigRefineOptions none, walk, tree;
  none.surface_weight = 0;
  walk.walk_closest_points = true;
  tree.walk_closest_points = false;
  const double e_none = error_after(none), e_walk = error_after(walk), e_tree = error_after(tree);
  EXPECT_LT(e_walk, 0.8 * e_none) << e_none << " " << e_walk;
  EXPECT_LT(e_tree, 0.8 * e_none) << e_none << " " << e_tree;
  EXPECT_NEAR(e_walk, e_tree, 0.1 * e_none);
}

// Frames the skeleton cannot follow: the arm bends, and one side of its lower half swells
// out by a different amount in every frame (a muscle, loose cloth). Helper bones take that
// up, fitted to the frames' surfaces; the skeleton's joints and transforms stay as they were.
TEST(HelperBones, TakeUpWhatTheSkeletonCannotAndLeaveTheSkeletonAlone) {
  const Arm arm = make_arm();
  const auto region = bone_regions(arm.mesh.V, arm.skeleton, arm.vertex_joint);
  const Rig truth = smooth_arm_rig(arm, region);
  const int T = 8;
  std::vector<Mesh> surfaces(T);
  std::vector<RigFitFrame> frames(T);
  for (int t = 0; t < T; ++t) {
    const auto g = bent_arm_pose(arm, axis_angle(12.0 * t, {0, 0, 1}));
    Vertices V = skin_vertices(truth, g);
    const double swell = 0.06 * ((t % 3) - 1);
    for (int i = 0; i < V.rows(); ++i)
      if (arm.mesh.V(i, 1) < 0.9 && arm.mesh.V(i, 0) > 0)
        V(i, 0) += swell * arm.mesh.V(i, 0) / 0.15;
    surfaces[t].V = V;
    surfaces[t].F = arm.mesh.F;
    frames[t].targets = V;
    frames[t].surface = &surfaces[t];
    frames[t].joints.resize(3, 3);
    for (int j = 0; j < 3; ++j) frames[t].joints.row(j) = g[j].translation.transpose();
    frames[t].global = g;
  }
  Rig rig = truth;
  auto error = [&] {
    double squared = 0;
    long count = 0;
    for (int t = 0; t < T; ++t) {
      squared += (skin_vertices(rig, frames[t].global) - surfaces[t].V).squaredNorm();
      count += surfaces[t].num_vertices();
    }
    return std::sqrt(squared / count);
  };
  const double before = error();
  const auto skeleton_transforms = frames;
  HelperBoneOptions options;
  const auto history = add_helper_bones(arm.mesh.V, rig.skeleton, rig.weights, frames, options);
  ASSERT_EQ(history.size(), static_cast<size_t>(options.iterations + 1));
  rig.frames.clear();
  for (const auto& f : frames) rig.frames.push_back({"", f.global});
  EXPECT_EQ(validate_rig(rig), "");
  ASSERT_GT(rig.skeleton.size(), 3);
  EXPECT_EQ(rig.skeleton.skeleton_size(), 3);
  for (int j = 0; j < 3; ++j) {
    EXPECT_EQ(rig.skeleton.joints[j].name, arm.skeleton.joints[j].name);
    EXPECT_EQ(rig.skeleton.joints[j].parent, arm.skeleton.joints[j].parent);
    EXPECT_EQ(rig.skeleton.joints[j].position, arm.skeleton.joints[j].position);
    for (int t = 0; t < T; ++t) {
      EXPECT_EQ(frames[t].global[j].translation, skeleton_transforms[t].global[j].translation);
      EXPECT_EQ(frames[t].global[j].rotation.coeffs(),
                skeleton_transforms[t].global[j].rotation.coeffs());
    }
  }
  for (int j = 3; j < rig.skeleton.size(); ++j) {
    EXPECT_TRUE(rig.skeleton.joints[j].helper);
    EXPECT_GE(rig.skeleton.joints[j].parent, 0);
    EXPECT_LT(rig.skeleton.joints[j].parent, 3);
  }
  const double after = error();
  EXPECT_LT(after, 0.5 * before) << before << " -> " << after;

  // Two per region (`--helper-bones 2`): each region's vertices split by their residual
  // motion; at most two helpers below any joint, and still far closer than the skeleton.
  Rig two = truth;
  std::vector<RigFitFrame> frames_two = skeleton_transforms;
  options.per_region = 2;
  add_helper_bones(arm.mesh.V, two.skeleton, two.weights, frames_two, options);
  for (const auto& f : frames_two) two.frames.push_back({"", f.global});
  EXPECT_EQ(validate_rig(two), "");
  EXPECT_GT(two.skeleton.size(), rig.skeleton.size());
  std::vector<int> below(3, 0);
  for (int j = 3; j < two.skeleton.size(); ++j) ++below[two.skeleton.joints[j].parent];
  for (int j = 0; j < 3; ++j) EXPECT_LE(below[j], 2) << j;
  double squared = 0;
  long count = 0;
  for (int t = 0; t < T; ++t) {
    squared += (skin_vertices(two, two.frames[t].global) - surfaces[t].V).squaredNorm();
    count += surfaces[t].num_vertices();
  }
  EXPECT_LT(std::sqrt(squared / count), 0.5 * before) << before;
}

// The arm's middle joint put off its true pivot (0, 1, 0); frames turn the upper half
// about the true pivot by `turns` (one rotation per frame), the lower half stays.
struct PivotCase {
  Arm arm;
  std::vector<std::vector<RigidTransform>> frames;
};
PivotCase off_pivot_arm(const std::vector<Eigen::Matrix3d>& turns) {
  PivotCase c{make_arm(), {}};
  c.arm.skeleton.joints[1].position = Eigen::Vector3d(0.05, 1.25, 0.03);
  c.arm.skeleton.joints[2].position = Eigen::Vector3d(0.0, 2.0, 0.0);
  const Eigen::Vector3d pivot(0, 1, 0);
  for (const auto& R : turns) {
    std::vector<RigidTransform> g(3);
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector3d p = c.arm.skeleton.joints[j].position;
      if (j > 0) g[j].rotation = Eigen::Quaterniond(R);
      g[j].translation = j > 0 ? Eigen::Vector3d(R * (p - pivot) + pivot) : p;
    }
    c.frames.push_back(g);
  }
  return c;
}

TEST(JointPivots, ABallJointIsFoundWhereItsBonesTurn) {
  std::vector<Eigen::Matrix3d> turns;
  for (int t = 0; t < 12; ++t)
    turns.push_back(axis_angle(8.0 * t, {0, 0, 1}) * axis_angle(25.0 * std::sin(t), {1, 0, 0}));
  const PivotCase c = off_pivot_arm(turns);
  const Vertices moved = estimate_joint_pivots(c.arm.skeleton, c.frames, c.arm.mesh);
  // The prior (JointPivotOptions::relative_prior, 5 %) keeps a few per cent of the way.
  const double offset = (c.arm.skeleton.joints[1].position - Eigen::Vector3d(0, 1, 0)).norm();
  EXPECT_LT((moved.row(1) - Eigen::RowVector3d(0, 1, 0)).norm(), 0.08 * offset) << moved.row(1);
  EXPECT_EQ(moved.row(0), c.arm.skeleton.positions().row(0));  // the root stays
}

TEST(JointPivots, AHingeKeepsItsPriorAlongTheAxis) {
  std::vector<Eigen::Matrix3d> turns;
  for (int t = 0; t < 12; ++t) turns.push_back(axis_angle(10.0 * t, {0, 0, 1}));
  const PivotCase c = off_pivot_arm(turns);
  const Vertices moved = estimate_joint_pivots(c.arm.skeleton, c.frames, c.arm.mesh);
  EXPECT_LT((moved.block<1, 2>(1, 0) - Eigen::RowVector2d(0, 1)).norm(), 0.01) << moved.row(1);
  EXPECT_NEAR(moved(1, 2), 0.03, 0.005);  // along the hinge axis the motion says nothing
}

TEST(JointPivots, FramesWithWrongTransformsAreOutweighed) {
  std::vector<Eigen::Matrix3d> turns;
  for (int t = 0; t < 16; ++t)
    turns.push_back(axis_angle(8.0 * t, {0, 0, 1}) * axis_angle(25.0 * std::sin(t), {1, 0, 0}));
  PivotCase c = off_pivot_arm(turns);
  // Three frames whose upper bone sits 0.3 off (a wrong map there).
  for (int t : {3, 8, 13}) c.frames[t][1].translation += Eigen::Vector3d(0.3, -0.2, 0.1);
  JointPivotOptions plain;
  plain.reweighting_passes = 0;
  const double error_plain =
      (estimate_joint_pivots(c.arm.skeleton, c.frames, c.arm.mesh, plain).row(1) -
       Eigen::RowVector3d(0, 1, 0))
          .norm();
  const double error = (estimate_joint_pivots(c.arm.skeleton, c.frames, c.arm.mesh).row(1) -
                        Eigen::RowVector3d(0, 1, 0))
                           .norm();
  EXPECT_LT(error, 0.5 * error_plain) << error << " " << error_plain;
  EXPECT_LT(error, 0.03);
}

TEST(JointPivots, MovingRestJointsLeavesTheSkinnedSurfaceAlone) {
  std::vector<Eigen::Matrix3d> turns = {axis_angle(40, {0, 0, 1}), axis_angle(-30, {1, 1, 0})};
  PivotCase c = off_pivot_arm(turns);
  const auto region = bone_regions(c.arm.mesh.V, c.arm.skeleton, c.arm.vertex_joint);
  Rig rig = smooth_arm_rig(c.arm, region);
  std::vector<Vertices> before;
  for (const auto& g : c.frames) before.push_back(skin_vertices(rig, g));
  const Vertices moved = estimate_joint_pivots(c.arm.skeleton, c.frames, c.arm.mesh);
  std::vector<std::vector<RigidTransform>*> frames;
  for (auto& g : c.frames) frames.push_back(&g);
  move_rest_joints(rig.skeleton, frames, moved);
  EXPECT_EQ(rig.skeleton.positions(), moved);
  for (size_t t = 0; t < c.frames.size(); ++t)
    EXPECT_LT((skin_vertices(rig, c.frames[t]) - before[t]).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(JointPivots, AnEstimateOutsideTheSurfaceIsNotTaken) {
  std::vector<Eigen::Matrix3d> turns;
  for (int t = 0; t < 12; ++t)
    turns.push_back(axis_angle(8.0 * t, {0, 0, 1}) * axis_angle(25.0 * std::sin(t), {1, 0, 0}));
  PivotCase c = off_pivot_arm(turns);
  // The same motion about a pivot beside the thin arm (radius 0.15).
  const Eigen::Vector3d outside(0.4, 1.0, 0.0);
  for (size_t t = 0; t < turns.size(); ++t) {
    const Eigen::Vector3d p = c.arm.skeleton.joints[1].position;
    c.frames[t][1].translation = turns[t] * (p - outside) + outside;
    c.frames[t][2].translation = turns[t] * (c.arm.skeleton.joints[2].position - outside) + outside;
  }
  const Vertices moved = estimate_joint_pivots(c.arm.skeleton, c.frames, c.arm.mesh);
  EXPECT_EQ(moved.row(1), c.arm.skeleton.positions().row(1));
  // Without a surface to check against, the pivot is taken (up to the largest move).
  const Vertices free = estimate_joint_pivots(c.arm.skeleton, c.frames, Mesh{});
  EXPECT_GT((free.row(1) - c.arm.skeleton.positions().row(1)).norm(), 0.2);
}

// The extracted elbow sits 0.3 up the forearm from where the arm bends. The rig assembly
// moves it to the pivot, derives the weights again from the moved skeleton, and fits the
// articulated transforms turning whole subtrees: the rig reproduces the frames far better
// than bone-by-bone fits alone on the extracted skeleton's weights.
TEST(RigAssembly, AnOffPivotElbowMovesAndTheArticulatedFitReproducesTheFrames) {
  const Arm arm = make_arm();  // joints at y = 0, 1, 2
  const Rig truth = smooth_arm_rig(arm, bone_regions(arm.mesh.V, arm.skeleton, arm.vertex_joint));
  auto source = std::make_shared<SourceResult>();
  source->mesh = arm.mesh;
  source->skeleton = arm.skeleton;
  source->skeleton.joints[1].position = Eigen::Vector3d(0.0, 1.3, 0.0);
  source->vertex_joint = arm.vertex_joint;
  source->bone_region = bone_regions(source->mesh.V, source->skeleton, source->vertex_joint);
  source->weights = skin_weights_by_diffusion(source->mesh.V, source->mesh.F, source->bone_region,
                                              3, {.smoothing = 0.08});
  std::vector<std::shared_ptr<const FrameResult>> frames;
  std::vector<Vertices> truth_positions;
  for (int t = 0; t < 10; ++t) {
    const auto g = bent_arm_pose(
        arm, axis_angle(12.0 * t, {0, 0, 1}) * axis_angle(20.0 * std::sin(t), {1, 0, 0}));
    auto f = std::make_shared<FrameResult>();
    f->index = t;
    Mesh posed = arm.mesh;
    posed.V = skin_vertices(truth, g);
    f->aligned = posed.V;
    truth_positions.push_back(posed.V);
    f->mesh = std::make_shared<const Mesh>(std::move(posed));
    // Transferred joints: where the true motion carries the extracted joints.
    f->joints.resize(3, 3);
    for (int j = 0; j < 3; ++j) {
      const int bone = j == 1 ? 1 : j;
      f->joints.row(j) = (g[bone].rotation * (source->skeleton.joints[j].position -
                                              arm.skeleton.joints[bone].position) +
                          g[bone].translation)
                             .transpose();
    }
    f->global = bone_transforms(source->skeleton, source->mesh.V, f->aligned, source->bone_region,
                                f->joints);
    frames.push_back(f);
  }
  auto rig_error = [&](bool new_steps, Eigen::Vector3d* elbow) {
    JobOptions options;
    options.threads = 1;
    options.reweight_after_pivots = new_steps;
    options.refine.subtree_rotations = new_steps;
    options.skinning.smoothing = 0.08;  // as the source's weights above
    const Rig rig = assemble_rig(*source, frames, options);
    *elbow = rig.skeleton.joints[1].position;
    double squared = 0;
    long count = 0;
    for (size_t t = 0; t < frames.size(); ++t) {
      squared += (skin_vertices(rig, rig.frames[t].global) - truth_positions[t]).squaredNorm();
      count += truth_positions[t].rows();
    }
    return std::sqrt(squared / count);
  };
  Eigen::Vector3d elbow_before, elbow;
  const double before = rig_error(false, &elbow_before);
  const double now = rig_error(true, &elbow);
  EXPECT_LT((elbow - Eigen::Vector3d(0, 1, 0)).norm(), 0.1) << elbow.transpose();
  EXPECT_LT(now, 0.6 * before) << before << " " << now;
}

// A joint the articulated fit put outside moves towards its transferred position just
// far enough to be inside; inside joints, and joints whose transfer is outside too, stay.
TEST(JointsInside, OutsideJointsMoveInAlongTheWayToTheirTransfer) {
  const Mesh capsule = test::capsule(2.0, 0.3, 8, 24);  // axis along y, radius 0.3
  std::vector<RigidTransform> global(3);
  global[0].translation = Eigen::Vector3d(0.0, 0.5, 0.0);  // inside
  global[1].translation = Eigen::Vector3d(0.6, 1.0, 0.0);  // outside, transfer inside
  global[2].translation = Eigen::Vector3d(0.0, 1.0, 0.9);  // outside, transfer outside too
  Vertices transferred(3, 3);
  transferred << 0.05, 0.5, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.8;
  const int moved = pull_joints_inside(global, transferred, capsule);
  EXPECT_EQ(moved, 1);
  EXPECT_EQ(global[0].translation, Eigen::Vector3d(0.0, 0.5, 0.0));
  EXPECT_EQ(global[2].translation, Eigen::Vector3d(0.0, 1.0, 0.9));
  const Eigen::Vector3d p = global[1].translation;
  EXPECT_NEAR(p.y(), 1.0, 1e-12);
  EXPECT_NEAR(p.z(), 0.0, 1e-12);
  EXPECT_LT(p.x(), 0.3);  // inside the radius
  EXPECT_GT(p.x(), 0.2);  // but only just: it moved no further than needed
}

// With the hierarchy, a joint outside turns about its parent (with its child) until it is
// inside: bone lengths stay as the rig has them.
TEST(JointsInside, WithParentsAJointTurnsAboutItsParentKeepingBoneLengths) {
  const Mesh capsule = test::capsule(2.0, 0.3, 8, 24);  // axis along y, radius 0.3
  std::vector<RigidTransform> global(3);
  global[0].translation = Eigen::Vector3d(0.0, 0.5, 0.0);  // inside
  global[1].translation = Eigen::Vector3d(0.6, 1.0, 0.0);  // outside, transfer inside
  global[2].translation = Eigen::Vector3d(0.8, 1.2, 0.0);  // its child, outside too
  Vertices transferred(3, 3);
  transferred << 0.0, 0.5, 0.0, 0.0, 1.2, 0.0, 0.0, 1.5, 0.0;
  const std::vector<int> parents = {-1, 0, 1};
  const double bone1 = (global[1].translation - global[0].translation).norm();
  const double bone2 = (global[2].translation - global[1].translation).norm();
  // Joint 1 turns (carrying joint 2), then joint 2, still outside, turns about joint 1.
  EXPECT_EQ(pull_joints_inside(global, transferred, capsule, parents), 2);
  EXPECT_EQ(global[0].translation, Eigen::Vector3d(0.0, 0.5, 0.0));
  EXPECT_NEAR((global[1].translation - global[0].translation).norm(), bone1, 1e-9);
  EXPECT_NEAR((global[2].translation - global[1].translation).norm(), bone2, 1e-9);
  const Eigen::Vector3d p = global[1].translation;
  EXPECT_LT(std::hypot(p.x(), p.z()), 0.3);  // inside the radius
  EXPECT_GT(std::hypot(p.x(), p.z()), 0.2);  // turned no further than needed
  EXPECT_LT(std::hypot(global[2].translation.x(), global[2].translation.z()), 0.3)
      << "the child is inside too";
  EXPECT_NEAR(global[1].rotation.norm(), 1.0, 1e-12);
}

// A bone too long for the frame: no turn gets its joint inside, so the joint turns
// towards its transfer and the bone shortens just enough; the bone below keeps its length.
TEST(JointsInside, ABoneTooLongForTheFrameShortensJustEnough) {
  const Mesh capsule = test::capsule(2.0, 0.3, 8, 24);  // axis along y, radius 0.3
  std::vector<RigidTransform> global(3);
  global[0].translation = Eigen::Vector3d(0.0, 0.5, 0.0);
  global[1].translation = Eigen::Vector3d(0.6, 0.5, 0.0);  // 0.6 from its parent, sideways
  global[2].translation = Eigen::Vector3d(0.6, 0.7, 0.0);
  Vertices transferred(3, 3);
  transferred << 0.0, 0.5, 0.0, 0.1, 0.6, 0.0, 0.1, 0.8, 0.0;
  const std::vector<int> parents = {-1, 0, 1};
  const double bone2 = (global[2].translation - global[1].translation).norm();
  EXPECT_GE(pull_joints_inside(global, transferred, capsule, parents), 1);
  const Eigen::Vector3d p = global[1].translation;
  EXPECT_LT(std::hypot(p.x(), p.z()), 0.3);
  EXPECT_GT(std::hypot(p.x(), p.z()), 0.2);
  const double bone1 = (p - global[0].translation).norm();
  EXPECT_LT(bone1, 0.6);
  EXPECT_GT(bone1, 0.3) << "shortened no more than needed";
  EXPECT_NEAR((global[2].translation - p).norm(), bone2, 1e-9);

  // keep_lengths: only turns; no turn gets this joint inside, so nothing moves.
  std::vector<RigidTransform> kept(3);
  kept[0].translation = Eigen::Vector3d(0.0, 0.5, 0.0);
  kept[1].translation = Eigen::Vector3d(0.6, 0.5, 0.0);
  kept[2].translation = Eigen::Vector3d(0.6, 0.7, 0.0);
  EXPECT_EQ(pull_joints_inside(kept, transferred, capsule, parents, true), 0);
  EXPECT_EQ(kept[1].translation, Eigen::Vector3d(0.6, 0.5, 0.0));
}

}  // namespace
}  // namespace bsc

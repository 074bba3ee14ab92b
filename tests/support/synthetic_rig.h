#pragma once
// Synthetic rigs with known poses, for the exporters' tests: capsules skinned to joint
// trees, posed by forward kinematics with known local rotations (rig.h convention).
#include <Eigen/Geometry>
#include <functional>

#include "rig.h"

namespace bsc::test {

// Local rotation of joint j at frame k (about the joint, in the parent's bind frame).
using PoseFunction = std::function<Eigen::Quaterniond(int joint, int frame)>;

// G_j(k) = G_parent(k) * [R_j(k) | p_j - p_parent], root: [R_root(k) | p_root + root_offset(k)].
std::vector<RigidTransform> forward_kinematics(const Skeleton& skeleton,
                                               const PoseFunction& rotation,
                                               const Eigen::Vector3d& root_offset, int frame);

// Smooth deterministic pose: every joint swings about its own random axis (seeded) with
// amplitude `amplitude` radians, one period over the frames; the root also drifts.
PoseFunction swinging_pose(int joints, int frames, double amplitude, unsigned seed);

// One capsule per bone (parent -> child), plus a cap past every leaf; the vertices blend
// from the bone's joint to the child near the child, from the grandparent near the parent
// (up to three influences). `rings`/`segments` set each capsule's resolution.
Rig capsule_tree_rig(const Skeleton& skeleton, int frames, double fps, int rings = 4,
                     int segments = 8, unsigned seed = 1);

// A single capsule (length `length` along +y from the origin) on a straight chain of
// `joints` joints, Gaussian weights on the four nearest joints; posed by swinging_pose.
Rig capsule_chain_rig(int joints, int frames, double fps = 30, double length = 1.6);

// A zig-zag chain of `joints` joints (one capsule per bone).
Skeleton chain_skeleton(int joints, double bone_length = 0.3);
// A 3-D binary tree of `depth` levels (2^depth - 1 joints), branches shrinking by 0.8.
Skeleton binary_tree_skeleton(int depth, double trunk_length = 0.4);
// One joint at the origin with a capsule above it.
Rig single_bone_rig(int frames, double fps = 30);

// Max over vertices and frames of |skin_vertices(a) - skin_vertices(b)|.
double max_skinning_difference(const Rig& a, const Rig& b);

}  // namespace bsc::test

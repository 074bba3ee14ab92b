#pragma once
// The rig: what the pipeline hands to the exporters and the viewer.
//
// Bind pose: the source mesh with every joint's global transform a pure translation to
// its bind position p_j (so the inverse bind matrix of joint j is translate(-p_j)).
// Frame t: joint j has a global rigid transform G_j(t) = [R_j(t) | q_j(t)] that carries
// p_j to q_j(t) (the transferred joint position) and rotates the bone's surroundings by
// R_j(t). Linear blend skinning of source vertex v:
//   v(t) = sum_k w_k * (R_{j_k}(t) (v - p_{j_k}) + q_{j_k}(t)).
// Local transforms (parent-relative, what glTF animates) follow from the globals.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "mesh.h"
#include "skeleton.h"

namespace bsc {

constexpr int kMaxInfluences = 4;

// Up to four influences per vertex, weights non-negative and summing to one; unused
// slots have weight 0 (and joint 0).
struct SkinWeights {
  Eigen::Matrix<int, Eigen::Dynamic, kMaxInfluences> joints;
  Eigen::Matrix<double, Eigen::Dynamic, kMaxInfluences> weights;
  int num_vertices() const { return static_cast<int>(joints.rows()); }
};

struct RigidTransform {
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Vector3d apply(const Eigen::Vector3d& x) const { return rotation * x + translation; }
  RigidTransform inverse() const;
  RigidTransform operator*(const RigidTransform& other) const;  // this after other
};

struct RigFrame {
  std::string file;                    // the input frame's path
  std::vector<RigidTransform> global;  // G_j(t) per joint, as in the header comment
};

struct Rig {
  std::string source_file;
  Mesh bind_mesh;     // the source mesh, in the source file's vertex order
  Skeleton skeleton;  // bind positions p_j, names, parents
  SkinWeights weights;
  std::vector<RigFrame> frames;
  double fps = 30.0;
};

// Parent-relative transform of joint j in a frame, with the bind convention above:
// local_j = G_parent^{-1} * G_j (for the root, G_j itself).
std::vector<RigidTransform> local_transforms(const Skeleton& skeleton,
                                             const std::vector<RigidTransform>& global);

// Linear blend skinning of the bind mesh by one frame's global transforms.
Vertices skin_vertices(const Rig& rig, const std::vector<RigidTransform>& global);
// The same for bind positions, a skeleton and weights that are not (yet) a Rig.
Vertices skin_vertices(const Vertices& bind_V, const Skeleton& skeleton, const SkinWeights& weights,
                       const std::vector<RigidTransform>& global);

// Checks shapes and invariants (weights normalised, indices in range, one transform per
// joint per frame). Returns an empty string when valid.
std::string validate_rig(const Rig& rig);

}  // namespace bsc

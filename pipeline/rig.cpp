#include "rig.h"

#include <cmath>

namespace bsc {

RigidTransform RigidTransform::inverse() const {
  RigidTransform inv;
  inv.rotation = rotation.conjugate();
  inv.translation = -(inv.rotation * translation);
  return inv;
}

RigidTransform RigidTransform::operator*(const RigidTransform& other) const {
  RigidTransform t;
  t.rotation = (rotation * other.rotation).normalized();
  t.translation = rotation * other.translation + translation;
  return t;
}

std::vector<RigidTransform> local_transforms(const Skeleton& skeleton,
                                             const std::vector<RigidTransform>& global) {
  std::vector<RigidTransform> local(global.size());
  for (int j = 0; j < skeleton.size(); ++j) {
    const int p = skeleton.joints[j].parent;
    local[j] = p < 0 ? global[j] : global[p].inverse() * global[j];
  }
  return local;
}

Vertices skin_vertices(const Vertices& V, const Skeleton& skeleton, const SkinWeights& weights,
                       const std::vector<RigidTransform>& global) {
  Vertices out = Vertices::Zero(V.rows(), 3);
  std::vector<Eigen::Matrix3d> R(global.size());
  for (size_t j = 0; j < global.size(); ++j) R[j] = global[j].rotation.toRotationMatrix();
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    const Eigen::Vector3d v = V.row(i).transpose();
    for (int k = 0; k < kMaxInfluences; ++k) {
      const double w = weights.weights(i, k);
      if (w == 0) continue;
      const int j = weights.joints(i, k);
      sum += w * (R[j] * (v - skeleton.joints[j].position) + global[j].translation);
    }
    out.row(i) = sum.transpose();
  }
  return out;
}

Vertices skin_vertices(const Rig& rig, const std::vector<RigidTransform>& global) {
  return skin_vertices(rig.bind_mesh.V, rig.skeleton, rig.weights, global);
}

std::string validate_rig(const Rig& rig) {
  const int n = rig.bind_mesh.num_vertices();
  const int J = rig.skeleton.size();
  if (auto problem = validate_hierarchy(rig.skeleton.parents()); !problem.empty()) return problem;
  const int skeleton_joints = rig.skeleton.skeleton_size();
  for (int j = skeleton_joints; j < J; ++j) {
    const int p = rig.skeleton.joints[j].parent;
    if (!rig.skeleton.joints[j].helper)
      return "joint " + std::to_string(j) + " (a skeleton joint) comes after a helper bone";
    if (p < 0 || p >= skeleton_joints)
      return "helper bone " + std::to_string(j) + " does not hang below a skeleton joint";
  }
  if (rig.weights.num_vertices() != n) return "skin weights do not cover every bind-mesh vertex";
  for (int i = 0; i < n; ++i) {
    double sum = 0;
    for (int k = 0; k < kMaxInfluences; ++k) {
      const double w = rig.weights.weights(i, k);
      if (!(w >= 0)) return "vertex " + std::to_string(i) + " has a negative or NaN weight";
      if (rig.weights.joints(i, k) < 0 || rig.weights.joints(i, k) >= J)
        return "vertex " + std::to_string(i) + " refers to a joint out of range";
      sum += w;
    }
    if (std::abs(sum - 1.0) > 1e-6)
      return "vertex " + std::to_string(i) + " has weights that do not sum to 1";
  }
  for (size_t t = 0; t < rig.frames.size(); ++t)
    if (static_cast<int>(rig.frames[t].global.size()) != J)
      return "frame " + std::to_string(t) + " does not have one transform per joint";
  if (!(rig.fps > 0)) return "fps must be positive";
  return {};
}

}  // namespace bsc

#include "gltf_bones.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <set>

namespace bsc {
namespace {

// Vertices whose largest weight is on each joint (or on one of its helper bones).
std::vector<std::vector<int>> dominant_regions(const Rig& rig) {
  std::vector<std::vector<int>> region(rig.skeleton.size());
  const auto& W = rig.weights;
  for (int i = 0; i < W.num_vertices(); ++i) {
    int best = 0;
    for (int k = 1; k < kMaxInfluences; ++k)
      if (W.weights(i, k) > W.weights(i, best)) best = k;
    if (!(W.weights(i, best) > 0)) continue;
    // A helper bone's vertices belong to the skeleton joint it hangs below.
    const int j = W.joints(i, best);
    region[rig.skeleton.joints[j].helper ? rig.skeleton.joints[j].parent : j].push_back(i);
  }
  return region;
}

// Tip of a leaf joint: along the direction from the joint to the centre of the vertices it
// drives (or along the incoming bone when the joint sits in that centre), as far as those
// vertices reach.
Eigen::Vector3d leaf_end(const Rig& rig, int j, const std::vector<int>& region, double scale) {
  const Eigen::Vector3d p = rig.skeleton.joints[j].position;
  const int parent = rig.skeleton.joints[j].parent;
  const Eigen::Vector3d incoming = parent >= 0
                                       ? Eigen::Vector3d(p - rig.skeleton.joints[parent].position)
                                       : Eigen::Vector3d::Zero();
  const double tiny = 1e-9 * std::max(scale, 1e-12);

  Eigen::Vector3d direction = Eigen::Vector3d::Zero();
  if (!region.empty()) {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (int i : region) centre += rig.bind_mesh.V.row(i).transpose();
    centre /= static_cast<double>(region.size());
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
    for (int i : region) {
      const Eigen::Vector3d d = rig.bind_mesh.V.row(i).transpose() - centre;
      covariance += d * d.transpose();
    }
    covariance /= static_cast<double>(region.size());
    const double radius = std::sqrt(covariance.trace());
    if ((centre - p).norm() > 0.25 * radius && (centre - p).norm() > tiny) {
      direction = (centre - p).normalized();
    } else if (incoming.norm() > tiny) {
      direction = incoming.normalized();
    } else if (radius > tiny) {
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(covariance);
      direction = eig.eigenvectors().col(2);
      if (direction.y() < 0) direction = -direction;  // deterministic sign: up-ish
    }
  } else if (incoming.norm() > tiny) {
    direction = incoming.normalized();
  }
  if (direction.norm() < 0.5) direction = Eigen::Vector3d::UnitY();

  double length = 0;
  for (int i : region)
    length = std::max(length, (rig.bind_mesh.V.row(i).transpose() - p).dot(direction));
  // Too short to be drawn (Blender drops bones under 4 mm): fall back to the incoming
  // bone's length, or a tenth of the model.
  if (length < 1e-2 * scale)
    length = incoming.norm() > 1e-2 * scale ? incoming.norm() : 0.1 * scale;
  if (!(length > 0)) length = 1;
  return p + length * direction;
}

std::string unique_end_name(const std::string& joint_name, std::set<std::string>& used) {
  std::string name = joint_name + "_end";
  for (int k = 2; used.count(name); ++k) name = joint_name + "_end" + std::to_string(k);
  used.insert(name);
  return name;
}

}  // namespace

BoneLayout bone_layout(const Rig& rig) {
  const Skeleton& skeleton = rig.skeleton;
  const int J = skeleton.size();
  // Helper bones hang below skeleton joints but do not steer their bones: a skeleton
  // joint aims at its skeleton children only, and a helper keeps its parent's orientation
  // and gets no end.
  auto children = skeleton.children();
  for (auto& list : children)
    list.erase(
        std::remove_if(list.begin(), list.end(), [&](int c) { return skeleton.joints[c].helper; }),
        list.end());
  double scale = rig.bind_mesh.num_vertices() > 0 ? bounding_box(rig.bind_mesh.V).diagonal() : 0;
  if (!(scale > 0)) scale = J > 0 ? bounding_box(skeleton.positions()).diagonal() : 0;
  if (!(scale > 0)) scale = 1;
  const double tiny = 1e-9 * scale;

  BoneLayout layout;
  const auto region = dominant_regions(rig);
  std::set<std::string> used;
  for (const auto& joint : skeleton.joints) used.insert(joint.name);
  std::vector<int> end_of(J, -1);
  for (int j = 0; j < J; ++j) {
    if (!children[j].empty() || skeleton.joints[j].helper) continue;
    end_of[j] = static_cast<int>(layout.ends.size());
    layout.ends.push_back(
        {j, unique_end_name(skeleton.joints[j].name, used), leaf_end(rig, j, region[j], scale)});
  }

  layout.bind_rotation.assign(J, Eigen::Quaterniond::Identity());
  for (int j : skeleton.topological_order()) {
    const Eigen::Vector3d p = skeleton.joints[j].position;
    Eigen::Vector3d aim = Eigen::Vector3d::Zero();
    if (end_of[j] >= 0) {
      aim = layout.ends[end_of[j]].position - p;
    } else {
      Eigen::Vector3d longest = Eigen::Vector3d::Zero();
      for (int c : children[j]) {
        const Eigen::Vector3d offset = skeleton.joints[c].position - p;
        if (offset.norm() <= tiny) continue;
        aim += offset;
        if (offset.norm() > longest.norm()) longest = offset;
      }
      if (aim.norm() <= tiny * children[j].size()) aim = longest;
    }
    const int parent = skeleton.joints[j].parent;
    const Eigen::Quaterniond base =
        parent >= 0 ? layout.bind_rotation[parent] : Eigen::Quaterniond::Identity();
    if (aim.norm() <= tiny) {
      layout.bind_rotation[j] = base;
      continue;
    }
    const Eigen::Quaterniond turn =
        Eigen::Quaterniond::FromTwoVectors(base * Eigen::Vector3d::UnitY(), aim);
    layout.bind_rotation[j] = (turn * base).normalized();
  }
  return layout;
}

}  // namespace bsc

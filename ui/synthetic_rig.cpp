#include "synthetic_rig.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace bsc::viewer {

SyntheticRig make_synthetic_rig(const Mesh& mesh, int joints) {
  const int n = mesh.num_vertices();
  if (joints < 1 || n < joints)
    throw std::invalid_argument("synthetic rig: need at least one vertex per joint");
  const Vertices& V = mesh.V;
  // Farthest-point seeds, then a few Lloyd steps: clusters of similar extent.
  std::vector<int> seeds = {0};
  Eigen::VectorXd nearest = (V.rowwise() - V.row(0)).rowwise().squaredNorm();
  while (static_cast<int>(seeds.size()) < joints) {
    Eigen::Index far = 0;
    nearest.maxCoeff(&far);
    seeds.push_back(static_cast<int>(far));
    nearest = nearest.cwiseMin((V.rowwise() - V.row(far)).rowwise().squaredNorm());
  }
  Vertices centres(joints, 3);
  for (int j = 0; j < joints; ++j) centres.row(j) = V.row(seeds[j]);
  std::vector<int> owner(n, 0);
  for (int iteration = 0; iteration < 4; ++iteration) {
    for (int i = 0; i < n; ++i) {
      Eigen::Index best = 0;
      (centres.rowwise() - V.row(i)).rowwise().squaredNorm().minCoeff(&best);
      owner[i] = static_cast<int>(best);
    }
    Vertices sum = Vertices::Zero(joints, 3);
    std::vector<int> count(joints, 0);
    for (int i = 0; i < n; ++i) {
      sum.row(owner[i]) += V.row(i);
      ++count[owner[i]];
    }
    for (int j = 0; j < joints; ++j)
      if (count[j] > 0) centres.row(j) = sum.row(j) / count[j];
  }

  SyntheticRig rig;
  rig.skeleton.joints.resize(joints);
  // Root: the centre nearest the mesh's centroid; parents: Prim's spanning tree from it.
  Eigen::Index root = 0;
  (centres.rowwise() - V.colwise().mean()).rowwise().squaredNorm().minCoeff(&root);
  std::vector<double> reach(joints, std::numeric_limits<double>::infinity());
  std::vector<int> via(joints, -1);
  std::vector<bool> in_tree(joints, false);
  reach[root] = 0;
  for (int step = 0; step < joints; ++step) {
    int next = -1;
    for (int j = 0; j < joints; ++j)
      if (!in_tree[j] && (next < 0 || reach[j] < reach[next])) next = j;
    in_tree[next] = true;
    rig.skeleton.joints[next].parent = via[next];
    for (int j = 0; j < joints; ++j) {
      const double d = (centres.row(j) - centres.row(next)).squaredNorm();
      if (!in_tree[j] && d < reach[j]) {
        reach[j] = d;
        via[j] = next;
      }
    }
  }
  for (int j = 0; j < joints; ++j) {
    rig.skeleton.joints[j].name = "synthetic_" + std::to_string(j);
    rig.skeleton.joints[j].position = centres.row(j).transpose();
  }

  // Weights: inverse squared distance to the four nearest joints.
  const int k_used = std::min(joints, kMaxInfluences);
  rig.weights.joints = Eigen::Matrix<int, Eigen::Dynamic, kMaxInfluences>::Zero(n, kMaxInfluences);
  rig.weights.weights =
      Eigen::Matrix<double, Eigen::Dynamic, kMaxInfluences>::Zero(n, kMaxInfluences);
  std::vector<int> order(joints);
  for (int i = 0; i < n; ++i) {
    const Eigen::VectorXd d2 = (centres.rowwise() - V.row(i)).rowwise().squaredNorm();
    for (int j = 0; j < joints; ++j) order[j] = j;
    std::partial_sort(order.begin(), order.begin() + k_used, order.end(),
                      [&](int a, int b) { return d2[a] < d2[b]; });
    double sum = 0;
    for (int k = 0; k < k_used; ++k) {
      const double w = 1.0 / (d2[order[k]] + 1e-8);
      rig.weights.joints(i, k) = order[k];
      rig.weights.weights(i, k) = w;
      sum += w;
    }
    rig.weights.weights.row(i) /= sum;
  }
  return rig;
}

std::vector<RigidTransform> synthetic_pose(const Skeleton& skeleton, double time) {
  const int count = skeleton.size();
  std::vector<RigidTransform> global(count);
  for (int j : skeleton.topological_order()) {
    const Joint& joint = skeleton.joints[j];
    // Each joint swings about its own axis with its own phase, by up to 8 degrees.
    const double angle = 0.14 * std::sin(2.0 * time + 0.7 * j);
    const Eigen::Vector3d axis =
        Eigen::Vector3d(std::sin(1.3 * j), 1.0, std::cos(0.9 * j)).normalized();
    const Eigen::Quaterniond swing(Eigen::AngleAxisd(angle, axis));
    if (joint.parent < 0) {
      global[j].rotation = swing;
      global[j].translation = joint.position;
      continue;
    }
    // G_j = G_parent composed with a rotation about p_j, in rig.h's convention:
    // q_j = G_parent applied to p_j, R_j = R_parent * swing.
    const RigidTransform& parent = global[joint.parent];
    const Eigen::Vector3d parent_bind = skeleton.joints[joint.parent].position;
    global[j].rotation = (parent.rotation * swing).normalized();
    global[j].translation = parent.rotation * (joint.position - parent_bind) + parent.translation;
  }
  return global;
}

}  // namespace bsc::viewer

#include "helper_bones.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>

#include "procrustes.h"
#include "skinning.h"
#include "surface_targets.h"

namespace bsc {
namespace {

// Splits `members` into k groups of like residual motion (k-means on each vertex's residual
// over all frames; farthest-point seeds from the largest residual, so it is deterministic).
std::vector<std::vector<int>> split_by_residual(const std::vector<int>& members,
                                                const std::vector<Vertices>& residual, int k) {
  const int m = static_cast<int>(members.size()), T = static_cast<int>(residual.size());
  if (k <= 1 || m < 2 * k) return {members};
  Eigen::MatrixXd X(m, 3 * T);
  for (int r = 0; r < m; ++r)
    for (int t = 0; t < T; ++t) X.block<1, 3>(r, 3 * t) = residual[t].row(members[r]);
  std::vector<int> seeds;
  Eigen::Index first = 0;
  X.rowwise().squaredNorm().maxCoeff(&first);
  seeds.push_back(static_cast<int>(first));
  Eigen::VectorXd nearest = (X.rowwise() - X.row(first)).rowwise().squaredNorm();
  while (static_cast<int>(seeds.size()) < k) {
    Eigen::Index next = 0;
    nearest.maxCoeff(&next);
    seeds.push_back(static_cast<int>(next));
    nearest = nearest.cwiseMin((X.rowwise() - X.row(next)).rowwise().squaredNorm());
  }
  Eigen::MatrixXd C(k, 3 * T);
  for (int c = 0; c < k; ++c) C.row(c) = X.row(seeds[c]);
  std::vector<int> label(m, 0);
  for (int iteration = 0; iteration < 20; ++iteration) {
    bool changed = false;
    for (int r = 0; r < m; ++r) {
      Eigen::Index best = 0;
      (C.rowwise() - X.row(r)).rowwise().squaredNorm().minCoeff(&best);
      if (best != label[r]) changed = true, label[r] = static_cast<int>(best);
    }
    if (!changed && iteration > 0) break;
    C.setZero();
    Eigen::VectorXd count = Eigen::VectorXd::Zero(k);
    for (int r = 0; r < m; ++r) C.row(label[r]) += X.row(r), count[label[r]] += 1;
    for (int c = 0; c < k; ++c)
      if (count[c] > 0) C.row(c) /= count[c];
  }
  std::vector<std::vector<int>> groups(k);
  for (int r = 0; r < m; ++r) groups[label[r]].push_back(members[r]);
  groups.erase(
      std::remove_if(groups.begin(), groups.end(), [](const auto& g) { return g.size() < 3; }),
      groups.end());
  return groups;
}

// Rigid transform [R | q] about `pivot` carrying bind points a onto b, weighted.
RigidTransform fit_rigid(const std::vector<Eigen::Vector3d>& a,
                         const std::vector<Eigen::Vector3d>& b, const std::vector<double>& w,
                         const Eigen::Vector3d& pivot) {
  Eigen::Vector3d ca = Eigen::Vector3d::Zero(), cb = Eigen::Vector3d::Zero();
  double total = 0;
  for (size_t i = 0; i < a.size(); ++i) ca += w[i] * a[i], cb += w[i] * b[i], total += w[i];
  RigidTransform g;
  if (!(total > 0)) return g;
  ca /= total;
  cb /= total;
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < a.size(); ++i) H += w[i] * (a[i] - ca) * (b[i] - cb).transpose();
  const Eigen::Matrix3d R = rotation_from_covariance(H);
  g.rotation = Eigen::Quaterniond(R).normalized();
  g.translation = cb + R * (pivot - ca);
  return g;
}

}  // namespace

std::vector<double> add_helper_bones(const Vertices& V, Skeleton& skeleton, SkinWeights& weights,
                                     std::vector<RigFitFrame>& frames,
                                     const HelperBoneOptions& options, const CancelToken* cancel) {
  const int n = static_cast<int>(V.rows()), T = static_cast<int>(frames.size());
  const int J0 = skeleton.size();
  std::vector<double> history;
  if (T == 0 || n == 0) return history;
  std::vector<Vertices> skinned(T), residual(T);
  parallel_for(T, options.threads, [&](int t) {
    skinned[t] = skin_vertices(V, skeleton, weights, frames[t].global);
    residual[t] = frames[t].targets - skinned[t];
  });
  history.push_back(rmse_to_targets(skinned, frames));

  // Regions by main influence; helpers for the large ones, grouped by residual motion.
  std::vector<std::vector<int>> region(J0);
  for (int i = 0; i < n; ++i) {
    int main = 0;
    for (int k = 1; k < kMaxInfluences; ++k)
      if (weights.weights(i, k) > weights.weights(i, main)) main = k;
    region[weights.joints(i, main)].push_back(i);
  }
  const int min_size = std::max(10, static_cast<int>(std::ceil(options.min_region_share * n)));
  std::vector<std::vector<int>> helpers_of(J0);  // skeleton joint -> its helpers
  std::vector<std::vector<int>> serves;          // helper -> the vertices it starts with
  for (int j = 0; j < J0; ++j) {
    if (skeleton.joints[j].helper) continue;
    if (static_cast<int>(region[j].size()) < min_size) continue;
    for (auto& group : split_by_residual(region[j], residual, options.per_region)) {
      Joint helper;
      helper.name = skeleton.joints[j].name + "_helper_" + std::to_string(helpers_of[j].size());
      helper.parent = j;
      helper.helper = true;
      Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
      for (int i : group) centroid += V.row(i).transpose();
      helper.position = centroid / static_cast<double>(group.size());
      helpers_of[j].push_back(skeleton.size());
      skeleton.joints.push_back(helper);
      serves.push_back(std::move(group));
    }
  }
  const int H = static_cast<int>(serves.size());
  if (H == 0) return history;
  const int J = skeleton.size();
  // First transforms: each helper as the best rigid motion of the vertices it serves.
  parallel_for(T, options.threads, [&](int t) {
    frames[t].global.resize(J);
    for (int h = 0; h < H; ++h) {
      const auto& group = serves[h];
      std::vector<Eigen::Vector3d> a, b;
      for (int i : group)
        a.push_back(V.row(i).transpose()), b.push_back(frames[t].targets.row(i).transpose());
      frames[t].global[J0 + h] =
          fit_rigid(a, b, std::vector<double>(group.size(), 1.0), skeleton.joints[J0 + h].position);
    }
  });

  const SkinWeights articulated = weights;
  const double body_length = rms_radius(V);
  SurfaceTargets surface_targets =
      surface_targets_of(frames, principal_box_diagonal(V), options.surface, options.threads);
  std::vector<Vertices> fit_targets(T);
  for (int iteration = 0; iteration < options.iterations; ++iteration) {
    if (cancel) cancel->throw_if_cancelled();
    // (Before the first weight fit the helpers carry no weight: `skinned` is still the
    // articulated rig's.)
    parallel_for(T, options.threads,
                 [&](int t) { fit_targets[t] = surface_targets.targets(t, skinned[t]); });
    // Weights: per vertex, its articulated influences and the helpers of their regions.
    std::vector<std::vector<Eigen::Matrix3d>> R(T, std::vector<Eigen::Matrix3d>(J));
    for (int t = 0; t < T; ++t)
      for (int j = 0; j < J; ++j) R[t][j] = frames[t].global[j].rotation.toRotationMatrix();
    parallel_for(n, options.threads, [&](int i) {
      std::vector<int> cand;
      for (int k = 0; k < kMaxInfluences; ++k)
        if (articulated.weights(i, k) > 0) {
          const int j = articulated.joints(i, k);
          cand.push_back(j);
          for (int h : helpers_of[j]) cand.push_back(h);
        }
      std::sort(cand.begin(), cand.end());
      cand.erase(std::unique(cand.begin(), cand.end()), cand.end());
      if (cand.size() <= 1) return;
      const Eigen::VectorXd x = fit_vertex_weights(V, i, skeleton, cand, frames, R, fit_targets, {},
                                                   articulated, options.weight_prior, body_length);
      set_largest_influences(weights, i, cand, x);
    });
    if (cancel) cancel->throw_if_cancelled();

    // Helper transforms, one helper at a time, each fitted to what the other bones leave.
    std::vector<std::vector<std::pair<int, double>>> users(H);  // helper -> (vertex, weight)
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < kMaxInfluences; ++k)
        if (weights.weights(i, k) > 0 && weights.joints(i, k) >= J0)
          users[weights.joints(i, k) - J0].emplace_back(i, weights.weights(i, k));
    parallel_for(T, options.threads, [&](int t) {
      Vertices current = skin_vertices(V, skeleton, weights, frames[t].global);
      auto& g = frames[t].global;
      for (int h = 0; h < H; ++h) {
        if (users[h].size() < 3) continue;
        const int j = J0 + h;
        const Eigen::Matrix3d Rh = g[j].rotation.toRotationMatrix();
        std::vector<Eigen::Vector3d> a, b;
        std::vector<double> w;
        for (const auto& [i, wi] : users[h]) {
          const Eigen::Vector3d ai = V.row(i).transpose() - skeleton.joints[j].position;
          const Eigen::Vector3d own = wi * (Rh * ai + g[j].translation);
          const Eigen::Vector3d rest = current.row(i).transpose() - own;
          a.push_back(V.row(i).transpose());
          b.push_back((fit_targets[t].row(i).transpose() - rest) / wi);
          w.push_back(wi * wi);
        }
        const RigidTransform updated = fit_rigid(a, b, w, skeleton.joints[j].position);
        const Eigen::Matrix3d Ru = updated.rotation.toRotationMatrix();
        for (const auto& [i, wi] : users[h]) {
          const Eigen::Vector3d ai = V.row(i).transpose() - skeleton.joints[j].position;
          current.row(i) +=
              (wi * (Ru * ai + updated.translation - (Rh * ai + g[j].translation))).transpose();
        }
        g[j] = updated;
      }
      skinned[t] = current;
    });
    history.push_back(rmse_to_targets(skinned, frames));
  }
  return history;
}

}  // namespace bsc

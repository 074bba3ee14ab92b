#include "transfer.h"

#include <algorithm>
#include <numeric>

#include "median.h"
#include "procrustes.h"

namespace bsc {

namespace {

// Rows of `points` that are not outliers: within `outlier_factor` x the median distance
// of the coordinate-wise median (all rows for few points or factor <= 0).
std::vector<int> robust_inliers(const Vertices& points, double outlier_factor) {
  const Eigen::Index n = points.rows();
  std::vector<int> all(n);
  std::iota(all.begin(), all.end(), 0);
  if (n < 4 || outlier_factor <= 0) return all;
  Eigen::Vector3d median;
  std::vector<double> column(n);
  for (int k = 0; k < 3; ++k) {
    for (Eigen::Index i = 0; i < n; ++i) column[i] = points(i, k);
    median[k] = median_of(column);
  }
  std::vector<double> distance(n);
  for (Eigen::Index i = 0; i < n; ++i) distance[i] = (points.row(i).transpose() - median).norm();
  const double limit = outlier_factor * std::max(median_of(distance), 1e-12);
  std::vector<int> inliers;
  for (Eigen::Index i = 0; i < n; ++i)
    if (distance[i] <= limit) inliers.push_back(static_cast<int>(i));
  return inliers.empty() ? all : inliers;
}

Vertices rows_of(const Vertices& points, const std::vector<int>& rows) {
  Vertices out(rows.size(), 3);
  for (size_t k = 0; k < rows.size(); ++k) out.row(k) = points.row(rows[k]);
  return out;
}

}  // namespace

Eigen::Vector3d robust_centroid(const Vertices& points, double outlier_factor) {
  if (points.rows() == 0) return Eigen::Vector3d::Zero();
  return rows_of(points, robust_inliers(points, outlier_factor)).colwise().mean().transpose();
}

std::vector<std::vector<int>> joint_groups(const Skeleton& skeleton, const Vertices& source_V,
                                           const std::vector<int>& vertex_joint,
                                           const TransferOptions& options) {
  const int J = skeleton.size();
  std::vector<std::vector<int>> groups(J);
  for (size_t i = 0; i < vertex_joint.size(); ++i)
    if (vertex_joint[i] >= 0 && vertex_joint[i] < J)
      groups[vertex_joint[i]].push_back(static_cast<int>(i));
  const int n = static_cast<int>(source_V.rows());
  for (int j = 0; j < J; ++j) {
    if (static_cast<int>(groups[j].size()) >= options.min_group_size || n == 0) continue;
    std::vector<int> order(n);
    std::iota(order.begin(), order.end(), 0);
    const Eigen::RowVector3d p = skeleton.joints[j].position.transpose();
    const int take = std::min(n, options.min_group_size);
    std::partial_sort(order.begin(), order.begin() + take, order.end(), [&](int a, int b) {
      return (source_V.row(a) - p).squaredNorm() < (source_V.row(b) - p).squaredNorm();
    });
    for (int k = 0; k < take; ++k)
      if (std::find(groups[j].begin(), groups[j].end(), order[k]) == groups[j].end())
        groups[j].push_back(order[k]);
  }
  return groups;
}

Vertices transfer_joints(const std::vector<std::vector<int>>& groups, const std::vector<int>& map,
                         const Vertices& target_V, const TransferOptions& options) {
  Vertices joints(groups.size(), 3);
  for (size_t j = 0; j < groups.size(); ++j) {
    Vertices mapped(groups[j].size(), 3);
    Eigen::Index count = 0;
    for (int v : groups[j]) {
      if (v < 0 || v >= static_cast<int>(map.size()) || map[v] < 0) continue;
      mapped.row(count++) = target_V.row(map[v]);
    }
    mapped.conservativeResize(count, 3);
    joints.row(j) = robust_centroid(mapped, options.outlier_factor).transpose();
  }
  return joints;
}

Vertices transfer_joints(const Skeleton& skeleton, const Vertices& source_V,
                         const std::vector<std::vector<int>>& groups, const std::vector<int>& map,
                         const Vertices& target_V, const TransferOptions& options) {
  Vertices joints(groups.size(), 3);
  for (size_t j = 0; j < groups.size(); ++j) {
    std::vector<int> sources, targets;
    for (int v : groups[j]) {
      if (v < 0 || v >= static_cast<int>(map.size()) || map[v] < 0) continue;
      sources.push_back(v);
      targets.push_back(map[v]);
    }
    if (sources.empty()) {
      joints.row(j).setZero();
      continue;
    }
    const Vertices mapped = rows_of(target_V, targets);
    const std::vector<int> inliers = robust_inliers(mapped, options.outlier_factor);
    std::vector<int> inlier_sources(inliers.size());
    for (size_t k = 0; k < inliers.size(); ++k) inlier_sources[k] = sources[inliers[k]];
    const Vertices A = rows_of(source_V, inlier_sources), B = rows_of(mapped, inliers);
    const Eigen::Vector3d a = A.colwise().mean().transpose(), b = B.colwise().mean().transpose();
    const Eigen::Vector3d offset = skeleton.joints[j].position - a;
    const Eigen::Matrix3d R = best_rotation(A, B, a, b);
    joints.row(j) = (b + R * offset).transpose();
  }
  return joints;
}

}  // namespace bsc

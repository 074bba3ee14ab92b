#include "transfer.h"

#include <algorithm>
#include <numeric>

namespace bsc {

Eigen::Vector3d robust_centroid(const Vertices& points, double outlier_factor) {
  const Eigen::Index n = points.rows();
  if (n == 0) return Eigen::Vector3d::Zero();
  Eigen::Vector3d mean = points.colwise().mean().transpose();
  if (n < 4 || outlier_factor <= 0) return mean;
  // Coordinate-wise median as a robust anchor, then the mean of the inliers around it.
  Eigen::Vector3d median;
  std::vector<double> column(n);
  for (int k = 0; k < 3; ++k) {
    for (Eigen::Index i = 0; i < n; ++i) column[i] = points(i, k);
    std::nth_element(column.begin(), column.begin() + n / 2, column.end());
    median[k] = column[n / 2];
  }
  std::vector<double> distance(n);
  for (Eigen::Index i = 0; i < n; ++i) distance[i] = (points.row(i).transpose() - median).norm();
  std::vector<double> sorted = distance;
  std::nth_element(sorted.begin(), sorted.begin() + n / 2, sorted.end());
  const double limit = outlier_factor * std::max(sorted[n / 2], 1e-12);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int count = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (distance[i] > limit) continue;
    sum += points.row(i).transpose();
    ++count;
  }
  return count ? Eigen::Vector3d(sum / count) : mean;
}

std::vector<std::vector<int>> joint_groups(const Skeleton& skeleton, const Vertices& source_V,
                                           const std::vector<int>& vertex_joint,
                                           const TransferOptions& options) {
  const int J = skeleton.size();
  std::vector<std::vector<int>> groups(J);
  for (size_t i = 0; i < vertex_joint.size(); ++i)
    if (vertex_joint[i] >= 0 && vertex_joint[i] < J) groups[vertex_joint[i]].push_back(static_cast<int>(i));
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
      if (std::find(groups[j].begin(), groups[j].end(), order[k]) == groups[j].end()) groups[j].push_back(order[k]);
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

}  // namespace bsc

#include "metrics.h"

#include <algorithm>
#include <cmath>

#include "procrustes.h"

namespace bsc {

BoneLengthStats bone_length_variation(const std::vector<int>& parents, const std::vector<Vertices>& frames) {
  BoneLengthStats stats;
  const int J = static_cast<int>(parents.size());
  for (int j = 0; j < J; ++j) {
    if (parents[j] < 0) continue;
    double sum = 0, sum2 = 0;
    int n = 0;
    for (const auto& P : frames) {
      if (P.rows() != J) continue;
      const double len = (P.row(j) - P.row(parents[j])).norm();
      sum += len;
      sum2 += len * len;
      ++n;
    }
    if (n == 0) continue;
    const double mean = sum / n;
    const double var = std::max(0.0, sum2 / n - mean * mean);
    stats.cv.push_back(mean > 0 ? std::sqrt(var) / mean : 0.0);
  }
  if (!stats.cv.empty()) {
    for (double c : stats.cv) stats.mean_cv += c;
    stats.mean_cv /= static_cast<double>(stats.cv.size());
    stats.max_cv = *std::max_element(stats.cv.begin(), stats.cv.end());
  }
  return stats;
}

double skinning_rmse(const std::vector<Vertices>& skinned, const std::vector<Vertices>& truth, double diagonal) {
  double sum = 0;
  long count = 0;
  for (size_t t = 0; t < std::min(skinned.size(), truth.size()); ++t) {
    if (skinned[t].rows() != truth[t].rows()) continue;
    sum += (skinned[t] - truth[t]).squaredNorm();
    count += skinned[t].rows();
  }
  return count ? std::sqrt(sum / count) / diagonal : 0.0;
}

double mean_joint_error(const std::vector<Vertices>& joints, const std::vector<Vertices>& truth, double height) {
  double sum = 0;
  long count = 0;
  for (size_t t = 0; t < std::min(joints.size(), truth.size()); ++t) {
    const Eigen::Index J = std::min(joints[t].rows(), truth[t].rows());
    for (Eigen::Index j = 0; j < J; ++j) {
      sum += (joints[t].row(j) - truth[t].row(j)).norm();
      ++count;
    }
  }
  return count ? sum / count / height : 0.0;
}

std::vector<int> skinning_regions(const Skeleton& skeleton, const SkinWeights& weights) {
  std::vector<int> region(weights.num_vertices(), 0);
  for (int i = 0; i < weights.num_vertices(); ++i) {
    int slot = 0;
    weights.weights.row(i).maxCoeff(&slot);
    int j = weights.joints(i, slot);
    // A helper's parent chain ends at a joint of the skeleton (helpers hang off its joints).
    while (j >= 0 && j < skeleton.size() && skeleton.joints[j].helper)
      j = skeleton.joints[j].parent;
    region[i] = std::max(j, 0);
  }
  return region;
}

void add_region_skinning_error(const Vertices& skinned, const Mesh& truth,
                               const std::vector<int>& region,
                               std::vector<RegionSkinningError>& regions) {
  const auto normals = vertex_normals(truth.V, truth.F);
  std::vector<std::vector<int>> members(regions.size());
  for (Eigen::Index i = 0; i < skinned.rows(); ++i) {
    const int r = region[i];
    members[r].push_back(static_cast<int>(i));
    const Eigen::Vector3d e = (skinned.row(i) - truth.V.row(i)).transpose();
    const double along = e.dot(normals.row(i).transpose());
    regions[r].normal += along * along;
    regions[r].tangential += std::max(0.0, e.squaredNorm() - along * along);
    ++regions[r].samples;
  }
  for (size_t r = 0; r < regions.size(); ++r) {
    const auto& m = members[r];
    if (m.empty()) continue;
    Eigen::Matrix<double, Eigen::Dynamic, 3> A(m.size(), 3), B(m.size(), 3);
    for (size_t k = 0; k < m.size(); ++k) {
      A.row(k) = skinned.row(m[k]);
      B.row(k) = truth.V.row(m[k]);
    }
    Eigen::Vector3d a_centroid, b_centroid;
    const Eigen::Matrix3d R = best_rotation_about_centroids(A, B, {}, &a_centroid, &b_centroid);
    for (size_t k = 0; k < m.size(); ++k)
      regions[r].after_rigid_fit +=
          (R * (A.row(k).transpose() - a_centroid) + b_centroid - B.row(k).transpose())
              .squaredNorm();
  }
}

}  // namespace bsc

#include "metrics.h"

#include <algorithm>
#include <cmath>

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

}  // namespace bsc

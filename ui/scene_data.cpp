#include "scene_data.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace bsc::viewer {

std::vector<float> flat_positions(const Vertices& V) {
  std::vector<float> out(3 * static_cast<size_t>(V.rows()));
  for (Eigen::Index i = 0; i < V.rows(); ++i)
    for (int k = 0; k < 3; ++k) out[3 * i + k] = static_cast<float>(V(i, k));
  return out;
}

std::vector<uint32_t> flat_triangles(const Faces& F) {
  std::vector<uint32_t> out(3 * static_cast<size_t>(F.rows()));
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) out[3 * f + k] = static_cast<uint32_t>(F(f, k));
  return out;
}

std::vector<glm::vec3> points_of(const Vertices& P) {
  std::vector<glm::vec3> out(P.rows());
  for (Eigen::Index i = 0; i < P.rows(); ++i) out[i] = glm::vec3(P(i, 0), P(i, 1), P(i, 2));
  return out;
}

void skin_arrays(const SkinWeights& weights, std::vector<int32_t>& joints,
                 std::vector<float>& values) {
  const int n = weights.num_vertices();
  joints.assign(4 * static_cast<size_t>(n), 0);
  values.assign(4 * static_cast<size_t>(n), 0.0f);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < kMaxInfluences; ++k) {
      joints[4 * i + k] = weights.joints(i, k);
      values[4 * i + k] = static_cast<float>(weights.weights(i, k));
    }
}

std::vector<glm::mat4> skinning_matrices(const Skeleton& skeleton,
                                         const std::vector<RigidTransform>& global) {
  const size_t n = std::min(global.size(), static_cast<size_t>(skeleton.size()));
  std::vector<glm::mat4> out(n, glm::mat4(1.0f));
  for (size_t j = 0; j < n; ++j) {
    const Eigen::Matrix3d r = global[j].rotation.normalized().toRotationMatrix();
    const Eigen::Vector3d t = global[j].translation - r * skeleton.joints[j].position;
    for (int c = 0; c < 3; ++c)
      for (int row = 0; row < 3; ++row) out[j][c][row] = static_cast<float>(r(row, c));
    for (int row = 0; row < 3; ++row) out[j][3][row] = static_cast<float>(t(row));
  }
  return out;
}

std::vector<glm::vec3> posed_joints(const std::vector<RigidTransform>& global) {
  std::vector<glm::vec3> out;
  out.reserve(global.size());
  for (const auto& g : global)
    out.emplace_back(g.translation.x(), g.translation.y(), g.translation.z());
  return out;
}

Eigen::Vector3d skin_vertex(const Eigen::Vector3d& v, int vertex, const SkinWeights& weights,
                            const Skeleton& skeleton, const std::vector<RigidTransform>& global) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int k = 0; k < kMaxInfluences; ++k) {
    const double w = weights.weights(vertex, k);
    if (w == 0) continue;
    const int j = weights.joints(vertex, k);
    sum += w * (global[j].rotation * (v - skeleton.joints[j].position) + global[j].translation);
  }
  return sum;
}

bool can_skin(const Skeleton& skeleton, const SkinWeights& weights, int vertices,
              const std::vector<RigidTransform>& global) {
  if (skeleton.size() == 0 || weights.num_vertices() != vertices) return false;
  if (static_cast<int>(global.size()) != skeleton.size()) return false;
  const int max_joint = weights.joints.size() > 0 ? weights.joints.maxCoeff() : 0;
  const int min_joint = weights.joints.size() > 0 ? weights.joints.minCoeff() : 0;
  return min_joint >= 0 && max_joint < skeleton.size();
}

std::vector<float> position_colors(const Vertices& V) {
  std::vector<float> out(3 * static_cast<size_t>(V.rows()), 0.5f);
  if (V.rows() == 0) return out;
  const Eigen::RowVector3d lo = V.colwise().minCoeff(), hi = V.colwise().maxCoeff();
  const Eigen::RowVector3d span = (hi - lo).cwiseMax(1e-12);
  for (Eigen::Index i = 0; i < V.rows(); ++i)
    for (int k = 0; k < 3; ++k)
      out[3 * i + k] = static_cast<float>(0.1 + 0.85 * (V(i, k) - lo(k)) / span(k));
  return out;
}

std::vector<float> transfer_colors(const std::vector<float>& source_colors,
                                   const std::vector<int>& map, int target_vertices,
                                   const glm::vec3& unmapped) {
  std::vector<float> sum(3 * static_cast<size_t>(target_vertices), 0.0f);
  std::vector<int> count(target_vertices, 0);
  const size_t sources = std::min(map.size(), source_colors.size() / 3);
  for (size_t s = 0; s < sources; ++s) {
    const int t = map[s];
    if (t < 0 || t >= target_vertices) continue;
    for (int k = 0; k < 3; ++k) sum[3 * t + k] += source_colors[3 * s + k];
    ++count[t];
  }
  for (int t = 0; t < target_vertices; ++t)
    for (int k = 0; k < 3; ++k)
      sum[3 * t + k] = count[t] > 0 ? sum[3 * t + k] / static_cast<float>(count[t]) : unmapped[k];
  return sum;
}

std::pair<float, float> field_range(const Eigen::VectorXf& values) {
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;
  for (Eigen::Index i = 0; i < values.size(); ++i)
    if (std::isfinite(values[i])) {
      lo = std::min(lo, values[i]);
      hi = std::max(hi, values[i]);
    }
  if (!(lo <= hi)) return {0.0f, 1.0f};
  if (lo == hi) return {lo - 0.5f, hi + 0.5f};
  return {lo, hi};
}

}  // namespace bsc::viewer

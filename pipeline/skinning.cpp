#include "skinning.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "cholesky.h"
#include "errors.h"
#include "laplacian.h"

namespace bsc {
namespace {

double point_segment_distance2(const Eigen::Vector3d& x, const Eigen::Vector3d& a,
                               const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((x - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - x).squaredNorm();
}

struct Segment {
  int owner;
  Eigen::Vector3d a, b;
};

}  // namespace

std::vector<int> bone_regions(const Vertices& V, const Skeleton& skeleton,
                              const std::vector<int>& vertex_joint) {
  const int J = skeleton.size();
  const auto children = skeleton.children();
  // Segments touching each joint: its outgoing bones and its incoming bone.
  std::vector<Segment> segments;
  std::vector<std::vector<int>> touching(J);
  for (int j = 0; j < J; ++j) {
    const Eigen::Vector3d pj = skeleton.joints[j].position;
    if (children[j].empty()) {
      // A leaf owns the region past its end: a short segment continuing its bone.
      const int p = skeleton.joints[j].parent;
      Eigen::Vector3d dir =
          p >= 0 ? Eigen::Vector3d(pj - skeleton.joints[p].position) : Eigen::Vector3d::Zero();
      segments.push_back({j, pj, pj + 0.25 * dir});
      touching[j].push_back(static_cast<int>(segments.size()) - 1);
      continue;
    }
    for (int c : children[j]) {
      segments.push_back({j, pj, skeleton.joints[c].position});
      const int s = static_cast<int>(segments.size()) - 1;
      touching[j].push_back(s);
      touching[c].push_back(s);
    }
  }
  std::vector<int> region(V.rows(), 0);
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    const Eigen::Vector3d x = V.row(i).transpose();
    double best = std::numeric_limits<double>::infinity();
    auto consider = [&](int s) {
      const double d = point_segment_distance2(x, segments[s].a, segments[s].b);
      if (d < best) {
        best = d;
        region[i] = segments[s].owner;
      }
    };
    const int g = i < static_cast<Eigen::Index>(vertex_joint.size()) ? vertex_joint[i] : -1;
    if (g >= 0 && g < J) {
      for (int s : touching[g]) consider(s);
    } else {
      for (size_t s = 0; s < segments.size(); ++s) consider(static_cast<int>(s));
    }
  }
  return region;
}

SkinWeights top_influences(const Eigen::MatrixXd& dense, double min_relative_weight) {
  const Eigen::Index n = dense.rows(), J = dense.cols();
  SkinWeights w;
  w.joints = Eigen::Matrix<int, Eigen::Dynamic, kMaxInfluences>::Zero(n, kMaxInfluences);
  w.weights = Eigen::Matrix<double, Eigen::Dynamic, kMaxInfluences>::Zero(n, kMaxInfluences);
  std::vector<int> order(J);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < J; ++j) order[j] = static_cast<int>(j);
    const int take = static_cast<int>(std::min<Eigen::Index>(kMaxInfluences, J));
    std::partial_sort(order.begin(), order.begin() + take, order.end(),
                      [&](int a, int b) { return dense(i, a) > dense(i, b); });
    const double top = std::max(dense(i, order[0]), 0.0);
    double sum = 0;
    for (int k = 0; k < take; ++k) {
      const double value = dense(i, order[k]);
      if (!(value > 0) || value < min_relative_weight * top) continue;
      w.joints(i, k) = order[k];
      w.weights(i, k) = value;
      sum += value;
    }
    if (sum > 0) {
      w.weights.row(i) /= sum;
    } else {
      w.joints(i, 0) = order[0];
      w.weights(i, 0) = 1.0;
    }
  }
  return w;
}

bool set_largest_influences(SkinWeights& weights, int vertex, const std::vector<int>& joints,
                            const Eigen::VectorXd& values) {
  const int c = static_cast<int>(joints.size());
  std::vector<int> idx(c);
  for (int m = 0; m < c; ++m) idx[m] = m;
  std::sort(idx.begin(), idx.end(), [&](int p, int q) { return values[p] > values[q]; });
  double total = 0;
  for (int k = 0; k < std::min(c, kMaxInfluences); ++k) total += values[idx[k]];
  if (!(total > 0)) return false;
  weights.joints.row(vertex).setZero();
  weights.weights.row(vertex).setZero();
  for (int k = 0; k < std::min(c, kMaxInfluences); ++k) {
    weights.joints(vertex, k) = joints[idx[k]];
    weights.weights(vertex, k) = values[idx[k]] / total;
  }
  return true;
}

Eigen::MatrixXd dense_weights(const SkinWeights& weights, int num_joints) {
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(weights.num_vertices(), num_joints);
  for (int i = 0; i < weights.num_vertices(); ++i)
    for (int k = 0; k < kMaxInfluences; ++k)
      dense(i, weights.joints(i, k)) += weights.weights(i, k);
  return dense;
}

SkinWeights skin_weights_by_diffusion(const Vertices& V, const Faces& F,
                                      const std::vector<int>& region, int num_joints,
                                      const SkinningOptions& options) {
  const Eigen::Index n = V.rows();
  Eigen::MatrixXd onehot = Eigen::MatrixXd::Zero(n, num_joints);
  for (Eigen::Index i = 0; i < n; ++i) onehot(i, region[i]) = 1.0;
  if (options.smoothing <= 0 || F.rows() == 0) return top_influences(onehot);
  // Implicit heat step (M + t L) W = M H with t = sigma^2 / 2, sigma the blend length.
  const SparseMatrix L = cotangent_laplacian(V, F);
  const Eigen::VectorXd mass = lumped_mass(V, F);
  const double sigma = options.smoothing * std::sqrt(mass.sum());
  const SparseMatrix A = diagonal_matrix(mass) + (0.5 * sigma * sigma) * L;
  SparseCholesky solver(A);
  if (!solver.ok())
    throw std::runtime_error("skinning: the diffusion system could not be factorised");
  const Eigen::MatrixXd rhs = mass.asDiagonal() * onehot;
  const Eigen::MatrixXd W = solver.solve(rhs);
  return top_influences(W, options.min_relative_weight);
}

}  // namespace bsc

#include "weight_interpolation.h"

#include <stdexcept>

#include "skinning.h"
#include "topology.h"

namespace bsc {

Eigen::Vector3d closest_point_barycentric(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                          const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  // The triangle's Voronoi regions in turn: the three corners, the three edges, the inside.
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return {1, 0, 0};
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return {0, 1, 0};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double t = d1 / (d1 - d3);
    return {1 - t, t, 0};
  }
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return {0, 0, 1};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double t = d2 / (d2 - d6);
    return {1 - t, 0, t};
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
    const double t = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {0, 1 - t, t};
  }
  const double sum = va + vb + vc;
  if (!(sum > 0)) return {1, 0, 0};  // degenerate triangle: its first corner
  return {va / sum, vb / sum, vc / sum};
}

SkinWeights interpolate_weights(const Vertices& V, const Mesh& coarse,
                                const std::vector<int>& nearest,
                                const SkinWeights& coarse_weights) {
  const int n = static_cast<int>(V.rows()), m = coarse.num_vertices();
  if (static_cast<int>(nearest.size()) != n || coarse_weights.num_vertices() != m)
    throw std::invalid_argument("interpolate_weights: sizes do not match");
  const VertexAdjacency faces = vertex_faces(m, coarse.F);

  SkinWeights out;
  out.joints = Eigen::Matrix<int, Eigen::Dynamic, kMaxInfluences>::Zero(n, kMaxInfluences);
  out.weights = Eigen::Matrix<double, Eigen::Dynamic, kMaxInfluences>::Zero(n, kMaxInfluences);
  std::vector<int> joints;
  Eigen::VectorXd values(3 * kMaxInfluences);
  for (int v = 0; v < n; ++v) {
    const int c = nearest[v];
    if (c < 0 || c >= m) throw std::invalid_argument("interpolate_weights: nearest out of range");
    out.joints.row(v) = coarse_weights.joints.row(c);
    out.weights.row(v) = coarse_weights.weights.row(c);
    const Eigen::Vector3d p = V.row(v).transpose();
    double best = std::numeric_limits<double>::infinity();
    int best_face = -1;
    Eigen::Vector3d best_bary;
    for (int i = faces.offsets[c]; i < faces.offsets[c + 1]; ++i) {
      const int f = faces.neighbors[i];
      const Eigen::Vector3d a = coarse.V.row(coarse.F(f, 0)).transpose(),
                            b = coarse.V.row(coarse.F(f, 1)).transpose(),
                            q = coarse.V.row(coarse.F(f, 2)).transpose();
      const Eigen::Vector3d bary = closest_point_barycentric(p, a, b, q);
      const double d = (bary[0] * a + bary[1] * b + bary[2] * q - p).squaredNorm();
      if (d < best) {
        best = d;
        best_face = f;
        best_bary = bary;
      }
    }
    if (best_face < 0) continue;
    joints.clear();
    values.setZero();
    for (int k = 0; k < 3; ++k) {
      const int corner = coarse.F(best_face, k);
      for (int s = 0; s < kMaxInfluences; ++s) {
        const double w = best_bary[k] * coarse_weights.weights(corner, s);
        if (!(w > 0)) continue;
        const int j = coarse_weights.joints(corner, s);
        size_t slot = 0;
        while (slot < joints.size() && joints[slot] != j) ++slot;
        if (slot == joints.size()) joints.push_back(j);
        values[static_cast<Eigen::Index>(slot)] += w;
      }
    }
    set_largest_influences(out, v, joints, values.head(static_cast<Eigen::Index>(joints.size())));
  }
  return out;
}

}  // namespace bsc

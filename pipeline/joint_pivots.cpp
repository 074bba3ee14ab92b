#include "joint_pivots.h"

#include <Eigen/Dense>
#include <algorithm>

#include "winding_number.h"

namespace bsc {

Vertices estimate_joint_pivots(const Skeleton& skeleton,
                               const std::vector<std::vector<RigidTransform>>& frames,
                               const Mesh& surface, const JointPivotOptions& options) {
  const int J = skeleton.size();
  Vertices positions = skeleton.positions();
  const Vertices old = positions;
  const int T = static_cast<int>(frames.size());
  if (T == 0) return positions;
  for (int j = 0; j < J; ++j) {
    const int p = skeleton.joints[j].parent;
    if (p < 0 || p >= J) continue;
    const Eigen::Vector3d pj = old.row(j).transpose(), pp = old.row(p).transpose();
    // G(t) c = R (c - p) + q: the two bones agree at c when (R_p - R_j) c = b. Frames
    // whose transforms disagree at the estimate (a wrong map) count less in the next pass
    // (iteratively reweighted least squares, an L1-like fit).
    std::vector<Eigen::Matrix3d> As;
    std::vector<Eigen::Vector3d> bs;
    for (const auto& g : frames) {
      if (static_cast<int>(g.size()) != J) continue;
      const Eigen::Matrix3d Rp = g[p].rotation.toRotationMatrix();
      const Eigen::Matrix3d Rj = g[j].rotation.toRotationMatrix();
      As.push_back(Rp - Rj);
      bs.push_back((g[j].translation - Rj * pj) - (g[p].translation - Rp * pp));
    }
    const int used = static_cast<int>(As.size());
    if (used == 0) continue;
    std::vector<double> weight(used, 1.0);
    Eigen::Vector3d c = pj;
    const double floor = 1e-3 * (pj - pp).norm();
    for (int pass = 0; pass <= options.reweighting_passes; ++pass) {
      Eigen::Matrix3d N = Eigen::Matrix3d::Zero();
      Eigen::Vector3d r = Eigen::Vector3d::Zero();
      double total = 0;
      for (int t = 0; t < used; ++t) {
        N += weight[t] * As[t].transpose() * As[t];
        r += weight[t] * As[t].transpose() * bs[t];
        total += weight[t];
      }
      const double lambda =
          options.relative_prior * N.trace() / 3.0 + options.prior_per_frame * total;
      c = (N + lambda * Eigen::Matrix3d::Identity()).ldlt().solve(r + lambda * pj);
      if (pass == options.reweighting_passes) break;
      for (int t = 0; t < used; ++t) {
        const double residual = (As[t] * c - bs[t]).norm();
        weight[t] = 1.0 / std::max(residual, floor);
      }
      // Weights relative to their mean, so that the prior keeps its share.
      double mean = 0;
      for (double w : weight) mean += w / used;
      for (double& w : weight) w /= mean;
    }
    if (!c.allFinite()) continue;
    Eigen::Vector3d shift = c - pj;
    const double limit = options.max_shift * (pj - pp).norm();
    if (shift.norm() > limit) shift *= limit / shift.norm();
    positions.row(j) = (pj + shift).transpose();
  }
  if (surface.num_faces() > 0) {
    const Eigen::VectorXd winding = winding_numbers(surface.V, surface.F, positions, 1);
    for (int j = 0; j < J; ++j)
      if (!is_inside(winding[j])) positions.row(j) = old.row(j);
  }
  return positions;
}

void move_rest_joints(Skeleton& skeleton, std::vector<std::vector<RigidTransform>*>& frames,
                      const Vertices& positions) {
  const Vertices old = skeleton.positions();
  for (auto* g : frames) {
    if (!g || static_cast<int>(g->size()) != skeleton.size()) continue;
    for (int j = 0; j < skeleton.size(); ++j) {
      const Eigen::Vector3d shift = (positions.row(j) - old.row(j)).transpose();
      (*g)[j].translation += (*g)[j].rotation * shift;
    }
  }
  skeleton.set_positions(positions);
}

}  // namespace bsc

#include "joints_inside.h"

#include <Eigen/Geometry>

#include "skeleton.h"
#include "winding_number.h"

namespace bsc {

namespace {
constexpr double kMargin = 0.03;  // past the crossing, as a share of the way to the transfer
}  // namespace

int pull_joints_inside(std::vector<RigidTransform>& global, const Vertices& transferred,
                       const Mesh& surface, const std::vector<int>& parents, bool keep_lengths) {
  const int J = static_cast<int>(global.size());
  if (surface.num_faces() == 0 || transferred.rows() != J) return 0;
  const bool hierarchy = static_cast<int>(parents.size()) == J;
  // Many points (bisections) against one surface: the hierarchy pays for itself.
  const WindingNumberTree winding(surface.V, surface.F);
  auto inside_at = [&](const Eigen::Vector3d& x) { return is_inside(winding(x)); };
  // Bisection for the first inside point of path(s), s in [0, 1], path(1) inside; then a
  // little past the crossing so that the joint is inside, not on the surface.
  auto crossing = [&](const auto& path) {
    double outside = 0.0, inside = 1.0;
    for (int it = 0; it < 12; ++it) {
      const double mid = 0.5 * (outside + inside);
      (inside_at(path(mid)) ? inside : outside) = mid;
    }
    return std::min(1.0, inside + kMargin);
  };
  const auto children = hierarchy ? children_of(parents) : std::vector<std::vector<int>>(J);
  const Eigen::VectorXd at_transfer = winding(transferred, 1);
  int moved = 0;
  // Parents before children, so that a turned subtree is checked again below.
  std::vector<int> order = hierarchy ? root_first_order(parents) : std::vector<int>();
  if (static_cast<int>(order.size()) != J) {
    order.resize(J);
    for (int j = 0; j < J; ++j) order[j] = j;
  }
  for (int j : order) {
    const Eigen::Vector3d from = global[j].translation, to = transferred.row(j).transpose();
    if (!is_inside(at_transfer[j]) || inside_at(from)) continue;
    const int p = hierarchy ? parents[j] : -1;
    if (p >= 0) {
      const Eigen::Vector3d pivot = global[p].translation;
      const double length = (from - pivot).norm();
      auto turned = [&](double s) {
        const Eigen::Vector3d d = from + (to - from) * s - pivot;
        return Eigen::Vector3d(d.norm() > 0 ? pivot + length * d.normalized() : from);
      };
      if (length > 0 && (to - pivot).norm() > 0) {
        // Turned as far as needed; when even the full turn leaves it outside (the rig's
        // bone is longer than this frame's), the bone also shortens along its new
        // direction, just enough: the subtree moves rigidly with the joint either way.
        Eigen::Vector3d target, shift = Eigen::Vector3d::Zero();
        if (inside_at(turned(1.0))) {
          target = turned(crossing(turned));
        } else if (keep_lengths) {
          continue;
        } else {
          target = turned(1.0);
          const auto shortened = [&](double s) {
            return Eigen::Vector3d(target + (to - target) * s);
          };
          shift = shortened(crossing(shortened)) - target;
        }
        const Eigen::Quaterniond turn =
            Eigen::Quaterniond::FromTwoVectors(from - pivot, target - pivot);
        std::vector<int> subtree = {j};
        for (size_t k = 0; k < subtree.size(); ++k)
          for (int c : children[subtree[k]]) subtree.push_back(c);
        for (int d : subtree) {
          global[d].translation = pivot + turn * (global[d].translation - pivot) + shift;
          global[d].rotation = (turn * global[d].rotation).normalized();
        }
        ++moved;
        continue;
      }
    }
    if (keep_lengths && hierarchy) continue;
    global[j].translation = from + (to - from) * crossing([&](double s) {
                                     return Eigen::Vector3d(from + (to - from) * s);
                                   });
    ++moved;
  }
  return moved;
}

}  // namespace bsc

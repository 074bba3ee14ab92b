#include "joints_inside.h"

#include "winding_number.h"

namespace bsc {

namespace {
constexpr double kMargin = 0.03;  // past the crossing, as a share of the way to the transfer
}  // namespace

int pull_joints_inside(std::vector<RigidTransform>& global, const Vertices& transferred,
                       const Mesh& surface) {
  const int J = static_cast<int>(global.size());
  if (surface.num_faces() == 0 || transferred.rows() != J) return 0;
  Vertices joints(J, 3);
  for (int j = 0; j < J; ++j) joints.row(j) = global[j].translation.transpose();
  const Eigen::VectorXd at_joint = winding_numbers(surface.V, surface.F, joints, 1);
  const Eigen::VectorXd at_transfer = winding_numbers(surface.V, surface.F, transferred, 1);
  int moved = 0;
  for (int j = 0; j < J; ++j) {
    if (is_inside(at_joint[j]) || !is_inside(at_transfer[j])) continue;
    const Eigen::RowVector3d from = joints.row(j), to = transferred.row(j);
    // Bisection on the way from the joint (outside) to the transfer (inside); the joint
    // stops a little past the crossing so that it is inside, not on the surface.
    double outside = 0.0, inside = 1.0;
    Vertices probe(1, 3);
    for (int it = 0; it < 12; ++it) {
      const double mid = 0.5 * (outside + inside);
      probe.row(0) = from + (to - from) * mid;
      (is_inside(winding_numbers(surface.V, surface.F, probe, 1)[0]) ? inside : outside) = mid;
    }
    const double step = std::min(1.0, inside + kMargin);
    global[j].translation = (from + (to - from) * step).transpose();
    ++moved;
  }
  return moved;
}

}  // namespace bsc

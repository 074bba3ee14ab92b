// Size measures of a point set: the length scales the method's tolerances are given in
// must not change when a capture is moved or turned.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "mesh.h"

namespace bsc {
namespace {

// A lattice filling the box [0, a] x [0, b] x [0, c]: its covariance is diagonal with
// distinct entries, so its principal axes are the box's.
Vertices box_lattice(double a, double b, double c, int steps) {
  Vertices V(steps * steps * steps, 3);
  int row = 0;
  for (int i = 0; i < steps; ++i)
    for (int j = 0; j < steps; ++j)
      for (int k = 0; k < steps; ++k)
        V.row(row++) << a * i / (steps - 1), b * j / (steps - 1), c * k / (steps - 1);
  return V;
}

TEST(MeshMeasures, PrincipalBoxDiagonalIsTheBoxDiagonalAndNoTurnChangesIt) {
  const Vertices V = box_lattice(1.0, 2.0, 4.0, 9);
  const double along_axes = std::sqrt(1.0 + 4.0 + 16.0);
  EXPECT_NEAR(bounding_box(V).diagonal(), along_axes, 1e-12);
  EXPECT_NEAR(principal_box_diagonal(V), along_axes, 1e-9);

  const Eigen::Matrix3d turn = (Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()) *
                                Eigen::AngleAxisd(-1.1, Eigen::Vector3d::UnitZ()))
                                   .toRotationMatrix();
  const Vertices turned = (V * turn.transpose()).rowwise() + Eigen::RowVector3d(30, -20, 5);
  EXPECT_NEAR(principal_box_diagonal(turned), along_axes, 1e-9);
  EXPECT_NEAR(rms_radius(turned), rms_radius(V), 1e-9);
  // The axis-aligned box of the turned points is another box: the reason for the measure.
  EXPECT_GT(std::abs(bounding_box(turned).diagonal() - along_axes), 0.05 * along_axes);
}

TEST(MeshMeasures, EmptyAndSinglePointHaveNoSize) {
  EXPECT_EQ(principal_box_diagonal(Vertices(0, 3)), 0.0);
  Vertices one(1, 3);
  one << 1, 2, 3;
  EXPECT_EQ(principal_box_diagonal(one), 0.0);
  EXPECT_EQ(rms_radius(one), 0.0);
}

}  // namespace
}  // namespace bsc

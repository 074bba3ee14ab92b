// Skin weights carried from a decimated copy of a mesh to the mesh (weight_interpolation.h),
// as a rig fitted on a large source's matching copy is bound to the source.
#include <gtest/gtest.h>

#include <random>

#include "remesh.h"
#include "skinning.h"
#include "test_support.h"
#include "weight_interpolation.h"

namespace bsc {
namespace {

TEST(WeightInterpolation, ClosestPointOnATriangleIsNoFartherThanAnyOfItsPoints) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  auto random_point = [&] { return Eigen::Vector3d(g(rng), g(rng), g(rng)); };
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d a = random_point(), b = random_point(), c = random_point();
    const Eigen::Vector3d p = 2.0 * random_point();
    const Eigen::Vector3d w = closest_point_barycentric(p, a, b, c);
    EXPECT_NEAR(w.sum(), 1.0, 1e-12);
    EXPECT_GE(w.minCoeff(), -1e-12);
    const double found = (w[0] * a + w[1] * b + w[2] * c - p).norm();
    // Every point of a fine barycentric grid is at least as far.
    const int steps = 60;
    double sampled = std::numeric_limits<double>::infinity();
    for (int i = 0; i <= steps; ++i)
      for (int j = 0; i + j <= steps; ++j) {
        const double u = static_cast<double>(i) / steps, v = static_cast<double>(j) / steps;
        sampled = std::min(sampled, ((1 - u - v) * a + u * b + v * c - p).norm());
      }
    EXPECT_LE(found, sampled + 1e-9) << "trial " << trial;
  }
  // Above the inside: the foot of the perpendicular.
  const Eigen::Vector3d w =
      closest_point_barycentric({0.25, 0.25, 3.0}, {0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  EXPECT_NEAR(w[0], 0.5, 1e-12);
  EXPECT_NEAR(w[1], 0.25, 1e-12);
  EXPECT_NEAR(w[2], 0.25, 1e-12);
}

// Weights that vary linearly with height on the coarse copy come back on the fine mesh as
// that same linear function (up to the chords' distance from the sphere), exactly at the
// vertices the decimation kept, normalised, with at most four influences.
TEST(WeightInterpolation, LinearWeightsOfADecimatedSphereComeBackOnTheSphere) {
  const Mesh fine = test::icosphere(4);  // 2562 vertices
  const Decimation coarse = decimate(fine, 300);
  const int m = coarse.mesh.num_vertices();
  // Six joints: a height blend of 0 and 1 everywhere, plus a one-hot band of 2..5 that
  // makes some corners carry four influences, so their blend has more than four.
  SkinWeights w;
  w.joints = Eigen::Matrix<int, Eigen::Dynamic, kMaxInfluences>::Zero(m, kMaxInfluences);
  w.weights = Eigen::Matrix<double, Eigen::Dynamic, kMaxInfluences>::Zero(m, kMaxInfluences);
  auto height_weight = [](const Eigen::Vector3d& p) { return 0.5 * (p.z() + 1.0); };
  for (int i = 0; i < m; ++i) {
    const Eigen::Vector3d p = coarse.mesh.V.row(i).transpose();
    const double h = height_weight(p);
    const bool band = std::abs(p.z()) < 0.3;
    const double scale = band ? 0.8 : 1.0;
    w.joints.row(i) << 0, 1, 0, 0;
    w.weights.row(i) << scale * h, scale * (1 - h), 0, 0;
    if (band) {
      w.joints(i, 2) = 2 + (i % 4);
      w.weights(i, 2) = 0.2;
    }
  }
  const SkinWeights lifted = interpolate_weights(fine.V, coarse.mesh, coarse.nearest, w);
  ASSERT_EQ(lifted.num_vertices(), fine.num_vertices());
  for (int v = 0; v < fine.num_vertices(); ++v) {
    EXPECT_NEAR(lifted.weights.row(v).sum(), 1.0, 1e-12);
    EXPECT_GE(lifted.weights.row(v).minCoeff(), 0.0);
    const Eigen::Vector3d p = fine.V.row(v).transpose();
    if (std::abs(p.z()) < 0.7) continue;  // within a coarse edge of the band: shared weights
    double w0 = 0;
    for (int k = 0; k < kMaxInfluences; ++k)
      if (lifted.joints(v, k) == 0) w0 += lifted.weights(v, k);
    EXPECT_NEAR(w0, height_weight(p), 0.03) << "vertex " << v;
  }
  const Eigen::MatrixXd coarse_dense = dense_weights(w, 6), fine_dense = dense_weights(lifted, 6);
  for (int i = 0; i < m; ++i)
    EXPECT_LT((fine_dense.row(coarse.kept[i]) - coarse_dense.row(i)).cwiseAbs().maxCoeff(), 1e-9)
        << "kept vertex " << coarse.kept[i];
  EXPECT_THROW(interpolate_weights(fine.V.topRows(10), coarse.mesh, coarse.nearest, w),
               std::invalid_argument);
}

}  // namespace
}  // namespace bsc

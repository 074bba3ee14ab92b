// The point-cloud Laplacian and mass (point_cloud_operators.h), its spectrum, the heat
// method on it and the point-cloud gradients.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>

#include "geodesics.h"
#include "one_rings.h"
#include "point_cloud.h"
#include "point_cloud_gradient.h"
#include "point_cloud_operators.h"
#include "point_samples.h"
#include "spectrum.h"
#include "test_support.h"

namespace bsc {
namespace {

struct Built {
  PointCloud cloud;
  OneRings rings;
  std::shared_ptr<const MeshOperators> shared;
  const MeshOperators& ops;
};

Built build(const Vertices& P) {
  PointCloud cloud = point_cloud(P);
  OneRings rings = one_rings(cloud);
  auto ops = std::make_shared<const MeshOperators>(point_cloud_operators(cloud, rings));
  return Built{std::move(cloud), std::move(rings), ops, *ops};
}

TEST(PointCloudOperators, SymmetricPositiveSemidefiniteWithTheSurfaceArea) {
  const Built b = build(test::random_sphere_points(3000, 4));
  const SparseMatrix& L = b.ops.L;
  EXPECT_LT((SparseMatrix(L.transpose()) - L).norm(), 1e-12 * L.norm());
  EXPECT_LT((L * Eigen::VectorXd::Ones(L.rows())).cwiseAbs().maxCoeff(),
            1e-10 * L.diagonal().maxCoeff());
  EXPECT_GT(b.ops.mass.minCoeff(), 0);
  // The soup's weights share area where fans disagree instead of counting it twice.
  EXPECT_NEAR(b.ops.area, 4 * std::numbers::pi, 0.01 * 4 * std::numbers::pi);
  // Positive semi-definite: the dense smallest eigenvalue of the symmetric form is >= 0.
  const Built small = build(test::random_sphere_points(600, 9));
  const Eigen::VectorXd s = small.ops.mass.cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd A = s.asDiagonal() * Eigen::MatrixXd(small.ops.L) * s.asDiagonal();
  const Eigen::VectorXd eig = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(A).eigenvalues();
  EXPECT_GT(eig[0], -1e-9 * eig[eig.size() - 1]);
  EXPECT_LT(eig[1], 3.0);  // lambda_1 = 2 on the unit sphere: one component
  EXPECT_LT(negative_weight_fraction(b.ops.L), 0.05);
}

// Eigenvalues of the unit sphere: l (l + 1) with multiplicity 2l + 1. The finite-element
// error of a cotangent Laplacian on a sample of spacing h grows like (l h)^2; at 5000
// points h ~ 0.05, so the first 25 eigenvalues (l <= 4) should be within a few percent.
void expect_sphere_spectrum(const Vertices& P, double tolerance, const char* name) {
  const Built b = build(P);
  const Spectrum spectrum = laplace_spectrum(b.ops, 26);
  EXPECT_NEAR(spectrum.values[0], 0.0, 1e-8) << name;
  int index = 1;
  for (int l = 1; l <= 4; ++l) {
    const double exact = l * (l + 1.0);
    for (int m = 0; m < 2 * l + 1; ++m, ++index) {
      const double err = std::abs(spectrum.values[index] - exact) / exact;
      EXPECT_LT(err, tolerance) << name << ": eigenvalue " << index << " = "
                                << spectrum.values[index] << ", l(l+1) = " << exact;
    }
  }
  // Multiplicities: the 9 eigenvalues of l = 4 are followed by l = 5's (30), not a tenth.
  EXPECT_NEAR(spectrum.values[25], 30.0, 30.0 * tolerance) << name;
}

TEST(PointCloudOperators, SphereEigenvaluesApproachLTimesLPlusOne) {
  expect_sphere_spectrum(test::random_sphere_points(5000, 21), 0.03, "random");
  expect_sphere_spectrum(test::fibonacci_sphere_points(5000), 0.01, "fibonacci");
}

// Heat-method geodesics on the operators: the plane against Euclidean distance, the sphere
// against great-circle distance.
TEST(PointCloudGeodesics, HeatMethodOnAPlaneAndASphere) {
  {
    const Vertices P = test::random_plane_points(4000, 8);
    const Built b = build(P);
    const HeatGeodesicSolver heat(P, b.ops.faces, b.shared);
    int source = 0;
    (P.rowwise() - Eigen::RowVector3d(0.5, 0.5, 0)).rowwise().squaredNorm().minCoeff(&source);
    const Eigen::VectorXd d = heat.distance({source});
    double sum = 0, worst = 0;
    int count = 0;
    for (int i = 0; i < P.rows(); ++i) {
      const double exact = (P.row(i) - P.row(source)).norm();
      if (exact < 0.1) continue;
      const double err = std::abs(d[i] - exact) / exact;
      sum += err;
      worst = std::max(worst, err);
      ++count;
    }
    std::cout << "plane: mean relative error " << sum / count << ", max " << worst << '\n';
    EXPECT_LT(sum / count, 0.03);
    EXPECT_LT(worst, 0.12);
  }
  {
    const Vertices P = test::random_sphere_points(5000, 13);
    const Built b = build(P);
    const HeatGeodesicSolver heat(P, b.ops.faces, b.shared);
    const int source = 17;
    const Eigen::VectorXd d = heat.distance({source});
    double sum = 0, worst = 0;
    int count = 0;
    for (int i = 0; i < P.rows(); ++i) {
      const double exact = std::acos(std::clamp(P.row(i).dot(P.row(source)), -1.0, 1.0));
      if (exact < 0.2) continue;
      const double err = std::abs(d[i] - exact) / exact;
      sum += err;
      worst = std::max(worst, err);
      ++count;
    }
    std::cout << "sphere: mean relative error " << sum / count << ", max " << worst << '\n';
    EXPECT_LT(sum / count, 0.03);
    EXPECT_LT(worst, 0.12);
  }
}

TEST(PointCloudGradient, ExactOnLinearFieldsAndTangentOnASphere) {
  const Vertices P = test::random_plane_points(1500, 3);
  const Built b = build(P);
  const auto G = point_cloud_gradient_operator(b.cloud, b.rings);
  const Eigen::VectorXd u =
      2.0 * P.col(0) - 3.0 * P.col(1) + Eigen::VectorXd::Constant(P.rows(), 1.0);
  const auto g = point_cloud_gradients(G, u);
  for (int i = 0; i < P.rows(); ++i) {
    ASSERT_NEAR(g(i, 0), 2.0, 1e-9) << i;
    ASSERT_NEAR(g(i, 1), -3.0, 1e-9) << i;
    ASSERT_NEAR(g(i, 2), 0.0, 1e-9) << i;
  }
  // On the unit sphere grad z = e_z - z n, and grad x x grad y = z n, so the signed angle
  // feature of (x, y) is z / sqrt((1 - x^2)(1 - y^2)): its sign tells the hemispheres apart.
  const Vertices S = test::random_sphere_points(4000, 5);
  const Built s = build(S);
  const auto Gs = point_cloud_gradient_operator(s.cloud, s.rings);
  const auto gz = point_cloud_gradients(Gs, S.col(2));
  double err = 0;
  for (int i = 0; i < S.rows(); ++i) {
    const Eigen::Vector3d p = S.row(i).transpose();
    const Eigen::Vector3d exact = Eigen::Vector3d::UnitZ() - p.z() * p;
    err += (Eigen::Vector3d(gz.row(i).transpose()) - exact).norm();
  }
  EXPECT_LT(err / S.rows(), 0.05);
  const Eigen::VectorXd angle = point_cloud_signed_gradient_angle(s.cloud, Gs, S.col(0), S.col(1));
  double angle_err = 0;
  int wrong_sign = 0;
  for (int i = 0; i < S.rows(); ++i) {
    const double x = S(i, 0), y = S(i, 1), z = S(i, 2);
    const double exact = z / std::sqrt((1 - x * x) * (1 - y * y));
    angle_err += std::abs(angle[i] - exact);
    wrong_sign += std::abs(z) > 0.1 && angle[i] * z <= 0;
  }
  EXPECT_LT(angle_err / S.rows(), 0.05);
  EXPECT_EQ(wrong_sign, 0);
}

}  // namespace
}  // namespace bsc

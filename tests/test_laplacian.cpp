// Cotangent Laplacian, lumped mass and the reusable Cholesky.
#include <gtest/gtest.h>

#include "cholesky.h"
#include "laplacian.h"
#include "test_support.h"

namespace bsc {
namespace {

TEST(Laplacian, SymmetricRowSumsZeroAndPositiveSemidefinite) {
  const Mesh s = test::icosphere(3);
  const SparseMatrix L = cotangent_laplacian(s.V, s.F);
  EXPECT_LT((SparseMatrix(L.transpose()) - L).norm(), 1e-12);
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(s.V.rows());
  EXPECT_LT((L * ones).cwiseAbs().maxCoeff(), 1e-10);
  const Eigen::VectorXd x = s.V.col(0);
  EXPECT_GT(x.dot(L * x), 0);
}

TEST(Laplacian, LinearFunctionsAreHarmonicInsideAFlatGrid) {
  const Mesh g = test::grid(12, 1.0, /*jitter=*/true);
  const SparseMatrix L = cotangent_laplacian(g.V, g.F);
  const Eigen::VectorXd f = 2.0 * g.V.col(0) - 3.0 * g.V.col(1);
  const Eigen::VectorXd Lf = L * f;
  for (int i = 1; i < 12; ++i)
    for (int j = 1; j < 12; ++j) EXPECT_NEAR(Lf[i * 13 + j], 0.0, 1e-10);
}

TEST(Laplacian, MassSumsToAreaForBothKinds) {
  const Mesh s = test::icosphere(3);
  const double area = surface_area(s.V, s.F);
  EXPECT_NEAR(lumped_mass(s.V, s.F, MassKind::Voronoi).sum(), area, 1e-9 * area);
  EXPECT_NEAR(lumped_mass(s.V, s.F, MassKind::Barycentric).sum(), area, 1e-9 * area);
  const Mesh g = test::grid(9, 2.0, true);
  EXPECT_NEAR(lumped_mass(g.V, g.F).sum(), 4.0, 1e-9);
}

TEST(Laplacian, StaysFiniteOnDegenerateTriangles) {
  Mesh g = test::grid(6);
  // Collapse one interior vertex onto its neighbour: two zero-area faces.
  g.V.row(3 * 7 + 3) = g.V.row(3 * 7 + 4);
  const SparseMatrix L = cotangent_laplacian(g.V, g.F);
  for (int k = 0; k < L.outerSize(); ++k)
    for (SparseMatrix::InnerIterator it(L, k); it; ++it) EXPECT_TRUE(std::isfinite(it.value()));
  EXPECT_TRUE(lumped_mass(g.V, g.F).allFinite());
}

TEST(Laplacian, ClampingRemovesNegativeWeights) {
  const Mesh g = test::grid(10, 1.0, true);
  LaplacianOptions clamp;
  clamp.clamp_negative_weights = true;
  const SparseMatrix L = cotangent_laplacian(g.V, g.F, clamp);
  for (int k = 0; k < L.outerSize(); ++k)
    for (SparseMatrix::InnerIterator it(L, k); it; ++it) {
      if (it.row() != it.col()) {
        EXPECT_LE(it.value(), 0.0);
      }
    }
}

TEST(Cholesky, SolvesAScreenedPoissonSystem) {
  const Mesh s = test::icosphere(3);
  const SparseMatrix L = cotangent_laplacian(s.V, s.F);
  const Eigen::VectorXd mass = lumped_mass(s.V, s.F);
  const SparseMatrix A = L + diagonal_matrix(mass);
  SparseCholesky solver(A);
  ASSERT_TRUE(solver.ok()) << solver.backend();
  Eigen::MatrixXd B = Eigen::MatrixXd::Random(s.V.rows(), 3);
  const Eigen::MatrixXd X = solver.solve(B);
  EXPECT_LT((A * X - B).norm() / B.norm(), 1e-10);
  // Refactorising with new values on the same pattern gives the new solution.
  const SparseMatrix A2 = L + diagonal_matrix(2.0 * mass);
  ASSERT_TRUE(solver.refactorize(A2));
  EXPECT_LT((A2 * solver.solve(B) - B).norm() / B.norm(), 1e-10);
}

TEST(Cholesky, ReportsAnIndefiniteMatrix) {
  const Mesh s = test::icosphere(2);
  SparseMatrix A = cotangent_laplacian(s.V, s.F);
  A = -A;  // negative semi-definite
  SparseCholesky solver;
  EXPECT_FALSE(solver.factorize(A));
}

}  // namespace
}  // namespace bsc

// Laplace-Beltrami spectrum: shift-invert Lanczos on the shared factorisation.
#include <gtest/gtest.h>

#include "spectrum.h"
#include "test_support.h"

namespace bsc {
namespace {

// On the unit sphere the eigenvalues are l(l+1) with multiplicity 2l+1. An icosphere with
// 5 subdivisions (10242 vertices, h ~ 0.03) approximates them to O(h^2 l^2): measured
// errors are below 0.4 % for l <= 6, so 1 % leaves room without hiding a wrong operator
// (a wrong mass or a factor 2 in L is off by far more), and the groups stay separated.
TEST(Spectrum, UnitSphereHasEigenvaluesLTimesLPlusOneWithMultiplicity) {
  const Mesh s = test::icosphere(5);
  ASSERT_GE(s.V.rows(), 10000);
  const int lmax = 6;
  const int k = (lmax + 1) * (lmax + 1);  // 49 = sum over l <= 6 of 2l + 1
  const Spectrum spec = laplace_spectrum(s.V, s.F, k);
  ASSERT_EQ(spec.size(), k);
  EXPECT_NEAR(spec.values[0], 0.0, 1e-8);
  int i = 1;
  for (int l = 1; l <= lmax; ++l) {
    const double exact = l * (l + 1.0);
    for (int m = 0; m < 2 * l + 1; ++m, ++i)
      EXPECT_NEAR(spec.values[i], exact, 0.01 * exact) << "l = " << l << ", eigenvalue " << i;
  }
  EXPECT_EQ(i, k);
}

TEST(Spectrum, VectorsAreMassOrthonormalAndSatisfyTheEigenproblem) {
  const Mesh s = test::icosphere(4);
  const MeshOperators ops = mesh_operators(s.V, s.F);
  const Spectrum spec = laplace_spectrum(ops, 30);
  const Eigen::MatrixXd gram = spec.vectors.transpose() * ops.mass.asDiagonal() * spec.vectors;
  EXPECT_LT((gram - Eigen::MatrixXd::Identity(30, 30)).cwiseAbs().maxCoeff(), 1e-8);
  const Eigen::MatrixXd residual =
      ops.L * spec.vectors - ops.mass.asDiagonal() * spec.vectors * spec.values.asDiagonal();
  const Eigen::MatrixXd scale = ops.mass.asDiagonal() * spec.vectors;
  for (int j = 1; j < 30; ++j)
    EXPECT_LT(residual.col(j).norm(), 1e-6 * spec.values[j] * scale.col(j).norm()) << j;
  for (int j = 1; j < 30; ++j) EXPECT_LE(spec.values[j - 1], spec.values[j]);
  // The first eigenvector is the constant 1 / sqrt(area).
  const double c = 1.0 / std::sqrt(ops.area);
  EXPECT_LT((spec.vectors.col(0).cwiseAbs().array() - c).abs().maxCoeff(), 1e-6 * c);
}

TEST(Spectrum, LanczosAgreesWithTheDenseSolver) {
  const Mesh t = test::torus(24, 16, 1.0, 0.3);  // 384 vertices, degenerate pairs
  SpectrumOptions dense, lanczos;
  dense.dense_below = 100000;
  lanczos.dense_below = 0;
  const Spectrum a = laplace_spectrum(t.V, t.F, 40, dense);
  const Spectrum b = laplace_spectrum(t.V, t.F, 40, lanczos);
  ASSERT_EQ(a.size(), 40);
  ASSERT_EQ(b.size(), 40);
  EXPECT_GT(b.solves, 0);
  for (int i = 0; i < 40; ++i) EXPECT_NEAR(a.values[i], b.values[i], 1e-8 * (1 + a.values[i])) << i;
}

// The block solver (chosen by Auto on large meshes) against the sphere's exact spectrum,
// with its multiplicities, and against Spectra's single-vector Lanczos.
TEST(Spectrum, BlockSolverFindsTheSphereSpectrumAndAgreesWithLanczos) {
  const Mesh s = test::icosphere(5);
  const MeshOperators ops = mesh_operators(s.V, s.F);
  const int lmax = 6, k = (lmax + 1) * (lmax + 1);
  SpectrumOptions block, lanczos;
  block.solver = EigenSolver::Block;
  lanczos.solver = EigenSolver::Lanczos;
  const Spectrum a = laplace_spectrum(ops, k, block);
  const Spectrum b = laplace_spectrum(ops, k, lanczos);
  EXPECT_TRUE(a.block);
  EXPECT_FALSE(b.block);
  ASSERT_EQ(a.size(), k);
  EXPECT_NEAR(a.values[0], 0.0, 1e-8);
  int i = 1;
  for (int l = 1; l <= lmax; ++l)
    for (int m = 0; m < 2 * l + 1; ++m, ++i)
      EXPECT_NEAR(a.values[i], l * (l + 1.0), 0.01 * l * (l + 1.0)) << "l = " << l;
  for (int j = 0; j < k; ++j) EXPECT_NEAR(a.values[j], b.values[j], 1e-8 * (1 + b.values[j])) << j;
  const Eigen::MatrixXd gram = a.vectors.transpose() * ops.mass.asDiagonal() * a.vectors;
  EXPECT_LT((gram - Eigen::MatrixXd::Identity(k, k)).cwiseAbs().maxCoeff(), 1e-8);
  const Eigen::MatrixXd residual =
      ops.L * a.vectors - ops.mass.asDiagonal() * a.vectors * a.values.asDiagonal();
  const Eigen::MatrixXd scale = ops.mass.asDiagonal() * a.vectors;
  for (int j = 1; j < k; ++j)
    EXPECT_LT(residual.col(j).norm(), 1e-6 * a.values[j] * scale.col(j).norm()) << j;
}

// The block solver's basis products split by rows over threads: one thread and three (an
// uneven split) give the same spectrum, up to the order of the partial sums.
TEST(Spectrum, BlockSolverGivesTheSameSpectrumOnOneThreadAndOnThree) {
  const Mesh s = test::icosphere(5);  // 10242 vertices: three parts of ~3400 rows
  const MeshOperators ops = mesh_operators(s.V, s.F);
  SpectrumOptions one, three;
  one.solver = three.solver = EigenSolver::Block;
  one.threads = 1;
  three.threads = 3;
  const Spectrum a = laplace_spectrum(ops, 40, one);
  const Spectrum b = laplace_spectrum(ops, 40, three);
  ASSERT_EQ(a.size(), 40);
  ASSERT_EQ(b.size(), 40);
  for (int j = 0; j < 40; ++j) EXPECT_NEAR(a.values[j], b.values[j], 1e-9 * (1 + a.values[j])) << j;
  const Eigen::MatrixXd gram = b.vectors.transpose() * ops.mass.asDiagonal() * b.vectors;
  EXPECT_LT((gram - Eigen::MatrixXd::Identity(40, 40)).cwiseAbs().maxCoeff(), 1e-8);
}

// A small mesh with degenerate pairs, every block size from 1 up: the same eigenvalues
// as the dense solver.
TEST(Spectrum, BlockSolverAgreesWithTheDenseSolverForEveryBlockSize) {
  const Mesh t = test::torus(24, 16, 1.0, 0.3);  // 384 vertices
  SpectrumOptions dense;
  dense.dense_below = 100000;
  const Spectrum a = laplace_spectrum(t.V, t.F, 40, dense);
  for (int size : {1, 3, 4, 8}) {
    SpectrumOptions block;
    block.dense_below = 0;
    block.solver = EigenSolver::Block;
    block.block_size = size;
    const Spectrum b = laplace_spectrum(t.V, t.F, 40, block);
    ASSERT_EQ(b.size(), 40);
    EXPECT_TRUE(b.block);
    for (int i = 0; i < 40; ++i)
      EXPECT_NEAR(a.values[i], b.values[i], 1e-8 * (1 + a.values[i]))
          << "block " << size << ", " << i;
  }
}

TEST(Spectrum, ScalesAsOneOverLengthSquared) {
  const Mesh s = test::capsule(2.0, 0.4, 24, 24);
  Vertices scaled = 3.0 * s.V;
  const Spectrum a = laplace_spectrum(s.V, s.F, 20);
  const Spectrum b = laplace_spectrum(scaled, s.F, 20);
  for (int i = 1; i < 20; ++i) EXPECT_NEAR(b.values[i] * 9.0, a.values[i], 1e-7 * a.values[i]);
}

TEST(Spectrum, FromAGivenLaplacianAndClampedCount) {
  const Mesh s = test::icosphere(2);  // 162 vertices: dense path, k clamped to n
  const SparseMatrix L = cotangent_laplacian(s.V, s.F);
  const Eigen::VectorXd mass = lumped_mass(s.V, s.F);
  const Spectrum spec = laplace_spectrum(L, mass, 1000);
  EXPECT_EQ(spec.size(), s.V.rows());
  EXPECT_NEAR(spec.values[1], 2.0, 0.1);
}

}  // namespace
}  // namespace bsc

// Shared geometry objects queried from several threads at once (the pipeline processes
// frames in parallel and may share one source's solvers): same results as serial queries.
#include <gtest/gtest.h>

#include <thread>

#include "geodesics.h"
#include "operators.h"
#include "parallel.h"
#include "spectrum.h"
#include "test_support.h"

namespace bsc {
namespace {

TEST(GeometryThreads, SharedSolversGiveSerialResults) {
  const Mesh t = test::torus(40, 20, 1.0, 0.3);
  const FastMarching fmm(t.V, t.F);
  auto ops = std::make_shared<const MeshOperators>(mesh_operators(t.V, t.F));
  const HeatGeodesicSolver heat(t.V, t.F, ops);
  const int queries = 16;
  std::vector<Eigen::VectorXd> fm_serial(queries), heat_serial(queries);
  for (int q = 0; q < queries; ++q) {
    fm_serial[q] = fmm.distance({q * 37});
    heat_serial[q] = heat.distance({q * 37});
  }
  std::vector<Eigen::VectorXd> fm_parallel(queries), heat_parallel(queries);
  std::vector<Eigen::VectorXd> lowered(queries);
  parallel_for(queries, 4, [&](int q) {
    fm_parallel[q] = fmm.distance({q * 37});
    heat_parallel[q] = heat.distance({q * 37});
    lowered[q] = Eigen::VectorXd::Constant(t.V.rows(), std::numeric_limits<double>::infinity());
    fmm.lower_distance({q * 37}, lowered[q]);
  });
  for (int q = 0; q < queries; ++q) {
    EXPECT_EQ(fm_parallel[q], fm_serial[q]) << q;
    EXPECT_LT((heat_parallel[q] - heat_serial[q]).cwiseAbs().maxCoeff(), 1e-12) << q;
    EXPECT_EQ(lowered[q], fm_serial[q]) << q;
  }
}

TEST(GeometryThreads, SpectraOfDifferentMeshesInParallel) {
  const std::vector<Mesh> meshes = {test::icosphere(3), test::torus(30, 15, 1.0, 0.3),
                                    test::capsule(1.0, 0.3, 8, 16)};
  std::vector<Spectrum> serial, parallel(meshes.size());
  for (const Mesh& m : meshes) serial.push_back(laplace_spectrum(m.V, m.F, 20));
  parallel_for(static_cast<int>(meshes.size()), 3,
               [&](int i) { parallel[i] = laplace_spectrum(meshes[i].V, meshes[i].F, 20); });
  for (size_t i = 0; i < meshes.size(); ++i)
    EXPECT_LT((parallel[i].values - serial[i].values).cwiseAbs().maxCoeff(),
              1e-9 * serial[i].values.maxCoeff());
}

}  // namespace
}  // namespace bsc

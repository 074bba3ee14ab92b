// Loop subdivision and quadric decimation.
#include <gtest/gtest.h>

#include <set>

#include "remesh.h"
#include "test_support.h"
#include "topology.h"

namespace bsc {
namespace {

TEST(Remesh, LoopSubdivisionQuadruplesFacesAndStaysClosed) {
  const Mesh s = test::icosphere(2);
  const Mesh r = loop_subdivide(s, 2);
  EXPECT_EQ(r.F.rows(), 16 * s.F.rows());
  // Closed genus 0: V - E + F = 2.
  EXPECT_EQ(r.V.rows() - unique_edges(r.F).rows() + r.F.rows(), 2);
  // Loop's limit surface of a sphere-like mesh stays near the sphere, inside the hull.
  const Eigen::VectorXd radius = r.V.rowwise().norm();
  EXPECT_GT(radius.minCoeff(), 0.9);
  EXPECT_LE(radius.maxCoeff(), 1.0 + 1e-9);
  EXPECT_EQ(loop_subdivide(s, 0).V, s.V);
}

TEST(Remesh, DecimationKeepsASubsetAndMapsEveryVertexNearby) {
  const Mesh s = test::icosphere(4);  // 2562 vertices
  const Decimation d = decimate(s, 600);
  const int n = static_cast<int>(d.mesh.V.rows());
  EXPECT_NEAR(n, 600, 10);
  EXPECT_EQ(n - unique_edges(d.mesh.F).rows() + d.mesh.F.rows(), 2);  // still a closed sphere
  ASSERT_EQ(static_cast<int>(d.kept.size()), n);
  EXPECT_EQ(std::set<int>(d.kept.begin(), d.kept.end()).size(), d.kept.size());
  for (int i = 0; i < n; ++i) EXPECT_EQ(d.mesh.V.row(i), s.V.row(d.kept[i]));
  ASSERT_EQ(static_cast<int>(d.nearest.size()), s.V.rows());
  const double spacing = std::sqrt(4 * 3.14159 / n);  // typical edge of the coarse mesh
  for (int v = 0; v < s.V.rows(); ++v) {
    ASSERT_GE(d.nearest[v], 0);
    EXPECT_LT((d.mesh.V.row(d.nearest[v]) - s.V.row(v)).norm(), 1.5 * spacing) << v;
  }
  // A kept vertex maps to itself.
  for (int i = 0; i < n; ++i) EXPECT_EQ(d.nearest[d.kept[i]], i);
  // Nothing to do: identity.
  const Decimation same = decimate(s, 100000);
  EXPECT_EQ(same.mesh.V.rows(), s.V.rows());
  EXPECT_EQ(same.kept[17], 17);
}

TEST(Remesh, RejectsNonManifoldInput) {
  Mesh m;
  m.V.resize(5, 3);
  m.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, -1, 0;
  m.F.resize(3, 3);
  m.F << 0, 1, 2, 0, 1, 3, 0, 1, 4;  // edge (0, 1) in three faces
  EXPECT_THROW(loop_subdivide(m, 1), std::invalid_argument);
}

}  // namespace
}  // namespace bsc

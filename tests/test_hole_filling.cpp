// Caps over holes (hole_filling.h): a sphere with patches cut out comes back closed,
// consistently oriented and about as large as the whole sphere, with its own vertices
// untouched; closed meshes and rims that cannot be walked are left as they are.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "hole_filling.h"
#include "test_support.h"
#include "topology.h"

namespace bsc {
namespace {

int boundary_edge_count(const Faces& F) {
  int count = 0;
  for (const auto& e : edge_uses(F)) count += e.faces == 1;
  return count;
}

TEST(HoleFilling, CapsASpheresHolesIntoAClosedOrientedSurface) {
  const Mesh sphere = test::icosphere(4);  // 2562 vertices, unit radius
  Mesh holed = test::cut_hole(sphere, Eigen::Vector3d(0, 0, 1), 0.45);
  holed = test::cut_hole(holed, Eigen::Vector3d(1, 0, 0), 0.3);
  ASSERT_GT(boundary_edge_count(holed.F), 20);
  const FilledMesh filled = fill_holes(holed);
  EXPECT_EQ(filled.holes_filled, 2);
  EXPECT_EQ(filled.holes_left, 0);
  EXPECT_EQ(filled.original_vertices, holed.num_vertices());
  EXPECT_EQ(filled.mesh.V.topRows(holed.num_vertices()), holed.V);
  EXPECT_EQ(filled.mesh.F.topRows(holed.num_faces()), holed.F);
  // Closed and consistently oriented: every edge has two faces, one each way.
  for (const auto& e : edge_uses(filled.mesh.F)) {
    ASSERT_EQ(e.faces, 2) << "edge " << e.a << "-" << e.b;
    ASSERT_EQ(e.forward, 1) << "edge " << e.a << "-" << e.b;
  }
  const int V = filled.mesh.num_vertices(), F = filled.mesh.num_faces();
  const int E = static_cast<int>(unique_edges(filled.mesh.F).rows());
  EXPECT_EQ(V - E + F, 2);  // a sphere again
  // The caps span the holes: the area is back near the sphere's (flat caps fall a little
  // short of the missing spherical patches), and the caps' vertices are sampled about as
  // densely as the rest, inside the sphere and near it.
  const double area = surface_area(filled.mesh.V, filled.mesh.F);
  const double sphere_area = surface_area(sphere.V, sphere.F);
  EXPECT_GT(area, 0.97 * sphere_area);
  EXPECT_LE(area, 1.001 * sphere_area);
  const int cap_vertices = V - holed.num_vertices();
  const int missing = sphere.num_vertices() - holed.num_vertices();
  EXPECT_GT(cap_vertices, missing / 2);
  EXPECT_LT(cap_vertices, 2 * missing);
  std::cout << "[ info ] " << missing << " vertices cut out, " << cap_vertices << " in the caps\n";
  for (int v = holed.num_vertices(); v < V; ++v) {
    const double r = filled.mesh.V.row(v).norm();
    EXPECT_LE(r, 1.0 + 1e-9);
    EXPECT_GT(r, 0.85);
  }
  // Outward faces, as the sphere's: the enclosed volume is positive.
  double volume = 0;
  for (int f = 0; f < F; ++f) {
    const Eigen::Vector3d a = filled.mesh.V.row(filled.mesh.F(f, 0)),
                          b = filled.mesh.V.row(filled.mesh.F(f, 1)),
                          c = filled.mesh.V.row(filled.mesh.F(f, 2));
    volume += a.dot(b.cross(c)) / 6;
  }
  EXPECT_NEAR(volume, 4.0 / 3.0 * std::numbers::pi, 0.05 * volume);
}

TEST(HoleFilling, LeavesClosedMeshesAndPointSetsAlone) {
  const Mesh sphere = test::icosphere(2);
  const FilledMesh filled = fill_holes(sphere);
  EXPECT_EQ(filled.holes_filled, 0);
  EXPECT_EQ(filled.mesh.V, sphere.V);
  EXPECT_EQ(filled.mesh.F, sphere.F);
  Mesh points;
  points.V = sphere.V;
  EXPECT_EQ(fill_holes(points).mesh.num_faces(), 0);
}

TEST(HoleFilling, LeavesARimItCannotWalkOpen) {
  // Two holes that share one rim vertex (a bow-tie there): both rims run through it and
  // are ambiguous, so they are reported and left open, and the mesh is unchanged.
  const Mesh sphere = test::icosphere(3);
  int apex = 0;
  sphere.V.col(2).maxCoeff(&apex);
  std::vector<int> around;
  for (int f = 0; f < sphere.num_faces(); ++f)
    for (int c = 0; c < 3; ++c)
      if (sphere.F(f, c) == apex) around.push_back(f);
  ASSERT_GE(around.size(), 5u);
  // Drop two non-adjacent faces of the apex's fan: two boundary loops through the apex.
  std::vector<char> drop(sphere.num_faces(), 0);
  drop[around[0]] = 1;
  int other = -1;
  for (size_t k = 1; k < around.size() && other < 0; ++k) {
    int shared = 0;
    for (int c = 0; c < 3; ++c)
      for (int d = 0; d < 3; ++d) shared += sphere.F(around[0], c) == sphere.F(around[k], d);
    if (shared == 1) other = around[k];
  }
  ASSERT_GE(other, 0);
  drop[other] = 1;
  Mesh holed = sphere;
  holed.F.resize(sphere.num_faces() - 2, 3);
  for (int f = 0, g = 0; f < sphere.num_faces(); ++f)
    if (!drop[f]) holed.F.row(g++) = sphere.F.row(f);
  const FilledMesh filled = fill_holes(holed);
  EXPECT_EQ(filled.holes_filled, 0);
  EXPECT_GE(filled.holes_left, 1);
  EXPECT_EQ(filled.mesh.V, holed.V);
  EXPECT_EQ(filled.mesh.F, holed.F);
}

}  // namespace
}  // namespace bsc

// Non-rigid registration: walking the target's edges for closest points (and the source's
// for the reverse pairs' nearest vertices) must register as the exact k-d tree queries do,
// on a bent capsule whose true correspondence is known.
#include <gtest/gtest.h>

#include <cmath>

#include "geodesics.h"
#include "mesh.h"
#include "nonrigid_registration.h"
#include "test_support.h"

namespace bsc {
namespace {

// The capsule (along z) bent about the y axis: a point at height z turns by bend * z.
Mesh bent(const Mesh& mesh, double bend) {
  Mesh out = mesh;
  for (int i = 0; i < mesh.num_vertices(); ++i) {
    const double a = bend * mesh.V(i, 2), x = mesh.V(i, 0), z = mesh.V(i, 2);
    out.V(i, 0) = std::cos(a) * x + std::sin(a) * z;
    out.V(i, 2) = -std::sin(a) * x + std::cos(a) * z;
  }
  return out;
}

TEST(Registration, WalkingClosestPointsRegistersLikeTheTree) {
  const Mesh source = test::capsule(2.0, 0.3, 40, 24);
  const Mesh target = bent(source, 0.6);
  const FastMarching fm(source.V, source.F);
  const DeformationGraph graph = deformation_graph(source, fm, 40);
  const double sqrt_area = std::sqrt(surface_area(target.V, target.F));
  // A weak prior: the true images of every 8th vertex only.
  Eigen::VectorXd trust = Eigen::VectorXd::Zero(source.num_vertices());
  for (int i = 0; i < source.num_vertices(); i += 8) trust[i] = 1;
  RegistrationOptions tree;
  tree.iterations = 15;
  tree.walk_closest_points = false;
  RegistrationOptions walk = tree;
  walk.walk_closest_points = true;
  const RegistrationTarget with_edges(target);
  const auto a = register_nonrigid(source, graph, with_edges, target.V, trust, sqrt_area, walk);
  const auto b = register_nonrigid(source, graph, with_edges, target.V, trust, sqrt_area, tree);
  // Both onto the surface, close to the true images, and close to each other.
  const double ta = (a.deformed - target.V).rowwise().norm().mean() / sqrt_area;
  const double tb = (b.deformed - target.V).rowwise().norm().mean() / sqrt_area;
  const double ab = (a.deformed - b.deformed).rowwise().norm().mean() / sqrt_area;
  std::cout << "mean distance from the true images / sqrt(area): walk " << ta << ", tree " << tb
            << "; walk vs tree " << ab << '\n';
  EXPECT_LT(a.residual.back(), 0.005);
  EXPECT_LT(ta, 0.02);
  EXPECT_LT(ta, 1.5 * tb + 1e-3);
  EXPECT_LT(ab, 0.01);
  EXPECT_NEAR(a.residual.back(), b.residual.back(), 0.25 * b.residual.back() + 1e-4);
  // Bare points have no edges to walk: the same target without adjacency uses the tree
  // for the forward pairs (the reverse pairs still walk the source, to the same vertices).
  const RegistrationTarget points_only(target.V, vertex_normals(target.V, target.F));
  const auto c = register_nonrigid(source, graph, points_only, target.V, trust, sqrt_area, walk);
  EXPECT_EQ((c.deformed - b.deformed).cwiseAbs().maxCoeff(), 0.0);
}

}  // namespace
}  // namespace bsc

// Generalised winding number: 1 inside, 0 outside, robust on open and flipped surfaces.
#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "test_support.h"
#include "winding_number.h"

namespace bsc {
namespace {

TEST(WindingNumber, OneInsideZeroOutsideASphere) {
  const Mesh s = test::icosphere(3, 1.0);
  EXPECT_NEAR(winding_number(s.V, s.F, Eigen::Vector3d(0, 0, 0)), 1.0, 1e-9);
  EXPECT_NEAR(winding_number(s.V, s.F, Eigen::Vector3d(0.5, 0.3, -0.2)), 1.0, 1e-9);
  EXPECT_NEAR(winding_number(s.V, s.F, Eigen::Vector3d(1.5, 0, 0)), 0.0, 1e-9);
  EXPECT_NEAR(winding_number(s.V, s.F, Eigen::Vector3d(0, -7, 2)), 0.0, 1e-9);
}

TEST(WindingNumber, TorusHoleIsOutsideTubeIsInside) {
  const Mesh t = test::torus(48, 24, 1.0, 0.3);
  EXPECT_NEAR(winding_number(t.V, t.F, Eigen::Vector3d(0, 0, 0)), 0.0, 1e-9);
  EXPECT_NEAR(winding_number(t.V, t.F, Eigen::Vector3d(1.0, 0, 0)), 1.0, 1e-9);
  EXPECT_NEAR(winding_number(t.V, t.F, Eigen::Vector3d(0, 0, -1.1)), 1.0, 1e-9);
}

TEST(WindingNumber, InwardOrientationGivesMinusOne) {
  Mesh s = test::icosphere(2);
  s.F.col(1).swap(s.F.col(2));
  EXPECT_NEAR(winding_number(s.V, s.F, Eigen::Vector3d::Zero()), -1.0, 1e-9);
  EXPECT_FALSE(is_inside(winding_number(s.V, s.F, Eigen::Vector3d::Zero())));
}

TEST(WindingNumber, HalfForTheCentreOfAHemisphere) {
  // An open surface: the winding number degrades gracefully, here exactly one half.
  const Mesh s = test::icosphere(4);
  std::vector<Eigen::Vector3i> kept;
  for (int f = 0; f < s.num_faces(); ++f) {
    const double y = (s.V.row(s.F(f, 0)) + s.V.row(s.F(f, 1)) + s.V.row(s.F(f, 2))).y();
    if (y > 0) kept.push_back(s.F.row(f).transpose());
  }
  Faces F(kept.size(), 3);
  for (size_t k = 0; k < kept.size(); ++k) F.row(k) = kept[k].transpose();
  const double w = winding_number(s.V, F, Eigen::Vector3d(0, -1e-3, 0));
  EXPECT_GT(w, 0.4);
  EXPECT_LT(w, 0.6);
}

TEST(WindingNumber, SolidAngleOfAnOctantFaceIsAnEighthOfTheSphere) {
  const double omega = solid_angle(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 0, 0),
                                   Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 0, 1));
  // Seen from the origin the flat triangle covers exactly the spherical octant: 4 pi / 8.
  EXPECT_NEAR(omega, std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(solid_angle(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 1),
                          Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(1, 0, 0)),
              -omega, 1e-12);
}

TEST(WindingNumber, BatchedAgreesWithSingleOnEveryThreadCount) {
  const Mesh s = test::capsule(2.0, 0.5, 6, 16);
  Vertices P(50, 3);
  for (int i = 0; i < 50; ++i) P.row(i) << 0.02 * i - 0.5, 0.06 * i - 0.5, 0.01 * i;
  const Eigen::VectorXd one = winding_numbers(s.V, s.F, P, 1);
  const Eigen::VectorXd two = winding_numbers(s.V, s.F, P, 2);
  for (int i = 0; i < 50; ++i) {
    EXPECT_NEAR(one[i], winding_number(s.V, s.F, P.row(i).transpose()), 1e-12);
    EXPECT_DOUBLE_EQ(one[i], two[i]);
  }
}

}  // namespace
}  // namespace bsc

namespace bsc {
namespace {

// The hierarchy must give the brute-force sum wherever the point is: inside, outside, near
// the surface, on closed meshes, on an open one and on a soup with flipped triangles.
void expect_tree_matches_brute_force(const Mesh& m, const char* what) {
  const WindingNumberTree tree(m.V, m.F);
  std::mt19937 rng(11);
  const Eigen::Vector3d lo = m.V.colwise().minCoeff().transpose(),
                        hi = m.V.colwise().maxCoeff().transpose();
  std::uniform_real_distribution<double> unit(-0.25, 1.25);
  std::uniform_int_distribution<int> vertex(0, static_cast<int>(m.V.rows()) - 1);
  std::normal_distribution<double> jitter(0.0, 1e-3);
  Vertices points(400, 3);
  for (int i = 0; i < 400; ++i) {
    if (i % 2 == 0) {
      for (int d = 0; d < 3; ++d) points(i, d) = lo[d] + unit(rng) * (hi[d] - lo[d]);
    } else {  // close to the surface
      points.row(i) = m.V.row(vertex(rng));
      for (int d = 0; d < 3; ++d) points(i, d) += jitter(rng);
    }
  }
  const Eigen::VectorXd brute = winding_numbers(m.V, m.F, points, 1);
  const Eigen::VectorXd fast = tree(points, 2);
  for (int i = 0; i < 400; ++i) ASSERT_NEAR(fast[i], brute[i], 1e-9) << what << ", point " << i;
  EXPECT_GT((brute.array() > 0.5).count(), 20) << what;  // some points are inside
}

TEST(WindingNumberTree, MatchesTheBruteForceSum) {
  expect_tree_matches_brute_force(test::icosphere(4), "sphere");
  expect_tree_matches_brute_force(test::torus(48, 24, 1.0, 0.3), "torus");
  expect_tree_matches_brute_force(test::capsule(2.0, 0.5, 12, 24), "capsule");
  // Open: a third of the sphere's faces removed.
  Mesh open = test::icosphere(4);
  Faces kept(open.F.rows(), 3);
  int k = 0;
  for (Eigen::Index f = 0; f < open.F.rows(); ++f)
    if (open.V.row(open.F(f, 0)).z() < 0.4) kept.row(k++) = open.F.row(f);
  open.F = kept.topRows(k);
  expect_tree_matches_brute_force(open, "open sphere");
  // Soup: every fifth triangle flipped.
  Mesh soup = test::capsule(2.0, 0.5, 12, 24);
  for (Eigen::Index f = 0; f < soup.F.rows(); f += 5) std::swap(soup.F(f, 1), soup.F(f, 2));
  expect_tree_matches_brute_force(soup, "soup");
}

TEST(WindingNumberTree, EmptyMeshGivesZero) {
  const WindingNumberTree tree(Vertices(0, 3), Faces(0, 3));
  EXPECT_EQ(tree(Eigen::Vector3d(0, 0, 0)), 0.0);
}

}  // namespace
}  // namespace bsc

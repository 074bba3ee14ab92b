// Point sets: the 2D Delaunay triangulation, neighbourhood size, PCA normals and their
// orientation, one-rings and the mesh reconstructed from them.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>

#include "delaunay_2d.h"
#include "one_rings.h"
#include "point_cloud.h"
#include "point_samples.h"
#include "test_support.h"
#include "validation.h"

namespace bsc {
namespace {

Points2 random_points_2d(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Points2 P(n, 2);
  for (int i = 0; i < n; ++i) P.row(i) << u(rng), u(rng);
  return P;
}

// Counter-clockwise Delaunay neighbours of every point, from a global triangulation.
std::vector<std::vector<int>> rings_of(int n, const Faces& F) {
  std::vector<std::map<int, int>> next(n);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) next[F(f, k)][F(f, (k + 1) % 3)] = F(f, (k + 2) % 3);
  std::vector<std::vector<int>> rings(n);
  for (int i = 0; i < n; ++i) {
    if (next[i].empty()) continue;
    const int start = next[i].begin()->first;
    int a = start;
    do {
      rings[i].push_back(a);
      auto it = next[i].find(a);
      if (it == next[i].end()) break;
      a = it->second;
    } while (a != start && rings[i].size() <= next[i].size());
  }
  return rings;
}

// Same cyclic sequence (any starting point).
bool same_cycle(const std::vector<int>& a, const std::vector<int>& b) {
  if (a.size() != b.size() || a.empty()) return false;
  const auto it = std::find(b.begin(), b.end(), a[0]);
  if (it == b.end()) return false;
  const size_t s = it - b.begin();
  for (size_t r = 0; r < a.size(); ++r)
    if (a[r] != b[(s + r) % b.size()]) return false;
  return true;
}

std::vector<int> ring_vector(const OneRings& rings, int i) {
  return std::vector<int>(rings.ring(i), rings.ring(i) + rings.size(i));
}

TEST(Delaunay2d, EmptyCircumcirclesAndEulerCount) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const Points2 P = random_points_2d(400, seed);
    const Faces F = delaunay_triangulation_2d(P);
    auto pt = [&](int i) { return Eigen::Vector2d(P.row(i).transpose()); };
    int violations = 0;
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
      const auto a = pt(F(f, 0)), b = pt(F(f, 1)), c = pt(F(f, 2));
      ASSERT_GT(orientation_2d(a, b, c), 0) << "triangle " << f << " is not counter-clockwise";
      for (int i = 0; i < P.rows(); ++i)
        if (i != F(f, 0) && i != F(f, 1) && i != F(f, 2) && in_circle_2d(a, b, c, pt(i)) > 1e-12)
          ++violations;
    }
    EXPECT_EQ(violations, 0) << "seed " << seed;
    // A triangulation of the convex hull: every edge in one or two triangles, the one-triangle
    // edges form the hull, and there are 2n - 2 - h triangles.
    std::map<std::pair<int, int>, int> uses;
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      for (int k = 0; k < 3; ++k) ++uses[std::minmax(F(f, k), F(f, (k + 1) % 3))];
    int hull = 0;
    for (const auto& [e, count] : uses) {
      ASSERT_LE(count, 2);
      hull += count == 1;
    }
    EXPECT_EQ(F.rows(), 2 * P.rows() - 2 - hull) << "seed " << seed;
  }
}

TEST(Delaunay2d, DegenerateInputsGiveNoBadTriangles) {
  Points2 line(5, 2);
  line << 0, 0, 1, 1, 2, 2, 3, 3, 4, 4;
  EXPECT_EQ(delaunay_triangulation_2d(line).rows(), 0);
  Points2 twice(6, 2);
  twice << 0, 0, 1, 0, 0, 1, 1, 1, 1, 0, 0, 0;  // two duplicates
  const Faces F = delaunay_triangulation_2d(twice);
  EXPECT_EQ(F.rows(), 2);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) EXPECT_LT(F(f, k), 4) << "a duplicate point was triangulated";
  EXPECT_EQ(delaunay_triangulation_2d(Points2(2, 2)).rows(), 0);
}

TEST(PointCloud, NeighbourhoodSizeFollowsThePaper) {
  EXPECT_EQ(neighborhood_size(100), 8);
  EXPECT_EQ(neighborhood_size(1000), 12);
  EXPECT_EQ(neighborhood_size(2000), 24);
  EXPECT_EQ(neighborhood_size(10000), 30);
  PointCloudOptions o;
  o.size = 0.001;
  EXPECT_EQ(neighborhood_size(10000, o), 10);
}

TEST(PointCloud, RejectsTooFewOrNonFinitePoints) {
  EXPECT_THROW(point_cloud(Vertices::Zero(3, 3)), std::invalid_argument);
  Vertices P = test::random_sphere_points(50);
  P(7, 1) = std::nan("");
  EXPECT_THROW(point_cloud(P), std::invalid_argument);
}

// On a plane (tilted in space) the rings of interior points are exactly the global 2D
// Delaunay triangulation's: 30 neighbours hold every Delaunay neighbour of a random sample.
TEST(OneRings, MatchGlobalDelaunayOnAPlane) {
  const int n = 2000;
  const Vertices flat = test::random_plane_points(n, 5);
  const Eigen::Matrix3d R =
      (Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized())).toRotationMatrix();
  const Vertices P = (flat * R.transpose()).rowwise() + Eigen::RowVector3d(0.3, -1.0, 2.0);
  const PointCloud cloud = point_cloud(P);
  ASSERT_EQ(cloud.knn.k, 24);
  const OneRings rings = one_rings(cloud);
  const auto expected = rings_of(n, delaunay_triangulation_2d(flat.leftCols(2)));
  const Eigen::Vector3d plane_normal = R.col(2);
  int interior = 0, matched = 0, mismatched = 0, explained = 0;
  for (int i = 0; i < n; ++i) {
    const double x = flat(i, 0), y = flat(i, 1);
    if (std::min({x, y, 1 - x, 1 - y}) < 0.08) continue;
    ++interior;
    EXPECT_TRUE(rings.closed[i]) << "point " << i;
    std::vector<int> want = expected[i];
    // The ring turns counter-clockwise about the point's normal, whichever way it points.
    if (cloud.normals.row(i).dot(plane_normal.transpose()) < 0)
      std::reverse(want.begin(), want.end());
    const bool same = same_cycle(ring_vector(rings, i), want);
    matched += same;
    if (!same) {
      // The only allowed reason: a Delaunay neighbour (the far end of a long, thin triangle)
      // is not among the k nearest points, so the local triangulation cannot see it.
      const int* nb = cloud.knn.of(i);
      bool outside = false;
      for (int j : want)
        outside = outside || std::find(nb, nb + cloud.knn.k, j) == nb + cloud.knn.k;
      ++mismatched;
      explained += outside;
    }
  }
  ASSERT_GT(interior, 1300);
  EXPECT_EQ(explained, mismatched)
      << "rings that differ although the k nearest hold every Delaunay neighbour";
  // About 1 % of a uniform random sample has a Delaunay neighbour beyond its 24 nearest.
  EXPECT_GE(matched, 0.985 * interior) << matched << " of " << interior << " rings match";
}

// Each consecutive pair of ring neighbours turns counter-clockwise about the normal.
int misordered_rings(const PointCloud& cloud, const OneRings& rings) {
  int bad = 0;
  for (int i = 0; i < cloud.num_points(); ++i) {
    const Eigen::Vector3d c = cloud.P.row(i).transpose(), n = cloud.normals.row(i).transpose();
    const int s = rings.size(i);
    bool ok = true;
    for (int a = 0; a < s; ++a) {
      const Eigen::Vector3d p = cloud.P.row(rings.ring(i)[a]).transpose() - c;
      const Eigen::Vector3d q = cloud.P.row(rings.ring(i)[(a + 1) % s]).transpose() - c;
      ok = ok && p.cross(q).dot(n) > 0;
    }
    bad += !ok;
  }
  return bad;
}

TEST(OneRings, ClosedOrderedAndSymmetricOnSpheres) {
  struct Case {
    const char* name;
    Vertices P;
    double within_4_10;  // share of rings with 4-10 neighbours
  };
  // The Fibonacci sphere is nearly evenly spread (every point has 5-7 Delaunay neighbours);
  // a uniform random sample has Delaunay degrees from 3 to ~12 (about 2 % outside 4-10).
  const Case cases[] = {{"fibonacci", test::fibonacci_sphere_points(3000), 1.0},
                        {"random", test::random_sphere_points(3000, 11), 0.97}};
  for (const auto& c : cases) {
    const PointCloud cloud = point_cloud(c.P);
    for (int i = 0; i < cloud.num_points(); ++i)
      ASSERT_GT(cloud.normals.row(i).dot(cloud.P.row(i)), 0.99)
          << c.name << ": normal " << i << " not outward";
    const OneRings rings = one_rings(cloud);
    int closed = 0, in_range = 0, symmetric = 0, total = 0;
    for (int i = 0; i < cloud.num_points(); ++i) {
      closed += rings.closed[i];
      in_range += rings.size(i) >= 4 && rings.size(i) <= 10;
      for (int a = 0; a < rings.size(i); ++a) {
        const int j = rings.ring(i)[a];
        ++total;
        symmetric += std::count(rings.ring(j), rings.ring(j) + rings.size(j), i) == 1;
      }
    }
    EXPECT_EQ(closed, cloud.num_points()) << c.name;
    EXPECT_GE(in_range, c.within_4_10 * cloud.num_points()) << c.name;
    EXPECT_EQ(misordered_rings(cloud, rings), 0) << c.name;
    // Neighbouring tangent planes differ slightly, so a few Delaunay edges are seen from one
    // side only (near-cocircular quads).
    EXPECT_GE(symmetric, 0.98 * total) << c.name << ": " << symmetric << " of " << total;
  }
}

TEST(RingMesh, IsAClosedOrientedSphereOnAnEvenSample) {
  const PointCloud cloud = point_cloud(test::fibonacci_sphere_points(3000));
  const RingTriangles soup = ring_triangles(one_rings(cloud));
  int consistent = 0;
  for (int f = 0; f < soup.num_faces(); ++f) consistent += soup.multiplicity[f] == 3;
  EXPECT_GE(consistent, 0.95 * soup.num_faces());
  const Faces F = ring_mesh(soup, cloud.P);
  const RingMeshStats s = ring_mesh_stats(cloud.num_points(), F);
  EXPECT_EQ(s.covered_points, cloud.num_points());
  EXPECT_EQ(s.misoriented_edges, 0);
  EXPECT_EQ(s.non_manifold_edges, 0);
  EXPECT_EQ(s.components, 1);
  // Holes are left where the three fans of a triangle disagree: few, small.
  EXPECT_LE(s.boundary_edges, 0.01 * 3 * F.rows());
  // Every face outward.
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = cloud.P.row(F(f, 0)), b = cloud.P.row(F(f, 1)),
                          c = cloud.P.row(F(f, 2));
    ASSERT_GT((b - a).cross(c - a).dot(a + b + c), 0) << "face " << f;
  }
}

// Normals of a torus (a hole: the centroid test alone would get the inner ring wrong) and of
// the crane's points (thin limbs close together) against the meshes' own normals.
TEST(PointCloud, SpanningTreeOrientationAgreesWithMeshNormals) {
  const Mesh t = test::torus(48, 96, 1.0, 0.35);
  const PointCloud cloud = point_cloud(t.V);
  const auto mesh_normals = vertex_normals(t.V, t.F);
  int agree = 0;
  for (int i = 0; i < cloud.num_points(); ++i)
    agree += cloud.normals.row(i).dot(mesh_normals.row(i)) > 0;
  EXPECT_EQ(agree, cloud.num_points());
  PointCloudOptions centroid;
  centroid.orientation = NormalOrientation::Centroid;
  const PointCloud naive = point_cloud(t.V, centroid);
  int naive_agree = 0;
  for (int i = 0; i < naive.num_points(); ++i)
    naive_agree += naive.normals.row(i).dot(mesh_normals.row(i)) > 0;
  EXPECT_LT(naive_agree, 0.9 * naive.num_points()) << "the torus should defeat the centroid rule";
}

TEST(PointCloud, CranePointNormalsAgreeWithTheMesh) {
  BSC_REQUIRE_SHARED(path, "vlasic-crane/mesh_0000.obj");
  const Mesh mesh = load_mesh(path).mesh;
  std::vector<int> order;
  const Vertices P = test::shuffled_subset(mesh.V, mesh.num_vertices() / 2, 3, order);
  const PointCloud cloud = point_cloud(P);
  const auto mesh_normals = vertex_normals(mesh.V, mesh.F);
  int agree = 0;
  for (int i = 0; i < cloud.num_points(); ++i)
    agree += cloud.normals.row(i).dot(mesh_normals.row(order[i])) > 0;
  EXPECT_GE(agree, 0.98 * cloud.num_points()) << agree << " of " << cloud.num_points();

  const OneRings rings = one_rings(cloud);
  const Faces F = ring_mesh(ring_triangles(rings), cloud.P);
  const RingMeshStats s = ring_mesh_stats(cloud.num_points(), F);
  int closed = 0;
  for (char c : rings.closed) closed += c;
  std::cout << "crane points " << cloud.num_points() << " (k " << cloud.knn.k << "): normals agree "
            << agree << ", closed rings " << closed << "; ring mesh: faces " << s.faces
            << ", covered " << s.covered_points << ", boundary edges " << s.boundary_edges
            << ", non-manifold edges " << s.non_manifold_edges << ", misoriented edges "
            << s.misoriented_edges << ", components " << s.components << ", chi "
            << s.euler_characteristic << '\n';
  EXPECT_GE(closed, 0.97 * cloud.num_points());
  EXPECT_GE(s.covered_points, 0.97 * cloud.num_points());
}

}  // namespace
}  // namespace bsc

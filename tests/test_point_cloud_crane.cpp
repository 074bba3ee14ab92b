// Point-set targets on real data: crane frames as points (faces dropped, order shuffled,
// half the points removed at random). The SIHKS of the point-cloud Laplacian must agree with
// the mesh's at the same surface points, and a mesh source must correspond to such a target
// about as well as to the mesh itself.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "correspondence.h"
#include "correspondence_eval.h"
#include "geodesics.h"
#include "one_rings.h"
#include "operators.h"
#include "point_cloud_operators.h"
#include "point_samples.h"
#include "point_set_features.h"
#include "sihks.h"
#include "spectrum.h"
#include "test_support.h"
#include "validation.h"

namespace bsc {
namespace {

// Rank test: for each point, where the distance from its point-cloud SIHKS to the mesh
// SIHKS of its own vertex falls among the distances to `draws` random vertices (0: closer
// than all of them).
TEST(PointCloudCrane, SihksAgreesWithTheMeshAtCorrespondingPoints) {
  BSC_REQUIRE_SHARED(path, "vlasic-crane/mesh_0000.obj");
  const Mesh mesh = load_mesh(path).mesh;
  const Eigen::MatrixXd mesh_sihks = scale_invariant_hks(laplace_spectrum(mesh.V, mesh.F, 40));
  std::vector<int> order;
  const Vertices P = test::shuffled_subset(mesh.V, mesh.num_vertices() / 2, 17, order);
  const MeshOperators ops = point_cloud_operators(P);
  const Eigen::MatrixXd point_sihks = scale_invariant_hks(laplace_spectrum(ops, 40));
  ASSERT_EQ(point_sihks.rows(), P.rows());

  std::mt19937 rng(5);
  std::uniform_int_distribution<int> any(0, mesh.num_vertices() - 1);
  const int draws = 100;
  std::vector<double> rank(P.rows());
  double true_sum = 0, random_sum = 0;
  for (int i = 0; i < P.rows(); ++i) {
    const double own = (point_sihks.row(i) - mesh_sihks.row(order[i])).norm();
    int closer = 0;
    for (int r = 0; r < draws; ++r) {
      const double other = (point_sihks.row(i) - mesh_sihks.row(any(rng))).norm();
      closer += other < own;
      random_sum += other / draws;
    }
    true_sum += own;
    rank[i] = static_cast<double>(closer) / draws;
  }
  std::vector<double> sorted = rank;
  std::sort(sorted.begin(), sorted.end());
  const double median = sorted[sorted.size() / 2], p90 = sorted[sorted.size() * 9 / 10];
  std::cout << "SIHKS rank of the true vertex among " << draws << " random ones: median " << median
            << ", 90th percentile " << p90 << "; mean distance true " << true_sum / P.rows()
            << ", random " << random_sum / P.rows() << '\n';
  // SIHKS varies smoothly over the surface, so vertices near the true one score about as
  // well: a rank of a few percent is what a good descriptor achieves; random is 0.5.
  // Measured: median 0, 90th percentile 0.02, mean distance ratio 0.11.
  EXPECT_LT(median, 0.02);
  EXPECT_LT(p90, 0.1);
  EXPECT_LT(true_sum, 0.25 * random_sum);
}

// Frame 130: the legs touch (the captured surfaces even interpenetrate), so the fans of
// points there mix both legs, and heat geodesics on the point-cloud operators take the
// shortcut. Sources: the mesh's base points in this frame (head, hands, feet). Dropping the
// triangles across the contact (without_shortcuts) must repair most of the damage; the foot
// (4190) stays shortcut through points the weak-point rule keeps (see one_rings.h).
TEST(PointCloudCrane, GeodesicsMostlyAvoidShortcutsAcrossTouchingLegs) {
  BSC_REQUIRE_SHARED(path, "vlasic-crane/mesh_0130.obj");
  const Mesh mesh = load_mesh(path).mesh;
  const FastMarching fm(mesh.V, mesh.F);
  const std::vector<int> sources = {4316, 4190, 101, 36, 9258};
  int off[2] = {0, 0}, counted = 0;
  for (const int pruned : {0, 1}) {
    PointCloudOptions o;
    o.shortcut_hops = pruned ? 3 : 0;
    const PointCloud cloud = point_cloud(mesh.V, o);
    auto ops =
        std::make_shared<const MeshOperators>(point_cloud_operators(cloud, one_rings(cloud)));
    const HeatGeodesicSolver heat(mesh.V, ops->faces, ops);
    const Eigen::MatrixXd d = heat.distances(sources);
    for (size_t s = 0; s < sources.size(); ++s) {
      const Eigen::VectorXd exact = fm.distance({sources[s]});
      int source_off = 0;
      for (int i = 0; i < mesh.num_vertices(); ++i) {
        if (exact[i] < 0.1) continue;
        counted += pruned;
        source_off += std::abs(d(i, s) - exact[i]) > 0.1 * exact[i];
      }
      off[pruned] += source_off;
      std::cout << (pruned ? "pruned" : "kept") << " shortcuts, source " << sources[s] << ": "
                << source_off << " points off by > 10 %\n";
    }
  }
  // Measured: 10681 without pruning, 7094 with it, of 49k.
  EXPECT_GT(off[0], counted / 6) << "the legs no longer touch in this frame?";
  EXPECT_LT(off[1], 0.75 * off[0]);
}

// Mesh source (frame 0) to a point-set target (frame 100 as half its points, shuffled),
// scored on the target's real mesh against the ground truth (shared connectivity).
TEST(PointCloudCrane, MeshSourceCorrespondsToAPointSetTarget) {
  BSC_REQUIRE_SHARED(source_path, "vlasic-crane/mesh_0000.obj");
  BSC_REQUIRE_SHARED(target_path, "vlasic-crane/mesh_0100.obj");
  const Mesh source = load_mesh(source_path).mesh;
  const Mesh target = load_mesh(target_path).mesh;
  ASSERT_EQ(source.num_vertices(), target.num_vertices());
  std::vector<int> order;
  const Vertices P = test::shuffled_subset(target.V, target.num_vertices() / 2, 23, order);

  const CorrespondenceOptions options;
  const ShapeFeatures s = shape_features(source, options, true);
  const PointSetFeatures t = point_set_features(P, options);
  std::cout << "ring mesh of the target points: " << t.mesh_stats.faces << " faces, "
            << t.mesh_stats.covered_points << " of " << P.rows() << " points covered, "
            << t.mesh_stats.boundary_edges << " boundary edges, " << t.mesh_stats.non_manifold_edges
            << " non-manifold\n";
  const CorrespondenceResult r = correspond(s, t.shape, options);
  ASSERT_EQ(r.map.size(), static_cast<size_t>(source.num_vertices()));
  // Back to the target mesh's vertex numbering: point j is target vertex order[j].
  std::vector<int> map(r.map.size()), truth(r.map.size());
  for (size_t v = 0; v < r.map.size(); ++v) {
    map[v] = order[r.map[v]];
    truth[v] = static_cast<int>(v);
  }
  const FastMarching fm(target.V, target.F);
  const MapError e =
      geodesic_map_error(fm, std::sqrt(surface_area(target.V, target.F)), map, truth, 4);
  std::cout << "point-set target: mean error " << e.mean << ", under 0.05: " << e.under_005
            << ", base pairs " << r.base_pairs.size() << ", confidence " << r.confidence << '\n';
  // Half the points are gone, so even a perfect map is off by about half a point spacing
  // (~0.004 sqrt(area)); the mesh-to-mesh map on this frame scores ~0.03.
  EXPECT_FALSE(e.failed);
  EXPECT_LT(e.mean, 0.06);

  // The source embedded with the point-cloud geodesics too: one discretisation on both sides.
  ShapeFeatures consistent = s;
  use_point_cloud_distances(consistent);
  EXPECT_EQ(consistent.base.vertices, s.base.vertices);
  const CorrespondenceResult rc = correspond(consistent, t.shape, options);
  for (size_t v = 0; v < rc.map.size(); ++v) map[v] = order[rc.map[v]];
  const MapError ec =
      geodesic_map_error(fm, std::sqrt(surface_area(target.V, target.F)), map, truth, 4);
  std::cout << "with point-cloud distances on the source: mean error " << ec.mean
            << ", under 0.05: " << ec.under_005 << '\n';
  EXPECT_FALSE(ec.failed);
  EXPECT_LT(ec.mean, 0.05);
}

// The registration onto points + normals is the mesh registration with the mesh's normals.
TEST(PointCloudCrane, RegistrationOntoPointsWithNormalsMatchesTheMeshOverload) {
  BSC_REQUIRE_SHARED(source_path, "vlasic-crane/mesh_0000.obj");
  BSC_REQUIRE_SHARED(target_path, "vlasic-crane/mesh_0010.obj");
  const Mesh source = load_mesh(source_path).mesh;
  const Mesh target = load_mesh(target_path).mesh;
  const FastMarching fm(source.V, source.F);
  const DeformationGraph graph = deformation_graph(source, fm, 60);
  const double sqrt_area = std::sqrt(surface_area(target.V, target.F));
  RegistrationOptions o;
  o.iterations = 3;
  o.walk_closest_points = false;  // bare points have no edges to walk: compare like with like
  const Eigen::VectorXd trust = Eigen::VectorXd::Ones(source.num_vertices());
  const auto a = register_nonrigid(source, graph, target, target.V, trust, sqrt_area, o);
  const auto b = register_nonrigid(source, graph, target.V, vertex_normals(target.V, target.F),
                                   target.V, trust, sqrt_area, o);
  EXPECT_EQ((a.deformed - b.deformed).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(a.residual, b.residual);
  EXPECT_THROW(
      register_nonrigid(source, graph, target.V, Eigen::Matrix<double, Eigen::Dynamic, 3>(3, 3),
                        target.V, trust, sqrt_area, o),
      std::invalid_argument);
}

}  // namespace
}  // namespace bsc

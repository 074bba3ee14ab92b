// BSC dense correspondence end to end: the identity on a mesh against itself, against a
// rigidly moved, scaled and renumbered copy, a mirror image that must not get the swapped
// map, another pose, and a target with another triangulation. Runs on the bundled
// CesiumMan frames (assets/), and on the crane when ../shared is present.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <numeric>
#include <random>

#include "correspondence.h"
#include "correspondence_eval.h"
#include "geodesics.h"
#include "remesh.h"
#include "test_support.h"
#include "validation.h"

namespace bsc {
namespace {

Mesh bundled_frame(int k) {
  char name[32];
  std::snprintf(name, sizeof(name), "frame_%03d.obj", k);
  return load_mesh(test::source_dir() / "assets" / "cesiumman" / "frames" / name).mesh;
}

CorrespondenceResult run(const Mesh& source, const Mesh& target) {
  const CorrespondenceOptions options;
  const ShapeFeatures s = shape_features(source, options, true);
  const ShapeFeatures t = shape_features(target, options, false);
  return correspond(s, t, options);
}

MapError error_of(const Mesh& target, const std::vector<int>& map, const std::vector<int>& truth) {
  const FastMarching geodesics(target.V, target.F);
  const double sqrt_area = std::sqrt(surface_area(target.V, target.F));
  return geodesic_map_error(geodesics, sqrt_area, map, truth);
}

std::vector<int> identity(int n) {
  std::vector<int> v(n);
  std::iota(v.begin(), v.end(), 0);
  return v;
}

void expect_dense(const CorrespondenceResult& r, const Mesh& source, const Mesh& target) {
  ASSERT_EQ(static_cast<int>(r.map.size()), source.num_vertices());
  for (int t : r.map) ASSERT_TRUE(t >= 0 && t < target.num_vertices());
}

TEST(Correspondence, AMeshAgainstItselfGivesTheIdentity) {
  const Mesh m = bundled_frame(0);
  const auto r = run(m, m);
  expect_dense(r, m, m);
  const MapError e = error_of(m, r.map, identity(m.num_vertices()));
  EXPECT_LT(e.mean, 1e-3);
  int exact = 0;
  for (int i = 0; i < m.num_vertices(); ++i) exact += r.map[i] == i;
  EXPECT_GT(exact, 0.99 * m.num_vertices());
}

TEST(Correspondence, RigidlyMovedScaledAndRenumberedCopyMapsBack) {
  const Mesh m = bundled_frame(5);
  // New position of every vertex: rotated, scaled by 2.3, moved, and in a shuffled order.
  std::vector<int> order = identity(m.num_vertices());
  std::mt19937 rng(7);
  std::shuffle(order.begin(), order.end(), rng);  // order[new] = old
  std::vector<int> new_index(m.num_vertices());
  for (int k = 0; k < m.num_vertices(); ++k) new_index[order[k]] = k;
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.9, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  Mesh moved;
  moved.V.resize(m.V.rows(), 3);
  for (int k = 0; k < m.num_vertices(); ++k)
    moved.V.row(k) =
        (2.3 * R * m.V.row(order[k]).transpose() + Eigen::Vector3d(4, -1, 7)).transpose();
  moved.F = m.F;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    for (int c = 0; c < 3; ++c) moved.F(f, c) = new_index[m.F(f, c)];
  const auto r = run(m, moved);
  expect_dense(r, m, moved);
  const MapError e = error_of(moved, r.map, new_index);
  EXPECT_LT(e.mean, 0.005);
  EXPECT_FALSE(e.failed);
}

// A mirror image is intrinsically the same shape: the identity (vertex i to its own
// reflection) is the intrinsically perfect map and it swaps left and right. The method
// must take the person's left side to the mirror person's left side instead.
TEST(Correspondence, AMirrorImageDoesNotGetTheSwappedMap) {
  const Mesh source = bundled_frame(0);
  const Mesh pose = bundled_frame(12);
  Mesh mirror = pose;
  mirror.V.col(0) *= -1.0;
  mirror.F.col(1).swap(mirror.F.col(2));  // keep the faces outward
  const auto straight = run(source, pose);
  const MapError straight_error = error_of(pose, straight.map, identity(pose.num_vertices()));
  ASSERT_LT(straight_error.mean, 0.05) << "the unmirrored pose must map well first";
  const auto r = run(source, mirror);
  expect_dense(r, source, mirror);
  // Against the swapped map (the identity into the mirror): far from it, as a whole.
  const MapError against_swapped = error_of(mirror, r.map, identity(mirror.num_vertices()));
  EXPECT_GT(against_swapped.mean, 0.10) << "the map follows the mirror (left and right swapped)";
  EXPECT_TRUE(against_swapped.failed);
}

// Screening the shortlisted hypotheses by a few registration steps only saves time: the
// choice and the map are those of the unscreened trials (a mirror image included, where the
// choice is between a hypothesis and its mirror).
TEST(Correspondence, ScreenedHypothesesGiveTheUnscreenedChoiceAndMap) {
  const CorrespondenceOptions screened;
  ASSERT_GT(screened.hypothesis_screen_iterations, 0);
  ASSERT_LT(screened.hypothesis_screen_iterations, screened.hypothesis_iterations);
  CorrespondenceOptions unscreened = screened;
  unscreened.hypothesis_screen_iterations = 0;
  const ShapeFeatures s = shape_features(bundled_frame(0), screened, true);
  Mesh mirror = bundled_frame(12);
  mirror.V.col(0) *= -1.0;
  mirror.F.col(1).swap(mirror.F.col(2));
  int contested = 0;
  for (const Mesh& target : {bundled_frame(7), bundled_frame(19), mirror}) {
    const ShapeFeatures t = shape_features(target, screened, false);
    const CorrespondenceResult a = correspond(s, t, screened), b = correspond(s, t, unscreened);
    EXPECT_EQ(a.base_pairs, b.base_pairs);
    EXPECT_EQ(a.map, b.map);
    EXPECT_GE(a.confidence, 0.0);
    EXPECT_LE(a.confidence, 1.0);
    contested += b.hypotheses_tried > 1;
  }
  EXPECT_GT(contested, 0) << "no pair had rival hypotheses: the screening was not exercised";
}

TEST(Correspondence, AnotherPoseOfTheBundledWalk) {
  const Mesh source = bundled_frame(0), target = bundled_frame(17);
  const auto r = run(source, target);
  expect_dense(r, source, target);
  const MapError e = error_of(target, r.map, identity(target.num_vertices()));
  EXPECT_FALSE(e.failed);
  EXPECT_LT(e.mean, 0.05);
  EXPECT_GT(e.under_010, 0.9);
}

// The map rounds (the source registered again towards the final flow's map, the map read
// off anew) carry the flow's evenness into the placement: the map ends closer to the truth
// than the single flow's, on the whole walk.
TEST(Correspondence, MapRoundsBringTheMapCloserToTheTruth) {
  const CorrespondenceOptions rounds;
  ASSERT_GT(rounds.map_rounds, 0);
  CorrespondenceOptions single = rounds;
  single.map_rounds = 0;
  const Mesh source = bundled_frame(0);
  const ShapeFeatures s = shape_features(source, rounds, true);
  double with_rounds = 0, without = 0;
  for (int k : {5, 11, 17, 23}) {
    const Mesh target = bundled_frame(k);
    const ShapeFeatures t = shape_features(target, rounds, false);
    const auto truth = identity(target.num_vertices());
    with_rounds += error_of(target, correspond(s, t, rounds).map, truth).mean;
    without += error_of(target, correspond(s, t, single).map, truth).mean;
  }
  std::cout << "[ info ] mean error over 4 frames: " << with_rounds / 4 << " with "
            << rounds.map_rounds << " map rounds, " << without / 4 << " without\n";
  EXPECT_LT(with_rounds, 0.95 * without);
}

// A rig round maps a frame straight from where the rig places the source
// (JobOptions::rig_round_registration_iterations 0): from a placement that is right (the
// walk's frames share the source's connectivity, so the true one is the target's own
// vertices), that map is the identity nearly everywhere, and the flow and map rounds that
// follow do not slide it away.
TEST(Correspondence, MappingStraightFromATruePlacementKeepsIt) {
  CorrespondenceOptions options;
  options.tracking_iterations = 0;
  const Mesh source = bundled_frame(0);
  const ShapeFeatures s = shape_features(source, options, true);
  for (int k : {7, 19}) {
    const Mesh target = bundled_frame(k);
    const auto r = correspond_from_prior(s, target, target.V, options);
    expect_dense(r, source, target);
    int exact = 0;
    for (int i = 0; i < source.num_vertices(); ++i) exact += r.map[i] == i;
    const MapError e = error_of(target, r.map, identity(target.num_vertices()));
    std::cout << "[ info ] frame " << k << ": " << exact << " of " << source.num_vertices()
              << " vertices mapped to themselves, mean error " << e.mean << "\n";
    EXPECT_GT(exact, 0.95 * source.num_vertices()) << "frame " << k;
    EXPECT_LT(e.mean, 2e-3) << "frame " << k;
  }
}

// The crane's most bent poses: even from the true placement, a registration whose
// neighbour ties are as strong as a first pass's (RegistrationOptions::smoothness) cannot
// follow the bend at the hips and knees with its nodes, and its map slides off the truth.
// The registration from a known placement ties them loosely
// (CorrespondenceOptions::prior_smoothness) and keeps closer to it.
TEST(Correspondence, LooseTiesKeepAMapFromABentTruePlacementCloser) {
  BSC_REQUIRE_SHARED(source_path, "vlasic-crane/mesh_0000.obj");
  const Mesh source = load_mesh(source_path).mesh;
  CorrespondenceOptions loose;
  loose.tracking_iterations = 0;  // as a rig round maps a frame
  CorrespondenceOptions tight = loose;
  tight.prior_smoothness = tight.registration.smoothness;
  ASSERT_LT(loose.prior_smoothness, 0.5 * tight.prior_smoothness);
  const ShapeFeatures s = shape_features(source, loose, true);
  for (const char* frame : {"vlasic-crane/mesh_0048.obj", "vlasic-crane/mesh_0097.obj"}) {
    BSC_REQUIRE_SHARED(target_path, frame);
    const Mesh target = load_mesh(target_path).mesh;
    ASSERT_EQ(target.num_vertices(), source.num_vertices());
    const auto truth = identity(target.num_vertices());
    const MapError with_loose =
        error_of(target, correspond_from_prior(s, target, target.V, loose).map, truth);
    const MapError with_tight =
        error_of(target, correspond_from_prior(s, target, target.V, tight).map, truth);
    std::cout << "[ info ] " << frame << ": mean error " << with_loose.mean << " with ties "
              << loose.prior_smoothness << ", " << with_tight.mean << " with "
              << tight.prior_smoothness << "\n";
    EXPECT_LT(with_loose.mean, 0.9 * with_tight.mean) << frame;
  }
}

// A source's stored base-pair angles (built once for a sequence) are the ones a frame
// would compute itself: the same map with the table as without it.
TEST(Correspondence, StoredBasePairAnglesGiveTheSameMap) {
  const Mesh source = bundled_frame(0), target = bundled_frame(6);
  const CorrespondenceOptions options;
  ShapeFeatures s = shape_features(source, options, true);
  const ShapeFeatures t = shape_features(target, options, false);
  const int m = static_cast<int>(s.base.vertices.size());
  ASSERT_GE(m, 2);
  ASSERT_EQ(s.base_pair_angles.cols(), m * (m - 1) / 2);
  const auto with_table = correspond(s, t, options);
  s.base_pair_angles = Eigen::MatrixXd();
  const auto without = correspond(s, t, options);
  EXPECT_EQ(with_table.map, without.map);
  EXPECT_EQ(with_table.base_pairs, without.base_pairs);
}

// The method must not depend on shared connectivity: a decimated target (another
// triangulation, another vertex count). Truth: the decimated vertex each original
// vertex collapsed into. Bounds for one pair: half the failed-frame error, and nine
// vertices in ten within 0.10 (the sequences' mean is measured by bsc eval-correspond).
void expect_retriangulated_target_maps(const Mesh& source, const Mesh& pose, int target_vertices) {
  const Decimation coarse = decimate(pose, target_vertices);
  ASSERT_LT(coarse.mesh.num_vertices(), pose.num_vertices());
  const auto r = run(source, coarse.mesh);
  expect_dense(r, source, coarse.mesh);
  const MapError e = error_of(coarse.mesh, r.map, coarse.nearest);
  std::cout << "[ info ] decimated target (" << coarse.mesh.num_vertices()
            << " vertices): mean error " << e.mean << ", under 0.10: " << e.under_010 << "\n";
  EXPECT_FALSE(e.failed);
  EXPECT_LT(e.mean, 0.05);
  EXPECT_GT(e.under_010, 0.9);
}

TEST(Correspondence, ADecimatedTargetOfTheBundledWalk) {
  expect_retriangulated_target_maps(bundled_frame(0), bundled_frame(9), 1800);
}

TEST(Correspondence, CranePoseAndItsDecimatedCopy) {
  BSC_REQUIRE_SHARED(source_file, "vlasic-crane/mesh_0000.obj");
  BSC_REQUIRE_SHARED(target_file, "vlasic-crane/mesh_0100.obj");
  const Mesh source = load_mesh(source_file).mesh, target = load_mesh(target_file).mesh;
  const auto r = run(source, target);
  const MapError e = error_of(target, r.map, identity(target.num_vertices()));
  EXPECT_FALSE(e.failed);
  EXPECT_LT(e.mean, 0.05);
  EXPECT_GT(e.under_010, 0.9);
  expect_retriangulated_target_maps(source, target, 5000);
}

}  // namespace
}  // namespace bsc

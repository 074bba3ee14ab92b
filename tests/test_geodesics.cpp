// Geodesic distances: fast marching, heat method, edge-graph Dijkstra.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "geodesics.h"
#include "operators.h"
#include "test_support.h"
#include "validation.h"

namespace bsc {
namespace {

struct ErrorStats {
  double max_relative = 0;
  double mean_relative = 0;
};

// Relative error against the Euclidean distance for vertices at least `min_distance` from
// the source (near a point source every discretisation has an O(h) absolute error, which
// is not what the accuracy claim is about).
ErrorStats flat_error(const Mesh& g, int source, const Eigen::VectorXd& d, double min_distance) {
  ErrorStats e;
  int count = 0;
  for (int v = 0; v < g.V.rows(); ++v) {
    const double exact = (g.V.row(v) - g.V.row(source)).norm();
    if (exact < min_distance) continue;
    const double rel = std::abs(d[v] - exact) / exact;
    e.max_relative = std::max(e.max_relative, rel);
    e.mean_relative += rel;
    ++count;
  }
  e.mean_relative /= std::max(count, 1);
  return e;
}

int center_vertex(const Mesh& g) {
  int best = 0;
  const Eigen::RowVector3d c(0.5, 0.5, 0);
  for (int v = 0; v < g.V.rows(); ++v)
    if ((g.V.row(v) - c).norm() < (g.V.row(best) - c).norm()) best = v;
  return best;
}

TEST(FastMarching, FlatGridMatchesEuclideanWithinOnePercent) {
  for (bool jitter : {false, true}) {
    const Mesh g = test::grid(80, 1.0, jitter);
    const FastMarching fmm(g.V, g.F);
    if (jitter) {
      EXPECT_GT(fmm.num_split_obtuse_corners(), 0)
          << "the jittered grid should have obtuse corners";
    }
    for (int source : {center_vertex(g), 0}) {
      const Eigen::VectorXd d = fmm.distance({source});
      const ErrorStats e = flat_error(g, source, d, 0.1);
      EXPECT_LT(e.max_relative, 0.01) << "jitter " << jitter << " source " << source;
      EXPECT_EQ(d[source], 0.0);
    }
  }
}

// The heat method with t = h^2 smooths and is slightly anisotropic on a lattice: its error
// is a few percent everywhere rather than concentrated near the source. Measured as the
// mean relative error beyond 0.1 (8 edges) of the source, with a looser bound on the worst
// vertex.
TEST(HeatMethod, FlatGridMatchesEuclideanWithinThreePercentOnAverage) {
  for (bool jitter : {false, true}) {
    const Mesh g = test::grid(80, 1.0, jitter);
    const HeatGeodesicSolver heat(g.V, g.F);
    for (int source : {center_vertex(g), 0}) {
      const Eigen::VectorXd d = heat.distance({source});
      const ErrorStats e = flat_error(g, source, d, 0.1);
      EXPECT_LT(e.mean_relative, 0.03) << "jitter " << jitter << " source " << source;
      EXPECT_LT(e.max_relative, 0.06)
          << "jitter " << jitter << " source " << source;  // corner: Neumann boundary
      EXPECT_EQ(d[source], 0.0);
    }
  }
}

// A sheared grid: every other triangle has a corner of ~127 degrees, so most updates go
// through the unfolded virtual triangles.
TEST(FastMarching, ShearedGridWithObtuseTrianglesStaysWithinOnePercent) {
  Mesh g = test::grid(60, 1.0);
  g.V.col(0) += 1.5 * g.V.col(1);
  const FastMarching fmm(g.V, g.F);
  EXPECT_GT(fmm.num_split_obtuse_corners(), g.F.rows() / 2);
  const int source = center_vertex(g);
  const ErrorStats e = flat_error(g, source, fmm.distance({source}), 0.1);
  EXPECT_LT(e.max_relative, 0.01);
}

// Great-circle distances on the unit sphere (chords of the inscribed mesh are ~0.2 % short).
TEST(FastMarching, UnitSphereGreatCircleDistances) {
  const Mesh s = test::icosphere(5);
  const Eigen::VectorXd d = fast_marching_distance(s.V, s.F, {0});
  const Eigen::Vector3d p = s.V.row(0).normalized();
  double worst = 0;
  for (int v = 0; v < s.V.rows(); ++v) {
    const double exact = std::acos(std::clamp(p.dot(s.V.row(v).normalized()), -1.0, 1.0));
    if (exact < 0.2 || exact > 3.0) continue;  // near the source and the antipode (cut locus)
    worst = std::max(worst, std::abs(d[v] - exact) / exact);
  }
  EXPECT_LT(worst, 0.01);
}

// Heat decays by about e per edge: across a long, finely meshed shape u falls below 1e-154,
// where squaring its gradient underflows. The far end must still get the right distance.
TEST(HeatMethod, LongShapeWhereTheHeatIsTinyStillGetsDistances) {
  const Mesh c = test::capsule(60.0, 0.2, 4, 8);
  const int bottom = 0, top = static_cast<int>(c.V.rows()) - 1;
  const HeatGeodesicSolver heat(c.V, c.F);
  const Eigen::VectorXd d = heat.distance({bottom});
  const Eigen::VectorXd f = fast_marching_distance(c.V, c.F, {bottom});
  EXPECT_GT(f[top], 60.0);
  EXPECT_NEAR(d[top], f[top], 0.03 * f[top]);
}

TEST(Geodesics, SeveralSourcesGiveTheMinimumAndIncrementalLoweringMatches) {
  const Mesh s = test::torus(40, 20, 1.0, 0.3);
  const FastMarching fmm(s.V, s.F);
  const std::vector<int> sources = {0, 123, 456};
  const Eigen::VectorXd together = fmm.distance(sources);
  Eigen::VectorXd lowered =
      Eigen::VectorXd::Constant(s.V.rows(), std::numeric_limits<double>::infinity());
  Eigen::VectorXd minimum = lowered;
  for (int src : sources) {
    minimum = minimum.cwiseMin(fmm.distance({src}));
    fmm.lower_distance({src}, lowered);
  }
  // Values can differ from the minimum of separate runs only where fronts from different
  // sources meet (there a triangle's corners belong to different sources and C gets edge
  // updates only), by a fraction of an edge.
  const double edge = (s.V.row(s.F(0, 0)) - s.V.row(s.F(0, 1))).norm();
  EXPECT_LT((together - minimum).cwiseAbs().maxCoeff(), 0.5 * edge);
  EXPECT_LT((together - minimum).cwiseAbs().mean(), 1e-3 * edge);
  EXPECT_LT((lowered - minimum).cwiseAbs().maxCoeff(), 0.5 * edge);
  EXPECT_LT((lowered - minimum).cwiseAbs().mean(), 1e-3 * edge);

  const HeatGeodesicSolver heat(s.V, s.F);
  const Eigen::MatrixXd columns = heat.distances(sources);
  ASSERT_EQ(columns.cols(), 3);
  for (int j = 0; j < 3; ++j)
    EXPECT_LT((columns.col(j) - heat.distance({sources[j]})).cwiseAbs().maxCoeff(), 1e-10);
}

TEST(Geodesics, UnreachableComponentIsInfiniteAndBadSourcesThrow) {
  const Mesh a = test::icosphere(2);
  Mesh two;
  two.V.resize(2 * a.V.rows(), 3);
  two.V << a.V, (a.V.rowwise() + Eigen::RowVector3d(5, 0, 0));
  two.F.resize(2 * a.F.rows(), 3);
  two.F << a.F, (a.F.array() + static_cast<int>(a.V.rows())).matrix();
  for (GeodesicMethod m : {GeodesicMethod::FastMarching, GeodesicMethod::Heat}) {
    const Eigen::VectorXd d = geodesic_distance(two.V, two.F, {0}, m);
    EXPECT_TRUE(std::isfinite(d.head(a.V.rows()).maxCoeff()));
    EXPECT_TRUE(std::isinf(d.tail(a.V.rows()).minCoeff()));
  }
  EXPECT_THROW(fast_marching_distance(a.V, a.F, {-1}), std::invalid_argument);
  EXPECT_THROW(fast_marching_distance(a.V, a.F, {static_cast<int>(a.V.rows())}),
               std::invalid_argument);
  EXPECT_THROW(heat_distance(a.V, a.F, {}), std::invalid_argument);
}

// The crane: a real captured mesh with many obtuse triangles.
class CraneGeodesics : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const auto path = test::shared_data("vlasic-crane/mesh_0000.obj");
    if (path) mesh_ = new Mesh(load_mesh(*path).mesh);
  }
  static void TearDownTestSuite() {
    delete mesh_;
    mesh_ = nullptr;
  }
  static Mesh* mesh_;
};
Mesh* CraneGeodesics::mesh_ = nullptr;

std::vector<int> spread_vertices(int n, int count) {
  std::vector<int> v;
  for (int i = 0; i < count; ++i)
    v.push_back(static_cast<int>((static_cast<long>(i) * 7919 + 13) % n));
  return v;
}

TEST_F(CraneGeodesics, SymmetricAndTriangleInequality) {
  BSC_REQUIRE_SHARED(path, "vlasic-crane/mesh_0000.obj");
  const FastMarching fmm(mesh_->V, mesh_->F);
  const HeatGeodesicSolver heat(mesh_->V, mesh_->F);
  const std::vector<int> samples = spread_vertices(static_cast<int>(mesh_->V.rows()), 12);
  Eigen::MatrixXd fm(mesh_->V.rows(), samples.size());
  for (size_t j = 0; j < samples.size(); ++j) fm.col(j) = fmm.distance({samples[j]});
  const Eigen::MatrixXd hm = heat.distances(samples);
  // Both are approximations of one metric: fast marching to a fraction of a percent, the
  // heat method (smoothed by t = h^2) to about 1 % on average and a few percent at worst.
  // Asymmetry and triangle-inequality violations are bounded by those errors.
  struct Case {
    const char* name;
    const Eigen::MatrixXd* D;
    double relative;  // tolerated fraction of the distance
  };
  const double edge = (mesh_->V.row(mesh_->F(0, 0)) - mesh_->V.row(mesh_->F(0, 1))).norm();
  for (const Case& c : {Case{"fast marching", &fm, 0.01}, Case{"heat", &hm, 0.03}}) {
    const Eigen::MatrixXd& D = *c.D;
    double worst_asymmetry = 0, worst_violation = 0;
    for (size_t a = 0; a < samples.size(); ++a)
      for (size_t b = 0; b < samples.size(); ++b) {
        const double ab = D(samples[b], a), ba = D(samples[a], b);
        worst_asymmetry = std::max(worst_asymmetry, std::abs(ab - ba) - c.relative * ab);
        for (size_t k = 0; k < samples.size(); ++k) {
          const double ak = D(samples[k], a), kb = D(samples[b], k);
          worst_violation = std::max(worst_violation, ab - (ak + kb) - c.relative * ab);
        }
      }
    // A couple of edge lengths of slack for the point-source error at the sources.
    EXPECT_LT(worst_asymmetry, 2 * edge) << c.name;
    EXPECT_LT(worst_violation, 2 * edge) << c.name;
  }
  // Fast marching specifically: asymmetry well under 1 %.
  double rel = 0;
  for (size_t a = 0; a < samples.size(); ++a)
    for (size_t b = a + 1; b < samples.size(); ++b) {
      const double ab = fm(samples[b], a), ba = fm(samples[a], b);
      rel = std::max(rel, std::abs(ab - ba) / std::max(ab, ba));
    }
  EXPECT_LT(rel, 0.01);
}

// Two independent discretisations of the same distance. Measured as the mean relative
// difference over vertices beyond 5 % of the largest distance from the source (close to a
// point source both are dominated by their O(h) error).
TEST_F(CraneGeodesics, FastMarchingAndHeatMethodAgreeWithinFivePercent) {
  BSC_REQUIRE_SHARED(path, "vlasic-crane/mesh_0000.obj");
  const FastMarching fmm(mesh_->V, mesh_->F);
  const HeatGeodesicSolver heat(mesh_->V, mesh_->F);
  const std::vector<int> sources = spread_vertices(static_cast<int>(mesh_->V.rows()), 6);
  const Eigen::MatrixXd hm = heat.distances(sources);
  for (size_t j = 0; j < sources.size(); ++j) {
    const Eigen::VectorXd d = fmm.distance({sources[j]});
    const double far = 0.05 * d.maxCoeff();
    double sum = 0;
    int count = 0;
    for (int v = 0; v < d.size(); ++v)
      if (d[v] > far) {
        sum += std::abs(hm(v, j) - d[v]) / d[v];
        ++count;
      }
    EXPECT_LT(sum / count, 0.05) << "source " << sources[j];
    // Fast marching is never longer than the edge-graph shortest path.
    const Eigen::VectorXd graph = edge_graph_distance(mesh_->V, mesh_->F, {sources[j]});
    EXPECT_TRUE((d.array() <= graph.array() + 1e-12).all());
  }
}

}  // namespace
}  // namespace bsc

// Heat kernel signature and its scale-invariant version.
#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>
#include <random>

#include "sihks.h"
#include "spectrum.h"
#include "test_support.h"
#include "validation.h"

namespace bsc {
namespace {

double relative_l2(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).norm() / b.norm();
}

// On the unit sphere h(x, t) = sum_l (2l + 1) / (4 pi) exp(-l(l+1) t) at every point.
TEST(Hks, MatchesTheUnitSphereSeries) {
  const Mesh s = test::icosphere(4);
  const Spectrum spec = laplace_spectrum(s.V, s.F, 36);  // l <= 5
  Eigen::VectorXd times(3);
  times << 0.3, 1.0, 3.0;
  const Eigen::MatrixXd h = heat_kernel_signature(spec, times);
  ASSERT_EQ(h.rows(), s.V.rows());
  ASSERT_EQ(h.cols(), 3);
  for (int j = 0; j < 3; ++j) {
    double exact = 0;
    for (int l = 0; l <= 5; ++l)
      exact += (2 * l + 1) / (4 * std::numbers::pi) * std::exp(-l * (l + 1.0) * times[j]);
    EXPECT_NEAR(h.col(j).mean(), exact, 0.01 * exact) << "t = " << times[j];
    // Every point of a sphere is alike: the spread over vertices is small.
    EXPECT_LT(h.col(j).maxCoeff() - h.col(j).minCoeff(), 0.02 * exact) << "t = " << times[j];
  }
}

class CraneSihks : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const auto path = test::shared_data("vlasic-crane/mesh_0000.obj");
    if (!path) return;
    mesh_ = new Mesh(load_mesh(*path).mesh);
    spectrum_ = new Spectrum(laplace_spectrum(mesh_->V, mesh_->F, 100));
  }
  static void TearDownTestSuite() {
    delete mesh_;
    delete spectrum_;
    mesh_ = nullptr;
    spectrum_ = nullptr;
  }
  static Mesh* mesh_;
  static Spectrum* spectrum_;
};
Mesh* CraneSihks::mesh_ = nullptr;
Spectrum* CraneSihks::spectrum_ = nullptr;

// Scaling by 2.5 divides the eigenvalues by 6.25: the SIHKS must not change (1 % relative
// L2 over all vertices and frequencies) while the plain HKS at the same times changes
// completely.
TEST_F(CraneSihks, ScaleInvariantUnlikePlainHks) {
  BSC_REQUIRE_SHARED(path, "vlasic-crane/mesh_0000.obj");
  const double s = 2.5;
  const Vertices scaled = s * mesh_->V;
  const Spectrum big = laplace_spectrum(scaled, mesh_->F, 100);
  for (int i = 1; i < 100; ++i)
    ASSERT_NEAR(big.values[i] * s * s, spectrum_->values[i], 1e-6 * spectrum_->values[i]);

  // Window placed from each mesh's own spectrum (the default).
  const Eigen::MatrixXd a = scale_invariant_hks(*spectrum_);
  const Eigen::MatrixXd b = scale_invariant_hks(big);
  ASSERT_EQ(a.rows(), mesh_->V.rows());
  ASSERT_EQ(a.cols(), SihksOptions{}.frequencies);
  EXPECT_LT(relative_l2(b, a), 0.01);

  // One fixed (absolute) window for both: the signal of the big copy sits 2 log2(2.5) =
  // 2.64 units of tau later in it, and only the |DFT| makes the descriptors agree.
  SihksOptions fixed;
  fixed.placement = SihksOptions::Window::Absolute;
  fixed.tau_start = std::log2(sihks_times(*spectrum_)[0]) - 1.3;
  const Eigen::MatrixXd fa = scale_invariant_hks(*spectrum_, fixed);
  const Eigen::MatrixXd fb = scale_invariant_hks(big, fixed);
  EXPECT_LT(relative_l2(fb, fa), 0.01);

  // Plain HKS at the same times: amplitude (1 / s^2) and time shift both show.
  const Eigen::VectorXd times = sihks_times(*spectrum_, fixed);
  const Eigen::MatrixXd ha = heat_kernel_signature(*spectrum_, times);
  const Eigen::MatrixXd hb = heat_kernel_signature(big, times);
  EXPECT_GT(relative_l2(hb, ha), 0.5);
  // Even with the amplitude normalised away, the time shift remains.
  EXPECT_GT(relative_l2(hb * (ha.norm() / hb.norm()), ha), 0.1);
}

// Frames 0 and 100 of the crane are the same person in two poses (same vertex order, used
// here only to evaluate). A vertex's descriptor in frame 100 should be closer to its own
// frame-0 descriptor than to the descriptors of other vertices: ranked among 200 random
// vertices, the true match should come out near the top, far from the chance level 0.5.
TEST_F(CraneSihks, NearlyIsometricPosesAgreeFarBetterThanRandomPairs) {
  BSC_REQUIRE_SHARED(path100, "vlasic-crane/mesh_0100.obj");
  const Mesh pose = load_mesh(path100).mesh;
  ASSERT_EQ(pose.V.rows(), mesh_->V.rows());
  const Eigen::MatrixXd a = scale_invariant_hks(*spectrum_);
  const Eigen::MatrixXd b = scale_invariant_hks(laplace_spectrum(pose.V, pose.F, 100));
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> pick(0, static_cast<int>(a.rows()) - 1);
  const int queries = 500, candidates = 200;
  std::vector<double> percentile;
  for (int q = 0; q < queries; ++q) {
    const int i = pick(rng);
    const double own = (b.row(i) - a.row(i)).norm();
    int closer = 0;
    for (int c = 0; c < candidates; ++c)
      if ((b.row(i) - a.row(pick(rng))).norm() < own) ++closer;
    percentile.push_back(static_cast<double>(closer) / candidates);
  }
  std::sort(percentile.begin(), percentile.end());
  const double median = percentile[queries / 2];
  const double mean = std::accumulate(percentile.begin(), percentile.end(), 0.0) / queries;
  EXPECT_LT(median, 0.05) << "mean rank percentile " << mean;
  EXPECT_LT(mean, 0.1);
}

TEST(Sihks, RejectsBadOptions) {
  const Mesh s = test::icosphere(2);
  const Spectrum spec = laplace_spectrum(s.V, s.F, 20);
  SihksOptions o;
  o.alpha = 1.0;
  EXPECT_THROW(scale_invariant_hks(spec, o), std::invalid_argument);
  EXPECT_THROW(scale_invariant_hks(Spectrum{}), std::invalid_argument);
}

}  // namespace
}  // namespace bsc

// Farthest-point sampling.
#include <gtest/gtest.h>

#include <set>

#include "geodesics.h"
#include "parallel.h"
#include "sampling.h"
#include "test_support.h"

namespace bsc {
namespace {

// The defining property: each new sample is the vertex farthest from the previous ones, so
// the covering radius never grows and every sample is at least that radius from all
// earlier samples.
void expect_farthest_point_properties(const FarthestPointSampling& s,
                                      const Eigen::MatrixXd& distance_from_sample) {
  ASSERT_GE(s.samples.size(), 2u);
  for (size_t i = 2; i < s.radius.size(); ++i) EXPECT_LE(s.radius[i], s.radius[i - 1] * (1 + 1e-9));
  for (size_t i = 1; i < s.samples.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      EXPECT_GE(distance_from_sample(s.samples[i], j), s.radius[i] * (1 - 1e-6)) << i << " " << j;
  // The final distance field is the minimum over the samples' fields.
  const Eigen::VectorXd minimum = distance_from_sample.rowwise().minCoeff();
  EXPECT_LT((s.distance - minimum).cwiseAbs().maxCoeff(), 0.02 * minimum.maxCoeff());
}

TEST(Sampling, GeodesicFarthestPointsOnATorus) {
  const Mesh t = test::torus(48, 24, 1.0, 0.35);
  const FastMarching fmm(t.V, t.F);
  const FarthestPointSampling s = farthest_point_sampling(fmm, 40, -1);
  ASSERT_EQ(s.samples.size(), 40u);
  EXPECT_EQ(std::set<int>(s.samples.begin(), s.samples.end()).size(), 40u);
  Eigen::MatrixXd d(t.V.rows(), 40);
  for (int j = 0; j < 40; ++j) d.col(j) = fmm.distance({s.samples[j]});
  expect_farthest_point_properties(s, d);
  for (int v = 0; v < t.V.rows(); ++v) {
    ASSERT_GE(s.nearest[v], 0);
    EXPECT_NEAR(s.distance[v], d(v, s.nearest[v]), 0.02 * d.maxCoeff());
  }
  // Evenly spread: the covering radius after 40 samples is a small part of the diameter.
  EXPECT_LT(s.radius.back(), 0.25 * d.maxCoeff());
}

TEST(Sampling, EuclideanFarthestPoints) {
  const Mesh c = test::capsule(2.0, 0.5, 24, 24);
  FarthestPointOptions o;
  o.distance = SamplingDistance::Euclidean;
  o.seed = 3;
  const FarthestPointSampling s = farthest_point_sampling(c.V, c.F, 25, o);
  ASSERT_EQ(s.samples.size(), 25u);
  EXPECT_EQ(s.samples[0], 3);
  Eigen::MatrixXd d(c.V.rows(), 25);
  for (int j = 0; j < 25; ++j) d.col(j) = (c.V.rowwise() - c.V.row(s.samples[j])).rowwise().norm();
  expect_farthest_point_properties(s, d);
  // The second sample is the farthest point from the seed: an end of the capsule.
  EXPECT_NEAR(d(s.samples[1], 0), d.col(0).maxCoeff(), 1e-12);
}

TEST(Sampling, ClampsTheCountAndRejectsBadSeeds) {
  const Mesh s = test::icosphere(1);  // 42 vertices
  const FarthestPointSampling all = farthest_point_sampling(s.V, s.F, 1000);
  EXPECT_EQ(all.samples.size(), 42u);
  EXPECT_EQ(all.distance.maxCoeff(), 0.0);
  FarthestPointOptions bad;
  bad.seed = 42;
  EXPECT_THROW(farthest_point_sampling(s.V, s.F, 5, bad), std::invalid_argument);
  CancelToken cancel;
  cancel.cancel();
  EXPECT_THROW(farthest_point_sampling(s.V, s.F, 5, {}, &cancel), Cancelled);
}

}  // namespace
}  // namespace bsc

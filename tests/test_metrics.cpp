// Quality figures (metrics.h): the skinning error's split per region, along the surface and
// off it, and what a rigid motion per region removes, on spheres moved in known ways.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "metrics.h"
#include "test_support.h"

namespace bsc {
namespace {

TEST(SkinningRegions, EachVertexBelongsToItsMainJointAndHelpersToTheirJoint) {
  Skeleton skeleton;
  skeleton.joints = {{"root", -1}, {"arm", 0}, {"arm_helper", 1}};
  skeleton.joints[2].helper = true;
  SkinWeights weights;
  weights.joints.setZero(3, kMaxInfluences);
  weights.weights.setZero(3, kMaxInfluences);
  weights.joints.row(0) << 0, 1, 0, 0;  // mostly the arm
  weights.weights.row(0) << 0.3, 0.7, 0, 0;
  weights.joints.row(1) << 2, 0, 0, 0;  // mostly the arm's helper
  weights.weights.row(1) << 0.6, 0.4, 0, 0;
  weights.joints.row(2) << 1, 0, 0, 0;  // mostly the root
  weights.weights.row(2) << 0.2, 0.8, 0, 0;
  EXPECT_EQ(skinning_regions(skeleton, weights), (std::vector<int>{1, 1, 0}));
}

TEST(RegionSkinningError, SlidingIsTangentialAndARigidMotionRemovesIt) {
  const Mesh truth = test::icosphere(3);
  const int n = truth.num_vertices();
  const std::vector<int> one_region(n, 0);
  // Turning the sphere about its centre slides every vertex along the surface.
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.1, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Vertices turned = (truth.V * R.transpose()).eval();
  std::vector<RegionSkinningError> e(1);
  add_region_skinning_error(turned, truth, one_region, e);
  EXPECT_EQ(e[0].samples, n);
  EXPECT_GT(e[0].tangential, 50 * e[0].normal);
  EXPECT_NEAR(e[0].normal + e[0].tangential, (turned - truth.V).squaredNorm(), 1e-9);
  EXPECT_LT(e[0].after_rigid_fit, 1e-12 * e[0].tangential);

  // Inflating it moves every vertex off the surface, which no rigid motion undoes.
  const Vertices inflated = (1.01 * truth.V).eval();
  std::vector<RegionSkinningError> f(1);
  add_region_skinning_error(inflated, truth, one_region, f);
  EXPECT_NEAR(f[0].normal, n * 1e-4, 0.02 * n * 1e-4);
  EXPECT_LT(f[0].tangential, 1e-3 * f[0].normal);
  EXPECT_GT(f[0].after_rigid_fit, 0.9 * f[0].normal);
}

TEST(RegionSkinningError, ErrorStaysInTheRegionThatMovedAndFramesAddUp) {
  const Mesh truth = test::icosphere(3);
  const int n = truth.num_vertices();
  std::vector<int> region(n);
  for (int i = 0; i < n; ++i) region[i] = truth.V(i, 0) > 0 ? 1 : 0;
  // The x > 0 half moved rigidly, the other half left in place.
  Vertices moved = truth.V;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  for (int i = 0; i < n; ++i)
    if (region[i] == 1)
      moved.row(i) = (R * truth.V.row(i).transpose() + Eigen::Vector3d(0.05, 0, 0)).transpose();
  std::vector<RegionSkinningError> e(2);
  add_region_skinning_error(moved, truth, region, e);
  add_region_skinning_error(moved, truth, region, e);  // a second, identical frame
  EXPECT_EQ(e[0].samples + e[1].samples, 2 * n);
  EXPECT_EQ(e[0].normal + e[0].tangential, 0.0);
  EXPECT_GT(e[1].normal + e[1].tangential, 0.0);
  EXPECT_LT(e[1].after_rigid_fit, 1e-12 * (e[1].normal + e[1].tangential));
}

}  // namespace
}  // namespace bsc

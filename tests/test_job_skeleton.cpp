// The skeleton stage inside the job: prepare_source fills the skeleton, the joint-to-surface
// map, the cores, notes and timings; it reports progress and honours cancellation.
#include <gtest/gtest.h>

#include <set>

#include "job.h"
#include "mesh_io.h"
#include "test_support.h"
#include "voxel_shapes.h"

namespace bsc {
namespace {

TEST(JobSkeleton, PrepareSourceExtractsTheSkeletonAndItsGroups) {
  test::TempDir dir;
  const Mesh star = test::star(4);
  write_obj(dir / "star.obj", star);
  CancelToken cancel;
  std::set<std::string> stages;
  const auto source = prepare_source((dir / "star.obj").string(), {}, cancel,
                                     [&](const StageProgress& p) { stages.insert(p.stage); });
  ASSERT_GT(source->skeleton.size(), 1);
  EXPECT_TRUE(validate_hierarchy(source->skeleton.parents()).empty());
  EXPECT_EQ(static_cast<int>(source->vertex_joint.size()), source->mesh.num_vertices());
  EXPECT_EQ(static_cast<int>(source->joint_groups.size()), source->skeleton.size());
  for (int j : source->vertex_joint) ASSERT_TRUE(j >= 0 && j < source->skeleton.size());
  EXPECT_TRUE(source->timings_ms.count("skeleton: contraction"));
  EXPECT_TRUE(source->timings_ms.count("skeleton: surgery"));
  EXPECT_TRUE(stages.count("skeleton: contraction"));
  EXPECT_TRUE(source->fields.count("joint"));
  // The skinning weights come with the skeleton: one row per vertex, rows summing to one.
  ASSERT_EQ(source->weights.num_vertices(), source->mesh.num_vertices());
  for (int v = 0; v < source->weights.num_vertices(); ++v)
    ASSERT_NEAR(source->weights.weights.row(v).sum(), 1.0, 1e-6) << v;
  bool noted = false;
  for (const auto& n : source->notes) noted |= n.find("person") != std::string::npos;
  EXPECT_TRUE(noted);  // a star is no person, and the notes say so
}

TEST(JobSkeleton, PrepareSourceWithAGivenSkeletonKeepsIt) {
  test::TempDir dir;
  write_obj(dir / "capsule.obj", test::capsule(2.0, 0.3, 6, 16));
  Skeleton given;
  given.joints = {{"root", -1, Eigen::Vector3d(0, 0.2, 0)}, {"mid", 0, Eigen::Vector3d(0, 1.0, 0)},
                  {"tip", 1, Eigen::Vector3d(0, 1.8, 0)}};
  write_skeleton(dir / "given.json", given);
  JobOptions options;
  options.source_skeleton_file = (dir / "given.json").string();
  CancelToken cancel;
  const auto source = prepare_source((dir / "capsule.obj").string(), options, cancel);
  ASSERT_EQ(source->skeleton.size(), 3);
  EXPECT_EQ(source->skeleton.joints[2].name, "tip");
  EXPECT_EQ(source->skeleton.joints[1].position, Eigen::Vector3d(0, 1.0, 0));
  // Vertices high up belong to the tip, low ones to the root.
  for (int v = 0; v < source->mesh.num_vertices(); ++v) {
    if (source->mesh.V(v, 1) > 1.9) {
      EXPECT_EQ(source->vertex_joint[v], 2);
    }
    if (source->mesh.V(v, 1) < 0.1) {
      EXPECT_EQ(source->vertex_joint[v], 0);
    }
  }
}

TEST(JobSkeleton, PrepareSourceStopsWhenCancelled) {
  test::TempDir dir;
  write_obj(dir / "star.obj", test::star(4));
  CancelToken cancel;
  // Cancel as soon as the contraction reports its first step.
  EXPECT_THROW(prepare_source((dir / "star.obj").string(), {}, cancel,
                              [&](const StageProgress& p) {
                                if (p.stage == "skeleton: contraction" && p.done >= 1) cancel.cancel();
                              }),
               Cancelled);
}

}  // namespace
}  // namespace bsc

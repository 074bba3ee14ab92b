// `bsc skeleton`: the file it writes, --contracted, --source-skeleton, --each, bad input.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "mesh_io.h"
#include "skeleton.h"
#include "test_support.h"
#include "voxel_shapes.h"

namespace bsc {
namespace {

TEST(CliSkeleton, WritesASkeletonFileWithEveryFileVertexsJoint) {
  test::TempDir dir;
  Mesh star = test::star(4);
  write_obj(dir / "star.obj", star);
  // A stray point the loader drops: vertex_joint is still indexed by the file's vertices.
  test::write_text(dir / "star_extra.obj", test::read_text(dir / "star.obj") + "v 9 9 9\n");
  const auto r = test::run_bsc({"skeleton", (dir / "star_extra.obj").string(), "--out", (dir / "s.json").string(),
                                "--contracted", (dir / "c.obj").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("joints"), std::string::npos);
  EXPECT_NE(r.out.find("ends"), std::string::npos);
  std::vector<int> vertex_joint;
  const Skeleton s = read_skeleton(dir / "s.json", &vertex_joint);
  EXPECT_EQ(static_cast<int>(vertex_joint.size()), star.num_vertices() + 1);
  const auto j = nlohmann::json::parse(test::read_text(dir / "s.json"));
  ASSERT_TRUE(j.contains("joint_groups"));
  EXPECT_EQ(static_cast<int>(j["joint_groups"].size()), s.size());
  const RawMesh contracted = read_raw_mesh(dir / "c.obj");
  EXPECT_EQ(static_cast<int>(contracted.points.size()), star.num_vertices());
  EXPECT_EQ(static_cast<int>(contracted.triangles.size()), star.num_faces());
}

TEST(CliSkeleton, GivenSkeletonKeepsNamesAndOrder) {
  test::TempDir dir;
  write_obj(dir / "capsule.obj", test::capsule(2.0, 0.3, 6, 16));
  test::write_text(dir / "given.json", R"({"joints": [
      {"name": "base", "parent": -1, "position": [0, 0.1, 0]},
      {"name": "top", "parent": 0, "position": [0, 1.9, 0]}]})");
  const auto r = test::run_bsc({"skeleton", (dir / "capsule.obj").string(), "--source-skeleton",
                                (dir / "given.json").string(), "--out", (dir / "s.json").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::vector<int> vertex_joint;
  const Skeleton s = read_skeleton(dir / "s.json", &vertex_joint);
  ASSERT_EQ(s.size(), 2);
  EXPECT_EQ(s.joints[0].name, "base");
  EXPECT_EQ(s.joints[1].name, "top");
  EXPECT_EQ(vertex_joint.size(), read_raw_mesh(dir / "capsule.obj").points.size());
}

TEST(CliSkeleton, EachFrameSummaryCountsJointsAndHierarchies) {
  test::TempDir dir;
  write_obj(dir / "frame_1.obj", test::star(4));
  write_obj(dir / "frame_2.obj", test::star(3));
  write_obj(dir / "frame_3.obj", test::capsule(2.0, 0.3, 6, 16));
  const auto r = test::run_bsc({"skeleton", "--each", dir.path().string(), "--out", (dir / "out").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(test::read_text(dir / "out" / "summary.json"));
  EXPECT_EQ(j["summary"]["frames"], 3);
  EXPECT_EQ(j["summary"]["extracted"], 3);
  EXPECT_EQ(j["summary"]["distinct_hierarchies"], 3);  // 4 ends, 3 ends, a chain
  ASSERT_EQ(j["per_frame"].size(), 3u);
  EXPECT_EQ(j["per_frame"][0]["ends"], 4);
  EXPECT_EQ(j["per_frame"][1]["ends"], 3);
  EXPECT_EQ(j["per_frame"][2]["ends"], 2);
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "frame_2.skeleton.json"));
  // A .json --out is the summary alone.
  const auto r2 = test::run_bsc({"skeleton", "--each", (dir / "frame_1.obj").string(), (dir / "frame_3.obj").string(),
                                 "--out", (dir / "summary.json").string(), "--json"});
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  EXPECT_EQ(nlohmann::json::parse(r2.out)["frames"], 2);
}

TEST(CliSkeleton, BadInputExitsTwoNamingTheProblem) {
  test::TempDir dir;
  auto r = test::run_bsc({"skeleton", (dir / "missing.obj").string(), "--out", (dir / "s.json").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("missing.obj"), std::string::npos);
  write_obj(dir / "capsule.obj", test::capsule(2.0, 0.3, 6, 16));
  r = test::run_bsc({"skeleton", (dir / "capsule.obj").string()});
  EXPECT_EQ(r.exit_code, 2);  // no --out
  test::write_text(dir / "bad.json", "{\"joints\": [{\"name\": \"a\", \"parent\": 3, \"position\": [0,0,0]}]}");
  r = test::run_bsc({"skeleton", (dir / "capsule.obj").string(), "--source-skeleton", (dir / "bad.json").string(),
                     "--out", (dir / "s.json").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bad.json"), std::string::npos);
  r = test::run_bsc({"skeleton", (dir / "capsule.obj").string(), "--each", (dir / "capsule.obj").string(), "--out",
                     (dir / "s.json").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir / "s.json"));
}

}  // namespace
}  // namespace bsc

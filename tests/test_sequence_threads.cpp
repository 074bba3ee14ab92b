// Sequences: natural order, expansion of directories and globs, parallel loading.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "errors.h"
#include "mesh_io.h"
#include "sequence.h"
#include "test_support.h"

namespace bsc {
namespace {

TEST(NaturalOrder, NumbersCompareByValue) {
  EXPECT_TRUE(natural_less("mesh_2.obj", "mesh_10.obj"));
  EXPECT_FALSE(natural_less("mesh_10.obj", "mesh_2.obj"));
  EXPECT_TRUE(natural_less("mesh_0009", "mesh_0010"));
  EXPECT_TRUE(natural_less("a.obj", "b.obj"));
  EXPECT_TRUE(natural_less("frame", "frame_1"));
  EXPECT_FALSE(natural_less("x1", "x1"));
  EXPECT_TRUE(natural_less("pose9/a", "pose10/a"));
  std::vector<std::string> names = {"m_10", "m_1", "m_100", "m_2", "m_02", "m_9"};
  std::sort(names.begin(), names.end(), natural_less);
  EXPECT_EQ(names, (std::vector<std::string>{"m_1", "m_2", "m_02", "m_9", "m_10", "m_100"}));
}

TEST(Sequence, DirectoryGlobAndListAgree) {
  test::TempDir dir;
  const Mesh m = test::icosphere(1);
  for (int i : {10, 2, 1, 33}) write_obj(dir / ("pose_" + std::to_string(i) + ".obj"), m);
  test::write_text(dir / "notes.txt", "not a mesh");
  const auto from_dir = expand_sequence({dir.path().string()});
  ASSERT_EQ(from_dir.size(), 4u);
  EXPECT_EQ(from_dir[0].filename(), "pose_1.obj");
  EXPECT_EQ(from_dir[1].filename(), "pose_2.obj");
  EXPECT_EQ(from_dir[2].filename(), "pose_10.obj");
  EXPECT_EQ(from_dir[3].filename(), "pose_33.obj");
  EXPECT_EQ(expand_sequence({(dir / "pose_*.obj").string()}), from_dir);
  // A shell expands a glob lexicographically; the list still comes out in natural order.
  EXPECT_EQ(expand_sequence({(dir / "pose_10.obj").string(), (dir / "pose_1.obj").string(),
                             (dir / "pose_2.obj").string(), (dir / "pose_33.obj").string()}),
            from_dir);
  EXPECT_THROW(expand_sequence({(dir / "nothing_*.obj").string()}), InputError);
}

TEST(Sequence, ParallelLoadMatchesSerialAndIsolatesABadFrame) {
  test::TempDir dir;
  std::vector<std::filesystem::path> files;
  for (int i = 0; i < 12; ++i) {
    Mesh m = test::icosphere(2, 1.0 + i);
    std::string name = "f";  // appended, not "f" + ...: GCC 12 warns falsely (-Wrestrict)
    name += std::to_string(i);
    name += ".obj";
    files.push_back(dir / name);
    write_obj(files.back(), m);
  }
  test::write_text(files[5], "garbage\n");
  const auto serial = load_sequence(files, {}, 1);
  const auto parallel = load_sequence(files, {}, 4);
  ASSERT_EQ(parallel.size(), files.size());
  for (size_t i = 0; i < files.size(); ++i) {
    EXPECT_EQ(serial[i].error.empty(), parallel[i].error.empty());
    if (i == 5) {
      EXPECT_FALSE(parallel[i].error.empty());
      continue;
    }
    EXPECT_TRUE(parallel[i].error.empty()) << parallel[i].error;
    EXPECT_EQ(parallel[i].loaded.mesh.V, serial[i].loaded.mesh.V);
    EXPECT_NEAR(parallel[i].loaded.mesh.V.row(0).norm(), 1.0 + i, 1e-5);
  }
}

TEST(Sequence, CraneLoadsInParallel) {
  BSC_REQUIRE_SHARED(dir, "vlasic-crane");
  auto files = expand_sequence({(dir / "mesh_00*.obj").string()});
  ASSERT_EQ(files.size(), 100u);
  EXPECT_EQ(files[9].filename(), "mesh_0009.obj");
  files.resize(20);
  const auto frames = load_sequence(files, {}, 2);
  for (const auto& f : frames) {
    EXPECT_TRUE(f.error.empty()) << f.error;
    EXPECT_EQ(f.loaded.mesh.num_vertices(), 10002);
  }
}

}  // namespace
}  // namespace bsc

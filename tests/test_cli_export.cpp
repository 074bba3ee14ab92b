// `bsc export DIR`: re-export of a `bsc rig` run's DIR/rig.glb with other options.
#include <gtest/gtest.h>

#include "gltf_export.h"
#include "gltf_import.h"
#include "synthetic_rig.h"
#include "test_support.h"

namespace bsc {
namespace {

struct RigDir {
  test::TempDir dir;
  Rig rig = test::capsule_chain_rig(4, 10, 30);
  RigDir() { export_rig_gltf(rig, dir / "rig.glb"); }
  std::string path() const { return dir.path().string(); }
};

TEST(CliExport, DefaultWritesGltfBesideTheInputWithoutTouchingIt) {
  RigDir d;
  const std::string before = test::read_text(d.dir / "rig.glb");
  const auto r = test::run_bsc({"export", d.path()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(d.dir / "rig.gltf"));
  EXPECT_TRUE(std::filesystem::exists(d.dir / "rig.bin"));
  EXPECT_EQ(test::read_text(d.dir / "rig.glb"), before);
  const Rig out = import_rig_gltf(d.dir / "rig.gltf");
  EXPECT_EQ(out.frames.size(), d.rig.frames.size());
  EXPECT_EQ(out.fps, d.rig.fps);
  EXPECT_EQ(out.frames[3].file, d.rig.frames[3].file);
  EXPECT_LE(test::max_skinning_difference(out, d.rig), 1e-5);
}

TEST(CliExport, GlbFormatDoesNotClobberTheInputUnlessNamed) {
  RigDir d;
  const std::string before = test::read_text(d.dir / "rig.glb");
  ASSERT_EQ(test::run_bsc({"export", d.path(), "--format", "glb", "--fps", "12"}).exit_code, 0);
  EXPECT_EQ(test::read_text(d.dir / "rig.glb"), before);
  EXPECT_EQ(import_rig_gltf(d.dir / "rig.export.glb").fps, 12);

  const auto r =
      test::run_bsc({"export", d.path(), "--out", (d.dir / "rig.glb").string(), "--fps", "60"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(import_rig_gltf(d.dir / "rig.glb").fps, 60);
}

TEST(CliExport, FrameRangeIsHalfOpen) {
  RigDir d;
  const std::vector<std::pair<std::string, std::pair<int, int>>> cases{
      {"2:5", {2, 5}}, {":3", {0, 3}}, {"7:", {7, 10}}, {":", {0, 10}}, {"9:10", {9, 10}}};
  for (const auto& [range, expected] : cases) {
    const auto out = d.dir / "range.glb";
    const auto r = test::run_bsc({"export", d.path(), "--frames", range, "--out", out.string()});
    ASSERT_EQ(r.exit_code, 0) << range << ": " << r.err;
    const Rig got = import_rig_gltf(out);
    ASSERT_EQ(static_cast<int>(got.frames.size()), expected.second - expected.first) << range;
    for (size_t k = 0; k < got.frames.size(); ++k) {
      const auto& want = d.rig.frames[expected.first + k];
      EXPECT_EQ(got.frames[k].file, want.file);
      EXPECT_LE((got.frames[k].global[2].translation - want.global[2].translation).norm(), 1e-5);
    }
  }
}

TEST(CliExport, BadInputExitsTwoWithAMessage) {
  RigDir d;
  test::TempDir empty;
  test::write_text(empty / "rig.glb.txt", "");
  test::TempDir broken;
  test::write_text(broken / "rig.glb", "not a glb");
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
      {{"export", "/no/such/dir"}, "not a directory"},
      {{"export", empty.path().string()}, "rig.glb"},
      {{"export", broken.path().string()}, "rig.glb"},
      {{"export", d.path(), "--frames", "5:2"}, "selects no frame"},
      {{"export", d.path(), "--frames", "0:11"}, "10 frames"},
      {{"export", d.path(), "--frames", "a:b"}, "not a frame index"},
      {{"export", d.path(), "--frames", "3"}, "expected A:B"},
      {{"export", d.path(), "--frames", "-1:3"}, "not a frame index"},
      {{"export", d.path(), "--fps", "0"}, "fps"},
      {{"export", d.path(), "--fps", "-3"}, "fps"},
      {{"export", d.path(), "--fps", "inf"}, "fps"},
      {{"export", d.path(), "--format", "obj"}, "format"},
      {{"export", d.path(), "--format", "gltf", "--out", (d.dir / "x.glb").string()}, ".gltf"},
      {{"export", d.path(), "--out", (d.dir / "no" / "such" / "x.glb").string()}, "x.glb"},
  };
  for (const auto& [args, message] : cases) {
    const auto r = test::run_bsc(args);
    EXPECT_EQ(r.exit_code, 2) << args.back() << "\n" << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << args.back() << ": " << r.err;
  }
}

TEST(CliExport, HelpDocumentsTheFrameRange) {
  const auto r = test::run_bsc({"export", "--help"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("inclusive"), std::string::npos);
  EXPECT_NE(r.out.find("exclusive"), std::string::npos);
}

}  // namespace
}  // namespace bsc

// One bad frame in a sequence is reported and skipped; the other frames are processed and
// exported.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "rig_outputs.h"
#include "test_support.h"

namespace bsc {
namespace {

namespace fs = std::filesystem;

TEST(BadInputSequence, ABadFrameIsReportedAndSkipped) {
  BSC_REQUIRE_SHARED(frames_dir, "cesiumman/frames");
  test::TempDir dir;
  const auto frames = dir / "frames";
  fs::create_directories(frames);
  for (const char* name : {"frame_000.obj", "frame_006.obj", "frame_012.obj", "frame_018.obj"})
    fs::copy_file(frames_dir / name, frames / name);
  const auto bad = frames / "frame_009.obj";  // sorts among the good ones
  std::string junk(3000, '\0');
  for (size_t i = 0; i < junk.size(); ++i) junk[i] = static_cast<char>((i * 2654435761u) >> 11);
  test::write_text(bad, junk);

  const auto out = dir / "out";
  const auto r = test::run_bsc(
      {"rig", "--quiet", "--source", (frames / "frame_000.obj").string(), "--frames", frames.string(), "--out", out.string()},
      900);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find(bad.string()), std::string::npos) << "stderr must name the bad frame: " << r.err;

  const auto report = nlohmann::json::parse(test::read_text(out / "report.json"));
  EXPECT_EQ(report["quality"]["skipped_frames"].get<int>(), 1);
  int listed_with_error = 0;
  for (const auto& f : report["frames"]) {
    if (f.contains("error")) {
      ++listed_with_error;
      EXPECT_EQ(f["file"].get<std::string>(), bad.string());
      EXPECT_NE(f["error"].get<std::string>().find(bad.string()), std::string::npos);
    }
  }
  EXPECT_EQ(listed_with_error, 1);

  const auto skeletons = nlohmann::json::parse(test::read_text(out / "skeletons.json"));
  ASSERT_EQ(skeletons["frames"].size(), 4u);
  for (const auto& f : skeletons["frames"]) EXPECT_NE(f["file"].get<std::string>(), bad.string());
  // The whole file through its reader once the per-frame stages fill in the positions.
  if (!skeletons["frames"][0]["positions"].empty()) {
    const SkeletonSequence s = read_skeletons_json(out / "skeletons.json");
    EXPECT_EQ(s.frames.size(), 4u);
  }
}

}  // namespace
}  // namespace bsc

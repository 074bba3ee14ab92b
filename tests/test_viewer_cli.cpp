// bsc-viewer on the command line: bad input exits 2 with a message; headless screenshots
// show the scene and the panels; the benchmark prints its one line.
#include <gtest/gtest.h>

#include <regex>

#include "image.h"
#include "mesh_io.h"
#include "test_support.h"

namespace bsc {
namespace {

test::CommandResult run_viewer(const std::vector<std::string>& arguments,
                               int timeout_seconds = 300) {
  std::string command = std::string("'") + BSC_VIEWER_PATH + "'";
  for (const auto& a : arguments) command += " '" + a + "'";
  return test::run_command(command, timeout_seconds);
}

engine::Image read_png(const std::filesystem::path& path) {
  return engine::decode_image(test::read_text(path));
}

int differing_pixels(const engine::Image& image, std::array<uint8_t, 4> colour, int x0, int y0,
                     int x1, int y1) {
  int count = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const auto p = image.pixel(x, y);
      if (std::abs(p[0] - colour[0]) + std::abs(p[1] - colour[1]) + std::abs(p[2] - colour[2]) > 12)
        ++count;
    }
  return count;
}

TEST(ViewerCli, BadInputExitsTwoWithAMessage) {
  test::TempDir dir;
  const auto missing = (dir / "missing.obj").string();
  auto r =
      run_viewer({"--headless", "--screenshot", (dir / "x.png").string(), "--source", missing});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(missing), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no such file"), std::string::npos) << r.err;

  r = run_viewer({"--headless", "--bench", "2", "--frames", (dir / "nothing_*.obj").string()});
  EXPECT_EQ(r.exit_code, 2) << r.err;

  const auto garbage = dir / "garbage.obj";
  test::write_text(garbage, "not a mesh at all\n");
  r = run_viewer(
      {"--headless", "--screenshot", (dir / "x.png").string(), "--source", garbage.string()});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(garbage.string()), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "x.png"));

  EXPECT_EQ(run_viewer({"--no-such-flag"}).exit_code, 2);
  EXPECT_EQ(run_viewer({"--headless", "--bench", "2", "--size", "12by12"}).exit_code, 2);
  EXPECT_EQ(run_viewer({"--headless", "--script", "fly 3"}).exit_code, 2);
  EXPECT_EQ(run_viewer({"--headless", "--bench", "2", "--frame", "999"}).exit_code, 2);
  for (const char* count : {"20", "x", "-5"})
    EXPECT_EQ(run_viewer({"--headless", "--bench", "2", "--match-vertices", count}).exit_code, 2)
        << count;
  r = run_viewer(
      {"--headless", "--screenshot", "/no/such/dir/x.png", "--no-ui", "--size", "64x64"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(run_viewer({"--help"}).exit_code, 0);
}

TEST(ViewerCli, HeadlessScreenshotOfTheDefaultSequenceShowsSceneAndPanels) {
  test::TempDir dir;
  const auto with_ui = dir / "ui.png", without_ui = dir / "scene.png";
  auto r = run_viewer(
      {"--headless", "--screenshot", with_ui.string(), "--size", "800x450", "--frame", "5"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_viewer({"--headless", "--screenshot", without_ui.string(), "--size", "800x450", "--no-ui",
                  "--headless-api", "osmesa"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const engine::Image ui = read_png(with_ui), scene = read_png(without_ui);
  ASSERT_EQ(ui.width, 800);
  ASSERT_EQ(ui.height, 450);
  ASSERT_EQ(scene.width, 800);
  // Without panels: the corner is the background; the meshes fill part of the middle.
  const auto background = scene.pixel(2, 2);
  const int middle = differing_pixels(scene, background, 200, 50, 600, 400);
  EXPECT_GT(middle, 5000) << "no mesh drawn";
  EXPECT_LT(middle, 400 * 350) << "everything differs from the background";
  // With panels: the left side holds the panel (text and widgets, not background).
  EXPECT_GT(differing_pixels(ui, background, 10, 10, 300, 300), 20000);
  // And the scene is still drawn to the right of it.
  EXPECT_GT(differing_pixels(ui, background, 360, 40, 780, 330), 3000);
}

TEST(ViewerCli, BenchPrintsMedianAndP99) {
  const auto r = run_viewer({"--headless", "--bench", "12", "--size", "320x180", "--threads", "1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::regex_match(r.out, std::regex(R"(median \d+\.\d ms  p99 \d+\.\d ms\n)")))
      << r.out;
}

TEST(ViewerCli, HeadlessScriptScrubsAndCancels) {
  test::TempDir dir;
  const auto shot = dir / "scripted.png";
  const auto r = run_viewer(
      {"--headless", "--size", "320x180", "--script",
       "wait-ready; scrub 7; wait 2; expect-frame 7; mode overlay; color correspondence; "
       "run; cancel; wait-idle; expect-state cancelled; screenshot " +
           shot.string() + "; wait 1; quit"});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("script: frame 7 on screen"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("script: pipeline cancelled"), std::string::npos) << r.out;
  EXPECT_EQ(read_png(shot).width, 320);
}

TEST(ViewerCli, CraneScreenshotWithPanels) {
  BSC_REQUIRE_SHARED(crane, "vlasic-crane");
  test::TempDir dir;
  const auto shot = dir / "crane.png";
  const auto r =
      run_viewer({"--headless", "--source", (crane / "mesh_0000.obj").string(), "--frames",
                  (crane / "mesh_00[0-2]?.obj").string(), "--frame", "20", "--synthetic-rig", "24",
                  "--screenshot", shot.string(), "--size", "640x360"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const engine::Image image = read_png(shot);
  ASSERT_EQ(image.width, 640);
  EXPECT_GT(differing_pixels(image, image.pixel(639, 200), 200, 20, 620, 280), 3000);
}

}  // namespace
}  // namespace bsc

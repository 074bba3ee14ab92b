// The real GLFW window under a virtual X server (xvfb-run -a): load the default sequence,
// run, scrub, play, open a folder as if dropped, cancel, capture, and exit cleanly.
#include <gtest/gtest.h>

#include "image.h"
#include "test_support.h"

namespace bsc {
namespace {

bool have_xvfb_run() { return test::run_command("sh -c 'command -v xvfb-run'", 10).exit_code == 0; }

test::CommandResult run_in_window(const std::vector<std::string>& arguments,
                                  int timeout_seconds = 300) {
  std::string command =
      std::string("xvfb-run -a -s '-screen 0 1280x800x24' '") + BSC_VIEWER_PATH + "'";
  for (const auto& a : arguments) command += " '" + a + "'";
  return test::run_command(command, timeout_seconds);
}

TEST(ViewerWindow, ScriptDrivesTheWindowAndExitsCleanly) {
  if (!have_xvfb_run())
    GTEST_SKIP() << "xvfb-run is not installed (package xvfb); skipping the window test";
  test::TempDir dir;
  const auto shot = dir / "window.png";
  const std::string frames = test::source_dir().string() + "/assets/cesiumman/frames";
  const auto r = run_in_window(
      {"--size", "960x540", "--script",
       "wait-ready 3; scrub 2; wait 2; expect-frame 2; play; wait 10; pause; open " + frames +
           "; wait-ready; scrub 12; wait 2; expect-frame 12; run; cancel; wait-idle; expect-state "
           "cancelled; "
           "run; wait-idle; expect-state finished; screenshot " +
           shot.string() + "; wait 1; quit"});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  for (const char* line :
       {"script: frame 2 on screen", "script: frame 12 on screen", "script: pipeline cancelled",
        "script: pipeline finished", "script: quit"})
    EXPECT_NE(r.out.find(line), std::string::npos) << line << "\n" << r.out;
  const engine::Image image = engine::decode_image(test::read_text(shot));
  EXPECT_EQ(image.width, 960);
  EXPECT_EQ(image.height, 540);
}

TEST(ViewerWindow, FramesToRunQuitsAfterThatManyFrames) {
  if (!have_xvfb_run())
    GTEST_SKIP() << "xvfb-run is not installed (package xvfb); skipping the window test";
  const auto r = run_in_window({"--frames-to-run", "5", "--size", "640x360", "--no-ui"});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("ran 5 frames"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace bsc

// Bad input through `bsc-viewer --headless`: a bad --source exits 2 with a message naming
// the file; a bad file among --frames does not bring the viewer down. Never a signal or a
// hang (run under a timeout).
#include <gtest/gtest.h>

#include "bad_corpus.h"
#include "mesh_io.h"
#include "test_support.h"

namespace bsc {
namespace {

test::CommandResult run_viewer(const std::vector<std::string>& arguments, int timeout_seconds = 120) {
  std::string command = test::shell_quote(BSC_VIEWER_PATH);
  for (const auto& a : arguments) {
    command += ' ';
    command += test::shell_quote(a);
  }
  return test::run_command(command, timeout_seconds);
}

TEST(BadInputViewer, EveryBadSourceExitsTwoNamingTheFile) {
  test::TempDir dir;
  const auto good = dir / "good.obj";
  write_obj(good, test::icosphere(2));
  for (const auto& bad : test::unusable_meshes()) {
    const std::string file = test::test_data(std::string("bad/") + bad.file).string();
    const auto shot = dir / "x.png";
    const auto r = run_viewer({"--headless", "--no-ui", "--size", "64x64", "--screenshot", shot.string(), "--source",
                               file, "--frames", good.string()});
    EXPECT_EQ(r.exit_code, 2) << bad.file << ": " << r.err;
    EXPECT_TRUE(test::contains_text(r.err, file)) << bad.file << ": " << r.err;
    EXPECT_TRUE(test::contains_text(r.err, bad.phrase)) << bad.file << ": expected '" << bad.phrase << "' in " << r.err;
    EXPECT_FALSE(std::filesystem::exists(shot)) << bad.file;
  }
}

TEST(BadInputViewer, ABadFrameAmongGoodOnesDoesNotCrash) {
  test::TempDir dir;
  const auto good = dir / "good.obj";
  write_obj(good, test::icosphere(2));
  for (const char* name : {"binary_junk.off", "nan.obj", "truncated.ply", "huge_count.ply"}) {
    const std::string bad = test::test_data(std::string("bad/") + name).string();
    const auto shot = dir / "frame.png";
    const auto r = run_viewer({"--headless", "--no-ui", "--size", "64x64", "--screenshot", shot.string(), "--source",
                               good.string(), "--frames", good.string(), bad});
    // Exit 0 (the good frame shown) or 2 naming the bad file; never a signal or a timeout.
    EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 2) << name << ": exit " << r.exit_code << ": " << r.err;
    if (r.exit_code == 2) {
      EXPECT_TRUE(test::contains_text(r.err, bad)) << r.err;
    }
  }
}

}  // namespace
}  // namespace bsc

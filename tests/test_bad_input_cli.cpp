// Bad input through every `bsc` entry point: each file of tests/data/bad (and generated bad
// cases) gives exit 2 with one message naming the file and the problem, or a result with the
// problem reported; nothing crashes (a signal) or hangs (run under a timeout).
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fstream>

#include "gltf_export.h"
#include "mesh_io.h"
#include "bad_corpus.h"
#include "synthetic_rig.h"
#include "test_support.h"

namespace bsc {
namespace {

namespace fs = std::filesystem;

// Exit 2 (not a signal, not a timeout: run_command gives -1 or 124+ for those), one line
// naming the file.
void expect_refused(const test::CommandResult& r, const std::string& file, const std::string& phrase,
                    const std::string& what) {
  EXPECT_EQ(r.exit_code, 2) << what << "\nstderr: " << r.err;
  EXPECT_TRUE(test::contains_text(r.err, file)) << what << ": the message must name " << file << ": " << r.err;
  EXPECT_TRUE(test::contains_text(r.err, phrase)) << what << ": expected '" << phrase << "' in: " << r.err;
}

const fs::path& good_mesh() {
  static const fs::path path = [] {
    static test::TempDir dir;
    const auto p = dir / "good.obj";
    write_obj(p, test::icosphere(2));
    return p;
  }();
  return path;
}

TEST(BadInputCli, InfoRefusesEveryBadFileWithItsProblem) {
  for (const auto& bad : test::unusable_meshes()) {
    const std::string file = test::test_data(std::string("bad/") + bad.file).string();
    const auto start = std::chrono::steady_clock::now();
    const auto r = test::run_bsc({"info", file}, 60);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    expect_refused(r, file, bad.phrase, std::string("bsc info ") + bad.file);
    // Junk must be refused by the cheap checks, not after seconds in a reader (generous bound
    // for sanitizer builds and a loaded machine; a hang would be caught by the timeout).
    EXPECT_LT(seconds, 20.0) << bad.file;
  }
}

TEST(BadInputCli, InfoReportsRepairableProblemsAndExitsZero) {
  // Degenerate and duplicate faces are errors for `info` (it reports the file as written);
  // the heavy stages repair them (tested below).
  for (const char* file : {"zero_area_face.obj", "repeated_corner.off", "duplicate_face.obj"}) {
    const auto path = test::test_data(std::string("bad/") + file).string();
    const auto r = test::run_bsc({"info", "--json", path}, 60);
    EXPECT_EQ(r.exit_code, 2) << file << r.err;
    EXPECT_NE(r.out.find("\"valid\": false"), std::string::npos) << r.out;
  }
}

TEST(BadInputCli, CorrespondRefusesBadSourceAndBadTarget) {
  test::TempDir dir;
  const std::string good = good_mesh().string();
  for (const auto& bad : test::unusable_meshes()) {
    const std::string file = test::test_data(std::string("bad/") + bad.file).string();
    const auto out = (dir / "map.txt").string();
    expect_refused(test::run_bsc({"correspond", file, good, "--out", out}, 120), file, bad.phrase,
                   std::string("correspond source ") + bad.file);
    expect_refused(test::run_bsc({"correspond", good, file, "--out", out}, 120), file, bad.phrase,
                   std::string("correspond target ") + bad.file);
    EXPECT_FALSE(fs::exists(out)) << bad.file;
  }
}

TEST(BadInputCli, SkeletonRefusesEveryBadFile) {
  test::TempDir dir;
  for (const auto& bad : test::unusable_meshes()) {
    const std::string file = test::test_data(std::string("bad/") + bad.file).string();
    const auto out = (dir / "s.json").string();
    expect_refused(test::run_bsc({"skeleton", file, "--out", out}, 120), file, bad.phrase,
                   std::string("skeleton ") + bad.file);
    EXPECT_FALSE(fs::exists(out)) << bad.file;
  }
}

TEST(BadInputCli, RigRefusesABadSource) {
  test::TempDir dir;
  const std::string good = good_mesh().string();
  for (const auto& bad : test::unusable_meshes()) {
    const std::string file = test::test_data(std::string("bad/") + bad.file).string();
    const auto out = dir / "rig";
    expect_refused(test::run_bsc({"rig", "--quiet", "--source", file, "--frames", good, "--out", out.string()}, 120),
                   file, bad.phrase, std::string("rig --source ") + bad.file);
    EXPECT_FALSE(fs::exists(out / "skeletons.json")) << bad.file;
  }
}

// A matching copy too coarse to hold a body, or no count at all, is a usage error.
TEST(BadInputCli, RigRefusesAMatchingResolutionThatIsNoCount) {
  test::TempDir dir;
  const std::string good = good_mesh().string();
  for (const char* bad : {"10", "499", "-1", "x", "5e3", "99999999999999999999"}) {
    const auto r = test::run_bsc({"rig", "--quiet", "--source", good, "--frames", good, "--out",
                                  (dir / "rig").string(), "--match-vertices", bad},
                                 60);
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.err;
    EXPECT_TRUE(test::contains_text(r.err, "--match-vertices")) << bad << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir / "rig")) << bad;
  }
}

TEST(BadInputCli, MalformedSourceSkeletonFilesAreRefused) {
  test::TempDir dir;
  const std::string good = good_mesh().string();
  const std::pair<const char*, const char*> cases[] = {
      {"skeleton_cycle.json", "cycle"},          {"skeleton_malformed.json", "not valid JSON"},
      {"skeleton_two_roots.json", "one root"},   {"skeleton_bad_parent.json", "out of range"},
      {"skeleton_not_object.json", "\"joints\""}, {"skeleton_huge_position.json", "skeleton_huge_position"},
      {"no_such_skeleton.json", "no such file"}, {"a_directory.obj", "directory"}};
  for (const auto& [name, phrase] : cases) {
    const std::string file = test::test_data(std::string("bad/") + name).string();
    expect_refused(test::run_bsc({"skeleton", good, "--source-skeleton", file, "--out", (dir / "s.json").string()}, 60),
                   file, phrase, std::string("skeleton --source-skeleton ") + name);
    expect_refused(test::run_bsc({"rig", "--quiet", "--source", good, "--frames", good, "--source-skeleton", file,
                                  "--out", (dir / "rig").string()},
                                 60),
                   file, phrase, std::string("rig --source-skeleton ") + name);
  }
}

TEST(BadInputCli, UnreadableFilesAreRefusedUnlessRunningAsRoot) {
  if (::geteuid() == 0) GTEST_SKIP() << "running as root: chmod 000 does not stop root from reading; skipping";
  test::TempDir dir;
  const auto path = dir / "locked.obj";
  write_obj(path, test::icosphere(1));
  ASSERT_EQ(::chmod(path.c_str(), 0), 0);
  expect_refused(test::run_bsc({"info", path.string()}, 30), path.string(), "cannot open", "info on chmod 000");
  expect_refused(test::run_bsc({"skeleton", path.string(), "--out", (dir / "s.json").string()}, 30), path.string(),
                 "cannot open", "skeleton on chmod 000");
  ::chmod(path.c_str(), 0644);
}

TEST(BadInputCli, OutputsThatCannotBeWrittenAreRefused) {
  test::TempDir dir;
  const std::string good = good_mesh().string();
  // A device that is always full: the write fails when flushed.
  auto r = test::run_bsc({"correspond", good, good, "--out", "/dev/full"}, 120);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(test::contains_text(r.err, "/dev/full")) << r.err;
  r = test::run_bsc({"skeleton", good, "--out", "/dev/full"}, 120);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(test::contains_text(r.err, "/dev/full")) << r.err;
  // An output directory that cannot be created (inside a regular file; inside /proc,
  // which refuses new files even to root), or is a file.
  const auto plain = dir / "plain.txt";
  test::write_text(plain, "x");
  for (const std::string& out : {(plain / "rig").string(), std::string("/proc/bsc-no-such-dir"), plain.string(),
                                std::string("/dev/full")}) {
    r = test::run_bsc({"rig", "--quiet", "--source", good, "--frames", good, "--out", out}, 120);
    EXPECT_EQ(r.exit_code, 2) << out << ": " << r.err;
    EXPECT_TRUE(test::contains_text(r.err, out)) << r.err;
  }
  r = test::run_bsc({"skeleton", "--each", good, "--out", (plain / "d").string()}, 120);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  // A file output in a directory that does not exist.
  r = test::run_bsc({"skeleton", good, "--out", (dir / "missing" / "s.json").string()}, 120);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(test::contains_text(r.err, "missing")) << r.err;
}

TEST(BadInputCli, ExportRefusesBadDirectoriesAndCorruptRigs) {
  test::TempDir dir;
  auto r = test::run_bsc({"export", (dir / "no_such_dir").string()}, 60);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(test::contains_text(r.err, "not a directory")) << r.err;
  r = test::run_bsc({"export", dir.path().string()}, 60);  // no rig.glb in it
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(test::contains_text(r.err, "rig.glb")) << r.err;

  // A valid rig, then corrupt versions of it: truncated, junk, empty, a directory.
  test::TempDir good_dir;
  export_rig_gltf(test::capsule_chain_rig(4, 5), good_dir / "rig.glb");
  const std::string glb = test::read_text(good_dir / "rig.glb");
  ASSERT_GT(glb.size(), 200u);
  std::string junk(glb.size(), '\0');
  for (size_t i = 0; i < junk.size(); ++i) junk[i] = static_cast<char>((i * 2654435761u) >> 13);
  std::string flipped = glb;  // a valid container whose JSON chunk is damaged
  for (size_t i = 40; i < 120 && i < flipped.size(); ++i) flipped[i] = '#';
  const std::pair<std::string, std::string> corrupt[] = {
      {"truncated", glb.substr(0, glb.size() / 2)}, {"header only", glb.substr(0, 20)},
      {"junk", junk}, {"empty", ""}, {"damaged json", flipped}};
  for (const auto& [what, bytes] : corrupt) {
    test::TempDir bad_dir;
    test::write_text(bad_dir / "rig.glb", bytes);
    r = test::run_bsc({"export", bad_dir.path().string()}, 60);
    EXPECT_EQ(r.exit_code, 2) << what << ": " << r.err;
    EXPECT_TRUE(test::contains_text(r.err, (bad_dir / "rig.glb").string())) << what << ": " << r.err;
    EXPECT_FALSE(fs::exists(bad_dir / "rig.gltf")) << what;
  }
  test::TempDir glb_is_dir;
  fs::create_directory(glb_is_dir / "rig.glb");
  r = test::run_bsc({"export", glb_is_dir.path().string()}, 60);
  EXPECT_EQ(r.exit_code, 2) << r.err;

  // Good rig, outputs that cannot be written.
  r = test::run_bsc({"export", good_dir.path().string(), "--out", "/dev/full", "--format", "glb"}, 60);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(test::contains_text(r.err, "/dev/full")) << r.err;
  r = test::run_bsc({"export", good_dir.path().string(), "--out", (good_dir / "no" / "x.glb").string()}, 60);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(test::read_text(good_dir / "rig.glb"), glb) << "the input rig must be left as it was";
}

}  // namespace
}  // namespace bsc

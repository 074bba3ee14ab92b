// Ctrl-C and kill during `bsc rig` and `bsc export` never leave a partial output where a
// good one was: every output present afterwards is the old good file or a complete new one,
// and after SIGINT no temporary file is left (after SIGKILL a stray dot-temp file may
// remain: tolerated and reported).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fcntl.h>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "gltf_export.h"
#include "gltf_import.h"
#include "rig_outputs.h"
#include "synthetic_rig.h"
#include "test_support.h"

namespace bsc {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// Starts `bsc` with arguments, stdout and stderr to /dev/null; returns its pid.
pid_t spawn_bsc(const std::vector<std::string>& arguments) {
  std::vector<std::string> all = {BSC_CLI_PATH};
  all.insert(all.end(), arguments.begin(), arguments.end());
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    ::dup2(null, 2);
    std::vector<char*> argv;
    for (auto& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

struct Ended {
  int exit_code = -1;  // when it exited
  int signal = 0;      // when a signal ended it
};

// Waits for `pid`, killing it after `timeout` seconds (a hang fails the test).
Ended wait_for(pid_t pid, double timeout = 300) {
  const auto start = Clock::now();
  int status = 0;
  while (::waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::duration<double>(Clock::now() - start).count() > timeout) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      ADD_FAILURE() << "bsc did not end within " << timeout << " s";
      return {};
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  Ended e;
  if (WIFEXITED(status)) e.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) e.signal = WTERMSIG(status);
  return e;
}

std::vector<fs::path> temporary_files(const fs::path& dir) {
  std::vector<fs::path> found;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.size() > 1 && name[0] == '.' && name.find(".tmp-") != std::string::npos) found.push_back(entry.path());
  }
  return found;
}

// A file is acceptable when it is byte-identical to the old good one or parses completely.
void expect_old_or_complete(const fs::path& file, const std::string& old_bytes, const std::string& when) {
  if (!fs::exists(file)) {
    EXPECT_TRUE(old_bytes.empty()) << when << ": " << file << " was removed";
    return;
  }
  const std::string bytes = test::read_text(file);
  if (bytes == old_bytes) return;
  const std::string name = file.filename().string();
  try {
    if (name == "skeletons.json") read_skeletons_json(file);
    else if (file.extension() == ".glb" || file.extension() == ".gltf") import_rig_gltf(file);
    else if (file.extension() == ".bin") return;  // checked through its .gltf
    else EXPECT_FALSE(nlohmann::json::parse(bytes).is_discarded()) << file;
  } catch (const std::exception& e) {
    ADD_FAILURE() << when << ": " << file << " is neither the old file nor a complete new one: " << e.what();
  }
}

std::map<std::string, std::string> snapshot(const fs::path& dir, const std::vector<std::string>& names) {
  std::map<std::string, std::string> files;
  for (const auto& name : names)
    if (fs::exists(dir / name)) files[name] = test::read_text(dir / name);
  return files;
}

// Runs `arguments` once to completion (the good outputs), then again several times, each
// interrupted with `signal` at a fraction of the full run's duration, checking the outputs.
void interrupt_at_several_points(const std::vector<std::string>& arguments, const fs::path& out_dir,
                                 const std::vector<std::string>& outputs, int signal) {
  const auto start = Clock::now();
  const Ended first = wait_for(spawn_bsc(arguments));
  ASSERT_EQ(first.exit_code, 0) << "the uninterrupted run failed";
  const double full = std::chrono::duration<double>(Clock::now() - start).count();
  const auto good = snapshot(out_dir, outputs);
  ASSERT_FALSE(good.empty()) << "the run wrote none of its outputs";

  int stray = 0;
  for (double fraction : {0.05, 0.2, 0.4, 0.6, 0.8, 0.9, 0.97, 1.0}) {
    const pid_t pid = spawn_bsc(arguments);
    std::this_thread::sleep_for(std::chrono::duration<double>(fraction * full));
    ::kill(pid, signal);
    const Ended ended = wait_for(pid);
    const std::string when = std::string(strsignal(signal)) + " at " + std::to_string(fraction) + " of " +
                             std::to_string(full) + " s";
    if (signal == SIGINT) {
      // Cancelled (130), already done (0), or ended by the default action before the
      // handler was installed; never a crash.
      EXPECT_TRUE(ended.exit_code == 130 || ended.exit_code == 0 || ended.signal == SIGINT) << when << ": exit " << ended.exit_code << " signal "
                                                                  << ended.signal;
    }
    for (const auto& name : outputs) {
      const auto it = good.find(name);
      expect_old_or_complete(out_dir / name, it == good.end() ? std::string() : it->second, when);
    }
    const auto temps = temporary_files(out_dir);
    if (signal == SIGINT) {
      EXPECT_TRUE(temps.empty()) << when << ": temporary file left: " << temps.front();
    } else {
      stray += static_cast<int>(temps.size());
      for (const auto& t : temps) fs::remove(t);
    }
  }
  if (signal == SIGKILL)
    std::cout << "[ info ] stray temporary files after SIGKILL (tolerated, removed): " << stray << '\n';
}

std::vector<std::string> rig_arguments(const fs::path& frames, const fs::path& out) {
  return {"rig", "--quiet", "--source", (frames / "frame_000.obj").string(), "--frames", frames.string(),
          "--out", out.string()};
}

fs::path copy_frames(const fs::path& from, const fs::path& to) {
  fs::create_directories(to);
  for (const char* name : {"frame_000.obj", "frame_008.obj", "frame_016.obj"}) fs::copy_file(from / name, to / name);
  return to;
}

const std::vector<std::string> kRigOutputs = {"skeletons.json", "report.json", "rig.glb"};

TEST(Faults, SigintDuringRigLeavesOldOrCompleteOutputs) {
  BSC_REQUIRE_SHARED(frames_dir, "cesiumman/frames");
  test::TempDir dir;
  const auto frames = copy_frames(frames_dir, dir / "frames");
  interrupt_at_several_points(rig_arguments(frames, dir / "out"), dir / "out", kRigOutputs, SIGINT);
}

TEST(Faults, SigkillDuringRigLeavesOldOrCompleteOutputs) {
  BSC_REQUIRE_SHARED(frames_dir, "cesiumman/frames");
  test::TempDir dir;
  const auto frames = copy_frames(frames_dir, dir / "frames");
  interrupt_at_several_points(rig_arguments(frames, dir / "out"), dir / "out", kRigOutputs, SIGKILL);
}

// `bsc export` of a rig large enough that writing takes a noticeable time.
class ExportFaults : public ::testing::TestWithParam<int> {};

TEST_P(ExportFaults, InterruptedExportLeavesOldOrCompleteOutputs) {
  test::TempDir dir;
  export_rig_gltf(test::capsule_tree_rig(test::binary_tree_skeleton(5), 400, 30, 12, 24), dir / "rig.glb");
  for (const char* format : {"glb", "gltf"}) {
    const std::string out = format == std::string("glb") ? "rig.export.glb" : "rig.gltf";
    std::vector<std::string> outputs = {out, "rig.glb"};
    if (format == std::string("gltf")) outputs.push_back("rig.bin");
    interrupt_at_several_points({"export", dir.path().string(), "--format", format, "--fps", "24"}, dir.path(),
                                outputs, GetParam());
  }
}

INSTANTIATE_TEST_SUITE_P(Signals, ExportFaults, ::testing::Values(SIGINT, SIGKILL));

}  // namespace
}  // namespace bsc

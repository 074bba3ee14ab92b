#pragma once
// Shared helpers for the tests: where the data is, generated shapes, running `bsc`.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "mesh.h"

namespace bsc::test {

// `../shared/data/<relative>` beside the checkout, or nullopt when absent.
std::optional<std::filesystem::path> shared_data(const std::string& relative);
std::filesystem::path test_data(const std::string& relative);  // tests/data/<relative>
std::filesystem::path source_dir();

// Skips the current test with a clear message when shared data is absent.
#define BSC_REQUIRE_SHARED(var, relative)                                                  \
  const auto var##_opt = ::bsc::test::shared_data(relative);                               \
  if (!var##_opt) GTEST_SKIP() << "../shared/data/" << (relative)                          \
                               << " is not present beside the checkout; skipping";         \
  const std::filesystem::path var = *var##_opt

// Generated closed surfaces, outward oriented.
Mesh icosphere(int subdivisions, double radius = 1.0);
Mesh uv_sphere(int rings, int segments, double radius = 1.0);
Mesh torus(int rings, int segments, double major_radius, double minor_radius);
// Capsule along +y from y = 0 to y = length (plus caps), radius r.
Mesh capsule(double length, double radius, int rings, int segments);
// Open flat grid in the z = 0 plane, [0, size]^2, (n+1)^2 vertices.
Mesh grid(int n, double size = 1.0, bool jitter = false);
Mesh cube();
// `mesh` without the faces that touch a vertex within `radius` of `centre`, and without
// the vertices then in no face (a scan's gap: the points are missing too).
Mesh cut_hole(const Mesh& mesh, const Eigen::Vector3d& centre, double radius);

// A temporary directory removed when the object dies.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

struct CommandResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};
// Runs the built `bsc` with arguments (each shell-quoted), capturing stdout and stderr.
CommandResult run_bsc(const std::vector<std::string>& arguments, int timeout_seconds = 600);
CommandResult run_command(const std::string& command, int timeout_seconds = 600);
// `bsc rig` of `frames` from `source` into `out`, then `bsc eval-rig --json` against
// `truth`: the evaluation's figures (both commands are expected to succeed).
nlohmann::json rig_and_evaluate(const std::filesystem::path& source,
                                const std::filesystem::path& frames,
                                const std::filesystem::path& truth,
                                const std::filesystem::path& out,
                                const std::vector<std::string>& rig_options = {});
std::string shell_quote(const std::string& s);  // one word for sh, whatever s holds

void write_text(const std::filesystem::path& path, const std::string& text);
std::string read_text(const std::filesystem::path& path);
// The whitespace-separated fields of each line of a text file (one row per line).
std::vector<std::vector<std::string>> read_rows(const std::filesystem::path& path);

}  // namespace bsc::test

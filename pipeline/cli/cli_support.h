#pragma once
// Shared by the subcommands: Ctrl-C handling, the vertex limit, the number format of the
// text outputs and the progress line.
#include <chrono>
#include <mutex>
#include <string>

#include "job.h"
#include "mesh_headers.h"
#include "parallel.h"

namespace CLI {
class App;
}

namespace bsc::cli {

// The process-wide cancel flag. The first SIGINT/SIGTERM sets it (work stops at the next
// check and no output is published); a second one removes temporary files and exits 130.
CancelToken& interrupt_token();
void install_interrupt_handlers();

// The vertex limit of the heavy stages (skeleton, correspondence, rig): their memory grows
// with the vertex count (`bsc skeleton` peaks at about 2.8 kB per vertex: 444 MB at 160k), so
// larger meshes are refused on load with a message instead of running the machine out of memory.
// `--max-vertices N` raises it up to the loaders' hard limit (kMaxFileVertices).
constexpr long long kDefaultMaxVertices = 500'000;
// Adds --max-vertices to `command`, stored into `value` (which should start at the default).
void add_max_vertices_option(CLI::App* command, long long& value);

// Appends `value` to `out` with 9 significant digits (the text outputs' number format).
void append_number(std::string& out, double value);

// One progress line on stderr: rewritten in place on a terminal, a line per ~10 % step
// otherwise (so logs stay short). Thread-safe.
class ProgressLine {
 public:
  explicit ProgressLine(bool enabled = true);
  ~ProgressLine();
  void update(const StageProgress& progress);
  void finish();
  ProgressCallback callback();

 private:
  bool enabled_;
  bool tty_;
  std::mutex mutex_;
  std::string last_stage_;
  int last_decile_ = -1;
  bool dirty_ = false;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace bsc::cli

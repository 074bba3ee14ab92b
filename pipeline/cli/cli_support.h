#pragma once
// Shared by the subcommands: Ctrl-C handling and the progress line.
#include <chrono>
#include <mutex>
#include <string>

#include "job.h"
#include "parallel.h"

namespace bsc::cli {

// The process-wide cancel flag. The first SIGINT/SIGTERM sets it (work stops at the next
// check and no output is published); a second one removes temporary files and exits 130.
CancelToken& interrupt_token();
void install_interrupt_handlers();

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

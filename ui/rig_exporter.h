#pragma once
// Exports what the viewer has (the source and the frames published so far) as a rigged
// glTF on a thread of its own: assembling the rig refines it against every frame, which
// takes seconds, and the UI thread never waits on it.
#include <atomic>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "job.h"

namespace bsc::viewer {

class RigExporter {
 public:
  RigExporter() = default;
  ~RigExporter();  // cancels a running export and joins it
  RigExporter(const RigExporter&) = delete;
  RigExporter& operator=(const RigExporter&) = delete;

  // Starts an export of the ready frames (null entries are frames not ready yet; they are
  // left out). Returns false without starting when one is running or nothing is ready.
  bool start(std::shared_ptr<const SourceResult> source,
             std::vector<std::shared_ptr<const FrameResult>> frames, JobOptions options,
             std::filesystem::path out);
  void cancel();
  bool busy() const { return busy_; }
  // Waits for a running export (tests and headless drivers only).
  void wait();
  // What the last export did: "", "exporting ...", "wrote FILE (N frames)" or its error.
  std::string status() const;
  bool succeeded() const { return succeeded_; }

 private:
  void set_status(std::string text, bool ok);
  mutable std::mutex mutex_;
  std::string status_;
  std::atomic<bool> busy_{false};
  std::atomic<bool> succeeded_{false};
  std::shared_ptr<CancelToken> cancel_;
  std::thread thread_;
};

}  // namespace bsc::viewer

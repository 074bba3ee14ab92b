#pragma once
// The whole `bsc rig` job: source, every frame in parallel, the rig and its files. The
// command line calls this; the viewer drives the same stages (job.h) itself.
#include <filesystem>
#include <string>
#include <vector>

#include "job.h"

namespace bsc {

struct RigJobInput {
  std::string source;
  std::vector<std::filesystem::path> frames;
  std::filesystem::path out_dir;
};

struct RigJobSummary {
  int frames_total = 0;
  int frames_done = 0;
  std::vector<std::string> skipped;  // "file: problem" per skipped frame
  std::vector<int>
      recovered;  // failed frames found by tracking from a neighbour (temporal_consistency.h)
  std::vector<int> temporally_repaired;  // frames redone from their neighbour (temporal_consistency.h)
  double wall_seconds = 0;
  std::vector<std::string> written;  // paths written
};

// Runs everything and writes skeletons.json, report.json (and rig.glb when an exporter
// is linked in) into out_dir, each atomically. Throws InputError for a bad source or
// output directory, Cancelled when `cancel` is set (nothing is written then).
RigJobSummary run_rig_job(const RigJobInput& input, const JobOptions& options, const CancelToken& cancel,
                          const ProgressCallback& progress = {});

}  // namespace bsc

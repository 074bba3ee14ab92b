#pragma once
// The files `bsc rig` writes: skeletons.json (the consistent skeleton of every frame) and
// report.json (timings, decisions and quality figures).
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "job.h"

namespace bsc {

// {"joints": [{"name", "parent"}], "source": [[x,y,z], ...], "source_file": path,
//  "frames": [{"file": path, "positions": [[x,y,z], ...]}, ...]} in input order, one entry
// per frame that was processed.
// `positions` (optional, one entry per frame, empty for skipped ones) replaces each
// frame's transferred joints, e.g. with the rig's articulated joints; `rest` (optional)
// then gives the "source" positions: the rig's own rest joints, which its pivot estimate
// may have moved from the source skeleton's (job.h JointPivots).
nlohmann::json skeletons_json(const SourceResult& source,
                              const std::vector<std::shared_ptr<const FrameResult>>& frames,
                              const std::vector<Vertices>* positions = nullptr,
                              const Skeleton* rest = nullptr);

struct SkeletonSequence {
  std::vector<std::string> names;
  std::vector<int> parents;
  Vertices source;
  std::string source_file;  // may be empty (files written before it was recorded)
  std::vector<std::string> files;
  std::vector<Vertices> frames;
};
// Reads skeletons.json; throws InputError naming the file when malformed.
SkeletonSequence read_skeletons_json(const std::filesystem::path& path);

}  // namespace bsc

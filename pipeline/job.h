#pragma once
// The pipeline as stages a driver (the `bsc rig` command, the viewer's worker thread)
// calls in order: prepare the source once, process every frame against it (frames are
// independent: any order, any thread), then assemble the rig. Each stage polls a
// CancelToken and reports progress; results are immutable once published.
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "parallel.h"
#include "rig.h"
#include "skeleton.h"
#include "validation.h"

namespace bsc {

// Progress of a named stage: done out of total units (frames, iterations...).
struct StageProgress {
  std::string stage;
  int done = 0;
  int total = 0;
};
using ProgressCallback = std::function<void(const StageProgress&)>;

struct JobOptions {
  int threads = 0;          // 0: every core
  double fps = 30.0;
  std::string source_skeleton_file;  // given skeleton instead of extraction (may be empty)
  LoadOptions load;
};

// Everything computed on the source pose, shared read-only by every frame.
struct SourceResult {
  std::string file;
  Mesh mesh;
  std::vector<int> file_index;          // mesh vertex -> vertex in the file
  Skeleton skeleton;                    // empty until the skeleton stage has run
  std::vector<int> vertex_joint;        // each vertex's joint (the joint-to-surface map)
  // Per joint, the "core" vertices whose centroid is the joint: a ring around the limb at
  // the joint (the whole extremity at an end joint). Transfer carries these through the
  // correspondence: target joint = centroid of the mapped core (paper eq. 12).
  std::vector<std::vector<int>> joint_groups;
  SkinWeights weights;
  std::vector<int> base_points;         // vertex indices
  // Named per-vertex scalar fields for display (e.g. "sihks", "weights:<joint>").
  std::map<std::string, Eigen::VectorXf> fields;
  std::map<std::string, double> timings_ms;
  std::vector<std::string> notes;       // problems found and reported, not fatal
};

struct FrameResult {
  int index = 0;                        // position in the input sequence
  std::string file;
  Mesh mesh;
  std::string error;                    // set when this frame was skipped
  std::vector<int> map;                 // source vertex -> target vertex
  Vertices joints;                      // transferred joint positions (one row per joint)
  std::vector<RigidTransform> global;   // bone transforms (rig.h convention)
  std::vector<int> base_points;
  std::string symmetry;                 // the left/right decision taken
  double symmetry_confidence = 0;
  std::map<std::string, double> timings_ms;
  std::map<std::string, double> quality;
  bool ok() const { return error.empty(); }
};

// Loads and validates the source and builds its skeleton, groups and weights.
std::shared_ptr<const SourceResult> prepare_source(const std::string& source_file, const JobOptions& options,
                                                   const CancelToken& cancel,
                                                   const ProgressCallback& progress = {});

// Correspondence, transfer and bone transforms of one target mesh. Never throws for a bad
// frame: the problem goes into FrameResult::error.
std::shared_ptr<const FrameResult> process_frame(const SourceResult& source, int index, const std::string& file,
                                                 Mesh target, const JobOptions& options, const CancelToken& cancel);

// Collects the frames that succeeded, in input order, into a rig.
Rig assemble_rig(const SourceResult& source, const std::vector<std::shared_ptr<const FrameResult>>& frames,
                 const JobOptions& options);

}  // namespace bsc

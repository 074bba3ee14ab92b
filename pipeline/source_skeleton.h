#pragma once
// The source skeleton stage (paper section 4.1): contraction -> connectivity surgery ->
// embedding refinement -> joint skeleton with its vertex groups; or, for a skeleton the
// user gives, only the vertex groups.
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "contraction.h"
#include "curve_skeleton.h"
#include "joint_skeleton.h"
#include "parallel.h"
#include "skeleton.h"

namespace bsc {

struct SourceSkeletonOptions {
  ContractionOptions contraction;
  CurveSkeletonOptions surgery;
  JointSkeletonOptions joints;
  int threads = 1;  // for the vertex groups of a given skeleton
};

struct SourceSkeleton {
  Skeleton skeleton;
  std::vector<int> vertex_joint;               // per mesh vertex (mesh order, not file order)
  std::vector<std::vector<int>> joint_groups;  // per joint: core vertices, centroid = joint
  std::vector<std::string> notes;
  std::map<std::string, double> timings_ms;    // "contraction", "surgery", "joints", "groups"
  bool extracted = false;                      // false: the skeleton was given
  bool human = false;                          // recognised as a person (extracted only)
  // The raw curve skeleton before clean-up (extracted only): how many nodes, ends
  // (degree 1) and branch nodes (degree >= 3) the surgery produced.
  int curve_nodes = 0, curve_ends = 0, curve_branches = 0;
  Vertices contracted;                         // the contracted mesh's positions (extracted only)
  CurveSkeleton curve;                         // the curve skeleton (extracted only)
};

// (stage name, done, total)
using SkeletonProgress = std::function<void(const std::string&, int, int)>;

// Extracts the skeleton of a closed mesh. Polls `cancel` (throws Cancelled).
SourceSkeleton extract_source_skeleton(const Mesh& mesh, const SourceSkeletonOptions& options = {},
                                       const CancelToken* cancel = nullptr,
                                       const SkeletonProgress& progress = {});

// Keeps the given skeleton (names, order, positions) and computes its vertex groups.
SourceSkeleton fit_given_skeleton(const Mesh& mesh, const Skeleton& given,
                                  const SourceSkeletonOptions& options = {},
                                  const CancelToken* cancel = nullptr);

}  // namespace bsc

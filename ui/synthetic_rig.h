#pragma once
// A stand-in rig for display and benchmarks while the pipeline gives no skeleton yet
// (`bsc-viewer --synthetic-rig N`): joints at the centres of N surface clusters, a
// spanning tree for parents, four-nearest-joint weights and a procedural swinging pose.
// Never a result of the method and never exported.
#include "rig.h"

namespace bsc::viewer {

struct SyntheticRig {
  Skeleton skeleton;
  SkinWeights weights;
};

// Throws std::invalid_argument when the mesh has fewer vertices than joints (or joints < 1).
SyntheticRig make_synthetic_rig(const Mesh& mesh, int joints);

// Global transforms (rig.h convention) at `time` seconds: every joint swings a few degrees
// about its parent, the chain composed from the root.
std::vector<RigidTransform> synthetic_pose(const Skeleton& skeleton, double time);

}  // namespace bsc::viewer

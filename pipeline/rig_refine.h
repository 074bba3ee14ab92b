#pragma once
// Refinement of the rig against the whole sequence (method.md section 7, SSDR-style):
// alternately fit every frame's bone transforms with the weights fixed, and every
// vertex's weights with the transforms fixed, so that linear blend skinning of the
// source reproduces the mapped target positions. Joints stay tied to their transferred
// positions through a pivot term, so the animated skeleton remains the consistent one.
#include <vector>

#include "mesh.h"
#include "parallel.h"
#include "rig.h"
#include "skeleton.h"

namespace bsc {

struct RigRefineOptions {
  int iterations = 3;
  // Bones a vertex may draw weight from: its current influences plus the bones of the
  // regions around it, up to this many; at most kMaxInfluences survive.
  int candidates = 6;
  // Weight of "joint j lands on its transferred position" in bone j's fit, as a fraction
  // of the bone's total vertex weight.
  double joint_pivot_weight = 0.25;
  // Pull of each vertex's weights towards the initial (diffusion) weights, relative to
  // the data term of one frame: keeps weights smooth where the data is noisy.
  double weight_prior = 0.5;
  bool refine_weights = true;
  int threads = 0;
};

struct RigFitFrame {
  Vertices targets;  // n x 3: where each source vertex should go (mapped target positions)
  Vertices joints;   // J x 3: transferred joint positions
  std::vector<RigidTransform> global;  // in: initial transforms; out: refined
};

// Refines `frames[t].global` and `weights` in place. Returns the RMSE of the skinned
// source against the targets after each iteration (first entry: before refinement).
std::vector<double> refine_rig(const Vertices& bind_V, const Skeleton& skeleton, SkinWeights& weights,
                               std::vector<RigFitFrame>& frames, const RigRefineOptions& options = {},
                               const CancelToken* cancel = nullptr);

}  // namespace bsc

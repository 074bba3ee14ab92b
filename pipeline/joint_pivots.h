#pragma once
// Joint pivots from the sequence's motion: a joint is where its bone and its parent's bone
// move alike. A skeleton extracted from one pose (mesh contraction) puts a joint near the
// middle of the limb there, not always at the point the limb turns about; an articulated
// rig built on it then swings the child bone about the wrong point, carrying the next joint
// off the limb. Over the frames, each joint j with parent p is re-estimated as the rest
// point c that minimises
//   sum_t | G_p(t) c - G_j(t) c |^2 + lambda | c - p_j |^2
// (G as in rig.h, from the per-bone transforms). A hinge leaves its axis undetermined by
// the motion: there the prior (the extracted position) decides.
#include <vector>

#include "mesh.h"
#include "rig.h"
#include "skeleton.h"

namespace bsc {

struct JointPivotOptions {
  // lambda as a share of the mean of the motion term's eigenvalues, plus a floor per frame
  // (so that a joint that hardly bends over the sequence stays where it was).
  double relative_prior = 0.05;
  double prior_per_frame = 2e-3;
  // Largest move of a joint, as a share of its bone's length (a wrong fit stays local).
  // Measured on CesiumMan's extracted skeleton (knee 15 cm up the thigh): 0.3 / 0.6
  // give skinning RMSE 1.55 / 1.43 % (1.77 % without the estimate).
  double max_shift = 0.6;
  // Reweighted passes after the least-squares one (0: plain least squares): frames whose
  // transforms disagree at the estimate (a wrong map) count less. CesiumMan: 3 passes
  // against 0: RMSE 1.55 / 1.76 %, bone-length CV max 7.1 / 10.7 %.
  int reweighting_passes = 3;
};

// New rest positions (J x 3) for `skeleton`'s joints from per-frame global transforms
// (frames[t][j], parametrised by the skeleton's positions). The root, and joints whose
// new position would leave `surface` (when it has faces), keep their positions.
Vertices estimate_joint_pivots(const Skeleton& skeleton,
                               const std::vector<std::vector<RigidTransform>>& frames,
                               const Mesh& surface, const JointPivotOptions& options = {});

// Moves the rest joints to `positions` without changing any bone's motion: each frame's
// G_j keeps its rotation and now carries the new rest point where it carried it before.
// The skinned surface stays exactly as it was.
void move_rest_joints(Skeleton& skeleton, std::vector<std::vector<RigidTransform>*>& frames,
                      const Vertices& positions);

}  // namespace bsc

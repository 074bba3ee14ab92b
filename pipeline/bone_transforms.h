#pragma once
// Per-frame bone transforms (rig.h convention): for each joint, the rotation that best
// carries the source vertices of its bone region onto their mapped target positions
// (orthogonal Procrustes about the joint, which recovers twist), with the joint itself
// carried to its transferred position.
#include <vector>

#include "mesh.h"
#include "rig.h"
#include "skeleton.h"

namespace bsc {

// source_V: bind positions; mapped_V: target position of every source vertex (row i =
// T.V[map[i]]); region: bone_regions(); joints: transferred joint positions (J x 3);
// weights: optional per-vertex confidence (empty = all ones). Joints whose region is
// empty take their parent's rotation.
std::vector<RigidTransform> bone_transforms(const Skeleton& skeleton, const Vertices& source_V,
                                            const Vertices& mapped_V, const std::vector<int>& region,
                                            const Vertices& joints, const Eigen::VectorXd& weights = {});

}  // namespace bsc

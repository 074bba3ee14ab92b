#pragma once
// Skeleton transfer (paper section 4.2, eq. 12): every source joint owns a group of
// source vertices; mapped through the correspondence, the group's centroid on the target
// is the target joint. Same joints and hierarchy in every frame by construction.
#include <vector>

#include "mesh.h"
#include "skeleton.h"

namespace bsc {

struct TransferOptions {
  // Groups smaller than this borrow the source vertices nearest to the joint, so every
  // joint has a well-defined centroid.
  int min_group_size = 8;
  // Robust centroid: mapped vertices farther than `outlier_factor` x the median distance
  // from the group's median point are ignored (a few mis-mapped vertices must not drag
  // a joint out of its limb).
  double outlier_factor = 2.5;
};

// Source vertices of each joint's group: vertex_joint[i] is vertex i's joint; small
// groups are topped up with the nearest vertices to the joint.
std::vector<std::vector<int>> joint_groups(const Skeleton& skeleton, const Vertices& source_V,
                                           const std::vector<int>& vertex_joint,
                                           const TransferOptions& options = {});

// Target joint positions (one row per joint): robust centroid of target_V[map[i]] over
// each group. map[i] is the target vertex of source vertex i.
Vertices transfer_joints(const std::vector<std::vector<int>>& groups, const std::vector<int>& map,
                         const Vertices& target_V, const TransferOptions& options = {});

// The same, keeping each source joint's offset from its group: target joint = robust
// centroid of the mapped group + R (p_j - centroid of the same source vertices), R the
// group's best rotation. A joint placed off its group's centroid (a given skeleton, an
// end joint inside its extremity) stays where it was relative to the surface, and a
// frame identical to the source gets the source joints back exactly.
Vertices transfer_joints(const Skeleton& skeleton, const Vertices& source_V,
                         const std::vector<std::vector<int>>& groups, const std::vector<int>& map,
                         const Vertices& target_V, const TransferOptions& options = {});

// Robust centroid of points (see TransferOptions::outlier_factor).
Eigen::Vector3d robust_centroid(const Vertices& points, double outlier_factor);

}  // namespace bsc

#pragma once
// The articulated rig keeps bone lengths constant, so a bone whose transferred length
// differs can carry its child joint out of a thin limb. This moves such a joint back
// towards its transferred position (the centre of its mapped group, inside the frame),
// just far enough to be inside: its global translation moves, and the vertices it drives
// with it, so the rig and the written skeleton stay one and the same.
#include <vector>

#include "mesh.h"
#include "rig.h"

namespace bsc {

// For every joint outside `surface` whose transferred position is inside: moved towards
// it to where the segment enters the surface, plus 3 % of the way as a margin.
// With `parents` (one per joint, -1 at the root), a joint with a parent first turns
// about its parent, with everything below it, towards its transferred position: bone
// lengths stay as the rig has them; when no turn brings it inside, its bone also
// shortens along the turned direction, just enough (the bones below keep their lengths).
// A root joint moves along the straight way. With keep_lengths (and parents), only turns
// are made: a joint no turn gets inside stays. Returns how many joints were moved.
int pull_joints_inside(std::vector<RigidTransform>& global, const Vertices& transferred,
                       const Mesh& surface, const std::vector<int>& parents = {},
                       bool keep_lengths = false);

}  // namespace bsc

#pragma once
// How the rig's joints are laid out for glTF clients that draw bones (Blender, engines).
//
// Bind orientation: the rig's bind globals are pure translations, but a client that draws
// bones places a bone's tail on the joint's local +Y axis (Blender's importer: "BLENDER"
// heuristic) or snaps the direction to the local axis nearest its children ("TEMPERANCE",
// the default). So every joint gets a constant bind rotation B_j whose +Y axis points at
// its children's centroid (or, for a leaf, at its end): bones then point exactly at their
// children in every heuristic. B_j is absorbed into the inverse bind matrix, so skinning is
// unchanged: node global N_j(t) = G_j(t) * B_j, inverse bind = (translate(p_j) B_j)^-1.
// The roll about the bone is carried down from the parent (parallel transport), so it
// does not flip between neighbouring bones.
//
// Ends: Blender makes bones only of skin joints (and nodes between them), and gives a bone
// without joint children its parent's length. So every leaf joint gets an extra skin joint
// "<name>_end" (zero weight, not animated) at the tip of the leaf's region: from the joint
// toward the centre of the vertices the leaf mostly drives (along the incoming bone when the
// joint sits in that centre), as far as those vertices reach. The end bones themselves get
// their leaf's length and direction in Blender.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "rig.h"

namespace bsc {

struct BoneEnd {
  int joint = 0;                                       // the leaf joint it ends
  std::string name;                                    // "<leaf name>_end", unique in the rig
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // bind position
};

struct BoneLayout {
  std::vector<Eigen::Quaterniond> bind_rotation;  // B_j per skeleton joint
  std::vector<BoneEnd> ends;                      // one per leaf joint, in joint order
};

// Needs a valid rig (validate_rig).
BoneLayout bone_layout(const Rig& rig);

}  // namespace bsc

#pragma once
// From a curve skeleton to a joint skeleton (a tree of named joints) with its
// joint-to-surface map.
//  1. Clean the curve skeleton into a tree of chains (skeleton_graph.h): cycles broken,
//     short spurious end branches pruned, nearby junctions merged.
//  2. Recognise a person (human_layout.h): head, hands, feet, pelvis, chest, left/right.
//  3. Place joints: every end and branch node is a joint. On a person, each limb gets its
//     anatomical joints (shoulder/elbow/wrist, hip/knee/ankle) at the strongest bend
//     inside a window of generic human proportions along the limb (at the window's
//     typical place when the limb is straight there), the spine two joints, the neck one.
//     Other chains are simplified by Douglas-Peucker, so joints sit at bends.
//  4. Root at the pelvis (a person) or at the most central branch node; parents point
//     towards the root.
//  5. Vertex groups (vertex_groups.h) from the curve-skeleton node that owns each vertex,
//     then every joint moves to the centroid of its core group (the centre of the limb
//     at the joint), so transferring the groups reproduces the skeleton exactly.
#include <string>
#include <vector>

#include "curve_skeleton.h"
#include "human_layout.h"
#include "skeleton.h"
#include "skeleton_graph.h"
#include "vertex_groups.h"

namespace bsc {

struct JointSkeletonOptions {
  SkeletonGraphOptions graph;
  // Douglas-Peucker tolerance on non-limb chains and the bend a limb joint needs to be
  // placed at a bend, in local radii; floored at min_tolerance * the mesh's principal box
  // diagonal (mesh.h: no turn of the mesh changes it).
  double bend_tolerance = 0.5;
  double min_tolerance = 0.01;
  bool recognise_human = true;
  bool recentre_joints = true;  // move joints to their core centroids (when inside)
  VertexGroupOptions groups;
};

struct JointSkeletonResult {
  Skeleton skeleton;
  VertexGroups groups;
  SkeletonGraph graph;
  HumanLayout layout;
  bool human = false;
  int ends = 0;      // joints of degree 1 in the tree
  int branches = 0;  // joints of degree >= 3
  std::vector<std::string> notes;
};

JointSkeletonResult build_joint_skeleton(const Mesh& mesh, const CurveSkeleton& curve,
                                         const JointSkeletonOptions& options = {});

// Degree of every joint in the (undirected) tree.
std::vector<int> joint_degrees(const Skeleton& skeleton);

}  // namespace bsc

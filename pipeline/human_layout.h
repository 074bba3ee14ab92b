#pragma once
// Recognising a person in a cleaned skeleton graph: which end is the head, which are the
// hands and the feet, where the pelvis and the chest junction are, and which side is the
// person's left, from the body's own frame (never the world axes).
#include <string>
#include <vector>

#include "skeleton_graph.h"

namespace bsc {

struct HumanLayout {
  bool found = false;
  std::string problem;            // why no person was recognised (when !found)
  int head = -1;                  // end nodes of the graph; [0] is the person's left
  int hand[2] = {-1, -1};
  int foot[2] = {-1, -1};
  int pelvis = -1;                // where the legs meet (root of the joint skeleton)
  int chest = -1;                 // where the neck leaves the spine
  int arm_attach[2] = {-1, -1};   // node where each arm leaves the spine
  // Body frame: up = pelvis to head; forward from the legs (toes point forward, bent knees
  // stick out forward), checked against the face; left = up x forward (right-handed: x left, y up, z forward is the
  // frame of a person facing +z with y up, whose left hand is at +x).
  Eigen::Vector3d up = Eigen::Vector3d::UnitY();
  Eigen::Vector3d forward = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d left = Eigen::Vector3d::UnitX();
  std::vector<std::string> notes;  // the evidence used, disagreements
};

// Tree distances (sum of edge lengths) from `source` to every live node of the graph.
std::vector<double> tree_distances(const SkeletonGraph& graph, int source);
// Nodes on the tree path from a to b, a first.
std::vector<int> tree_path(const SkeletonGraph& graph, int a, int b);

// Needs exactly five ends. The legs are the two ends that leave one branch node with the
// longest limbs together (the legs share the pelvis, head and arms share the chest, and
// legs outreach arms). Of the other three, the arms are the symmetric pair (equal
// limb lengths) and the head the one continuing the trunk's direction from the pelvis.
// Then the trunk junctions are centred, which changes the graph: surgery often leaves
// the leg or arm junction off to one side (at one hip, at one shoulder), but the legs have
// equal length, and so do the arms, so the middle (by arclength) of the foot-to-foot path
// is the centre of the pelvis and that of the hand-to-hand path the centre of the chest,
// in any pose. The branches hanging off those paths (spine, neck) move there.
// Finally the body frame decides left and right. `original` (the surface) gives the face
// cue.
HumanLayout find_human_layout(SkeletonGraph& graph, const Vertices& original);

}  // namespace bsc

#pragma once
// The joint-to-surface map: which joint each source vertex belongs to, and for every joint
// the "core" group whose centroid is the joint (what later stages carry through the
// correspondence: target joint = centroid of the mapped core, paper eq. 12).
//
// Rule. Every vertex has a bone coordinate: the bone it sits around (nearest bone seen
// through the inside of the surface, or the bone its curve-skeleton node lies on) and the
// parameter t of its projection on that bone, 0 at the parent joint and 1 at the child.
//  - Partition (vertex_joint): the nearer end of its bone along the skeleton, i.e. the
//    parent if t < 0.5, else the child. Each joint owns the surface from half-way up
//    its parent bone to half-way down its child bones.
//  - Core (joint_groups[j]): the vertices whose projection lies within core_width *
//    (local limb radius at j) of j along one of j's bones: a ring around the limb at the
//    joint, a collar around a junction. Cores of neighbouring joints may overlap (a vertex
//    near both ends of a short bone); a core is not cut by the partition's half-way
//    split, which would make a junction's core lopsided when its bones differ in length.
//    With end_caps, an end joint's (a hand's, a foot's, the head's) core is its whole
//    partition group, the distal part of the extremity: where the extraction places end
//    joints; the groups it hands on have rings there too. A ring's centroid is the limb's centre at
//    the joint in any pose, where the whole partition group of a bent elbow or knee would put its
//    centroid inside the bend, outside the limb.
#include <vector>

#include "mesh.h"
#include "skeleton.h"

namespace bsc {

struct BoneCoordinate {
  int joint = -1;       // the bone's child joint (the bone runs parent[joint] -> joint);
                        // -1 when the skeleton has a single joint
  double t = 0;         // projection parameter on the bone, clamped to [0, 1]
  double t_line = 0;    // the same on the bone's line, unclamped (< 0 or > 1 past an end)
  double distance = 0;  // distance from the vertex to the bone
};

struct VertexGroupOptions {
  double core_width = 0.5;    // core half-width along the skeleton, in local radii
  int min_core_vertices = 12; // a thinner core takes the nearest vertices up to this many
  // An end joint's core is its whole partition group (the extremity past the middle of
  // its bone): the extraction places end joints at these cores' centroids. The groups a
  // skeleton hands on to the transfer have rings at its ends like everywhere (a given
  // skeleton's end joint can sit anywhere, at the base of the head, say; an extracted
  // one's: CesiumMan skinning RMSE 0.607 % with caps, 0.578 % with rings).
  bool end_caps = true;
};

struct VertexGroups {
  std::vector<int> vertex_joint;               // partition: one joint per vertex
  std::vector<std::vector<int>> joint_groups;  // core vertices per joint, sorted
  std::vector<double> joint_radius;            // local limb radius at each joint
};

// Partition and cores from per-vertex bone coordinates.
VertexGroups groups_from_bone_coordinates(const Skeleton& skeleton, const Vertices& V,
                                          const std::vector<BoneCoordinate>& coordinates,
                                          const VertexGroupOptions& options = {});

// For a given skeleton: each vertex to its nearest bone segment among those whose closest
// point is visible from the vertex through the inside of the surface (the straight path
// crosses no triangle); the nearest bone when none is visible.
std::vector<BoneCoordinate> nearest_visible_bones(const Mesh& mesh, const Skeleton& skeleton,
                                                  int threads = 1);

// Centroid of each joint's core (the joint's own position when the core is empty).
Vertices core_centroids(const Skeleton& skeleton, const Vertices& V, const VertexGroups& groups);

}  // namespace bsc

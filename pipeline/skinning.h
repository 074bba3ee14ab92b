#pragma once
// Skinning weights from the joint-to-surface map.
//
// Rig convention (rig.h): joint j's transform moves the bone that starts at j (from j
// towards its children), so a vertex is driven by the joint whose outgoing bone it
// lies on. bone_regions() labels each vertex with that joint; skin_weights_by_diffusion()
// smooths the one-hot labels over the surface (heat diffusion, one factorisation for all
// joints), keeps the four largest and normalises.
#include <vector>

#include "mesh.h"
#include "rig.h"
#include "skeleton.h"

namespace bsc {

// Nearest bone segment per vertex. A segment [p_j, p_c] for each child c of j belongs to
// j; the candidate segments of vertex i are restricted to those touching its own joint
// group vertex_joint[i] (the topology of the joint-to-surface map, so that a thigh
// vertex never snaps to the other leg's bone). Leaf joints, whose bone has no end, own
// the vertices beyond them. Empty vertex_joint: every bone is a candidate.
std::vector<int> bone_regions(const Vertices& V, const Skeleton& skeleton,
                              const std::vector<int>& vertex_joint);

struct SkinningOptions {
  // Diffusion length, relative to sqrt(surface area): how far weights blend across a
  // region border. 0 keeps rigid (one-hot) weights.
  double smoothing = 0.02;
  // Influences below this fraction of the vertex's largest are dropped before normalising.
  double min_relative_weight = 0.02;
};

SkinWeights skin_weights_by_diffusion(const Vertices& V, const Faces& F,
                                      const std::vector<int>& region, int num_joints,
                                      const SkinningOptions& options = {});

// Keeps the kMaxInfluences largest entries of each row of a dense n x J weight matrix and
// normalises them to sum to one.
SkinWeights top_influences(const Eigen::MatrixXd& dense, double min_relative_weight = 0.0);

// Row `vertex` of `weights` from candidate joints and their non-negative values (a weight
// fit's solution): the kMaxInfluences largest, normalised. Returns false, leaving the row
// as it was, when those sum to zero.
bool set_largest_influences(SkinWeights& weights, int vertex, const std::vector<int>& joints,
                            const Eigen::VectorXd& values);

// Dense n x J matrix of a SkinWeights.
Eigen::MatrixXd dense_weights(const SkinWeights& weights, int num_joints);

}  // namespace bsc

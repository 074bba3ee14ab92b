#pragma once
// Skin weights carried from a coarse copy of a mesh to the mesh itself: the rig is fitted on
// a decimated copy when the source is large (JobOptions::matching_vertices) and bound to the
// source as loaded.
#include <vector>

#include "mesh.h"
#include "rig.h"

namespace bsc {

// Closest point to `p` on triangle (a, b, c), as barycentric coordinates (sum 1, each >= 0).
Eigen::Vector3d closest_point_barycentric(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                          const Eigen::Vector3d& b, const Eigen::Vector3d& c);

// Weights of every vertex of `V` from `coarse_weights` (one row per vertex of `coarse`):
// interpolated at the vertex's closest point on the coarse triangles around `nearest[v]`
// (its nearest coarse vertex, remesh.h Decimation::nearest), the kMaxInfluences largest kept
// and normalised. A vertex whose nearest coarse vertex has no triangle takes its weights.
SkinWeights interpolate_weights(const Vertices& V, const Mesh& coarse,
                                const std::vector<int>& nearest, const SkinWeights& coarse_weights);

}  // namespace bsc

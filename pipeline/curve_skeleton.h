#pragma once
// Connectivity surgery (Au et al. 2008, section 4): edge collapses on the contracted mesh,
// cheapest first, until no triangle is left. What remains is a 1D curve skeleton: nodes
// joined by edges, every original vertex owned by exactly one node (a collapsed vertex
// hands what it owns to the vertex it collapses into). Then the embedding refinement moves
// each node back to the centre of the original surface it owns.
#include <array>
#include <vector>

#include "mesh.h"
#include "parallel.h"

namespace bsc {

struct CurveSkeletonOptions {
  // Cost of collapsing i into j: shape_weight * F_a + sampling_weight * F_b (Au et al.
  // eq. 5-7): F_a sums the squared distances of p_j to the lines of the edges i and j have
  // absorbed (keeps the skeleton's shape), F_b = |p_i - p_j| * sum_k |p_i - p_k| over i's
  // neighbours (penalises long edges, keeps the nodes evenly spaced). Both are squared
  // lengths; the paper uses 1.0 and 0.1.
  double shape_weight = 1.0;
  double sampling_weight = 0.1;
};

struct CurveSkeleton {
  Vertices nodes;                          // node positions (refined when refine_embedding ran)
  Vertices contracted;                     // node positions on the contracted mesh
  std::vector<std::array<int, 2>> edges;   // node pairs (a < b), each once
  std::vector<int> vertex_node;            // original vertex -> owning node
  std::vector<int> node_vertex;            // node -> the mesh vertex that survived as it
  int num_nodes() const { return static_cast<int>(nodes.rows()); }
  // Node adjacency lists (from edges).
  std::vector<std::vector<int>> adjacency() const;
  // Number of independent cycles (edges - nodes + components).
  int cycle_count() const;
};

// Collapses edges of the contracted mesh (positions `contracted`, faces F) until no face
// remains. Uses a priority queue with lazy invalidation: the queue holds each vertex's
// cheapest collapse, each vertex carries a version that every collapse nearby bumps, and
// stale entries are skipped when popped.
// Polls `cancel` every few thousand collapses.
CurveSkeleton collapse_to_curve_skeleton(const Vertices& contracted, const Faces& F,
                                         const CurveSkeletonOptions& options = {},
                                         const CancelToken* cancel = nullptr);

// Embedding refinement (Au et al. section 4.3): node += area-weighted mean over its owned
// vertices of (original - contracted) position, i.e. the node moves to the centre of the
// surface patch it owns, keeping its place along the curve.
void refine_embedding(CurveSkeleton& skeleton, const Vertices& original, const Vertices& contracted,
                      const Faces& F);

}  // namespace bsc

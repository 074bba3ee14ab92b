#pragma once
// Refining and coarsening a triangle mesh (OpenMesh Tools): Loop subdivision and quadric
// edge-collapse decimation. Used to build the same shape at other resolutions (scaling
// benchmarks) and coarse working copies of a frame (correspondence on base points).
#include <vector>

#include "mesh.h"

namespace bsc {

// Loop subdivision, `iterations` times (each multiplies the face count by 4). Throws
// std::invalid_argument for a mesh OpenMesh cannot represent (non-manifold).
Mesh loop_subdivide(const Mesh& mesh, int iterations);

struct Decimation {
  Mesh mesh;
  // Halfedge collapses keep the surviving vertices where they were, so the decimated
  // vertices are a subset of the original ones: kept[i] is the original index of vertex i.
  std::vector<int> kept;
  // Original vertex -> decimated vertex: the one it was collapsed into, moved to the
  // nearest (in space) along the decimated surface by a greedy walk from there.
  std::vector<int> nearest;
};

// Decimates to about `target_vertices` (quadric error order, no normal flips). Returns the
// mesh unchanged (kept = identity) when it already has no more vertices than that.
Decimation decimate(const Mesh& mesh, int target_vertices);

}  // namespace bsc

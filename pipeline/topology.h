#pragma once
// Combinatorial structure of a triangle mesh: edges, adjacency, components.
#include <utility>
#include <vector>

#include "mesh.h"

namespace bsc {

// Union-find with path halving and union by size.
class DisjointSets {
 public:
  explicit DisjointSets(int n);
  int find(int x);
  bool unite(int a, int b);  // true when a and b were in different sets
  int size_of(int x) { return size_[find(x)]; }

 private:
  std::vector<int> parent_;
  std::vector<int> size_;
};

// Undirected edge (a < b) with how its faces use it.
struct EdgeUse {
  int a = 0, b = 0;
  int faces = 0;    // number of incident faces
  int forward = 0;  // incident faces that traverse it a -> b
  int first_face = -1, second_face = -1;
};

// Every undirected edge once, sorted by (a, b).
std::vector<EdgeUse> edge_uses(const Faces& F);

// Unique undirected edges, one row (a < b) each.
Eigen::Matrix<int, Eigen::Dynamic, 2> unique_edges(const Faces& F);

// Compressed vertex -> neighbouring vertices (through edges of faces).
struct VertexAdjacency {
  std::vector<int> offsets;    // size n + 1
  std::vector<int> neighbors;  // neighbours of v: [offsets[v], offsets[v+1])
  int degree(int v) const { return offsets[v + 1] - offsets[v]; }
};
VertexAdjacency vertex_adjacency(int num_vertices, const Faces& F);

// Greedy descent from vertex `start` along the edges towards `x`, through vertices whose
// normal agrees with `normal` (dot >= min_dot): a local minimum of the distance, which is
// the nearest such vertex when x is near the surface and start is near x (a step of a
// registration from its last pairs). Returns the vertex and its squared
// distance; `start` itself is taken whatever its normal.
std::pair<int, double> descend_to_nearest(const Vertices& points,
                                          const Eigen::Matrix<double, Eigen::Dynamic, 3>& normals,
                                          const VertexAdjacency& adjacency, int start,
                                          const Eigen::Vector3d& x, const Eigen::Vector3d& normal,
                                          double min_dot);

// Compressed vertex -> incident faces.
VertexAdjacency vertex_faces(int num_vertices, const Faces& F);

// Component label per vertex (vertices in no face get their own label); returns count.
int connected_components(int num_vertices, const Faces& F, std::vector<int>& label);

}  // namespace bsc

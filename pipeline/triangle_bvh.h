#pragma once
// Axis-aligned bounding-box tree over the triangles of a mesh, for segment queries
// ("is the straight path from a to b free of the surface?").
#include <vector>

#include "mesh.h"

namespace bsc {

class TriangleBvh {
 public:
  TriangleBvh(const Vertices& V, const Faces& F);
  // True when the open segment (a, b) crosses a triangle not incident to vertex
  // `ignore_vertex` (-1: none).
  bool segment_hits(const Eigen::Vector3d& a, const Eigen::Vector3d& b, int ignore_vertex = -1) const;

 private:
  struct Node {
    Eigen::Vector3d lo, hi;
    int first = 0, count = 0;  // leaf: triangles [first, first + count) of order_
    int left = -1, right = -1;
  };
  int build(int first, int count);
  Vertices V_;  // copies: the tree does not depend on the caller's arrays living on
  Faces F_;
  std::vector<int> order_;
  std::vector<Eigen::Vector3d> centroid_;
  std::vector<Node> nodes_;
};

}  // namespace bsc

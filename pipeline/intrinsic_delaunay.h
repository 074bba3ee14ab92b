#pragma once
// Intrinsic Delaunay retriangulation (Bobenko & Springborn 2007; Sharp, Soliman & Crane
// 2019): flip edges of the intrinsic triangulation, keeping the vertices and the piecewise
// flat metric, until every interior edge is locally Delaunay (its two opposite angles sum
// to at most pi). The cotangent Laplacian on the result has non-negative off-diagonal
// weights, so M + tL is an M-matrix and heat diffusion stays positive and monotone; on a
// poor triangulation (many obtuse triangles) the plain cotangent operator does not.
#include "laplacian.h"

namespace bsc {

struct IntrinsicTriangulation {
  Faces F;              // same vertex indices, flipped connectivity (faces may repeat a vertex)
  EdgeLengths lengths;  // column k: intrinsic length of the edge opposite corner k
  int flips = 0;
};

// Starts from (F, lengths), which must satisfy the triangle inequality (mollified lengths do).
// Boundary and non-manifold edges are never flipped.
IntrinsicTriangulation intrinsic_delaunay(int num_vertices, const Faces& F,
                                          const EdgeLengths& lengths);

}  // namespace bsc

#pragma once
// Laplace-Beltrami operators of a point set, compatible with everything built on
// MeshOperators (spectrum.h, sihks.h, the heat method of geodesics.h).
//
// Construction (Sharp & Crane 2020, "A Laplacian for nonmanifold triangle meshes", point
// clouds; the local triangulations of Liu, Prabhakaran & Guo 2012 and Cao et al. 2010):
// each point's one-ring fan (one_rings.h) is a set of local Delaunay triangles. L and M sum
// the cotangent stiffness and the lumped (mixed Voronoi) mass of every fan triangle with
// weight (number of corners whose fan holds it) / 3, edge lengths measured in 3D (mollified
// as for meshes). Every triangle's cotangent stiffness matrix is positive semi-definite and
// annihilates constants, so L is symmetric positive semi-definite with L 1 = 0 whatever the
// fans look like; the weights make overlapping alternatives (where neighbouring fans
// disagree) share the area instead of counting it twice.
//
// Most triangles across touching parts are dropped first (one_rings.h without_shortcuts).
// The soup is kept in MeshOperators::faces / lengths with face_weights, so the heat method
// takes gradients and divergence on the same triangles L was built from. The intrinsic
// Delaunay option does not apply (the soup is not a manifold); the fans are Delaunay in the
// tangent plane, which keeps most weights non-negative (measured: see the tests).
// A point in no fan (a degenerate neighbourhood) gets no edges and 1e-3 of the median mass,
// so L + eps M stays positive definite; it becomes its own component (unreachable for the
// heat method, a spurious zero eigenvalue for the spectrum).
#include "one_rings.h"
#include "operators.h"
#include "point_cloud.h"

namespace bsc {

// Throws std::invalid_argument when no point has a one-ring (collinear or coincident points).
MeshOperators point_cloud_operators(const PointCloud& cloud, const OneRings& rings,
                                    const OperatorOptions& options = {});
// Normals, rings and operators from the points alone.
MeshOperators point_cloud_operators(const Vertices& P, const PointCloudOptions& cloud_options = {},
                                    const OperatorOptions& options = {});

// Off-diagonal entries of L that are positive (negative edge weights), as a fraction of all
// off-diagonal entries: a quality figure (0 on an intrinsic Delaunay mesh).
double negative_weight_fraction(const SparseMatrix& L);

}  // namespace bsc

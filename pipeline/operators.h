#pragma once
// The operators every geometry stage shares, built once per mesh: the cotangent Laplacian
// L, the lumped mass M and one Cholesky factorisation of the slightly shifted L + eps M.
// That one factorisation serves the spectrum (shift-invert with sigma = -eps) and the
// Poisson step of the heat method (L itself is singular on a closed surface).
#include "cholesky.h"

namespace bsc {

struct OperatorOptions {
  LaplacianOptions laplacian;
  MassKind mass = MassKind::Voronoi;
  // Build L and M on the intrinsic Delaunay retriangulation of the (mollified) mesh
  // (intrinsic_delaunay.h): same vertices and metric, non-negative weights. Captured meshes
  // have many obtuse triangles, on which the plain cotangent heat flow oscillates.
  bool intrinsic_delaunay = true;
  // eps = relative_shift / area. Eigenvalues scale as 1 / area, and the first non-zero one
  // of a compact shape is about 5-25 / area, so eps sits ~5 orders of magnitude below it:
  // the Poisson solutions are off by ~eps / lambda_1 (negligible) while L + eps M keeps a
  // condition number that double precision factorises cleanly even at 10^6 vertices.
  double relative_shift = 1e-4;
  CholeskyOptions cholesky;
};

struct MeshOperators {
  // The triangulation the operators are built on (the mesh's faces, or its intrinsic
  // Delaunay retriangulation) with per-face edge lengths (column k opposite corner k).
  // Empty when built from a given L and mass.
  Faces faces;
  EdgeLengths lengths;
  // Per-face weight of `faces` in L and M (empty: every face 1). A point cloud's operators
  // (point_cloud_operators.h) sum a triangle soup whose triangles count by the share of
  // their corners that see them; the heat method weighs its divergence the same way.
  Eigen::VectorXd face_weights;
  SparseMatrix L;        // positive semi-definite cotangent Laplacian (laplacian.h)
  Eigen::VectorXd mass;  // lumped mass (diagonal of M)
  double area = 0;       // sum of mass
  double shift = 0;      // eps: `shifted` factorises L + eps M
  SparseCholesky shifted;
  int num_vertices() const { return static_cast<int>(mass.size()); }
};

// eps for a mesh of the given total mass (area).
double operator_shift(double area, double relative_shift);

// L, M and the factorisation of L + eps M. Throws std::runtime_error if the factorisation
// fails (it cannot for a mesh with positive area, since L + eps M is positive definite).
MeshOperators mesh_operators(const Vertices& V, const Faces& F,
                             const OperatorOptions& options = {});
// The same from an already assembled L and mass.
MeshOperators mesh_operators(SparseMatrix L, Eigen::VectorXd mass,
                             const OperatorOptions& options = {});

}  // namespace bsc

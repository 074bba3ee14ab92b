#pragma once
// Cotangent Laplacian and lumped mass matrix of a triangle mesh.
//
// Convention: L is the positive semi-definite "stiffness" matrix, L_ij = -w_ij for an edge
// (w_ij = (cot a + cot b) / 2), L_ii = sum_j w_ij, so L 1 = 0 and the Laplace-Beltrami
// eigenproblem reads L phi = lambda M phi with lambda >= 0.
//
// Everything is computed from edge lengths (intrinsically), so the same code serves the
// mesh itself and an intrinsic retriangulation of it (intrinsic_delaunay.h).
#include <Eigen/Sparse>

#include "mesh.h"

namespace bsc {

using SparseMatrix = Eigen::SparseMatrix<double>;  // column-major
// Per-face edge lengths, column k the length of the edge opposite corner k.
using EdgeLengths = Eigen::Matrix<double, Eigen::Dynamic, 3>;

enum class MassKind {
  Barycentric,  // a third of each incident face's area
  Voronoi,      // mixed Voronoi areas (Meyer et al. 2003): obtuse faces split at mid-edges
};

struct LaplacianOptions {
  // Intrinsic mollification (Sharp & Crane 2020): every edge length grows by the smallest
  // delta that makes each triangle satisfy the triangle inequality with margin
  // `mollify * mean edge length`. Keeps cotangents finite on degenerate triangles;
  // leaves a good mesh essentially unchanged (delta = 0 there).
  double mollify = 1e-4;
  // Replace negative weights (edges opposite two obtuse angles) by zero. Off by default:
  // the plain cotangent operator is the consistent one; contraction turns it on.
  bool clamp_negative_weights = false;
  // Upper bound on |cot| as a last guard (a cotangent of 1e5 is an angle of 1e-5 rad).
  double max_cotangent = 1e5;
};

// Per-face edge lengths after intrinsic mollification. Every operator built on them (L, M,
// the heat method's gradients) sees one geometry.
EdgeLengths mollified_edge_lengths(const Vertices& V, const Faces& F,
                                   const LaplacianOptions& options = {});

// Area of a triangle from its edge lengths (Kahan's stable Heron formula).
double triangle_area(double a, double b, double c);

// Per-face cotangents of the three corner angles (column k: angle at corner k), from
// mollified edge lengths.
Eigen::Matrix<double, Eigen::Dynamic, 3> corner_cotangents(const Vertices& V, const Faces& F,
                                                           const LaplacianOptions& options = {});
Eigen::Matrix<double, Eigen::Dynamic, 3> corner_cotangents(const EdgeLengths& lengths,
                                                           const LaplacianOptions& options = {});

SparseMatrix cotangent_laplacian(const Vertices& V, const Faces& F,
                                 const LaplacianOptions& options = {});
// From per-face lengths (used as given: mollify them first if they may be degenerate).
SparseMatrix cotangent_laplacian(int num_vertices, const Faces& F, const EdgeLengths& lengths,
                                 const LaplacianOptions& options = {});

// Lumped (diagonal) mass, one entry per vertex; the entries sum to the surface area.
Eigen::VectorXd lumped_mass(const Vertices& V, const Faces& F, MassKind kind = MassKind::Voronoi,
                            const LaplacianOptions& options = {});
Eigen::VectorXd lumped_mass(int num_vertices, const Faces& F, const EdgeLengths& lengths,
                            MassKind kind = MassKind::Voronoi);

// The diagonal vector as a sparse matrix.
SparseMatrix diagonal_matrix(const Eigen::VectorXd& diagonal);

}  // namespace bsc

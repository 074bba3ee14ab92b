#pragma once
// The first eigenpairs of the Laplace-Beltrami operator: L phi = lambda M phi with the
// cotangent L and the lumped (diagonal) M, by shift-invert Lanczos (Spectra) on the
// symmetric form M^-1/2 L M^-1/2 with the factorisation of L + eps M (operators.h).
#include "operators.h"

namespace bsc {

struct SpectrumOptions {
  // Krylov subspace dimension; 0 picks min(n, 2k + 1) (measured fastest at k = 100,
  // 10k vertices: larger spaces cost more per restart than the restarts they save).
  int ncv = 0;
  // Spectra's convergence test: residual < tolerance * |Ritz value| of the transformed
  // problem. 1e-8 gives eigenvalues to ~1e-10 relative and vectors to ~1e-6, far below the
  // discretisation error; the default of Spectra (1e-10) costs an extra restart.
  double tolerance = 1e-8;
  int max_restarts = 1000;
  // Completeness check (see spectrum.cpp): rounds of a small deflated Lanczos run looking
  // for eigenvalues below the largest one found that the main run missed (repeated
  // eigenvalues of symmetric shapes); each round looks for this many pairs.
  int completeness_rounds = 8;
  int completeness_pairs = 4;
  // Meshes up to this many vertices are solved densely (exact, and faster than Lanczos).
  int dense_below = 400;
  // Used by the (V, F) overload only.
  OperatorOptions operators;
};

struct Spectrum {
  Eigen::VectorXd values;   // ascending; values[0] ~ 0 (the constant) on a connected mesh
  Eigen::MatrixXd vectors;  // n x k, column i the eigenvector of values[i]; M-orthonormal
  int size() const { return static_cast<int>(values.size()); }
  // How the solve went (0 for the dense path): Lanczos restarts, operator applications.
  int restarts = 0;
  int solves = 0;
};

// The k smallest eigenpairs. k is clamped to the vertex count. Throws std::runtime_error
// if Lanczos does not converge.
Spectrum laplace_spectrum(const MeshOperators& ops, int k, const SpectrumOptions& options = {});
Spectrum laplace_spectrum(const SparseMatrix& L, const Eigen::VectorXd& mass, int k,
                          const SpectrumOptions& options = {});
Spectrum laplace_spectrum(const Vertices& V, const Faces& F, int k,
                          const SpectrumOptions& options = {});

}  // namespace bsc

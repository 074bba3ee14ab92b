#pragma once
// The first eigenpairs of the Laplace-Beltrami operator: L phi = lambda M phi with the
// cotangent L and the lumped (diagonal) M, by shift-invert Lanczos on the symmetric form
// M^-1/2 L M^-1/2 with the factorisation of L + eps M (operators.h): Spectra's
// single-vector Krylov-Schur, or a block Krylov-Schur of our own for large meshes.
#include "operators.h"

namespace bsc {

enum class EigenSolver {
  // Block from `block_from_vertices` on, or from `block_many_pairs_from_vertices` when
  // `block_many_pairs` or more are asked for; Spectra otherwise.
  Auto,
  // Spectra's single-vector Lanczos (Krylov-Schur restarts): each step orthogonalises one
  // vector against the whole basis, a matrix-vector product that reads the basis from
  // memory once per vector.
  Lanczos,
  // Block Lanczos with thick restarts (block Krylov-Schur): `block_size` vectors per step,
  // one multi-right-hand-side solve and matrix-matrix products that read the basis twice
  // per block (each block's second Gram-Schmidt pass shares the first pass after its
  // solve). More solves than single-vector Lanczos (about 1.1-1.5x), less memory traffic.
  Block,
};

struct SpectrumOptions {
  EigenSolver solver = EigenSolver::Auto;
  // Auto picks the block solver from this many vertices on, and from the second count on
  // when many pairs are asked. Crane, built for x86-64-v3 (AVX2, FMA), Lanczos / block
  // (bench BM_Spectrum): 100 pairs at 2.5k vertices 0.093 / 0.123 s, 10k 0.54 / 0.45 s,
  // 40k 2.36 / 1.99 s; at 10k, 30 pairs 0.11 / 0.16 s, 50 pairs 0.19 / 0.22 s, 70 pairs
  // 0.39 / 0.31 s. The block solver needs more solves, and pays off where the basis is
  // long or no longer fits the caches (its products read it once per block).
  int block_from_vertices = 25000;
  int block_many_pairs_from_vertices = 8000;
  int block_many_pairs = 60;
  int block_size = 4;
  // Threads for the block solver's products with its basis (split by rows; 0: every
  // core). They bound its time; on two cores they ran 1.5x faster (spectrum.cpp). Work
  // that already runs meshes in parallel (the pipeline's frames) passes 1.
  int threads = 0;
  // Krylov subspace dimension; 0 picks min(n, 2k + 1) (measured fastest at k = 100,
  // 10k vertices: larger spaces cost more per restart than the restarts they save). The
  // block solver rounds it up to whole blocks.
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
  // How the solve went (0 for the dense path): restarts, operator applications (one per
  // right-hand side), and whether the block solver ran.
  int restarts = 0;
  int solves = 0;
  bool block = false;
};

// The k smallest eigenpairs. k is clamped to the vertex count. Throws std::runtime_error
// if Lanczos does not converge.
Spectrum laplace_spectrum(const MeshOperators& ops, int k, const SpectrumOptions& options = {});
Spectrum laplace_spectrum(const SparseMatrix& L, const Eigen::VectorXd& mass, int k,
                          const SpectrumOptions& options = {});
Spectrum laplace_spectrum(const Vertices& V, const Faces& F, int k,
                          const SpectrumOptions& options = {});

}  // namespace bsc

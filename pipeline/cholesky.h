#pragma once
// A reusable sparse Cholesky factorisation of a symmetric positive (semi-)definite matrix:
// CHOLMOD (called directly, so that solves reuse their workspace and a second matrix with
// the same pattern can reuse the symbolic analysis) when available, Eigen's SimplicialLDLT
// otherwise. Factor once, solve many right-hand sides.
#include <memory>

#include "laplacian.h"

namespace bsc {

enum class CholeskyMethod {
  Auto,        // CHOLMOD's choice from the analysis (supernodal for dense-ish factors)
  Supernodal,  // LL' in supernodes (BLAS-3); best for large 3D-like fill
  Simplicial,  // LDL' column by column; usually fastest for surface meshes below ~50k vertices
};

// Fill-reducing ordering (CHOLMOD; the Eigen fallback always uses AMD).
enum class CholeskyOrdering {
  Amd,     // approximate minimum degree: fastest to compute
  Metis,   // nested dissection: less fill on large 2D-like meshes (surfaces)
  Default  // CHOLMOD's default strategy (AMD, METIS when AMD's fill looks poor)
};

struct CholeskyOptions {
  // Simplicial by default: with the reference BLAS of this platform, supernodal LL' was
  // slower at every size measured (2.5k-160k vertices; bench_geometry BM_Factorize).
  CholeskyMethod method = CholeskyMethod::Simplicial;
  CholeskyOrdering ordering = CholeskyOrdering::Default;
};

class SparseCholesky {
 public:
  explicit SparseCholesky(const CholeskyOptions& options = {});
  ~SparseCholesky();
  SparseCholesky(SparseCholesky&&) noexcept;
  SparseCholesky& operator=(SparseCholesky&&) noexcept;
  explicit SparseCholesky(const SparseMatrix& A, const CholeskyOptions& options = {})
      : SparseCholesky(options) {
    factorize(A);
  }

  // Symbolic + numeric factorisation (only the lower triangle of A is read). Returns false
  // (and ok() is false) when A is not positive definite.
  bool factorize(const SparseMatrix& A);
  // Numeric refactorisation for a matrix with the sparsity pattern of the last one.
  bool refactorize(const SparseMatrix& A);
  // Numeric factorisation of A reusing the symbolic analysis (ordering, elimination tree)
  // of `analysed`, which must have factorised a matrix with A's sparsity pattern. Both
  // factorisations stay usable.
  bool factorize_like(const SparseCholesky& analysed, const SparseMatrix& A);
  bool ok() const;
  Eigen::Index rows() const;

  // Solves A X = B (B may have several columns).
  Eigen::MatrixXd solve(const Eigen::MatrixXd& B) const;
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const;
  // The same on raw column-major storage: b and x hold rows() x columns values and must not
  // overlap. Reuses an internal workspace (no allocation when the column count repeats);
  // concurrent calls on one object are safe (a second caller gets its own workspace).
  void solve(const double* b, double* x, int columns) const;

  // Which backend is in use: "cholmod" or "eigen-ldlt".
  const char* backend() const;
  // Non-zeros of the factor (0 before a successful factorisation).
  long factor_nonzeros() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bsc

#pragma once
// A reusable sparse Cholesky factorisation of a symmetric positive (semi-)definite matrix:
// CHOLMOD (supernodal, through Eigen's CholmodSupport) when available, Eigen's
// SimplicialLDLT otherwise. Factor once, solve many right-hand sides.
#include <memory>

#include "laplacian.h"

namespace bsc {

enum class CholeskyMethod {
  Default,     // CHOLMOD supernodal when available (best for large systems), else Eigen LDLT
  Simplicial,  // Eigen's SimplicialLLT: no BLAS, faster below ~50k unknowns on a very
               // sparse system (measured 20 ms vs 35 ms for CHOLMOD at 10k, 2-ring pattern)
};

class SparseCholesky {
 public:
  SparseCholesky();
  explicit SparseCholesky(CholeskyMethod method);
  ~SparseCholesky();
  SparseCholesky(SparseCholesky&&) noexcept;
  SparseCholesky& operator=(SparseCholesky&&) noexcept;
  explicit SparseCholesky(const SparseMatrix& A) : SparseCholesky() { factorize(A); }

  // Symbolic + numeric factorisation. Returns false (and ok() is false) when A is not
  // positive definite.
  bool factorize(const SparseMatrix& A);
  // Numeric refactorisation for a matrix with the sparsity pattern of the last one.
  bool refactorize(const SparseMatrix& A);
  bool ok() const;
  Eigen::Index rows() const;

  // Solves A X = B (B may have several columns).
  Eigen::MatrixXd solve(const Eigen::MatrixXd& B) const;
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const;

  // Which backend is in use: "cholmod", "eigen-ldlt" or "eigen-llt".
  const char* backend() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bsc

#pragma once
// A reusable sparse Cholesky factorisation of a symmetric positive (semi-)definite matrix:
// CHOLMOD (supernodal, through Eigen's CholmodSupport) when available, Eigen's
// SimplicialLDLT otherwise. Factor once, solve many right-hand sides.
#include <memory>

#include "laplacian.h"

namespace bsc {

class SparseCholesky {
 public:
  SparseCholesky();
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

  // Which backend is in use: "cholmod" or "eigen-ldlt".
  const char* backend() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bsc

#include "cholesky.h"

#ifdef BSC_HAVE_CHOLMOD
#include <Eigen/CholmodSupport>
#endif
#include <Eigen/SparseCholesky>

namespace bsc {

struct SparseCholesky::Impl {
#ifdef BSC_HAVE_CHOLMOD
  Eigen::CholmodDecomposition<SparseMatrix, Eigen::Lower> solver;
  Impl() { solver.setMode(Eigen::CholmodSupernodalLLt); }
#else
  Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower> solver;
#endif
  bool ok = false;
  Eigen::Index n = 0;
};

SparseCholesky::SparseCholesky() : impl_(std::make_unique<Impl>()) {}
SparseCholesky::~SparseCholesky() = default;
SparseCholesky::SparseCholesky(SparseCholesky&&) noexcept = default;
SparseCholesky& SparseCholesky::operator=(SparseCholesky&&) noexcept = default;

bool SparseCholesky::factorize(const SparseMatrix& A) {
  impl_->n = A.rows();
  impl_->solver.compute(A);
  impl_->ok = impl_->solver.info() == Eigen::Success;
  return impl_->ok;
}

bool SparseCholesky::refactorize(const SparseMatrix& A) {
  if (impl_->n != A.rows()) return factorize(A);
  impl_->solver.factorize(A);
  impl_->ok = impl_->solver.info() == Eigen::Success;
  return impl_->ok;
}

bool SparseCholesky::ok() const { return impl_->ok; }
Eigen::Index SparseCholesky::rows() const { return impl_->n; }

Eigen::MatrixXd SparseCholesky::solve(const Eigen::MatrixXd& B) const {
  return impl_->solver.solve(B);
}

Eigen::VectorXd SparseCholesky::solve(const Eigen::VectorXd& b) const {
  return impl_->solver.solve(b);
}

const char* SparseCholesky::backend() const {
#ifdef BSC_HAVE_CHOLMOD
  return "cholmod";
#else
  return "eigen-ldlt";
#endif
}

}  // namespace bsc

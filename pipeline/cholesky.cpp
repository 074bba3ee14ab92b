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
  Eigen::SimplicialLLT<SparseMatrix, Eigen::Lower> simplicial;
  CholeskyMethod method = CholeskyMethod::Default;
  bool ok = false;
  Eigen::Index n = 0;

  template <typename F>
  decltype(auto) with_solver(F&& f) {
    if (method == CholeskyMethod::Simplicial) return f(simplicial);
    return f(solver);
  }
  template <typename F>
  decltype(auto) with_solver(F&& f) const {
    if (method == CholeskyMethod::Simplicial) return f(simplicial);
    return f(solver);
  }
};

SparseCholesky::SparseCholesky() : impl_(std::make_unique<Impl>()) {}
SparseCholesky::SparseCholesky(CholeskyMethod method) : SparseCholesky() { impl_->method = method; }
SparseCholesky::~SparseCholesky() = default;
SparseCholesky::SparseCholesky(SparseCholesky&&) noexcept = default;
SparseCholesky& SparseCholesky::operator=(SparseCholesky&&) noexcept = default;

bool SparseCholesky::factorize(const SparseMatrix& A) {
  impl_->n = A.rows();
  impl_->ok = impl_->with_solver([&](auto& s) {
    s.compute(A);
    return s.info() == Eigen::Success;
  });
  return impl_->ok;
}

bool SparseCholesky::refactorize(const SparseMatrix& A) {
  if (impl_->n != A.rows()) return factorize(A);
  impl_->ok = impl_->with_solver([&](auto& s) {
    s.factorize(A);
    return s.info() == Eigen::Success;
  });
  return impl_->ok;
}

bool SparseCholesky::ok() const { return impl_->ok; }
Eigen::Index SparseCholesky::rows() const { return impl_->n; }

Eigen::MatrixXd SparseCholesky::solve(const Eigen::MatrixXd& B) const {
  return impl_->with_solver([&](const auto& s) -> Eigen::MatrixXd { return s.solve(B); });
}

Eigen::VectorXd SparseCholesky::solve(const Eigen::VectorXd& b) const {
  return impl_->with_solver([&](const auto& s) -> Eigen::VectorXd { return s.solve(b); });
}

const char* SparseCholesky::backend() const {
  if (impl_->method == CholeskyMethod::Simplicial) return "eigen-llt";
#ifdef BSC_HAVE_CHOLMOD
  return "cholmod";
#else
  return "eigen-ldlt";
#endif
}

}  // namespace bsc

#include "cholesky.h"

#include <cmath>
#include <cstring>
#include <mutex>
#include <stdexcept>

#ifdef BSC_HAVE_CHOLMOD
#include <cholmod.h>
#else
#include <Eigen/SparseCholesky>
#endif

namespace bsc {

#ifdef BSC_HAVE_CHOLMOD

namespace {

// RAII for a cholmod_common; CHOLMOD's messages are off (failures are reported by ok()).
struct Common {
  cholmod_common c;
  Common() {
    cholmod_start(&c);
    c.print = 0;
  }
  ~Common() { cholmod_finish(&c); }
  Common(const Common&) = delete;
  Common& operator=(const Common&) = delete;
};

// A CHOLMOD view of the lower triangle of a compressed Eigen matrix (no copy).
cholmod_sparse view_lower(const SparseMatrix& A) {
  cholmod_sparse s{};
  s.nrow = static_cast<size_t>(A.rows());
  s.ncol = static_cast<size_t>(A.cols());
  s.nzmax = static_cast<size_t>(A.nonZeros());
  s.p = const_cast<int*>(A.outerIndexPtr());
  s.i = const_cast<int*>(A.innerIndexPtr());
  s.nz = nullptr;
  s.x = const_cast<double*>(A.valuePtr());
  s.z = nullptr;
  s.stype = -1;  // symmetric, lower triangle used, upper ignored
  s.itype = CHOLMOD_INT;
  s.xtype = CHOLMOD_REAL;
  s.dtype = CHOLMOD_DOUBLE;
  s.sorted = 1;
  s.packed = 1;
  return s;
}

cholmod_dense view_dense(const double* data, size_t rows, size_t columns) {
  cholmod_dense d{};
  d.nrow = rows;
  d.ncol = columns;
  d.nzmax = rows * columns;
  d.d = rows;
  d.x = const_cast<double*>(data);
  d.z = nullptr;
  d.xtype = CHOLMOD_REAL;
  d.dtype = CHOLMOD_DOUBLE;
  return d;
}

// Per-solve scratch that cholmod_solve2 reuses when the shape repeats.
struct SolveWorkspace {
  cholmod_dense* X = nullptr;
  cholmod_dense* Y = nullptr;
  cholmod_dense* E = nullptr;
  void release(cholmod_common* c) {
    cholmod_free_dense(&X, c);
    cholmod_free_dense(&Y, c);
    cholmod_free_dense(&E, c);
  }
};

}  // namespace

struct SparseCholesky::Impl {
  CholeskyOptions options;
  Common common;
  cholmod_factor* factor = nullptr;
  bool ok = false;
  Eigen::Index n = 0;
  mutable std::mutex workspace_mutex;
  mutable SolveWorkspace workspace;

  explicit Impl(const CholeskyOptions& o) : options(o) {
    switch (o.method) {
      case CholeskyMethod::Auto:
        common.c.supernodal = CHOLMOD_AUTO;
        break;
      case CholeskyMethod::Supernodal:
        common.c.supernodal = CHOLMOD_SUPERNODAL;
        break;
      case CholeskyMethod::Simplicial:
        common.c.supernodal = CHOLMOD_SIMPLICIAL;
        break;
    }
    if (o.ordering != CholeskyOrdering::Default) {
      common.c.nmethods = 1;
      common.c.method[0].ordering =
          o.ordering == CholeskyOrdering::Amd ? CHOLMOD_AMD : CHOLMOD_METIS;
    }
  }
  ~Impl() {
    workspace.release(&common.c);
    cholmod_free_factor(&factor, &common.c);
  }

  bool numeric(const SparseMatrix& A) {
    cholmod_sparse a = view_lower(A);
    cholmod_factorize(&a, factor, &common.c);
    ok = common.c.status == CHOLMOD_OK && factor->minor == factor->n && positive_pivots();
    return ok;
  }

  // A simplicial LDL' factorisation runs through indefinite matrices (negative pivots are
  // not an error for it); positive definiteness is a positive D.
  bool positive_pivots() const {
    if (factor->is_super || factor->is_ll) return true;
    const int* p = static_cast<const int*>(factor->p);
    const double* x = static_cast<const double*>(factor->x);
    for (size_t j = 0; j < factor->n; ++j) {
      const double d = x[p[j]];  // the diagonal is the first entry of each column
      if (!(d > 0) || !std::isfinite(d)) return false;
    }
    return true;
  }
};

SparseCholesky::SparseCholesky(const CholeskyOptions& options)
    : impl_(std::make_unique<Impl>(options)) {}
SparseCholesky::~SparseCholesky() = default;
SparseCholesky::SparseCholesky(SparseCholesky&&) noexcept = default;
SparseCholesky& SparseCholesky::operator=(SparseCholesky&&) noexcept = default;

namespace {
// CHOLMOD needs compressed storage; most callers already have it, so copy only when not.
const SparseMatrix& compressed(const SparseMatrix& A, SparseMatrix& storage) {
  if (A.isCompressed()) return A;
  storage = A;
  storage.makeCompressed();
  return storage;
}
}  // namespace

bool SparseCholesky::factorize(const SparseMatrix& A_in) {
  if (A_in.rows() != A_in.cols())
    throw std::invalid_argument("SparseCholesky: matrix is not square");
  SparseMatrix storage;
  const SparseMatrix& A = compressed(A_in, storage);
  Impl& m = *impl_;
  m.workspace.release(&m.common.c);
  cholmod_free_factor(&m.factor, &m.common.c);
  m.n = A.rows();
  m.ok = false;
  cholmod_sparse a = view_lower(A);
  m.factor = cholmod_analyze(&a, &m.common.c);
  if (!m.factor) return false;
  return m.numeric(A);
}

bool SparseCholesky::refactorize(const SparseMatrix& A_in) {
  if (!impl_->factor || impl_->n != A_in.rows()) return factorize(A_in);
  SparseMatrix storage;
  return impl_->numeric(compressed(A_in, storage));
}

bool SparseCholesky::factorize_like(const SparseCholesky& analysed, const SparseMatrix& A_in) {
  if (!analysed.impl_->factor || analysed.impl_->n != A_in.rows()) return factorize(A_in);
  SparseMatrix storage;
  const SparseMatrix& A = compressed(A_in, storage);
  Impl& m = *impl_;
  m.workspace.release(&m.common.c);
  cholmod_free_factor(&m.factor, &m.common.c);
  m.n = A.rows();
  m.ok = false;
  // A copy of the other factor carries its ordering and (supernodal) structure; the numeric
  // factorisation overwrites its values.
  m.factor = cholmod_copy_factor(analysed.impl_->factor, &m.common.c);
  if (!m.factor) return false;
  return m.numeric(A);
}

bool SparseCholesky::ok() const { return impl_->ok; }
Eigen::Index SparseCholesky::rows() const { return impl_->n; }

void SparseCholesky::solve(const double* b, double* x, int columns) const {
  const Impl& m = *impl_;
  if (!m.ok) throw std::logic_error("SparseCholesky::solve without a successful factorisation");
  const size_t n = static_cast<size_t>(m.n);
  if (columns <= 0 || n == 0) return;
  cholmod_dense B = view_dense(b, n, static_cast<size_t>(columns));
  auto run = [&](SolveWorkspace& w, cholmod_common* c) {
    if (!cholmod_solve2(CHOLMOD_A, m.factor, &B, nullptr, &w.X, nullptr, &w.Y, &w.E, c))
      throw std::runtime_error("CHOLMOD solve failed");
    std::memcpy(x, w.X->x, n * static_cast<size_t>(columns) * sizeof(double));
  };
  std::unique_lock lock(m.workspace_mutex, std::try_to_lock);
  if (lock.owns_lock()) {
    run(m.workspace, &impl_->common.c);
    return;
  }
  // Another thread holds the shared workspace: solve with private scratch (the factor is
  // only read by a solve).
  Common local;
  SolveWorkspace w;
  try {
    run(w, &local.c);
  } catch (...) {
    w.release(&local.c);
    throw;
  }
  w.release(&local.c);
}

long SparseCholesky::factor_nonzeros() const {
  const cholmod_factor* f = impl_->factor;
  if (!f || !impl_->ok) return 0;
  if (f->is_super) {
    // Supernodal: sum of the dense supernode blocks' lower parts.
    long total = 0;
    const int* super = static_cast<const int*>(f->super);
    const int* pi = static_cast<const int*>(f->pi);
    for (size_t s = 0; s < f->nsuper; ++s) {
      const long cols = super[s + 1] - super[s];
      const long rows = pi[s + 1] - pi[s];
      total += cols * rows - cols * (cols - 1) / 2;
    }
    return total;
  }
  const int* colcount = static_cast<const int*>(f->ColCount);
  long total = 0;
  for (size_t j = 0; j < f->n; ++j) total += colcount[j];
  return total;
}

const char* SparseCholesky::backend() const { return "cholmod"; }

#else  // Eigen fallback

struct SparseCholesky::Impl {
  Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower> solver;
  bool ok = false;
  Eigen::Index n = 0;
  explicit Impl(const CholeskyOptions&) {}
};

SparseCholesky::SparseCholesky(const CholeskyOptions& options)
    : impl_(std::make_unique<Impl>(options)) {}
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

bool SparseCholesky::factorize_like(const SparseCholesky&, const SparseMatrix& A) {
  return factorize(A);
}

bool SparseCholesky::ok() const { return impl_->ok; }
Eigen::Index SparseCholesky::rows() const { return impl_->n; }

void SparseCholesky::solve(const double* b, double* x, int columns) const {
  if (!impl_->ok)
    throw std::logic_error("SparseCholesky::solve without a successful factorisation");
  Eigen::Map<const Eigen::MatrixXd> B(b, impl_->n, columns);
  Eigen::Map<Eigen::MatrixXd> X(x, impl_->n, columns);
  X = impl_->solver.solve(B);
}

long SparseCholesky::factor_nonzeros() const {
  return impl_->ok ? static_cast<long>(impl_->solver.matrixL().nestedExpression().nonZeros()) : 0;
}

const char* SparseCholesky::backend() const { return "eigen-ldlt"; }

#endif

Eigen::MatrixXd SparseCholesky::solve(const Eigen::MatrixXd& B) const {
  Eigen::MatrixXd X(B.rows(), B.cols());
  if (B.rows() != rows()) throw std::invalid_argument("SparseCholesky::solve: size mismatch");
  solve(B.data(), X.data(), static_cast<int>(B.cols()));
  return X;
}

Eigen::VectorXd SparseCholesky::solve(const Eigen::VectorXd& b) const {
  Eigen::VectorXd x(b.size());
  if (b.size() != rows()) throw std::invalid_argument("SparseCholesky::solve: size mismatch");
  solve(b.data(), x.data(), 1);
  return x;
}

}  // namespace bsc

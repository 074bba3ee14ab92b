#include "spectrum.h"

#include <Spectra/SymEigsShiftSolver.h>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cstdint>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include "parallel.h"

namespace bsc {
namespace {

// y = (A - sigma I)^-1 x for A = M^-1/2 L M^-1/2 and sigma = -eps:
// (A + eps I)^-1 = M^1/2 (L + eps M)^-1 M^1/2, one Cholesky solve per product.
class ShiftInvertOp {
 public:
  ShiftInvertOp(const SparseCholesky& factor, const Eigen::VectorXd& sqrt_mass)
      : factor_(factor), sqrt_mass_(sqrt_mass), scaled_(sqrt_mass.size()) {}
  Eigen::Index rows() const { return sqrt_mass_.size(); }
  void perform_op(const double* x_in, double* y_out) const {
    const Eigen::Index n = rows();
    scaled_ = sqrt_mass_.cwiseProduct(Eigen::Map<const Eigen::VectorXd>(x_in, n));
    factor_.solve(scaled_.data(), y_out, 1);
    Eigen::Map<Eigen::VectorXd>(y_out, n).array() *= sqrt_mass_.array();
  }
  // Y = op(X) for a block of columns: one solve with X.cols() right-hand sides.
  void apply(const Eigen::Ref<const Eigen::MatrixXd>& X, Eigen::MatrixXd& Y) const {
    scaled_block_ = sqrt_mass_.asDiagonal() * X;
    Y.resize(X.rows(), X.cols());
    factor_.solve(scaled_block_.data(), Y.data(), static_cast<int>(X.cols()));
    Y = sqrt_mass_.asDiagonal() * Y;
  }

 private:
  const SparseCholesky& factor_;
  const Eigen::VectorXd& sqrt_mass_;
  mutable Eigen::VectorXd scaled_;
  mutable Eigen::MatrixXd scaled_block_;
};

// The shift-invert operator on the complement of the orthonormal columns Q: y = P op(x),
// P = I - Q Q'. Lanczos started in range(P) stays there, where this equals P op P. With
// no columns it is op itself: the one operator type Spectra's solver is built for (each
// instantiation of it costs ~15 s of compile time per build).
class DeflatedOp {
 public:
  using Scalar = double;
  DeflatedOp(const ShiftInvertOp& op, const Eigen::MatrixXd& Q) : op_(op), Q_(Q), c_(Q.cols()) {}
  Eigen::Index rows() const { return Q_.rows(); }
  Eigen::Index cols() const { return Q_.rows(); }
  void set_shift(double) {}  // the factorisation is built for the one shift in use
  void perform_op(const double* x_in, double* y_out) const {
    op_.perform_op(x_in, y_out);
    if (Q_.cols() == 0) return;
    Eigen::Map<Eigen::VectorXd> y(y_out, rows());
    c_.noalias() = Q_.transpose() * y;
    y.noalias() -= Q_ * c_;
  }

 private:
  const ShiftInvertOp& op_;
  const Eigen::MatrixXd& Q_;
  mutable Eigen::VectorXd c_;
};

// Entries uniform in [-0.5, 0.5) from a fixed 64-bit LCG stream: reproducible start vectors.
void fill_deterministic(double* x, Eigen::Index count, std::uint64_t& state) {
  for (Eigen::Index i = 0; i < count; ++i) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    x[i] = static_cast<double>(state >> 11) * 0x1.0p-53 - 0.5;
  }
}

// The basis products split by rows over `threads` threads: they read the whole basis per
// block and bound the block solver's time. Crane, 10k vertices, 100 pairs, interleaved:
// the two passes over the basis 175 -> 115 ms and the restarts 40 -> 23 ms on two cores,
// the whole solve 390 -> 320-345 ms; 160k vertices 10.6 -> 8.5 s.
class RowSplit {
 public:
  RowSplit(Eigen::Index rows, int threads)
      : rows_(rows),
        threads_(static_cast<int>(std::clamp<Eigen::Index>(
            resolve_thread_count(threads), 1, std::max<Eigen::Index>(1, rows / 2048)))) {}
  int threads() const { return threads_; }
  // body(part, first_row, row_count) for each part, in parallel.
  template <class Body>
  void run(const Body& body) const {
    parallel_for(threads_, threads_, [&](int part) {
      // Part boundaries on whole cache lines of a column.
      const Eigen::Index begin = rows_ * part / threads_ / 8 * 8;
      const Eigen::Index end = part + 1 == threads_ ? rows_ : rows_ * (part + 1) / threads_ / 8 * 8;
      body(part, begin, end - begin);
    });
  }

 private:
  Eigen::Index rows_;
  int threads_;
};

// Largest mesh solved densely when nearly the whole spectrum is asked for.
constexpr Eigen::Index kDenseLimit = 3000;

// Lanczos steps of the completeness probe.
constexpr int kProbeSteps = 16;

// The largest Ritz value of the deflated operator after `steps` Lanczos steps from a
// deterministic start (full reorthogonalisation; a handful of solves). Ritz values bound
// the largest eigenvalue from below, so a value above nu_k proves a missed eigenpair; an
// eigenvalue missed by a wide margin (as when a cluster's copy is replaced by the next
// cluster's value) is separated from the rest and shows within a few steps.
double largest_deflated_ritz_value(const ShiftInvertOp& op, const Eigen::MatrixXd& Q, int steps) {
  const Eigen::Index n = Q.rows();
  DeflatedOp deflated(op, Q);
  Eigen::MatrixXd K(n, steps + 1);
  Eigen::VectorXd v(n);
  std::uint64_t state = 0x2545F4914F6CDD1Dull;
  fill_deterministic(v.data(), n, state);
  v -= Q * (Q.transpose() * v);
  K.col(0) = v / v.norm();
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(steps, steps);
  Eigen::VectorXd w(n);
  int used = 0;
  for (int j = 0; j < steps; ++j) {
    deflated.perform_op(K.col(j).data(), w.data());
    for (int pass = 0; pass < 2; ++pass) {
      const Eigen::VectorXd h = K.leftCols(j + 1).transpose() * w;
      w.noalias() -= K.leftCols(j + 1) * h;
      T.col(j).head(j + 1) += h;
    }
    used = j + 1;
    const double beta = w.norm();
    if (j + 1 < steps) T(j + 1, j) = beta;
    if (!(beta > 1e-12)) break;
    K.col(j + 1) = w / beta;
  }
  const Eigen::MatrixXd Tu = T.topLeftCorner(used, used).selfadjointView<Eigen::Upper>();
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Tu, Eigen::EigenvaluesOnly)
      .eigenvalues()
      .maxCoeff();
}

// Dominant pairs of the deflated operator, as Laplacian eigenvalues (ascending).
struct DeflatedResult {
  bool ok = false;
  Eigen::VectorXd values;
  Eigen::MatrixXd vectors;
  int restarts = 0, solves = 0;
};
DeflatedResult deflated_pairs(const ShiftInvertOp& op, const Eigen::MatrixXd& Q, int pairs,
                              double shift, double tolerance, int max_restarts) {
  const Eigen::Index n = Q.rows();
  DeflatedOp deflated(op, Q);
  const int ncv = static_cast<int>(std::min<Eigen::Index>(n - Q.cols(), std::max(4 * pairs, 20)));
  Spectra::SymEigsShiftSolver<DeflatedOp> eigs(deflated, pairs, ncv, -shift);
  // Deterministic start vector in range(P).
  Eigen::VectorXd start(n);
  std::uint64_t state = 0x9E3779B97F4A7C15ull;
  fill_deterministic(start.data(), n, state);
  start -= Q * (Q.transpose() * start);
  eigs.init(start.data());
  eigs.compute(Spectra::SortRule::LargestMagn, max_restarts, tolerance,
               Spectra::SortRule::SmallestAlge);
  DeflatedResult r;
  r.restarts = static_cast<int>(eigs.num_iterations());
  r.solves = static_cast<int>(eigs.num_operations());
  if (eigs.info() != Spectra::CompInfo::Successful) return r;
  r.ok = true;
  r.values = eigs.eigenvalues();
  r.vectors = eigs.eigenvectors();
  return r;
}

// The k dominant pairs of the shift-invert operator by block Lanczos with thick restarts
// (block Krylov-Schur), as Laplacian eigenvalues (ascending) and vectors orthonormal in
// the symmetric form. The basis V keeps A V = V H + F E' (H = V' A V, F orthogonal to V,
// E' selecting the last block), so a Ritz pair (theta, y) of H has the residual norm
// |F y_last| from a b x b Gram matrix; a restart keeps the leading Ritz vectors, for
// which the relation holds with E' y_last in place of E'.
struct BlockResult {
  Eigen::VectorXd values;
  Eigen::MatrixXd vectors;
  int restarts = 0, solves = 0;
};
BlockResult block_pairs(const ShiftInvertOp& op, int k, double shift,
                        const SpectrumOptions& options) {
  const Eigen::Index n = op.rows();
  const int b = std::max(1, options.block_size);
  const int requested = options.ncv > k ? options.ncv : 2 * k + 1;
  // Whole blocks, room for k pairs plus two blocks, and never more columns than rows.
  int m_max = std::max((requested + b - 1) / b * b, (k + 2 * b + b - 1) / b * b);
  m_max = std::min<int>(m_max, static_cast<int>(n / b * b) - b);
  if (m_max < k + 2 * b) throw std::invalid_argument("block_pairs: mesh too small");
  const int keep = std::min(m_max - 2 * b, k + std::max(b, (m_max - k) / 5));
  // Convergence is tested when the basis is full and every few blocks once it could be.
  constexpr int kCheckEvery = 4;

  Eigen::MatrixXd V(n, m_max + b);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(m_max + b, m_max + b);
  Eigen::MatrixXd F(n, b), Q(n, b), W(n, b), QW(n, 2 * b);
  // A V = V H + F B: B holds the residual's coefficients (the last block's rows; after a
  // restart, the kept Ritz vectors' last rows).
  Eigen::MatrixXd B(b, 0);
  std::uint64_t state = 0x2545F4914F6CDD1Dull;  // deterministic start block
  fill_deterministic(F.data(), n * b, state);   // column by column
  // X = Q R with orthonormal Q (Cholesky QR); false, X untouched, when X is (nearly) rank
  // deficient.
  auto cholesky_qr = [&](Eigen::MatrixXd& X, Eigen::MatrixXd& R) {
    const Eigen::MatrixXd G = X.transpose() * X;
    const Eigen::LLT<Eigen::MatrixXd> llt(G);
    const double floor = 1e-7 * std::sqrt(std::max(G.diagonal().maxCoeff(), 1e-300));
    if (llt.info() != Eigen::Success) return false;
    R = llt.matrixU();
    if (!(R.diagonal().minCoeff() > floor)) return false;
    X = llt.matrixU().solve<Eigen::OnTheRight>(X);
    return true;
  };
  // Orthonormal columns spanning X; a rank-deficient X gets its missing directions from a
  // Householder basis.
  auto orthonormalise = [&](Eigen::MatrixXd& X) {
    Eigen::MatrixXd R;
    if (cholesky_qr(X, R)) return true;
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(X);
    X = qr.householderQ() * Eigen::MatrixXd::Identity(n, X.cols());
    return false;
  };
  // The products with the basis V's first m columns, split by rows.
  const RowSplit split(n, options.threads);
  std::vector<Eigen::MatrixXd> partial(split.threads());
  auto basis_transpose_times = [&](int m, const Eigen::MatrixXd& X) {  // V' X
    split.run([&](int part, Eigen::Index row, Eigen::Index rows) {
      partial[part].noalias() = V.block(row, 0, rows, m).transpose() * X.middleRows(row, rows);
    });
    Eigen::MatrixXd sum = partial[0];
    for (int part = 1; part < split.threads(); ++part) sum += partial[part];
    return sum;
  };
  auto subtract_basis_times = [&](int m, const Eigen::MatrixXd& C, Eigen::MatrixXd& X) {
    split.run([&](int, Eigen::Index row, Eigen::Index rows) {
      X.middleRows(row, rows).noalias() -= V.block(row, 0, rows, m) * C;
    });
  };
  auto basis_times = [&](int m, const Eigen::Ref<const Eigen::MatrixXd>& C, Eigen::MatrixXd& X) {
    split.run([&](int, Eigen::Index row, Eigen::Index rows) {
      X.middleRows(row, rows).noalias() = V.block(row, 0, rows, m) * C;
    });
  };
  BlockResult r;
  int m = 0, since_check = 0;
  while (true) {
    // The next block Q: the residual block, orthonormalised (Q R = F, Cholesky QR twice).
    // Its second Gram-Schmidt pass against the basis is delayed to the pass after the
    // solve, which reads the basis once for both V'Q and V'W; the solve's result is then
    // corrected through the Krylov relation. Two passes over V per block instead of four
    // (classical Gram-Schmidt twice), which bound the time here (crane, 10k vertices, 100
    // pairs: 0.35 of 0.55 s before, 0.24-0.29 s now); the same eigenpairs to 1e-11.
    Eigen::MatrixXd R, R2;
    Q = F;
    bool delayed = m > 0 && cholesky_qr(Q, R) && cholesky_qr(Q, R2);
    if (delayed) {
      R = R2 * R;
    } else {
      // The first block, or a residual too small to be orthonormalised on its own: the
      // projection before the solve, repeated while it loses rank.
      Q = F;
      for (int pass = 0; pass < 3; ++pass) {
        const bool clean = orthonormalise(Q);
        if (m > 0) Q.noalias() -= V.leftCols(m) * (V.leftCols(m).transpose() * Q);
        if (orthonormalise(Q) && clean) break;
      }
    }
    op.apply(Q, W);  // W = A Q: one solve with b right-hand sides
    r.solves += b;
    Eigen::MatrixXd Cm(m, b), Cq;  // H's new column block: V'A Q and Q'A Q
    if (m == 0) {
      Cq = Q.transpose() * W;
      F = W - Q * Cq;
    } else {
      QW.leftCols(b) = Q;
      QW.rightCols(b) = W;
      const Eigen::MatrixXd G = basis_transpose_times(m, QW);  // first pass over V
      const Eigen::MatrixXd D =
          delayed ? Eigen::MatrixXd(G.leftCols(b)) : Eigen::MatrixXd::Zero(m, b);
      const Eigen::MatrixXd C = G.rightCols(b);
      // The projected block is Q - V D. With F = Q R and A V = V H + F B, its image is
      // A (Q - V D) = W - V (H D) - Q (R B D); H's new column block follows to first
      // order in D (the terms dropped are of the order of D squared).
      const Eigen::MatrixXd HD = H.topLeftCorner(m, m) * D;
      const Eigen::MatrixXd RBD =
          delayed ? Eigen::MatrixXd(R * (B * D)) : Eigen::MatrixXd::Zero(b, b);
      Cm = C - HD;
      Cq = Q.transpose() * W - D.transpose() * C - RBD;
      Eigen::MatrixXd coefficients(m, 2 * b);
      coefficients.leftCols(b) = D;
      coefficients.rightCols(b) = HD + Cm;
      subtract_basis_times(m, coefficients, QW);  // second pass over V
      // QW = [Q - V D, A (Q - V D) - V Cm + Q (R B D)]. The projected block, normalised
      // again (S'S its Gram matrix), and its image and coefficients with it: A is linear.
      const Eigen::MatrixXd projected_image = QW.rightCols(b) - Q * RBD;
      const Eigen::LLT<Eigen::MatrixXd> gram(QW.leftCols(b).transpose() * QW.leftCols(b));
      if (gram.info() != Eigen::Success)
        throw std::runtime_error("block_pairs: the new block lost its rank");
      const Eigen::MatrixXd S_inverse = Eigen::MatrixXd(gram.matrixU())
                                            .triangularView<Eigen::Upper>()
                                            .solve(Eigen::MatrixXd::Identity(b, b));
      Q = QW.leftCols(b) * S_inverse;
      Cm = Cm * S_inverse;
      Cq = S_inverse.transpose() * Cq * S_inverse;
      F = projected_image * S_inverse - Q * Cq;  // the residual block: A Q - V Cm - Q Cq
    }
    V.middleCols(m, b) = Q;
    m += b;
    H.block(0, m - b, m - b, b) = Cm;
    H.block(m - b, 0, b, m - b) = Cm.transpose();
    H.block(m - b, m - b, b, b) = 0.5 * (Cq + Cq.transpose());
    B.setZero(b, m);
    B.rightCols(b).setIdentity();
    ++since_check;
    const bool full = m + b > m_max;
    if (!full && !(m >= k + b && since_check >= kCheckEvery)) continue;
    since_check = 0;
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(H.topLeftCorner(m, m));
    if (eig.info() != Eigen::Success) throw std::runtime_error("block_pairs: Ritz solve failed");
    const Eigen::VectorXd theta = eig.eigenvalues().reverse();  // descending
    const Eigen::MatrixXd Y = eig.eigenvectors().rowwise().reverse();
    const Eigen::MatrixXd FtF = F.transpose() * F;
    int converged = 0;
    for (; converged < k; ++converged) {
      const Eigen::VectorXd y_last = Y.col(converged).tail(b);
      const double residual = std::sqrt(std::max(0.0, y_last.dot(FtF * y_last)));
      if (!(residual <= options.tolerance * std::abs(theta[converged]))) break;
    }
    if (converged == k) {
      r.vectors.resize(n, k);
      basis_times(m, Y.leftCols(k), r.vectors);
      r.values = (1.0 / theta.head(k).array() - shift).matrix();
      return r;
    }
    if (!full) continue;
    if (r.restarts >= options.max_restarts)
      throw std::runtime_error("laplace_spectrum: block Lanczos did not converge for " +
                               std::to_string(k) + " eigenpairs (basis " + std::to_string(m_max) +
                               ")");
    Eigen::MatrixXd kept(n, keep);
    basis_times(m, Y.leftCols(keep), kept);
    V.leftCols(keep) = kept;
    H.setZero();
    H.diagonal().head(keep) = theta.head(keep);
    B = B * Y.leftCols(keep);  // A V Y = V Y Theta + F (B Y)
    m = keep;
    ++r.restarts;
  }
}

Spectrum dense_spectrum(const SparseMatrix& L, const Eigen::VectorXd& mass, int k) {
  const Eigen::VectorXd inv_sqrt = mass.cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd A = inv_sqrt.asDiagonal() * Eigen::MatrixXd(L) * inv_sqrt.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(A);  // ascending
  if (eig.info() != Eigen::Success)
    throw std::runtime_error("laplace_spectrum: dense eigensolver failed");
  Spectrum s;
  s.values = eig.eigenvalues().head(k);
  s.vectors = inv_sqrt.asDiagonal() * eig.eigenvectors().leftCols(k);
  return s;
}

}  // namespace

Spectrum laplace_spectrum(const MeshOperators& ops, int k, const SpectrumOptions& options) {
  const Eigen::Index n = ops.mass.size();
  k = std::clamp(k, 0, static_cast<int>(n));
  if (k == 0) return {Eigen::VectorXd(0), Eigen::MatrixXd(n, 0)};
  if ((ops.mass.array() <= 0).any())
    throw std::invalid_argument("laplace_spectrum: non-positive mass");
  if (n <= options.dense_below) return dense_spectrum(ops.L, ops.mass, k);
  if (k + 2 > n) {
    // Lanczos needs k < ncv <= n; almost the whole spectrum is a dense problem.
    if (n <= kDenseLimit) return dense_spectrum(ops.L, ops.mass, k);
    throw std::invalid_argument("laplace_spectrum: " + std::to_string(k) + " eigenpairs of a " +
                                std::to_string(n) + "-vertex mesh is the whole spectrum");
  }
  if (!ops.shifted.ok())
    throw std::invalid_argument("laplace_spectrum: operators are not factorised");

  const Eigen::VectorXd sqrt_mass = ops.mass.cwiseSqrt();
  ShiftInvertOp op(ops.shifted, sqrt_mass);
  const int ncv = options.ncv > k ? std::min<int>(options.ncv, static_cast<int>(n))
                                  : std::min<int>(static_cast<int>(n), 2 * k + 1);
  const bool block =
      (options.solver == EigenSolver::Block ||
       (options.solver == EigenSolver::Auto &&
        (n >= options.block_from_vertices ||
         (n >= options.block_many_pairs_from_vertices && k >= options.block_many_pairs)))) &&
      k + 3 * std::max(1, options.block_size) <= n;
  Eigen::VectorXd values;
  Eigen::MatrixXd vectors;  // orthonormal in the symmetric form
  int restarts = 0, solves = 0;
  if (block) {
    BlockResult r = block_pairs(op, k, ops.shift, options);
    values = std::move(r.values);
    vectors = std::move(r.vectors);
    restarts = r.restarts;
    solves = r.solves;
  } else {
    const Eigen::MatrixXd none(n, 0);
    DeflatedOp undeflated(op, none);
    Spectra::SymEigsShiftSolver<DeflatedOp> eigs(undeflated, k, ncv, -ops.shift);
    // A fixed start vector keeps results reproducible (Spectra's default is also seeded).
    eigs.init();
    eigs.compute(Spectra::SortRule::LargestMagn, options.max_restarts, options.tolerance,
                 Spectra::SortRule::SmallestAlge);
    if (eigs.info() != Spectra::CompInfo::Successful)
      throw std::runtime_error("laplace_spectrum: Lanczos did not converge for " +
                               std::to_string(k) + " eigenpairs (ncv " + std::to_string(ncv) + ")");
    values = eigs.eigenvalues();
    vectors = eigs.eigenvectors();
    restarts = static_cast<int>(eigs.num_iterations());
    solves = static_cast<int>(eigs.num_operations());
  }

  // Single-vector Lanczos finds one vector per exactly repeated eigenvalue (in exact
  // arithmetic) and may end with the next cluster's value in place of a missing copy; a
  // symmetric shape (sphere, capsule, torus) has such multiplicities. Look at the
  // complement of what was found: a short probe decides whether anything below the largest
  // kept value was missed; only then a converged run supplies the missing pairs.
  for (int round = 0; round < options.completeness_rounds; ++round) {
    const int pairs =
        std::min<int>(options.completeness_pairs, static_cast<int>(n - vectors.cols()) - 21);
    if (pairs < 1) break;
    const double largest = values.maxCoeff();
    // nu = 1 / (lambda + eps): a missed lambda below `largest` has nu above this.
    const double nu_bound = 1.0 / (largest + ops.shift);
    solves += kProbeSteps;
    if (largest_deflated_ritz_value(op, vectors, kProbeSteps) <= nu_bound * (1 + 1e-9)) break;
    DeflatedResult found =
        deflated_pairs(op, vectors, pairs, ops.shift, options.tolerance, options.max_restarts);
    restarts += found.restarts;
    solves += found.solves;
    if (!found.ok) break;
    std::vector<int> missed;
    for (Eigen::Index i = 0; i < found.values.size(); ++i)
      if (found.values[i] < largest * (1 - 1e-9)) missed.push_back(static_cast<int>(i));
    if (missed.empty()) break;
    const Eigen::Index old = values.size();
    values.conservativeResize(old + static_cast<Eigen::Index>(missed.size()));
    vectors.conservativeResize(Eigen::NoChange, old + static_cast<Eigen::Index>(missed.size()));
    for (size_t j = 0; j < missed.size(); ++j) {
      values[old + static_cast<Eigen::Index>(j)] = found.values[missed[j]];
      vectors.col(old + static_cast<Eigen::Index>(j)) = found.vectors.col(missed[j]);
    }
    // Keep the k smallest, ascending.
    std::vector<int> order(values.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return values[a] < values[b]; });
    Eigen::VectorXd kept_values(k);
    Eigen::MatrixXd kept_vectors(n, k);
    for (int i = 0; i < k; ++i) {
      kept_values[i] = values[order[i]];
      kept_vectors.col(i) = vectors.col(order[i]);
    }
    values = std::move(kept_values);
    vectors = std::move(kept_vectors);
  }

  Spectrum s;
  s.values = std::move(values);
  s.vectors = std::move(vectors);
  s.vectors.array().colwise() /= sqrt_mass.array();
  s.restarts = restarts;
  s.solves = solves;
  s.block = block;
  for (Eigen::Index i = 1; i < s.values.size(); ++i)
    if (s.values[i] < s.values[i - 1])
      throw std::logic_error("laplace_spectrum: unsorted eigenvalues");
  return s;
}

Spectrum laplace_spectrum(const SparseMatrix& L, const Eigen::VectorXd& mass, int k,
                          const SpectrumOptions& options) {
  const Eigen::Index n = mass.size();
  const int kk = std::clamp(k, 0, static_cast<int>(n));
  if (n <= options.dense_below || (kk + 2 > n && n <= kDenseLimit)) {
    if (L.rows() != n || L.cols() != n)
      throw std::invalid_argument("laplace_spectrum: size mismatch");
    return kk == 0 ? Spectrum{Eigen::VectorXd(0), Eigen::MatrixXd(n, 0)}
                   : dense_spectrum(L, mass, kk);
  }
  return laplace_spectrum(mesh_operators(L, mass, options.operators), k, options);
}

Spectrum laplace_spectrum(const Vertices& V, const Faces& F, int k,
                          const SpectrumOptions& options) {
  return laplace_spectrum(mesh_operators(V, F, options.operators), k, options);
}

}  // namespace bsc

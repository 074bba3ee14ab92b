#include "contraction.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "cholesky.h"

namespace bsc {
namespace {

// A = w^2 L^T L + diag(h^2) for a symmetric L whose sparsity pattern never changes: the
// pattern of A is built once, later steps only recompute its values in place.
class NormalMatrix {
 public:
  const SparseMatrix& assemble(const SparseMatrix& L, double w, const Eigen::VectorXd& h) {
    if (A_.rows() != L.rows() || L.nonZeros() != pattern_nonzeros_) {
      A_ = SparseMatrix(L * L);
      A_.makeCompressed();
      pattern_nonzeros_ = L.nonZeros();
      marker_.assign(static_cast<size_t>(L.rows()), -1);
    }
    double* values = A_.valuePtr();
    std::fill(values, values + A_.nonZeros(), 0.0);
    const int* a_outer = A_.outerIndexPtr();
    const int* a_inner = A_.innerIndexPtr();
    const int* l_outer = L.outerIndexPtr();
    const int* l_inner = L.innerIndexPtr();
    const double* l_values = L.valuePtr();
    const double w2 = w * w;
    for (Eigen::Index j = 0; j < L.cols(); ++j) {
      for (int p = a_outer[j]; p < a_outer[j + 1]; ++p) marker_[a_inner[p]] = p;
      // Column j of L L = sum over k of L(k, j) * column k of L (L is symmetric).
      for (int q = l_outer[j]; q < l_outer[j + 1]; ++q) {
        const int k = l_inner[q];
        const double lkj = w2 * l_values[q];
        for (int r = l_outer[k]; r < l_outer[k + 1]; ++r) values[marker_[l_inner[r]]] += l_values[r] * lkj;
      }
      values[marker_[j]] += h[j] * h[j];
    }
    return A_;
  }

 private:
  SparseMatrix A_;
  Eigen::Index pattern_nonzeros_ = -1;
  std::vector<int> marker_;
};

}  // namespace

Eigen::VectorXd one_ring_areas(const Vertices& V, const Faces& F) {
  const Eigen::VectorXd a = face_areas(V, F);
  Eigen::VectorXd ring = Eigen::VectorXd::Zero(V.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) ring[F(f, k)] += a[f];
  return ring;
}

ContractionResult contract_mesh(const Mesh& mesh, const ContractionOptions& options,
                                const CancelToken* cancel, const IterationCallback& progress) {
  ContractionResult result;
  result.V = mesh.V;
  const Eigen::Index n = mesh.V.rows();
  if (n == 0 || mesh.F.rows() == 0) {
    result.stop_reason = "empty mesh";
    return result;
  }
  const Eigen::VectorXd area0 = one_ring_areas(mesh.V, mesh.F);
  const double total_area0 = area0.sum() / 3.0;
  const double volume0 = std::abs(signed_volume(mesh.V, mesh.F));
  const double mean_face_area = total_area0 / static_cast<double>(mesh.F.rows());
  if (!(total_area0 > 0)) {
    result.stop_reason = "zero area";
    return result;
  }

  double wl = options.initial_contraction_weight > 0
                  ? options.initial_contraction_weight
                  : options.initial_smoothing * options.initial_smoothing * total_area0 / mean_face_area;
  Eigen::VectorXd wh = Eigen::VectorXd::Constant(n, options.initial_attraction_weight);

  // Eigen's simplicial LLT beats CHOLMOD's supernodal one on these very sparse systems
  // up to a few tens of thousands of unknowns (no dense BLAS blocks to exploit).
  SparseCholesky solver(CholeskyOptions{n < options.simplicial_below ? CholeskyMethod::Simplicial : CholeskyMethod::Auto});
  NormalMatrix normal;
  bool factored = false;
  double best_area = total_area0;
  int stalled = 0;
  result.stop_reason = "iteration limit";
  for (int it = 0; it < options.max_iterations; ++it) {
    if (cancel) cancel->throw_if_cancelled();
    const SparseMatrix L = cotangent_laplacian(result.V, mesh.F, options.laplacian);
    // L keeps one sparsity pattern (zero weights stay stored), so after the first
    // factorisation only the numeric part is redone.
    const SparseMatrix& A = normal.assemble(L, wl, wh);
    const bool ok = factored ? solver.refactorize(A) : solver.factorize(A);
    factored = true;
    if (!ok) {
      if (it == 0) throw std::runtime_error("contraction: the normal equations are not positive definite");
      result.stop_reason = "factorisation failed; kept the previous step";
      break;
    }
    const Eigen::MatrixXd rhs = wh.cwiseAbs2().asDiagonal() * result.V;
    const Eigen::MatrixXd next = solver.solve(rhs);
    if (!next.allFinite()) {
      result.stop_reason = "non-finite solution; kept the previous step";
      break;
    }
    result.V = next;
    ++result.iterations;

    const Eigen::VectorXd area = one_ring_areas(result.V, mesh.F);
    const double total_area = area.sum() / 3.0;
    result.area_ratio = total_area / total_area0;
    result.volume_ratio = volume0 > 0 ? std::abs(signed_volume(result.V, mesh.F)) / volume0 : 0.0;
    result.area_history.push_back(result.area_ratio);
    if (progress) progress(it + 1, options.max_iterations);

    if (result.volume_ratio < options.volume_ratio_stop) {
      result.stop_reason = "volume ratio";
      break;
    }
    if (result.area_ratio < options.area_ratio_stop) {
      result.stop_reason = "area ratio";
      break;
    }
    // A membrane can grow for a step or two before W_L overcomes it; only a run of
    // steps without progress ends the iteration.
    stalled = total_area < best_area ? 0 : stalled + 1;
    best_area = std::min(best_area, total_area);
    if (stalled >= options.max_stalled_steps) {
      result.stop_reason = "stalled";
      break;
    }

    wl = std::min(wl * options.contraction_growth, options.max_contraction_weight);
    for (Eigen::Index i = 0; i < n; ++i) {
      const double ratio = area[i] > 0 ? std::sqrt(area0[i] / area[i]) : options.max_attraction_weight;
      wh[i] = std::min(options.initial_attraction_weight * ratio, options.max_attraction_weight);
    }
  }
  // An early stop (converged, stalled) still finishes the stage.
  if (progress && result.iterations < options.max_iterations) progress(options.max_iterations, options.max_iterations);
  return result;
}

}  // namespace bsc

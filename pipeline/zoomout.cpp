#include "zoomout.h"

#include <Eigen/Dense>
#include <algorithm>

#include "spectrum.h"

namespace bsc {

std::vector<int> zoomout(const Spectrum& source, const Spectrum& target, const std::vector<int>& source_rows,
                         const std::vector<int>& target_rows, std::vector<int> map, const ZoomOutOptions& options) {
  const int K = std::min(source.size(), target.size());
  const int end = options.end > 0 ? std::min(options.end, K) : K;
  const int ns = static_cast<int>(source_rows.size()), nt = static_cast<int>(target_rows.size());
  Eigen::MatrixXd Ps(ns, K), Pt(nt, K);
  for (int i = 0; i < ns; ++i) Ps.row(i) = source.vectors.row(source_rows[i]).leftCols(K);
  for (int j = 0; j < nt; ++j) Pt.row(j) = target.vectors.row(target_rows[j]).leftCols(K);
  for (int k = std::min(options.start, end); k <= end; k += std::max(1, options.step)) {
    // Functional map C (k x k) with Ps C ~ Pt[map]: least squares over the samples.
    Eigen::MatrixXd Y(ns, k);
    for (int i = 0; i < ns; ++i) Y.row(i) = Pt.row(map[i]).leftCols(k);
    const Eigen::MatrixXd A = Ps.leftCols(k);
    const Eigen::MatrixXd C = (A.transpose() * A).ldlt().solve(A.transpose() * Y);
    // Point map from C: each source sample to the target sample nearest to its row times C.
    const Eigen::MatrixXd Q = A * C;  // ns x k
    const Eigen::MatrixXd B = Pt.leftCols(k);
    const Eigen::VectorXd bn = B.rowwise().squaredNorm();
    const Eigen::MatrixXd cross = Q * B.transpose();  // ns x nt
    for (int i = 0; i < ns; ++i) {
      Eigen::Index best = 0;
      (bn.transpose() - 2.0 * cross.row(i)).minCoeff(&best);
      map[i] = static_cast<int>(best);
    }
    if (k == end) break;
    if (k + options.step > end) k = end - std::max(1, options.step);
  }
  return map;
}

}  // namespace bsc

#include "nnls.h"

#include <Eigen/Cholesky>
#include <vector>

namespace bsc {

Eigen::VectorXd nnls(const Eigen::MatrixXd& A, const Eigen::VectorXd& b) {
  const int c = static_cast<int>(A.cols());
  Eigen::VectorXd x = Eigen::VectorXd::Zero(c);
  std::vector<char> passive(c, 0);
  const Eigen::MatrixXd AtA = A.transpose() * A;
  const Eigen::VectorXd Atb = A.transpose() * b;
  for (int outer = 0; outer < 3 * c; ++outer) {
    const Eigen::VectorXd grad = Atb - AtA * x;
    int best = -1;
    double best_value = 1e-12;
    for (int k = 0; k < c; ++k)
      if (!passive[k] && grad[k] > best_value) best = k, best_value = grad[k];
    if (best < 0) break;
    passive[best] = 1;
    for (int inner = 0; inner < 3 * c; ++inner) {
      std::vector<int> P;
      for (int k = 0; k < c; ++k)
        if (passive[k]) P.push_back(k);
      Eigen::MatrixXd sub(P.size(), P.size());
      Eigen::VectorXd rhs(P.size());
      for (size_t r = 0; r < P.size(); ++r) {
        rhs[r] = Atb[P[r]];
        for (size_t s = 0; s < P.size(); ++s) sub(r, s) = AtA(P[r], P[s]);
      }
      const Eigen::VectorXd z_sub = sub.ldlt().solve(rhs);
      if (z_sub.minCoeff() > 0) {
        x.setZero();
        for (size_t r = 0; r < P.size(); ++r) x[P[r]] = z_sub[r];
        break;
      }
      // Step towards z until a passive variable hits zero, then drop it.
      double alpha = 1;
      for (size_t r = 0; r < P.size(); ++r)
        if (z_sub[r] <= 0) alpha = std::min(alpha, x[P[r]] / std::max(x[P[r]] - z_sub[r], 1e-300));
      for (size_t r = 0; r < P.size(); ++r) x[P[r]] += alpha * (z_sub[r] - x[P[r]]);
      for (int k = 0; k < c; ++k)
        if (passive[k] && x[k] <= 1e-14) passive[k] = 0, x[k] = 0;
    }
  }
  return x;
}

}  // namespace bsc

#include "procrustes.h"

#include <Eigen/LU>
#include <Eigen/SVD>

namespace bsc {

Eigen::Matrix3d rotation_from_covariance(const Eigen::Matrix3d& H) {
  if (!H.allFinite() || H.norm() == 0) return Eigen::Matrix3d::Identity();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix3d U = svd.matrixU(), V = svd.matrixV();
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  if ((V * U.transpose()).determinant() < 0) D(2, 2) = -1;  // no reflections
  return V * D * U.transpose();
}

Eigen::Matrix3d best_rotation(const Eigen::Matrix<double, Eigen::Dynamic, 3>& A,
                              const Eigen::Matrix<double, Eigen::Dynamic, 3>& B,
                              const Eigen::Vector3d& a_pivot, const Eigen::Vector3d& b_pivot,
                              const Eigen::VectorXd& weights) {
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (Eigen::Index i = 0; i < A.rows(); ++i) {
    const double w = weights.size() ? weights[i] : 1.0;
    H += w * (A.row(i).transpose() - a_pivot) * (B.row(i).transpose() - b_pivot).transpose();
  }
  return rotation_from_covariance(H);
}

Eigen::Matrix3d best_rotation_about_centroids(const Eigen::Matrix<double, Eigen::Dynamic, 3>& A,
                                              const Eigen::Matrix<double, Eigen::Dynamic, 3>& B,
                                              const Eigen::VectorXd& weights, Eigen::Vector3d* a_centroid,
                                              Eigen::Vector3d* b_centroid) {
  Eigen::Vector3d ca = Eigen::Vector3d::Zero(), cb = Eigen::Vector3d::Zero();
  double total = 0;
  for (Eigen::Index i = 0; i < A.rows(); ++i) {
    const double w = weights.size() ? weights[i] : 1.0;
    ca += w * A.row(i).transpose();
    cb += w * B.row(i).transpose();
    total += w;
  }
  if (total > 0) {
    ca /= total;
    cb /= total;
  }
  if (a_centroid) *a_centroid = ca;
  if (b_centroid) *b_centroid = cb;
  return best_rotation(A, B, ca, cb, weights);
}

}  // namespace bsc

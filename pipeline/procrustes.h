#pragma once
// Orthogonal Procrustes (Kabsch): the rotation that best carries one point set onto
// another. Unlike joint positions alone, it recovers a bone's twist about its own axis.
#include <Eigen/Core>

namespace bsc {

// Proper rotation R minimising sum_i w_i |R (a_i - a_pivot) - (b_i - b_pivot)|^2.
// A, B: n x 3 rows in correspondence; weights may be empty (all ones). Degenerate input
// (fewer than 3 points in general position) gives the closest rotation the data allows,
// falling back to the identity when there is no information.
Eigen::Matrix3d best_rotation(const Eigen::Matrix<double, Eigen::Dynamic, 3>& A,
                              const Eigen::Matrix<double, Eigen::Dynamic, 3>& B,
                              const Eigen::Vector3d& a_pivot, const Eigen::Vector3d& b_pivot,
                              const Eigen::VectorXd& weights = {});

// Same with the weighted centroids as pivots; also returns them.
Eigen::Matrix3d best_rotation_about_centroids(const Eigen::Matrix<double, Eigen::Dynamic, 3>& A,
                                              const Eigen::Matrix<double, Eigen::Dynamic, 3>& B,
                                              const Eigen::VectorXd& weights, Eigen::Vector3d* a_centroid,
                                              Eigen::Vector3d* b_centroid);

// Rotation closest to a 3x3 cross-covariance H = sum w (a)(b)^T: R = V diag(1,1,det) U^T.
Eigen::Matrix3d rotation_from_covariance(const Eigen::Matrix3d& H);

}  // namespace bsc

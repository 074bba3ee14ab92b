#pragma once
// Non-negative least squares for the small per-vertex weight fits of the rig.
#include <Eigen/Core>

namespace bsc {

// min |A x - b|^2 subject to x >= 0 (Lawson-Hanson active set). Meant for few columns
// (a vertex's candidate bones, up to ~10): it forms the normal equations.
Eigen::VectorXd nnls(const Eigen::MatrixXd& A, const Eigen::VectorXd& b);

}  // namespace bsc

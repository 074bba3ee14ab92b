#pragma once
// Gradients of scalar fields on a point set, and the orientation-aware feature built on them
// (the point-set counterpart of gradient.h's signed_gradient_angle).
//
// Per point, the gradient is the least-squares fit of a linear function in its tangent
// plane to the field's differences towards its one-ring neighbours (projected on the
// plane); exact for fields linear on a plane, first order on curved surfaces. Points with
// fewer than 3 usable ring neighbours (or a degenerate ring) fit to their k nearest
// neighbours instead. As a sparse operator it serves any number of fields at once.
#include <Eigen/Sparse>

#include "one_rings.h"
#include "point_cloud.h"

namespace bsc {

// 3n x n: rows 3i .. 3i + 2 give grad u at point i (a tangent vector in 3D).
Eigen::SparseMatrix<double> point_cloud_gradient_operator(const PointCloud& cloud,
                                                          const OneRings& rings);

// n x 3 gradients of u from that operator.
Eigen::Matrix<double, Eigen::Dynamic, 3> point_cloud_gradients(const Eigen::SparseMatrix<double>& G,
                                                               const Eigen::VectorXd& u);

// sin of the signed angle from grad u to grad v about the normal,
// n . (grad u x grad v) / (|grad u| |grad v|), per point (0 where a gradient vanishes).
Eigen::VectorXd signed_gradient_angle_of_point_gradients(
    const Normals& N, const Eigen::Matrix<double, Eigen::Dynamic, 3>& gu,
    const Eigen::Matrix<double, Eigen::Dynamic, 3>& gv);
Eigen::VectorXd point_cloud_signed_gradient_angle(const PointCloud& cloud,
                                                  const Eigen::SparseMatrix<double>& G,
                                                  const Eigen::VectorXd& u,
                                                  const Eigen::VectorXd& v);

}  // namespace bsc

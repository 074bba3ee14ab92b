#pragma once
// Gradients of piecewise-linear scalar fields on a triangle mesh.
#include "mesh.h"

namespace bsc {

// Per-face gradient (m x 3) of the field u given at vertices.
Eigen::Matrix<double, Eigen::Dynamic, 3> face_gradients(const Vertices& V, const Faces& F, const Eigen::VectorXd& u);

// Area-weighted average of the incident faces' gradients at each vertex (n x 3).
Eigen::Matrix<double, Eigen::Dynamic, 3> vertex_gradients(const Vertices& V, const Faces& F, const Eigen::VectorXd& u);

// Orientation-aware feature of two fields: sin of the signed angle from grad u to grad v
// about the outward normal, n . (grad u x grad v) / (|grad u| |grad v|), per vertex.
// Invariant under orientation-preserving isometries, negated by a reflection: what lets
// a map tell a person's left from right, which distances alone cannot.
Eigen::VectorXd signed_gradient_angle(const Vertices& V, const Faces& F, const Eigen::VectorXd& u,
                                      const Eigen::VectorXd& v);
// The same from precomputed face gradients (face_gradients) of u and v.
Eigen::VectorXd signed_gradient_angle_of_gradients(const Vertices& V, const Faces& F,
                                                   const Eigen::Matrix<double, Eigen::Dynamic, 3>& gu,
                                                   const Eigen::Matrix<double, Eigen::Dynamic, 3>& gv);

}  // namespace bsc

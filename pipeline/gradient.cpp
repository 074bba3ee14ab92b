#include "gradient.h"

#include <Eigen/Geometry>

namespace bsc {

Eigen::Matrix<double, Eigen::Dynamic, 3> face_gradients(const Vertices& V, const Faces& F, const Eigen::VectorXd& u) {
  Eigen::Matrix<double, Eigen::Dynamic, 3> G(F.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    const Eigen::Vector3d n = (b - a).cross(c - a);  // |n| = 2 area
    const double n2 = n.squaredNorm();
    if (n2 <= 0) {
      G.row(f).setZero();
      continue;
    }
    // grad u = sum_i u_i (n x e_i) / |n|^2 with e_i the edge opposite corner i.
    const Eigen::Vector3d g = (u[F(f, 0)] * n.cross(c - b) + u[F(f, 1)] * n.cross(a - c) + u[F(f, 2)] * n.cross(b - a)) / n2;
    G.row(f) = g.transpose();
  }
  return G;
}

Eigen::Matrix<double, Eigen::Dynamic, 3> vertex_gradients(const Vertices& V, const Faces& F, const Eigen::VectorXd& u) {
  const auto G = face_gradients(V, F, u);
  Eigen::Matrix<double, Eigen::Dynamic, 3> out = Eigen::Matrix<double, Eigen::Dynamic, 3>::Zero(V.rows(), 3);
  Eigen::VectorXd weight = Eigen::VectorXd::Zero(V.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    const double area = 0.5 * (b - a).cross(c - a).norm();
    for (int k = 0; k < 3; ++k) {
      out.row(F(f, k)) += area * G.row(f);
      weight[F(f, k)] += area;
    }
  }
  for (Eigen::Index i = 0; i < out.rows(); ++i)
    if (weight[i] > 0) out.row(i) /= weight[i];
  return out;
}

Eigen::VectorXd signed_gradient_angle(const Vertices& V, const Faces& F, const Eigen::VectorXd& u,
                                      const Eigen::VectorXd& v) {
  return signed_gradient_angle_of_gradients(V, F, face_gradients(V, F, u), face_gradients(V, F, v));
}

Eigen::VectorXd signed_gradient_angle_of_gradients(const Vertices& V, const Faces& F,
                                                   const Eigen::Matrix<double, Eigen::Dynamic, 3>& gu,
                                                   const Eigen::Matrix<double, Eigen::Dynamic, 3>& gv) {
  // Per face, then averaged at vertices: the face normal is exact there.
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(V.rows()), weight = Eigen::VectorXd::Zero(V.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    const Eigen::Vector3d n = (b - a).cross(c - a);
    const double len = n.norm();
    const double nu = gu.row(f).norm(), nv = gv.row(f).norm();
    if (len <= 0 || nu <= 0 || nv <= 0) continue;
    const double s = (n / len).dot(Eigen::Vector3d(gu.row(f).transpose()).cross(Eigen::Vector3d(gv.row(f).transpose()))) / (nu * nv);
    const double area = 0.5 * len;
    for (int k = 0; k < 3; ++k) {
      sum[F(f, k)] += area * s;
      weight[F(f, k)] += area;
    }
  }
  for (Eigen::Index i = 0; i < sum.size(); ++i) sum[i] = weight[i] > 0 ? sum[i] / weight[i] : 0.0;
  return sum;
}

}  // namespace bsc

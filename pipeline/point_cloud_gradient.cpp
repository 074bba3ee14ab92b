#include "point_cloud_gradient.h"

#include <Eigen/Geometry>
#include <cmath>
#include <vector>

namespace bsc {
namespace {

// Least-squares gradient weights of point i towards `neighbors`: coefficient c_j (3D) per
// neighbour, grad u ~ sum_j c_j (u_j - u_i). False when the neighbours do not span the plane.
bool fit_gradient(const PointCloud& cloud, int i, const int* neighbors, int count,
                  std::vector<Eigen::Vector3d>& coefficients) {
  const Eigen::Vector3d n = cloud.normals.row(i).transpose();
  if (count < 2 || !(n.squaredNorm() > 0)) return false;
  Eigen::Vector3d u, v;
  tangent_frame(n, u, v);
  const Eigen::Vector3d c = cloud.P.row(i).transpose();
  std::vector<Eigen::Vector2d> t(count);
  Eigen::Matrix2d AtA = Eigen::Matrix2d::Zero();
  double scale = 0;
  for (int a = 0; a < count; ++a) {
    const Eigen::Vector3d d = cloud.P.row(neighbors[a]).transpose() - c;
    t[a] = {d.dot(u), d.dot(v)};
    AtA += t[a] * t[a].transpose();
    scale += t[a].squaredNorm();
  }
  // Both principal spreads of the projected neighbours must be a fair share of the total.
  if (!(AtA.determinant() > 1e-4 * scale * scale)) return false;
  const Eigen::Matrix2d inverse = AtA.inverse();
  coefficients.resize(count);
  for (int a = 0; a < count; ++a) {
    const Eigen::Vector2d g = inverse * t[a];
    coefficients[a] = g.x() * u + g.y() * v;
  }
  return true;
}

}  // namespace

Eigen::SparseMatrix<double> point_cloud_gradient_operator(const PointCloud& cloud,
                                                          const OneRings& rings) {
  const int n = cloud.num_points();
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(static_cast<size_t>(n) * 3 * 8);
  std::vector<Eigen::Vector3d> c;
  for (int i = 0; i < n; ++i) {
    const int* nb = rings.ring(i);
    int count = rings.size(i);
    if (count < 3 || !fit_gradient(cloud, i, nb, count, c)) {
      nb = cloud.knn.of(i);
      count = cloud.knn.k;
      if (!fit_gradient(cloud, i, nb, count, c)) continue;  // a zero gradient
    }
    Eigen::Vector3d self = Eigen::Vector3d::Zero();
    for (int a = 0; a < count; ++a) {
      for (int d = 0; d < 3; ++d) triplets.emplace_back(3 * i + d, nb[a], c[a][d]);
      self -= c[a];
    }
    for (int d = 0; d < 3; ++d) triplets.emplace_back(3 * i + d, i, self[d]);
  }
  Eigen::SparseMatrix<double> G(3 * n, n);
  G.setFromTriplets(triplets.begin(), triplets.end());
  return G;
}

Eigen::Matrix<double, Eigen::Dynamic, 3> point_cloud_gradients(const Eigen::SparseMatrix<double>& G,
                                                               const Eigen::VectorXd& u) {
  const Eigen::VectorXd g = G * u;
  Eigen::Matrix<double, Eigen::Dynamic, 3> out(G.rows() / 3, 3);
  for (Eigen::Index i = 0; i < out.rows(); ++i) out.row(i) << g[3 * i], g[3 * i + 1], g[3 * i + 2];
  return out;
}

Eigen::VectorXd signed_gradient_angle_of_point_gradients(
    const Normals& N, const Eigen::Matrix<double, Eigen::Dynamic, 3>& gu,
    const Eigen::Matrix<double, Eigen::Dynamic, 3>& gv) {
  Eigen::VectorXd s = Eigen::VectorXd::Zero(N.rows());
  for (Eigen::Index i = 0; i < N.rows(); ++i) {
    const Eigen::Vector3d a = gu.row(i).transpose(), b = gv.row(i).transpose();
    const double na = a.norm(), nb = b.norm();
    if (na > 0 && nb > 0) s[i] = N.row(i).dot(a.cross(b).transpose()) / (na * nb);
  }
  return s;
}

Eigen::VectorXd point_cloud_signed_gradient_angle(const PointCloud& cloud,
                                                  const Eigen::SparseMatrix<double>& G,
                                                  const Eigen::VectorXd& u,
                                                  const Eigen::VectorXd& v) {
  return signed_gradient_angle_of_point_gradients(cloud.normals, point_cloud_gradients(G, u),
                                                  point_cloud_gradients(G, v));
}

}  // namespace bsc

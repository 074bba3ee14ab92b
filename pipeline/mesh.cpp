#include "mesh.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

namespace bsc {

BoundingBox bounding_box(const Vertices& V) {
  BoundingBox box;
  if (V.rows() == 0) return box;
  box.min = V.colwise().minCoeff().transpose();
  box.max = V.colwise().maxCoeff().transpose();
  return box;
}

double rms_radius(const Vertices& V) {
  if (V.rows() == 0) return 0.0;
  const Eigen::RowVector3d centroid = V.colwise().mean();
  return std::sqrt((V.rowwise() - centroid).squaredNorm() / static_cast<double>(V.rows()));
}

double principal_box_diagonal(const Vertices& V) {
  if (V.rows() == 0) return 0.0;
  const Eigen::RowVector3d centroid = V.colwise().mean();
  const Eigen::MatrixXd X = V.rowwise() - centroid;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(X.transpose() * X);
  const Eigen::MatrixXd along = X * eig.eigenvectors();  // coordinates on the axes
  return (along.colwise().maxCoeff() - along.colwise().minCoeff()).norm();
}

Eigen::VectorXd face_areas(const Vertices& V, const Faces& F) {
  Eigen::VectorXd areas(F.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    areas[f] = 0.5 * (b - a).cross(c - a).norm();
  }
  return areas;
}

double surface_area(const Vertices& V, const Faces& F) { return face_areas(V, F).sum(); }

Eigen::Matrix<double, Eigen::Dynamic, 3> face_normals(const Vertices& V, const Faces& F) {
  Eigen::Matrix<double, Eigen::Dynamic, 3> N(F.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    Eigen::Vector3d n = (b - a).cross(c - a);
    const double len = n.norm();
    N.row(f) = len > 0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d::Zero();
  }
  return N;
}

Eigen::Matrix<double, Eigen::Dynamic, 3> vertex_normals(const Vertices& V, const Faces& F) {
  Eigen::Matrix<double, Eigen::Dynamic, 3> N = Eigen::Matrix<double, Eigen::Dynamic, 3>::Zero(V.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    const Eigen::Vector3d n = (b - a).cross(c - a);  // length = 2 * area: area weighting
    for (int k = 0; k < 3; ++k) N.row(F(f, k)) += n.transpose();
  }
  for (Eigen::Index v = 0; v < N.rows(); ++v) {
    const double len = N.row(v).norm();
    if (len > 0) N.row(v) /= len;
  }
  return N;
}

double signed_volume(const Vertices& V, const Faces& F) {
  double volume = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    volume += a.dot(b.cross(c));
  }
  return volume / 6.0;
}

}  // namespace bsc

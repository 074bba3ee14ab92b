#pragma once
// The pipeline's triangle mesh: flat Eigen arrays, libigl style.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace bsc {

using Vertices = Eigen::Matrix<double, Eigen::Dynamic, 3>;  // n x 3 positions
using Faces = Eigen::Matrix<int, Eigen::Dynamic, 3>;        // m x 3 vertex indices, 0-based

struct Mesh {
  Vertices V;
  Faces F;  // empty for a point set
  int num_vertices() const { return static_cast<int>(V.rows()); }
  int num_faces() const { return static_cast<int>(F.rows()); }
  bool is_point_set() const { return F.rows() == 0; }
};

struct BoundingBox {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
  Eigen::Vector3d extent() const { return max - min; }
  double diagonal() const { return (max - min).norm(); }
};

BoundingBox bounding_box(const Vertices& V);
// Root-mean-square distance of the points from their centroid: a size that depends neither
// on where the points are nor, unlike the bounding box's diagonal, on how they are turned.
double rms_radius(const Vertices& V);
// Diagonal of the points' box along their principal axes (the eigenvectors of their
// covariance): about the bounding box's diagonal for a body standing along the axes, but
// the same however the body is turned. The length scale of the method's tolerances.
double principal_box_diagonal(const Vertices& V);
Eigen::VectorXd face_areas(const Vertices& V, const Faces& F);
double surface_area(const Vertices& V, const Faces& F);
// Unit face normals (zero for degenerate faces).
Eigen::Matrix<double, Eigen::Dynamic, 3> face_normals(const Vertices& V, const Faces& F);
// Area-weighted unit vertex normals.
Eigen::Matrix<double, Eigen::Dynamic, 3> vertex_normals(const Vertices& V, const Faces& F);
// Signed volume enclosed by a closed, outward-oriented surface (negative if inward).
double signed_volume(const Vertices& V, const Faces& F);

}  // namespace bsc

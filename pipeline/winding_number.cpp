#include "winding_number.h"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <vector>

#include "parallel.h"

namespace bsc {
namespace {

// Triangle corners laid out contiguously: the inner loop streams through them.
struct FlatTriangles {
  std::vector<double> xyz;  // 9 per face
};

FlatTriangles flatten(const Vertices& V, const Faces& F) {
  FlatTriangles t;
  t.xyz.resize(static_cast<size_t>(F.rows()) * 9);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      for (int d = 0; d < 3; ++d) t.xyz[f * 9 + k * 3 + d] = V(F(f, k), d);
  return t;
}

double winding_number_flat(const FlatTriangles& t, const Eigen::Vector3d& p) {
  double sum = 0;
  const size_t m = t.xyz.size() / 9;
  const double* x = t.xyz.data();
  for (size_t f = 0; f < m; ++f, x += 9) {
    const double ax = x[0] - p.x(), ay = x[1] - p.y(), az = x[2] - p.z();
    const double bx = x[3] - p.x(), by = x[4] - p.y(), bz = x[5] - p.z();
    const double cx = x[6] - p.x(), cy = x[7] - p.y(), cz = x[8] - p.z();
    const double la = std::sqrt(ax * ax + ay * ay + az * az);
    const double lb = std::sqrt(bx * bx + by * by + bz * bz);
    const double lc = std::sqrt(cx * cx + cy * cy + cz * cz);
    const double det = ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx);
    const double ab = ax * bx + ay * by + az * bz, ac = ax * cx + ay * cy + az * cz,
                 bc = bx * cx + by * cy + bz * cz;
    const double den = la * lb * lc + ab * lc + ac * lb + bc * la;
    sum += std::atan2(det, den);
  }
  // atan2 gives half the solid angle: w = sum(2 * half) / (4 pi).
  return sum / (2.0 * std::numbers::pi);
}

}  // namespace

double solid_angle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                   const Eigen::Vector3d& c) {
  const Eigen::Vector3d x = a - p, y = b - p, z = c - p;
  const double lx = x.norm(), ly = y.norm(), lz = z.norm();
  const double det = x.dot(y.cross(z));
  const double den = lx * ly * lz + x.dot(y) * lz + x.dot(z) * ly + y.dot(z) * lx;
  return 2.0 * std::atan2(det, den);
}

double winding_number(const Vertices& V, const Faces& F, const Eigen::Vector3d& point) {
  return winding_number_flat(flatten(V, F), point);
}

Eigen::VectorXd winding_numbers(const Vertices& V, const Faces& F, const Vertices& points,
                                int threads) {
  const FlatTriangles t = flatten(V, F);
  Eigen::VectorXd w(points.rows());
  parallel_for(static_cast<int>(points.rows()), threads,
               [&](int i) { w[i] = winding_number_flat(t, points.row(i).transpose()); });
  return w;
}

}  // namespace bsc

#include "triangle_bvh.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <limits>
#include <numeric>

namespace bsc {
namespace {

// Slab test of the segment a + t d, t in [0, 1], against a box.
bool segment_box(const Eigen::Vector3d& a, const Eigen::Vector3d& d, const Eigen::Vector3d& lo,
                 const Eigen::Vector3d& hi) {
  double t0 = 0, t1 = 1;
  for (int k = 0; k < 3; ++k) {
    if (d[k] == 0) {
      if (a[k] < lo[k] || a[k] > hi[k]) return false;
      continue;
    }
    double u = (lo[k] - a[k]) / d[k], v = (hi[k] - a[k]) / d[k];
    if (u > v) std::swap(u, v);
    t0 = std::max(t0, u);
    t1 = std::min(t1, v);
    if (t0 > t1) return false;
  }
  return true;
}

// Moller-Trumbore, restricted to the open segment.
bool segment_triangle(const Eigen::Vector3d& a, const Eigen::Vector3d& d, const Eigen::Vector3d& p0,
                      const Eigen::Vector3d& p1, const Eigen::Vector3d& p2) {
  const Eigen::Vector3d e1 = p1 - p0, e2 = p2 - p0;
  const Eigen::Vector3d q = d.cross(e2);
  const double det = e1.dot(q);
  if (std::abs(det) < 1e-300) return false;
  const double inv = 1.0 / det;
  const Eigen::Vector3d s = a - p0;
  const double u = s.dot(q) * inv;
  if (u < 0 || u > 1) return false;
  const Eigen::Vector3d r = s.cross(e1);
  const double v = d.dot(r) * inv;
  if (v < 0 || u + v > 1) return false;
  const double t = e2.dot(r) * inv;
  return t > 1e-9 && t < 1 - 1e-9;
}

}  // namespace

TriangleBvh::TriangleBvh(const Vertices& V, const Faces& F) : V_(V), F_(F) {
  const int m = static_cast<int>(F.rows());
  order_.resize(m);
  std::iota(order_.begin(), order_.end(), 0);
  centroid_.resize(m);
  for (int f = 0; f < m; ++f)
    centroid_[f] = (V.row(F(f, 0)) + V.row(F(f, 1)) + V.row(F(f, 2))).transpose() / 3.0;
  nodes_.reserve(2 * static_cast<size_t>(m) / 4 + 2);
  if (m > 0) build(0, m);
}

int TriangleBvh::build(int first, int count) {
  Node node;
  node.lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  node.hi = -node.lo;
  for (int i = first; i < first + count; ++i)
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d p = V_.row(F_(order_[i], k)).transpose();
      node.lo = node.lo.cwiseMin(p);
      node.hi = node.hi.cwiseMax(p);
    }
  const int index = static_cast<int>(nodes_.size());
  nodes_.push_back(node);
  if (count <= 4) {
    nodes_[index].first = first;
    nodes_[index].count = count;
    return index;
  }
  int axis = 0;
  (node.hi - node.lo).maxCoeff(&axis);
  const int half = count / 2;
  std::nth_element(order_.begin() + first, order_.begin() + first + half, order_.begin() + first + count,
                   [&](int x, int y) { return centroid_[x][axis] < centroid_[y][axis]; });
  const int left = build(first, half);
  const int right = build(first + half, count - half);
  nodes_[index].left = left;
  nodes_[index].right = right;
  return index;
}

bool TriangleBvh::segment_hits(const Eigen::Vector3d& a, const Eigen::Vector3d& b, int ignore_vertex) const {
  if (nodes_.empty()) return false;
  const Eigen::Vector3d d = b - a;
  int stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (!segment_box(a, d, node.lo, node.hi)) continue;
    if (node.left < 0) {
      for (int i = node.first; i < node.first + node.count; ++i) {
        const int f = order_[i];
        if (F_(f, 0) == ignore_vertex || F_(f, 1) == ignore_vertex || F_(f, 2) == ignore_vertex) continue;
        if (segment_triangle(a, d, V_.row(F_(f, 0)).transpose(), V_.row(F_(f, 1)).transpose(),
                             V_.row(F_(f, 2)).transpose()))
          return true;
      }
      continue;
    }
    stack[top++] = node.left;
    stack[top++] = node.right;
  }
  return false;
}

}  // namespace bsc

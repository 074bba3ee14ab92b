#include "winding_number.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <numeric>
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

// Sum of half solid angles (atan2 of the Van Oosterom-Strackee terms) of m flat triangles.
double half_solid_angles(const double* x, size_t m, const Eigen::Vector3d& p) {
  double sum = 0;
  for (size_t f = 0; f < m; ++f, x += 9) {
    const double ax = x[0] - p.x(), ay = x[1] - p.y(), az = x[2] - p.z();
    const double bx = x[3] - p.x(), by = x[4] - p.y(), bz = x[5] - p.z();
    const double cx = x[6] - p.x(), cy = x[7] - p.y(), cz = x[8] - p.z();
    const double la = std::sqrt(ax * ax + ay * ay + az * az);
    const double lb = std::sqrt(bx * bx + by * by + bz * bz);
    const double lc = std::sqrt(cx * cx + cy * cy + cz * cz);
    const double det =
        ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx);
    const double ab = ax * bx + ay * by + az * bz, ac = ax * cx + ay * cy + az * cz,
                 bc = bx * cx + by * cy + bz * cz;
    const double den = la * lb * lc + ab * lc + ac * lb + bc * la;
    sum += std::atan2(det, den);
  }
  return sum;
}

double winding_number_flat(const FlatTriangles& t, const Eigen::Vector3d& p) {
  // atan2 gives half the solid angle: w = sum(2 * half) / (4 pi).
  return half_solid_angles(t.xyz.data(), t.xyz.size() / 9, p) / (2.0 * std::numbers::pi);
}

// Directed edges with opposite pairs cancelled: what is left is the boundary of the
// triangles the edges came from (with multiplicity, so soups and odd orientations work).
std::vector<std::pair<int, int>> cancel_opposite(const std::vector<std::pair<int, int>>& edges) {
  // Key: the undirected edge, with the direction in the lowest bit.
  std::vector<uint64_t> keys;
  keys.reserve(edges.size());
  for (const auto& [a, b] : edges)
    if (a != b)
      keys.push_back(
          ((static_cast<uint64_t>(std::min(a, b)) << 32 | static_cast<uint32_t>(std::max(a, b)))
           << 1) |
          (a < b ? 0u : 1u));
  std::sort(keys.begin(), keys.end());
  std::vector<std::pair<int, int>> out;
  for (size_t k = 0; k < keys.size();) {
    size_t end = k;
    int net = 0;
    for (; end < keys.size() && (keys[end] >> 1) == (keys[k] >> 1); ++end)
      net += (keys[end] & 1) ? -1 : 1;
    const int lo = static_cast<int>(keys[k] >> 33),
              hi = static_cast<int>((keys[k] >> 1) & 0xffffffffu);
    for (int r = 0; r < std::abs(net); ++r) out.emplace_back(net > 0 ? lo : hi, net > 0 ? hi : lo);
    k = end;
  }
  return out;
}

constexpr int kLeafTriangles = 8;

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

WindingNumberTree::WindingNumberTree(const Vertices& V, const Faces& F) {
  const int m = static_cast<int>(F.rows());
  std::vector<int> order(m);
  std::iota(order.begin(), order.end(), 0);
  face_lo_.resize(m);
  face_hi_.resize(m);
  centroid_.resize(m);
  for (int f = 0; f < m; ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)).transpose(), b = V.row(F(f, 1)).transpose(),
                          c = V.row(F(f, 2)).transpose();
    face_lo_[f] = a.cwiseMin(b).cwiseMin(c);
    face_hi_[f] = a.cwiseMax(b).cwiseMax(c);
    centroid_[f] = (a + b + c) / 3.0;
  }
  nodes_.reserve(2 * static_cast<size_t>(m) / kLeafTriangles + 2);
  if (m > 0) build(V, F, order, 0, m);
  face_lo_ = {};
  face_hi_ = {};
  centroid_ = {};
  triangles_.resize(static_cast<size_t>(m) * 9);
  for (int k = 0; k < m; ++k)
    for (int c = 0; c < 3; ++c)
      for (int d = 0; d < 3; ++d) triangles_[k * 9 + c * 3 + d] = V(F(order[k], c), d);
}

std::vector<std::pair<int, int>> WindingNumberTree::build(const Vertices& V, const Faces& F,
                                                          std::vector<int>& order, int first,
                                                          int count) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo, clo = lo, chi = hi;
  for (int k = first; k < first + count; ++k) {
    const int f = order[k];
    lo = lo.cwiseMin(face_lo_[f]);
    hi = hi.cwiseMax(face_hi_[f]);
    clo = clo.cwiseMin(centroid_[f]);
    chi = chi.cwiseMax(centroid_[f]);
  }
  nodes_[index].lo = lo;
  nodes_[index].hi = hi;
  nodes_[index].first = first;
  nodes_[index].count = count;
  std::vector<std::pair<int, int>> boundary;
  if (count <= kLeafTriangles) {
    for (int k = first; k < first + count; ++k)
      for (int c = 0; c < 3; ++c) boundary.emplace_back(F(order[k], c), F(order[k], (c + 1) % 3));
  } else {
    // Median split of the centroids along the box's longest side.
    int axis = 0;
    (chi - clo).maxCoeff(&axis);
    const int half = count / 2;
    std::nth_element(order.begin() + first, order.begin() + first + half,
                     order.begin() + first + count,
                     [&](int a, int b) { return centroid_[a][axis] < centroid_[b][axis]; });
    auto left = build(V, F, order, first, half);
    nodes_[index].left = index + 1;
    nodes_[index].right = static_cast<int>(nodes_.size());
    auto right = build(V, F, order, first + half, count - half);
    boundary = std::move(left);
    boundary.insert(boundary.end(), right.begin(), right.end());
  }
  boundary = cancel_opposite(boundary);
  // The fan pays off when it has fewer triangles than the cluster.
  if (boundary.size() < static_cast<size_t>(count)) {
    Node& node = nodes_[index];
    node.use_fan = true;
    node.fan_first = static_cast<int>(fans_.size() / 9);
    if (!boundary.empty()) {
      const int apex = boundary.front().first;
      for (const auto& [a, b] : boundary) {
        if (a == apex || b == apex) continue;
        for (int v : {apex, a, b})
          for (int d = 0; d < 3; ++d) fans_.push_back(V(v, d));
      }
    }
    node.fan_count = static_cast<int>(fans_.size() / 9) - node.fan_first;
  }
  return boundary;
}

double WindingNumberTree::operator()(const Eigen::Vector3d& p) const {
  if (nodes_.empty()) return 0.0;
  double sum = 0;
  int stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    const bool outside = (p.array() < node.lo.array()).any() || (p.array() > node.hi.array()).any();
    if (outside && node.use_fan) {
      sum += half_solid_angles(fans_.data() + 9 * static_cast<size_t>(node.fan_first),
                               node.fan_count, p);
    } else if (node.left < 0 || top + 2 > 128) {
      sum +=
          half_solid_angles(triangles_.data() + 9 * static_cast<size_t>(node.first), node.count, p);
    } else {
      stack[top++] = node.left;
      stack[top++] = node.right;
    }
  }
  return sum / (2.0 * std::numbers::pi);
}

Eigen::VectorXd WindingNumberTree::operator()(const Vertices& points, int threads) const {
  Eigen::VectorXd w(points.rows());
  parallel_for(static_cast<int>(points.rows()), threads,
               [&](int i) { w[i] = (*this)(Eigen::Vector3d(points.row(i).transpose())); });
  return w;
}

}  // namespace bsc

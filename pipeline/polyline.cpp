#include "polyline.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace bsc {

double point_segment_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                              const Eigen::Vector3d& b, double* t) {
  const Eigen::Vector3d d = b - a;
  const double dd = d.squaredNorm();
  const double u = dd > 0 ? std::clamp((p - a).dot(d) / dd, 0.0, 1.0) : 0.0;
  if (t) *t = u;
  return (p - (a + u * d)).norm();
}

void Polyline::update() {
  arclength.assign(points.size(), 0.0);
  for (size_t k = 1; k < points.size(); ++k)
    arclength[k] = arclength[k - 1] + (points[k] - points[k - 1]).norm();
}

Eigen::Vector3d Polyline::at(double s) const {
  if (points.empty()) return Eigen::Vector3d::Zero();
  if (points.size() == 1 || s <= 0) return points.front();
  if (s >= length()) return points.back();
  const auto it = std::upper_bound(arclength.begin(), arclength.end(), s);
  const size_t k = static_cast<size_t>(it - arclength.begin()) - 1;
  const double span = arclength[k + 1] - arclength[k];
  const double u = span > 0 ? (s - arclength[k]) / span : 0.0;
  return points[k] + u * (points[k + 1] - points[k]);
}

double Polyline::project(const Eigen::Vector3d& p, int first, int last, double* distance) const {
  const int segments = static_cast<int>(points.size()) - 1;
  if (segments < 1) {
    if (distance) *distance = points.empty() ? 0.0 : (p - points.front()).norm();
    return 0.0;
  }
  first = std::clamp(first, 0, segments - 1);
  last = std::clamp(last, first + 1, segments);
  double best = std::numeric_limits<double>::infinity(), best_s = 0;
  for (int k = first; k < last; ++k) {
    double t = 0;
    const double d = point_segment_distance(p, points[k], points[k + 1], &t);
    if (d < best) {
      best = d;
      best_s = arclength[k] + t * (arclength[k + 1] - arclength[k]);
    }
  }
  if (distance) *distance = best;
  return best_s;
}

double Polyline::bend(double s, double h) const {
  const double lo = std::max(0.0, s - h), hi = std::min(length(), s + h);
  if (hi - lo <= 0) return 0.0;
  return point_segment_distance(at(s), at(lo), at(hi));
}

std::vector<int> douglas_peucker(const std::vector<Eigen::Vector3d>& points, double tolerance) {
  const int n = static_cast<int>(points.size());
  if (n <= 2) {
    std::vector<int> all(n);
    for (int i = 0; i < n; ++i) all[i] = i;
    return all;
  }
  std::vector<char> keep(n, 0);
  keep[0] = keep[n - 1] = 1;
  std::vector<std::pair<int, int>> stack = {{0, n - 1}};
  while (!stack.empty()) {
    const auto [a, b] = stack.back();
    stack.pop_back();
    double worst = -1;
    int at = -1;
    for (int k = a + 1; k < b; ++k) {
      const double d = point_segment_distance(points[k], points[a], points[b]);
      if (d > worst) {
        worst = d;
        at = k;
      }
    }
    if (at >= 0 && worst > tolerance) {
      keep[at] = 1;
      stack.push_back({a, at});
      stack.push_back({at, b});
    }
  }
  std::vector<int> kept;
  for (int i = 0; i < n; ++i)
    if (keep[i]) kept.push_back(i);
  return kept;
}

}  // namespace bsc

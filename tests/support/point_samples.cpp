#include "point_samples.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <random>

namespace bsc::test {

Vertices random_sphere_points(int n, unsigned seed, double radius) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  Vertices P(n, 3);
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d p(g(rng), g(rng), g(rng));
    while (p.norm() < 1e-6) p = Eigen::Vector3d(g(rng), g(rng), g(rng));
    P.row(i) = radius * p.normalized().transpose();
  }
  return P;
}

Vertices fibonacci_sphere_points(int n, double radius) {
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  Vertices P(n, 3);
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / n;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    P.row(i) << radius * r * std::cos(golden * i), radius * r * std::sin(golden * i), radius * z;
  }
  return P;
}

Vertices random_plane_points(int n, unsigned seed, double size) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, size);
  Vertices P(n, 3);
  for (int i = 0; i < n; ++i) P.row(i) << u(rng), u(rng), 0.0;
  return P;
}

Vertices shuffled_subset(const Vertices& V, int keep, unsigned seed, std::vector<int>& order) {
  order.resize(V.rows());
  std::iota(order.begin(), order.end(), 0);
  std::mt19937 rng(seed);
  std::shuffle(order.begin(), order.end(), rng);
  order.resize(std::min<size_t>(order.size(), keep));
  Vertices out(order.size(), 3);
  for (size_t i = 0; i < order.size(); ++i) out.row(i) = V.row(order[i]);
  return out;
}

}  // namespace bsc::test

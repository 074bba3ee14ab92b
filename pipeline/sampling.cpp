#include "sampling.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "geodesics.h"
#include "parallel.h"

namespace bsc {
namespace {

int argmax(const Eigen::VectorXd& d) {
  // Unreachable vertices (infinite distance) cannot be sampled from a connected start.
  int best = -1;
  double best_value = -1;
  for (Eigen::Index i = 0; i < d.size(); ++i)
    if (std::isfinite(d[i]) && d[i] > best_value) {
      best_value = d[i];
      best = static_cast<int>(i);
    }
  return best;
}

void check_seed(int seed, int n) {
  if (seed < -1 || seed >= n)
    throw std::invalid_argument("farthest_point_sampling: seed vertex " + std::to_string(seed) +
                                " is out of range (" + std::to_string(n) + " vertices)");
}

}  // namespace

FarthestPointSampling farthest_point_sampling(const FastMarching& fmm, int count, int seed,
                                              const CancelToken* cancel) {
  const int n = fmm.num_vertices();
  check_seed(seed, n);
  FarthestPointSampling out;
  const double inf = std::numeric_limits<double>::infinity();
  out.distance = Eigen::VectorXd::Constant(n, inf);
  out.nearest.assign(n, -1);
  if (n == 0 || count <= 0) return out;
  if (seed < 0) seed = std::max(0, argmax(fmm.distance({0})));
  int next = seed;
  double radius = inf;
  while (static_cast<int>(out.samples.size()) < count && next >= 0) {
    if (cancel) cancel->throw_if_cancelled();
    const int label = static_cast<int>(out.samples.size());
    out.samples.push_back(next);
    out.radius.push_back(radius);
    fmm.lower_distance({next}, out.distance, &out.nearest, label);
    next = argmax(out.distance);
    if (next < 0 || !(out.distance[next] > 0)) break;  // every reachable vertex is a sample
    radius = out.distance[next];
  }
  return out;
}

FarthestPointSampling farthest_point_sampling(const Vertices& V, const Faces& F, int count,
                                              const FarthestPointOptions& options,
                                              const CancelToken* cancel) {
  const int n = static_cast<int>(V.rows());
  check_seed(options.seed, n);
  if (options.distance == SamplingDistance::Geodesic)
    return farthest_point_sampling(FastMarching(V, F), count, options.seed, cancel);

  FarthestPointSampling out;
  out.distance = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::infinity());
  out.nearest.assign(n, -1);
  if (n == 0 || count <= 0) return out;
  int next = options.seed;
  if (next < 0) next = std::max(0, argmax((V.rowwise() - V.row(0)).rowwise().norm()));
  double radius = std::numeric_limits<double>::infinity();
  while (static_cast<int>(out.samples.size()) < std::min(count, n)) {
    if (cancel) cancel->throw_if_cancelled();
    const int label = static_cast<int>(out.samples.size());
    out.samples.push_back(next);
    out.radius.push_back(radius);
    const Eigen::RowVector3d p = V.row(next);
    for (int i = 0; i < n; ++i) {
      const double d = (V.row(i) - p).norm();
      if (d < out.distance[i]) {
        out.distance[i] = d;
        out.nearest[i] = label;
      }
    }
    next = argmax(out.distance);
    if (!(out.distance[next] > 0)) break;
    radius = out.distance[next];
  }
  return out;
}

}  // namespace bsc

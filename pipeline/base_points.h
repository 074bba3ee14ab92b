#pragma once
// Base points (paper 3.3): local maxima of a scalar summary of the scale-invariant heat
// kernel signature within a geodesic radius. On a person they land on the extremities
// (head, hands, feet) and maybe a few more salient points.
#include <vector>

#include "mesh.h"

namespace bsc {

class FastMarching;

struct BasePointOptions {
  // Suppression radius, relative to sqrt(surface area): no two base points closer.
  double radius = 0.25;
  int max_points = 8;
  // A maximum must reach this fraction of the range of the summary above its median:
  // only strong protrusions, whose counterparts exist in every pose (weaker bumps such
  // as a bent knee come and go with the pose and mislead the matching).
  double min_prominence = 0.5;
};

// Greedy non-maximum suppression: the highest vertex, then the highest outside its
// geodesic ball, and so on; returns vertices in decreasing summary order.
std::vector<int> local_maxima(const FastMarching& geodesics, const Eigen::VectorXd& summary, double radius,
                              int max_points, double min_prominence);

}  // namespace bsc

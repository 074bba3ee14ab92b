#include "correspondence_eval.h"

#include <algorithm>
#include <cmath>

#include "geodesics.h"

namespace bsc {

MapError geodesic_map_error(const FastMarching& fmm, double sqrt_area, const std::vector<int>& map,
                            const std::vector<int>& truth, int stride) {
  MapError e;
  stride = std::max(1, stride);
  for (size_t i = 0; i < map.size(); i += stride) {
    double d = 0;
    if (map[i] != truth[i]) {
      // Grow the search radius until the mapped vertex is reached.
      for (double radius = 0.05 * sqrt_area;; radius *= 4) {
        const bool last = radius > 8 * sqrt_area;
        const Eigen::VectorXd dist = fmm.distance({truth[i]}, last ? std::numeric_limits<double>::infinity() : radius);
        d = dist[map[i]];
        if (std::isfinite(d) || last) break;
      }
      if (!std::isfinite(d)) d = sqrt_area;  // another component: count as a full miss
    }
    e.per_vertex.push_back(d / sqrt_area);
  }
  const double n = static_cast<double>(e.per_vertex.size());
  for (double v : e.per_vertex) {
    e.mean += v / n;
    e.under_005 += (v <= 0.05) / n;
    e.under_010 += (v <= 0.10) / n;
    e.under_025 += (v <= 0.25) / n;
    e.max = std::max(e.max, v);
  }
  e.failed = e.mean > 0.10;
  return e;
}

}  // namespace bsc

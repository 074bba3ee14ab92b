#pragma once
// Correspondence error as in ../shared/docs/metrics.md: e_i = d_T(m(i), g(i)) / sqrt(area(T)),
// geodesic on the target, against a ground-truth map g (identity for sequences that share
// one connectivity). For evaluation only: the method never sees g.
#include <vector>

#include "mesh.h"

namespace bsc {

class FastMarching;

struct MapError {
  double mean = 0;
  double under_005 = 0, under_010 = 0, under_025 = 0;  // fractions of vertices
  double max = 0;
  bool failed = false;                                 // mean > 0.10 (a swap or limb mix-up)
  std::vector<double> per_vertex;                      // e_i per source vertex (evaluated ones)
};

// Every source vertex when `stride` is 1, else every stride-th. Each distance runs a fast
// marching from g(i) that stops once it has passed m(i), so good maps are cheap to score.
MapError geodesic_map_error(const FastMarching& target_geodesics, double target_sqrt_area, const std::vector<int>& map,
                            const std::vector<int>& truth, int stride = 1);

}  // namespace bsc

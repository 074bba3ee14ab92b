#pragma once
// Farthest-point sampling (Eldar et al. 1997; paper section 3.1): each new sample is the
// vertex farthest from all previous ones, so samples come out almost evenly spaced.
#include <vector>

#include "mesh.h"

namespace bsc {

class CancelToken;   // parallel.h
class FastMarching;  // geodesics.h

enum class SamplingDistance {
  Geodesic,   // fast marching on the surface, updated incrementally per sample
  Euclidean,  // straight-line distance in space
};

struct FarthestPointOptions {
  SamplingDistance distance = SamplingDistance::Geodesic;
  // First sample; -1 starts from the vertex farthest from vertex 0 (an extremity, so the
  // result does not depend on the file's vertex order as much as vertex 0 itself).
  int seed = -1;
};

struct FarthestPointSampling {
  std::vector<int> samples;    // vertex indices, in selection order
  Eigen::VectorXd distance;    // each vertex's distance to its nearest sample
  std::vector<int> nearest;    // each vertex's nearest sample (index into samples)
  std::vector<double> radius;  // radius[i]: the distance at which sample i was chosen
};

// `count` samples (clamped to the reachable vertex count). Throws std::invalid_argument for
// a bad seed. Polls `cancel` between samples when given.
FarthestPointSampling farthest_point_sampling(const Vertices& V, const Faces& F, int count,
                                              const FarthestPointOptions& options = {},
                                              const CancelToken* cancel = nullptr);
// The same with a prebuilt fast-marching structure (geodesic distance only).
FarthestPointSampling farthest_point_sampling(const FastMarching& fmm, int count, int seed,
                                              const CancelToken* cancel = nullptr);

}  // namespace bsc

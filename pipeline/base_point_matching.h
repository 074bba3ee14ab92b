#pragma once
// Matching source base points to target base points (paper 3.3): descriptor similarity
// plus preservation of the pairwise geodesic distances between base points (the poses
// are near-isometric). Returns the best few distinct hypotheses, because an intrinsic
// score cannot tell a person's left from right: the mirror of the best match scores
// about the same, and the orientation test (symmetry.h) decides between them.
#include <Eigen/Core>
#include <vector>

namespace bsc {

struct BasePointSet {
  std::vector<int> vertices;   // vertex index of each base point
  Eigen::MatrixXd descriptors; // one row per base point (e.g. its SIHKS)
  Eigen::MatrixXd geodesics;   // pairwise geodesic distances, divided by sqrt(area)
};

struct BasePointMatchOptions {
  int min_matches = 5;         // fewer matched points than this is a failed match
  double descriptor_weight = 1.0;
  double distortion_weight = 1.0;
  // Cost of leaving a source base point unmatched (in the units of the score per point).
  double unmatched_cost = 0.6;
  int beam_width = 400;
  int hypotheses = 6;          // how many distinct matchings to return
};

struct BasePointMatch {
  std::vector<std::pair<int, int>> pairs;  // (source base point, target base point), source order
  double score = 0;                        // lower is better
  double distortion = 0;                   // mean |G_s - G_t| over matched pairs
};

// Best matchings, best first. Descriptor distances are normalised by their median over
// all source x target pairs, so the weights are unit-free.
std::vector<BasePointMatch> match_base_points(const BasePointSet& source, const BasePointSet& target,
                                             const BasePointMatchOptions& options = {});

// The shape's own left/right symmetry on its base points: the involution (points swapped
// in pairs, others fixed or left out) other than the identity that best preserves the
// pairwise geodesics. Returns partner[i] (i itself when fixed, -1 when left out), or an
// empty vector when no involution keeps the mean distortion under `max_distortion`.
std::vector<int> base_point_symmetry(const BasePointSet& points, double max_distortion,
                                     double unmatched_cost = 0.01);

}  // namespace bsc

#pragma once
// Dense correspondence as an assignment between two embedded point sets (paper eq. 6-7):
// the map minimising the summed distance between each source point and its image,
// solved as a min-cost flow over candidate edges from k-d trees (a dense n x n graph is
// out of reach at 10k vertices).
#include <Eigen/Core>
#include <vector>

#include "flow/min_cost_flow.h"
#include "kdtree.h"

namespace bsc {

// How the flow is solved: shortest augmenting paths (sparse_assignment.h) or LEMON's
// network simplex or cost scaling on the flow graph. All reach the same optimum (ties
// aside). BM_AlignedSurfaceAssignment (crane frames 50/51, 3 candidates): 19 / 30 ms;
// BM_Assignment, 10k points: 38 / 53 / 84 ms; `bsc rig` on the crane 175 frames: 54.0 /
// 61.4 s wall, skinning RMSE 1.116 % both. With 12 candidates the searches grow and the
// network simplex is the faster (228 / 130 ms).
enum class AssignmentSolver { AugmentingPaths, NetworkSimplex, CostScaling };

struct AssignmentOptions {
  // Candidate targets per source point (and candidate sources per target point).
  int candidates = 8;
  AssignmentSolver solver = AssignmentSolver::AugmentingPaths;
  // Flow rounds: sources the candidates could not absorb go round again against the
  // targets left, with 3x the candidates. After the last round they take their nearest
  // target (the map is then not one-to-one there, but no vertex is sent far away).
  int rounds = 1;
  // Candidates as approximate nearest neighbours: each within (1 + candidate_epsilon) times
  // the distance of the exact one of its rank. The flow chooses among them, so a near
  // candidate serves as well, and the search costs much less in the final map's nine
  // dimensions. 0: exact.
  double candidate_epsilon = 0;
};

struct AssignmentStats {
  int arcs = 0;
  int unmatched = 0;      // source points the flow left to the overflow (then given their nearest)
  double mean_cost = 0;   // mean embedding distance of the final map
  int capacity = 1;       // how many source points one target point may take
};

// Rows of `source` and `target` are points of the same dimension. Returns, for every
// source row, a target row. When there are at least as many targets as sources the map
// is injective; otherwise each target takes at most ceil(n_s / n_t) sources.
// `target_tree`, when given, is a KdTree over all of `target`'s rows: callers that assign
// several sources to one target build it once.
std::vector<int> min_cost_assignment(const Eigen::MatrixXd& source, const Eigen::MatrixXd& target,
                                     const AssignmentOptions& options = {},
                                     AssignmentStats* stats = nullptr,
                                     const KdTree* target_tree = nullptr);

// Nearest target row of every source row (the greedy map the flow improves on).
std::vector<int> nearest_assignment(const Eigen::MatrixXd& source, const Eigen::MatrixXd& target);

}  // namespace bsc

#include "assignment.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <unordered_set>

#include "kdtree.h"
#include "sparse_assignment.h"

namespace bsc {

std::vector<int> nearest_assignment(const Eigen::MatrixXd& source, const Eigen::MatrixXd& target) {
  const KdTree tree(target);
  std::vector<int> map(source.rows());
  Eigen::VectorXd query(source.cols());
  for (Eigen::Index i = 0; i < source.rows(); ++i) {
    query = source.row(i).transpose();
    map[i] = tree.nearest(query.data());
  }
  return map;
}

namespace {

// One flow round between all source rows in `sources` and the targets with spare
// capacity; returns map entries (or -1 where the overflow arc was used).
std::vector<int> flow_round(const Eigen::MatrixXd& source, const Eigen::MatrixXd& target,
                            const std::vector<int>& sources, const std::vector<int>& targets,
                            const std::vector<int>& spare, int k, double epsilon,
                            AssignmentSolver solver, int* arc_count,
                            const KdTree* all_targets_tree) {
  const int ns = static_cast<int>(sources.size()), nt = static_cast<int>(targets.size());
  std::vector<int> map(ns, -1);
  if (ns == 0 || nt == 0) return map;
  Eigen::MatrixXd S(ns, source.cols()), T(nt, target.cols());
  for (int i = 0; i < ns; ++i) S.row(i) = source.row(sources[i]);
  for (int j = 0; j < nt; ++j) T.row(j) = target.row(targets[j]);
  k = std::max(1, std::min(k, nt));

  // Candidate pairs from both directions, deduplicated.
  std::vector<std::vector<std::pair<int, double>>> candidates(ns);
  std::vector<int> idx;
  std::vector<double> d2;
  Eigen::VectorXd q(source.cols());
  {
    // The caller's tree serves when every target takes part (it indexes them in order).
    const bool all =
        all_targets_tree && nt == static_cast<int>(target.rows()) && all_targets_tree->size() == nt;
    std::optional<KdTree> own;
    if (!all) own.emplace(T);
    const KdTree& tree = all ? *all_targets_tree : *own;
    for (int i = 0; i < ns; ++i) {
      q = S.row(i).transpose();
      tree.nearest(q.data(), k, idx, d2, epsilon);
      for (size_t m = 0; m < idx.size(); ++m) candidates[i].emplace_back(idx[m], std::sqrt(d2[m]));
    }
  }
  {
    const KdTree tree(S);
    const int back = std::max(1, std::min(k / 2, ns));
    for (int j = 0; j < nt; ++j) {
      q = T.row(j).transpose();
      tree.nearest(q.data(), back, idx, d2, epsilon);
      for (size_t m = 0; m < idx.size(); ++m) candidates[idx[m]].emplace_back(j, std::sqrt(d2[m]));
    }
  }
  double max_distance = 0;
  size_t total = 0;
  for (auto& list : candidates) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end(), [](const auto& a, const auto& b) { return a.first == b.first; }),
               list.end());
    for (const auto& c : list) max_distance = std::max(max_distance, c.second);
    total += list.size();
  }
  // Integer costs with ~1e-6 relative resolution; the overflow arc costs more than any
  // candidate, so the flow uses it only when the candidates cannot absorb a source.
  const double scale = max_distance > 0 ? 1e6 / max_distance : 1.0;
  constexpr int64_t kOverflowCost = 4'000'000;
  std::vector<std::vector<std::pair<int, int64_t>>> costs(ns);
  for (int i = 0; i < ns; ++i) {
    costs[i].reserve(candidates[i].size());
    for (const auto& [j, d] : candidates[i]) costs[i].emplace_back(j, std::llround(d * scale));
  }
  // The flow graph's arcs: the candidates, one per target to the sink, one overflow per source.
  *arc_count += static_cast<int>(total) + nt + ns;
  if (solver == AssignmentSolver::AugmentingPaths) {
    const SparseAssignmentResult solved = sparse_min_cost_assignment(costs, spare, kOverflowCost);
    for (int i = 0; i < ns; ++i)
      if (solved.target[i] >= 0) map[i] = targets[solved.target[i]];
    return map;
  }
  const int sink = ns + nt;
  std::vector<FlowArc> arcs;
  arcs.reserve(total + nt + ns);
  for (int i = 0; i < ns; ++i)
    for (const auto& [j, c] : costs[i]) arcs.push_back({i, ns + j, 1, c});
  const size_t candidate_arcs = arcs.size();
  for (int j = 0; j < nt; ++j) arcs.push_back({ns + j, sink, spare[j], 0});
  for (int i = 0; i < ns; ++i) arcs.push_back({i, sink, 1, kOverflowCost});
  std::vector<int> supply(ns + nt + 1, 0);
  for (int i = 0; i < ns; ++i) supply[i] = 1;
  supply[sink] = -ns;
  const FlowResult flow =
      solve_min_cost_flow(ns + nt + 1, supply, arcs,
                          solver == AssignmentSolver::CostScaling ? FlowAlgorithm::CostScaling
                                                                  : FlowAlgorithm::NetworkSimplex);
  if (flow.feasible)
    for (size_t a = 0; a < candidate_arcs; ++a)
      if (flow.flow[a] > 0) map[arcs[a].from] = targets[arcs[a].to - ns];
  return map;
}

}  // namespace

std::vector<int> min_cost_assignment(const Eigen::MatrixXd& source, const Eigen::MatrixXd& target,
                                     const AssignmentOptions& options, AssignmentStats* stats,
                                     const KdTree* target_tree) {
  const int ns = static_cast<int>(source.rows()), nt = static_cast<int>(target.rows());
  std::vector<int> map(ns, -1);
  if (ns == 0 || nt == 0) return map;
  const int capacity = std::max(1, (ns + nt - 1) / nt);
  std::vector<int> load(nt, 0);
  std::vector<int> pending(ns);
  for (int i = 0; i < ns; ++i) pending[i] = i;
  int arcs = 0;
  // Sources the candidates could not absorb go round again against the targets with
  // spare capacity, with a wider candidate list each time.
  int k = std::max(1, options.candidates);
  for (int round = 0; round < std::max(1, options.rounds) && !pending.empty(); ++round, k *= 3) {
    std::vector<int> targets, spare;
    for (int j = 0; j < nt; ++j)
      if (load[j] < capacity) {
        targets.push_back(j);
        spare.push_back(capacity - load[j]);
      }
    const auto part = flow_round(source, target, pending, targets, spare, k,
                                 options.candidate_epsilon, options.solver, &arcs, target_tree);
    std::vector<int> still;
    for (size_t i = 0; i < pending.size(); ++i) {
      if (part[i] < 0) {
        still.push_back(pending[i]);
        continue;
      }
      map[pending[i]] = part[i];
      ++load[part[i]];
    }
    pending = std::move(still);
  }
  const int unmatched = static_cast<int>(pending.size());
  if (!pending.empty()) {  // give up on injectivity for these: the nearest target
    // A handful of sources (the usual case) is cheaper to scan against every target than
    // a tree over the targets is to build (crane: 2 % of a rig job's time went there).
    if (pending.size() <= 64) {
      for (int i : pending) {
        Eigen::Index best = 0;
        (target.rowwise() - source.row(i)).rowwise().squaredNorm().minCoeff(&best);
        map[i] = static_cast<int>(best);
      }
    } else {
      // The caller's tree when it has one (it indexes every target in order).
      std::optional<KdTree> own;
      if (!target_tree || target_tree->size() != nt) own.emplace(target);
      const KdTree& tree = own ? *own : *target_tree;
      Eigen::VectorXd query(source.cols());
      for (int i : pending) {
        query = source.row(i).transpose();
        map[i] = tree.nearest(query.data());
      }
    }
  }
  double cost = 0;
  for (int i = 0; i < ns; ++i) cost += (source.row(i) - target.row(map[i])).norm();
  if (stats) {
    stats->arcs = arcs;
    stats->unmatched = unmatched;
    stats->mean_cost = cost / ns;
    stats->capacity = capacity;
  }
  return map;
}

}  // namespace bsc

// Min-cost-flow assignment between embedded point sets.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <set>

#include "assignment.h"
#include "flow/min_cost_flow.h"
#include "kdtree.h"
#include "sparse_assignment.h"

namespace bsc {
namespace {

// The tree has a compile-time-dimension form for small dimensions and a general one:
// every form must answer like a brute-force search.
TEST(KdTree, AnswersLikeABruteForceSearchInEveryDimension) {
  std::mt19937 rng(7);
  std::normal_distribution<double> gauss;
  for (int dim : {1, 2, 3, 4, 6, 9, 10, 16, 17, 23}) {
    Eigen::MatrixXd P(600, dim);
    for (Eigen::Index i = 0; i < P.size(); ++i) P.data()[i] = gauss(rng);
    const KdTree tree(P);
    ASSERT_EQ(tree.dimension(), dim);
    ASSERT_EQ(tree.size(), 600);
    std::vector<int> idx;
    std::vector<double> d2;
    for (int q = 0; q < 30; ++q) {
      Eigen::VectorXd x(dim);
      for (int d = 0; d < dim; ++d) x[d] = gauss(rng);
      std::vector<std::pair<double, int>> all;
      for (int i = 0; i < 600; ++i) all.emplace_back((P.row(i) - x.transpose()).squaredNorm(), i);
      std::sort(all.begin(), all.end());
      tree.nearest(x.data(), 5, idx, d2);
      ASSERT_EQ(idx.size(), 5u);
      for (int k = 0; k < 5; ++k) {
        EXPECT_EQ(idx[k], all[k].second) << "dimension " << dim;
        EXPECT_NEAR(d2[k], all[k].first, 1e-12);
      }
      EXPECT_EQ(tree.nearest(x.data()), all[0].second);
      // Approximate k nearest: distinct points, nearest first, the k-th within (1 + epsilon)
      // of the exact k-th distance.
      tree.nearest(x.data(), 5, idx, d2, 2.0);
      ASSERT_EQ(idx.size(), 5u);
      EXPECT_EQ(std::set<int>(idx.begin(), idx.end()).size(), 5u);
      for (int k = 0; k < 5; ++k) {
        EXPECT_NEAR(d2[k], (P.row(idx[k]) - x.transpose()).squaredNorm(), 1e-12);
        if (k > 0) {
          EXPECT_LE(d2[k - 1], d2[k]);
        }
        EXPECT_LE(std::sqrt(d2[k]), 3.0 * std::sqrt(all[k].first) + 1e-12) << "dimension " << dim;
      }
      // Approximate: within (1 + epsilon) of the nearest distance.
      const int approx = tree.nearest(x.data(), 1.0);
      EXPECT_LE(std::sqrt((P.row(approx) - x.transpose()).squaredNorm()),
                2.0 * std::sqrt(all[0].first) + 1e-12);
      const double radius = std::sqrt(all[9].first) * (1 + 1e-9);
      tree.within(x.data(), radius, idx, d2);
      ASSERT_EQ(idx.size(), 10u) << "dimension " << dim;
      for (int k = 0; k < 10; ++k) EXPECT_EQ(idx[k], all[k].second);
    }
  }
}

TEST(MinCostFlow, SolvesASmallTransportationProblem) {
  // Two suppliers, two consumers; the cheap crossing arcs win.
  std::vector<FlowArc> arcs = {{0, 2, 5, 10}, {0, 3, 5, 1}, {1, 2, 5, 1}, {1, 3, 5, 10}};
  const auto r = solve_min_cost_flow(4, {3, 2, -2, -3}, arcs);
  ASSERT_TRUE(r.feasible);
  EXPECT_EQ(r.flow[1], 3);
  EXPECT_EQ(r.flow[2], 2);
  EXPECT_EQ(r.total_cost, 5);
  const auto cs = solve_min_cost_flow(4, {3, 2, -2, -3}, arcs, FlowAlgorithm::CostScaling);
  EXPECT_EQ(cs.total_cost, 5);
}

TEST(MinCostFlow, ReportsInfeasibility) {
  const auto r = solve_min_cost_flow(2, {2, -2}, {{0, 1, 1, 0}});
  EXPECT_FALSE(r.feasible);
}

TEST(Assignment, RecoversAPermutationAndIsInjective) {
  std::mt19937 rng(3);
  std::normal_distribution<double> normal;
  const int n = 3000;
  Eigen::MatrixXd source(n, 6);
  for (int i = 0; i < n; ++i)
    for (int d = 0; d < 6; ++d) source(i, d) = normal(rng);
  std::vector<int> perm(n);
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), rng);
  Eigen::MatrixXd target(n, 6);
  for (int i = 0; i < n; ++i)
    target.row(perm[i]) =
        source.row(i) + 0.01 * Eigen::RowVectorXd::NullaryExpr(6, [&] { return normal(rng); });
  AssignmentStats stats;
  const auto map = min_cost_assignment(source, target, {}, &stats);
  int correct = 0;
  for (int i = 0; i < n; ++i) correct += map[i] == perm[i];
  EXPECT_EQ(correct, n);
  EXPECT_EQ(std::set<int>(map.begin(), map.end()).size(), static_cast<size_t>(n));
  EXPECT_EQ(stats.unmatched, 0);
}

TEST(Assignment, FlowIsOneToOneWhereGreedyIsNot) {
  // Independent random sets: greedy nearest piles several sources onto one target, the
  // flow keeps the map one-to-one (widening candidates where the first lists run out).
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  const int n = 500;
  Eigen::MatrixXd source(n, 2), target(n, 2);
  for (int i = 0; i < n; ++i) {
    source.row(i) << u(rng), u(rng);
    target.row(i) << u(rng) * 0.5 + (i % 2) * 0.5, u(rng);
  }
  AssignmentOptions wide;
  wide.candidates = 16;
  wide.rounds = 4;
  const auto flow = min_cost_assignment(source, target, wide);
  const auto greedy = nearest_assignment(source, target);
  EXPECT_EQ(std::set<int>(flow.begin(), flow.end()).size(), static_cast<size_t>(n));
  EXPECT_LT(std::set<int>(greedy.begin(), greedy.end()).size(), static_cast<size_t>(n));
}

TEST(Assignment, UnequalCountsRespectCapacity) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(0, 1);
  Eigen::MatrixXd source(1000, 3), target(400, 3);
  for (int i = 0; i < 1000; ++i) source.row(i) << u(rng), u(rng), u(rng);
  for (int i = 0; i < 400; ++i) target.row(i) << u(rng), u(rng), u(rng);
  AssignmentStats stats;
  const auto map = min_cost_assignment(source, target, {}, &stats);
  EXPECT_EQ(stats.capacity, 3);
  std::vector<int> load(400, 0);
  for (int j : map) {
    ASSERT_GE(j, 0);
    ASSERT_LT(j, 400);
    ++load[j];
  }
  EXPECT_EQ(stats.unmatched, 0);
  EXPECT_LE(*std::max_element(load.begin(), load.end()), 3);
}

TEST(Assignment, ACallersTargetTreeGivesTheSameMap) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(0, 1);
  Eigen::MatrixXd source(800, 6), target(800, 6);
  for (int i = 0; i < 800; ++i)
    for (int d = 0; d < 6; ++d) {
      source(i, d) = u(rng);
      target(i, d) = u(rng);
    }
  AssignmentOptions options;
  options.candidates = 3;
  options.rounds = 2;  // the second round's targets are a subset: the tree must not serve it
  const KdTree tree(target);
  AssignmentStats own, given;
  EXPECT_EQ(min_cost_assignment(source, target, options, &own),
            min_cost_assignment(source, target, options, &given, &tree));
  EXPECT_EQ(own.arcs, given.arcs);
}

// Sources the flow cannot place take their nearest target, whether there are few of them
// (scanned) or many (a tree); every target shared by several sources has at most one
// source that the flow placed there.
TEST(Assignment, LeftoverSourcesTakeTheirNearestTarget) {
  for (const int n : {60, 3000}) {
    std::mt19937 rng(33);
    std::uniform_real_distribution<double> u(0, 1);
    Eigen::MatrixXd source(n, 3), target(n, 3);
    for (int i = 0; i < n; ++i) {
      source.row(i) << u(rng), u(rng), u(rng);
      target.row(i) << u(rng), u(rng), u(rng);
    }
    AssignmentOptions options;
    options.candidates = 1;
    AssignmentStats stats;
    const auto map = min_cost_assignment(source, target, options, &stats);
    const auto nearest = nearest_assignment(source, target);
    ASSERT_GT(stats.unmatched, 0) << n;
    std::vector<std::vector<int>> sharing(n);
    for (int i = 0; i < n; ++i) sharing[map[i]].push_back(i);
    int leftovers_seen = 0;
    for (const auto& sources : sharing) {
      if (sources.size() < 2) continue;
      int not_nearest = 0;
      for (int i : sources) not_nearest += map[i] != nearest[i];
      EXPECT_LE(not_nearest, 1) << n;
      leftovers_seen += static_cast<int>(sources.size()) - 1;
    }
    EXPECT_GT(leftovers_seen, 0) << n;
  }
}

// The augmenting-path solver reaches the flow's optimum: random sparse instances with
// capacities above one, candidates that run out (overflow) and ties, against LEMON's
// network simplex on the same arcs.
TEST(SparseAssignment, ReachesTheMinCostFlowsOptimum) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 60; ++trial) {
    const int ns = 20 + static_cast<int>(rng() % 300), nt = 10 + static_cast<int>(rng() % 300);
    const int max_capacity = 1 + trial % 3;
    const int degree = 1 + static_cast<int>(rng() % 6);
    const int64_t max_cost = trial % 4 == 0 ? 5 : 1000;  // few distinct costs: many ties
    const int64_t overflow = 2 * max_cost + static_cast<int64_t>(rng() % (2 * max_cost));
    std::vector<int> capacity(nt);
    for (int& c : capacity) c = 1 + static_cast<int>(rng() % max_capacity);
    std::vector<std::vector<std::pair<int, int64_t>>> candidates(ns);
    std::vector<FlowArc> arcs;
    for (int i = 0; i < ns; ++i) {
      std::set<int> chosen;
      // Targets near the source's place in the order: a geometric-like neighbourhood.
      const int centre = static_cast<int>(static_cast<int64_t>(i) * nt / ns);
      for (int k = 0; k < degree; ++k)
        chosen.insert(std::clamp(centre + static_cast<int>(rng() % 11) - 5, 0, nt - 1));
      for (int j : chosen) {
        const int64_t cost = static_cast<int64_t>(rng() % (max_cost + 1));
        candidates[i].emplace_back(j, cost);
        arcs.push_back({i, ns + j, 1, cost});
      }
    }
    const int sink = ns + nt;
    for (int j = 0; j < nt; ++j) arcs.push_back({ns + j, sink, capacity[j], 0});
    for (int i = 0; i < ns; ++i) arcs.push_back({i, sink, 1, overflow});
    std::vector<int> supply(ns + nt + 1, 0);
    for (int i = 0; i < ns; ++i) supply[i] = 1;
    supply[sink] = -ns;
    const FlowResult flow = solve_min_cost_flow(ns + nt + 1, supply, arcs);
    ASSERT_TRUE(flow.feasible);
    const SparseAssignmentResult solved =
        sparse_min_cost_assignment(candidates, capacity, overflow);
    EXPECT_EQ(solved.total_cost, flow.total_cost) << "trial " << trial;
    // The result is an assignment of that cost within the capacities.
    ASSERT_EQ(solved.target.size(), static_cast<size_t>(ns));
    std::vector<int> load(nt, 0);
    int64_t cost = 0;
    for (int i = 0; i < ns; ++i) {
      const int j = solved.target[i];
      if (j < 0) {
        cost += overflow;
        continue;
      }
      const auto arc = std::find_if(candidates[i].begin(), candidates[i].end(),
                                    [&](const auto& a) { return a.first == j; });
      ASSERT_NE(arc, candidates[i].end()) << "trial " << trial << ": not a candidate";
      cost += arc->second;
      ++load[j];
    }
    EXPECT_EQ(cost, solved.total_cost);
    for (int j = 0; j < nt; ++j) EXPECT_LE(load[j], capacity[j]);
  }
}

// Where the greedy start is wrong the searches undo it: both sources prefer target 0, and
// the cheaper whole takes the second source there.
TEST(SparseAssignment, SearchesUndoTheGreedyStart) {
  const auto solved =
      sparse_min_cost_assignment({{{0, 1}, {1, 10}}, {{0, 2}, {1, 50}}}, {1, 1}, 1000);
  EXPECT_EQ(solved.target, (std::vector<int>{1, 0}));
  EXPECT_EQ(solved.total_cost, 12);
  // A source whose only candidate is taken more cheaply by another takes the overflow.
  const auto overflowed = sparse_min_cost_assignment({{{0, 1}}, {{0, 5}}}, {1}, 100);
  EXPECT_EQ(overflowed.target, (std::vector<int>{0, -1}));
  EXPECT_EQ(overflowed.total_cost, 101);
  EXPECT_THROW(sparse_min_cost_assignment({{{3, 1}}}, {1}, 100), std::invalid_argument);
}

// The assignment's solvers give maps of the same total cost on embedded point sets.
TEST(Assignment, SolversAgree) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(0, 1);
  for (const int n : {400, 2000}) {
    Eigen::MatrixXd source(n, 3), target(n + n / 5, 3);
    for (Eigen::Index i = 0; i < source.rows(); ++i) source.row(i) << u(rng), u(rng), u(rng);
    for (Eigen::Index i = 0; i < target.rows(); ++i) target.row(i) << u(rng), u(rng), u(rng);
    double cost[3] = {0, 0, 0};
    for (int solver = 0; solver < 3; ++solver) {
      AssignmentOptions options;
      options.candidates = 6;
      options.solver = static_cast<AssignmentSolver>(solver);
      AssignmentStats stats;
      const auto map = min_cost_assignment(source, target, options, &stats);
      EXPECT_EQ(std::set<int>(map.begin(), map.end()).size(), static_cast<size_t>(n));
      cost[solver] = stats.mean_cost;
    }
    EXPECT_NEAR(cost[0], cost[1], 1e-6 * cost[1]) << n;
    EXPECT_NEAR(cost[0], cost[2], 1e-6 * cost[1]) << n;
  }
}

}  // namespace
}  // namespace bsc

// Min-cost-flow assignment between embedded point sets.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <set>

#include "assignment.h"
#include "flow/min_cost_flow.h"
#include "kdtree.h"

namespace bsc {
namespace {

// The tree has a compile-time-dimension form for small dimensions and a general one:
// every form must answer like a brute-force search.
TEST(KdTree, AnswersLikeABruteForceSearchInEveryDimension) {
  std::mt19937 rng(7);
  std::normal_distribution<double> gauss;
  for (int dim : {1, 2, 3, 4, 6, 10, 16, 17, 23}) {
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

}  // namespace
}  // namespace bsc

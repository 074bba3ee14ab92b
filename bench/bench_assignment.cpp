// Min-cost-flow assignment at mesh scale: 10k points in a distance embedding.
#include <random>

#include "assignment.h"
#include "bench_support.h"

namespace {

// Points on a unit sphere embedded by their distances to `dim` anchors, and a perturbed copy.
void make_embeddings(int n, int dim, double noise, Eigen::MatrixXd& source, Eigen::MatrixXd& target) {
  std::mt19937 rng(1);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd points(n, 3), anchors(dim, 3);
  for (int i = 0; i < n; ++i) points.row(i) = Eigen::RowVector3d(normal(rng), normal(rng), normal(rng)).normalized();
  for (int a = 0; a < dim; ++a) anchors.row(a) = Eigen::RowVector3d(normal(rng), normal(rng), normal(rng)).normalized();
  source.resize(n, dim);
  target.resize(n, dim);
  for (int i = 0; i < n; ++i)
    for (int a = 0; a < dim; ++a) {
      source(i, a) = (points.row(i) - anchors.row(a)).norm();
      target(i, a) = source(i, a) + noise * normal(rng);
    }
}

void BM_Assignment(benchmark::State& state) {
  Eigen::MatrixXd source, target;
  make_embeddings(static_cast<int>(state.range(0)), 8, 0.01, source, target);
  bsc::AssignmentOptions options;
  options.algorithm = state.range(1) ? bsc::FlowAlgorithm::CostScaling : bsc::FlowAlgorithm::NetworkSimplex;
  bsc::AssignmentStats stats;
  for (auto _ : state) benchmark::DoNotOptimize(bsc::min_cost_assignment(source, target, options, &stats));
  state.counters["arcs"] = stats.arcs;
  state.counters["unmatched"] = stats.unmatched;
}
BENCHMARK(BM_Assignment)->Args({2500, 0})->Args({10000, 0})->Args({10000, 1})->Unit(benchmark::kMillisecond);

void BM_NearestAssignment(benchmark::State& state) {
  Eigen::MatrixXd source, target;
  make_embeddings(static_cast<int>(state.range(0)), 8, 0.01, source, target);
  for (auto _ : state) benchmark::DoNotOptimize(bsc::nearest_assignment(source, target));
}
BENCHMARK(BM_NearestAssignment)->Arg(10000)->Unit(benchmark::kMillisecond);

}  // namespace

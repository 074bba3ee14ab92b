// Min-cost-flow assignment at mesh scale: 10k points in a distance embedding.
#include <random>

#include "assignment.h"
#include "bench_support.h"
#include "mesh.h"
#include "validation.h"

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
  options.solver = static_cast<bsc::AssignmentSolver>(state.range(1));
  bsc::AssignmentStats stats;
  for (auto _ : state) benchmark::DoNotOptimize(bsc::min_cost_assignment(source, target, options, &stats));
  state.counters["arcs"] = stats.arcs;
  state.counters["unmatched"] = stats.unmatched;
}
// Solvers: 0 augmenting paths, 1 network simplex, 2 cost scaling.
BENCHMARK(BM_Assignment)
    ->Args({2500, 0})
    ->Args({2500, 1})
    ->Args({10000, 0})
    ->Args({10000, 1})
    ->Args({10000, 2})
    ->Unit(benchmark::kMillisecond);

// The final map's flow (correspondence.cpp): two neighbouring crane frames, already close
// as aligned surfaces are, in positions per sqrt(area) plus 0.05 x normals, 3 candidates.
void BM_AlignedSurfaceAssignment(benchmark::State& state) {
  const auto dir = bsc::bench::shared_data(state, "vlasic-crane");
  if (dir.empty()) return;
  auto features = [](const bsc::Mesh& mesh) {
    Eigen::MatrixXd E(mesh.V.rows(), 6);
    E << mesh.V / 1.3, 0.05 * bsc::vertex_normals(mesh.V, mesh.F);
    return E;
  };
  const Eigen::MatrixXd source = features(bsc::load_mesh(dir / "mesh_0050.obj").mesh);
  const Eigen::MatrixXd target = features(bsc::load_mesh(dir / "mesh_0051.obj").mesh);
  const bsc::KdTree target_tree(target);
  bsc::AssignmentOptions options;
  options.candidates = static_cast<int>(state.range(0));
  options.solver = static_cast<bsc::AssignmentSolver>(state.range(1));
  bsc::AssignmentStats stats;
  for (auto _ : state)
    benchmark::DoNotOptimize(
        bsc::min_cost_assignment(source, target, options, &stats, &target_tree));
  state.counters["arcs"] = stats.arcs;
  state.counters["unmatched"] = stats.unmatched;
}
BENCHMARK(BM_AlignedSurfaceAssignment)
    ->ArgsProduct({{3, 6, 12, 24}, {0, 1}})
    ->Unit(benchmark::kMillisecond);

void BM_NearestAssignment(benchmark::State& state) {
  Eigen::MatrixXd source, target;
  make_embeddings(static_cast<int>(state.range(0)), 8, 0.01, source, target);
  for (auto _ : state) benchmark::DoNotOptimize(bsc::nearest_assignment(source, target));
}
BENCHMARK(BM_NearestAssignment)->Arg(10000)->Unit(benchmark::kMillisecond);

}  // namespace

// Point-set targets, stage by stage, on the crane frame's vertices as a point set: a random
// half (5001 points) and all of them (10002). Arg(0) = 5k, Arg(1) = 10k. Single-threaded.
#include <array>
#include <memory>
#include <mutex>
#include <numeric>
#include <random>

#include "bench_support.h"
#include "geodesics.h"
#include "one_rings.h"
#include "point_cloud.h"
#include "point_cloud_operators.h"
#include "sihks.h"
#include "spectrum.h"
#include "validation.h"

namespace {

const bsc::Vertices* crane_points(benchmark::State& state) {
  static std::array<std::unique_ptr<bsc::Vertices>, 2> sets;
  static std::mutex mutex;
  std::lock_guard lock(mutex);
  const int level = static_cast<int>(state.range(0));
  if (!sets[level]) {
    const auto path = bsc::bench::shared_data(state, "vlasic-crane/mesh_0000.obj");
    if (path.empty()) return nullptr;
    const bsc::Mesh m = bsc::load_mesh(path).mesh;
    std::vector<int> order(m.num_vertices());
    std::iota(order.begin(), order.end(), 0);
    std::mt19937 rng(1);
    std::shuffle(order.begin(), order.end(), rng);
    order.resize(level == 0 ? order.size() / 2 : order.size());
    sets[level] = std::make_unique<bsc::Vertices>(order.size(), 3);
    for (size_t i = 0; i < order.size(); ++i) sets[level]->row(i) = m.V.row(order[i]);
  }
  state.counters["points"] = static_cast<double>(sets[level]->rows());
  return sets[level].get();
}

void sizes(benchmark::internal::Benchmark* b) {
  b->DenseRange(0, 1)->Unit(benchmark::kMillisecond);
}

// kNN (k-d tree), PCA normals, spanning-tree orientation.
void BM_PointCloudNormals(benchmark::State& state) {
  const auto* P = crane_points(state);
  if (!P) return;
  for (auto _ : state) benchmark::DoNotOptimize(bsc::point_cloud(*P).normals.data());
}
BENCHMARK(BM_PointCloudNormals)->Apply(sizes);

// Per point: projection and local Delaunay triangulation of its neighbourhood.
void BM_PointCloudRings(benchmark::State& state) {
  const auto* P = crane_points(state);
  if (!P) return;
  const bsc::PointCloud cloud = bsc::point_cloud(*P);
  for (auto _ : state) benchmark::DoNotOptimize(bsc::one_rings(cloud).neighbors.data());
}
BENCHMARK(BM_PointCloudRings)->Apply(sizes);

// Ring triangles, L, M and the factorisation of L + eps M.
void BM_PointCloudOperators(benchmark::State& state) {
  const auto* P = crane_points(state);
  if (!P) return;
  const bsc::PointCloud cloud = bsc::point_cloud(*P);
  const bsc::OneRings rings = bsc::one_rings(cloud);
  for (auto _ : state)
    benchmark::DoNotOptimize(bsc::point_cloud_operators(cloud, rings).mass.data());
}
BENCHMARK(BM_PointCloudOperators)->Apply(sizes);

void BM_PointCloudSpectrum40(benchmark::State& state) {
  const auto* P = crane_points(state);
  if (!P) return;
  const bsc::MeshOperators ops = bsc::point_cloud_operators(*P);
  for (auto _ : state) benchmark::DoNotOptimize(bsc::laplace_spectrum(ops, 40).values.data());
}
BENCHMARK(BM_PointCloudSpectrum40)->Apply(sizes);

void BM_PointCloudSihks(benchmark::State& state) {
  const auto* P = crane_points(state);
  if (!P) return;
  const bsc::Spectrum spectrum = bsc::laplace_spectrum(bsc::point_cloud_operators(*P), 40);
  for (auto _ : state) benchmark::DoNotOptimize(bsc::scale_invariant_hks(spectrum).data());
}
BENCHMARK(BM_PointCloudSihks)->Apply(sizes);

// Everything from the points to the descriptor: rings + operators + 40 eigenpairs + SIHKS.
void BM_PointCloudToSihks(benchmark::State& state) {
  const auto* P = crane_points(state);
  if (!P) return;
  for (auto _ : state) {
    const bsc::PointCloud cloud = bsc::point_cloud(*P);
    const bsc::MeshOperators ops = bsc::point_cloud_operators(cloud, bsc::one_rings(cloud));
    benchmark::DoNotOptimize(bsc::scale_invariant_hks(bsc::laplace_spectrum(ops, 40)).data());
  }
}
BENCHMARK(BM_PointCloudToSihks)->Apply(sizes);

// Heat-method setup on the point-cloud operators, and one distance field.
void BM_PointCloudHeatSetupAndSource(benchmark::State& state) {
  const auto* P = crane_points(state);
  if (!P) return;
  auto ops = std::make_shared<const bsc::MeshOperators>(bsc::point_cloud_operators(*P));
  for (auto _ : state) {
    const bsc::HeatGeodesicSolver heat(*P, ops->faces, ops);
    benchmark::DoNotOptimize(heat.distance({0}).data());
  }
}
BENCHMARK(BM_PointCloudHeatSetupAndSource)->Apply(sizes);

}  // namespace

// The geometry core, stage by stage, on the crane frame at four resolutions: decimated to
// ~2.5k vertices, the original 10k, and Loop-subdivided once (40k) and twice (160k).
// Arg(0..3) selects the resolution. Single-threaded throughout.
#include <array>
#include <cmath>
#include <memory>
#include <mutex>

#include "bench_support.h"
#include "geodesics.h"
#include "intrinsic_delaunay.h"
#include "operators.h"
#include "remesh.h"
#include "sampling.h"
#include "sihks.h"
#include "spectrum.h"
#include "validation.h"

namespace {

const bsc::Mesh* crane(benchmark::State& state, int level) {
  static std::array<std::unique_ptr<bsc::Mesh>, 4> meshes;
  static std::mutex mutex;
  std::lock_guard lock(mutex);
  if (!meshes[1]) {
    const auto path = bsc::bench::shared_data(state, "vlasic-crane/mesh_0000.obj");
    if (path.empty()) return nullptr;
    meshes[1] = std::make_unique<bsc::Mesh>(bsc::load_mesh(path).mesh);
  }
  if (!meshes[level]) {
    if (level == 0) meshes[0] = std::make_unique<bsc::Mesh>(bsc::decimate(*meshes[1], 2500).mesh);
    if (level >= 2)
      meshes[level] = std::make_unique<bsc::Mesh>(bsc::loop_subdivide(*meshes[1], level - 1));
  }
  state.counters["vertices"] = static_cast<double>(meshes[level]->V.rows());
  return meshes[level].get();
}

const bsc::Mesh* mesh_for(benchmark::State& state) {
  return crane(state, static_cast<int>(state.range(0)));
}

void resolutions(benchmark::internal::Benchmark* b) {
  b->DenseRange(0, 3)->Unit(benchmark::kMillisecond);
}

// Plain cotangent L and Voronoi mass on the mesh's own triangles.
void BM_LaplacianAndMass(benchmark::State& state) {
  const auto* m = mesh_for(state);
  if (!m) return;
  for (auto _ : state) {
    auto L = bsc::cotangent_laplacian(m->V, m->F);
    auto M = bsc::lumped_mass(m->V, m->F);
    benchmark::DoNotOptimize(L.valuePtr());
    benchmark::DoNotOptimize(M.data());
  }
}
BENCHMARK(BM_LaplacianAndMass)->Apply(resolutions);

// What mesh_operators assembles: mollified lengths, intrinsic Delaunay flips, L and M.
void BM_IntrinsicDelaunayLaplacianAndMass(benchmark::State& state) {
  const auto* m = mesh_for(state);
  if (!m) return;
  int flips = 0;
  for (auto _ : state) {
    const auto t = bsc::intrinsic_delaunay(static_cast<int>(m->V.rows()), m->F,
                                           bsc::mollified_edge_lengths(m->V, m->F));
    auto L = bsc::cotangent_laplacian(static_cast<int>(m->V.rows()), t.F, t.lengths);
    auto M = bsc::lumped_mass(static_cast<int>(m->V.rows()), t.F, t.lengths);
    flips = t.flips;
    benchmark::DoNotOptimize(L.valuePtr());
    benchmark::DoNotOptimize(M.data());
  }
  state.counters["flips"] = flips;
}
BENCHMARK(BM_IntrinsicDelaunayLaplacianAndMass)->Apply(resolutions);

// Cholesky of L + eps M (symbolic + numeric).
void BM_Factorize(benchmark::State& state) {
  const auto* m = mesh_for(state);
  if (!m) return;
  const auto ops = bsc::mesh_operators(m->V, m->F);
  bsc::SparseMatrix A = ops.L + ops.shift * bsc::diagonal_matrix(ops.mass);
  long nnz = 0;
  bsc::CholeskyOptions options;
  options.method = static_cast<bsc::CholeskyMethod>(state.range(1));
  options.ordering = static_cast<bsc::CholeskyOrdering>(state.range(2));
  for (auto _ : state) {
    bsc::SparseCholesky c(A, options);
    nnz = c.factor_nonzeros();
    benchmark::DoNotOptimize(nnz);
  }
  state.counters["nnz(factor)"] = static_cast<double>(nnz);
}
// Arg 1: CholeskyMethod (0 auto, 1 supernodal, 2 simplicial); Arg 2: ordering (0 AMD,
// 1 METIS, 2 CHOLMOD's default).
BENCHMARK(BM_Factorize)->ArgsProduct({{0, 1, 2, 3}, {2}, {2}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Factorize)->ArgsProduct({{1, 3}, {0, 1}, {2}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Factorize)->ArgsProduct({{1, 3}, {2}, {0, 1}})->Unit(benchmark::kMillisecond);

// One solve (Arg 2 right-hand sides) with the factorisation of L + eps M.
void BM_Solve(benchmark::State& state) {
  const auto* m = mesh_for(state);
  if (!m) return;
  const auto ops = bsc::mesh_operators(m->V, m->F);
  bsc::SparseMatrix A = ops.L + ops.shift * bsc::diagonal_matrix(ops.mass);
  bsc::CholeskyOptions options;
  options.method = static_cast<bsc::CholeskyMethod>(state.range(1));
  const bsc::SparseCholesky c(A, options);
  const int cols = static_cast<int>(state.range(2));
  const Eigen::MatrixXd B = Eigen::MatrixXd::Random(A.rows(), cols);
  Eigen::MatrixXd X(A.rows(), cols);
  for (auto _ : state) {
    c.solve(B.data(), X.data(), cols);
    benchmark::DoNotOptimize(X.data());
  }
}
BENCHMARK(BM_Solve)->ArgsProduct({{1, 3}, {1, 2}, {1, 10}})->Unit(benchmark::kMillisecond);

void BM_MeshOperators(benchmark::State& state) {
  const auto* m = mesh_for(state);
  if (!m) return;
  for (auto _ : state) {
    auto ops = bsc::mesh_operators(m->V, m->F);
    benchmark::DoNotOptimize(ops.mass.data());
  }
}
BENCHMARK(BM_MeshOperators)->Apply(resolutions);

// Arg 1: eigenpair count.
void BM_Spectrum(benchmark::State& state) {
  const auto* m = mesh_for(state);
  if (!m) return;
  const auto ops = bsc::mesh_operators(m->V, m->F);
  bsc::Spectrum s;
  bsc::SpectrumOptions so;
  so.completeness_rounds = static_cast<int>(state.range(2));
  so.solver = static_cast<bsc::EigenSolver>(state.range(3));
  for (auto _ : state) {
    s = bsc::laplace_spectrum(ops, static_cast<int>(state.range(1)), so);
    benchmark::DoNotOptimize(s.values.data());
  }
  state.counters["restarts"] = s.restarts;
  state.counters["solves"] = s.solves;
  state.counters["block"] = s.block;
}
// Arg 2: completeness-check rounds (8 is the default, 0 skips the check). Arg 3: solver
// (0 auto, 1 Spectra's Lanczos, 2 block Lanczos).
BENCHMARK(BM_Spectrum)
    ->ArgsProduct({{0, 1, 2, 3}, {100}, {8}, {0, 1, 2}})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Spectrum)
    ->ArgsProduct({{1}, {30, 50, 100}, {0, 8}, {0}})
    ->Unit(benchmark::kMillisecond);
// Where the block solver starts to pay off: Lanczos against block by size and count.
BENCHMARK(BM_Spectrum)
    ->ArgsProduct({{0, 1}, {30, 50, 70}, {8}, {1, 2}})
    ->Unit(benchmark::kMillisecond);

// 100 eigenpairs by the block solver on one thread and on two. Arg 1: threads.
void BM_SpectrumThreads(benchmark::State& state) {
  const auto* m = mesh_for(state);
  if (!m) return;
  const auto ops = bsc::mesh_operators(m->V, m->F);
  bsc::SpectrumOptions so;
  so.solver = bsc::EigenSolver::Block;
  so.threads = static_cast<int>(state.range(1));
  bsc::Spectrum s;
  for (auto _ : state) {
    s = bsc::laplace_spectrum(ops, 100, so);
    benchmark::DoNotOptimize(s.values.data());
  }
  state.counters["solves"] = s.solves;
}
BENCHMARK(BM_SpectrumThreads)->ArgsProduct({{1, 2, 3}, {1, 2}})->Unit(benchmark::kMillisecond);

// 100 eigenpairs with the factorisation's fill-reducing ordering forced. Arg 1: ordering
// (0 AMD, 1 METIS, 2 CHOLMOD's default); counts the factor's non-zeros.
void BM_SpectrumOrdering(benchmark::State& state) {
  const auto* m = mesh_for(state);
  if (!m) return;
  bsc::OperatorOptions oo;
  oo.cholesky.ordering = static_cast<bsc::CholeskyOrdering>(state.range(1));
  const auto ops = bsc::mesh_operators(m->V, m->F, oo);
  bsc::Spectrum s;
  for (auto _ : state) {
    s = bsc::laplace_spectrum(ops, 100);
    benchmark::DoNotOptimize(s.values.data());
  }
  state.counters["nnz(factor)"] = static_cast<double>(ops.shifted.factor_nonzeros());
  state.counters["solves"] = s.solves;
}
BENCHMARK(BM_SpectrumOrdering)->ArgsProduct({{1, 2, 3}, {0, 1, 2}})->Unit(benchmark::kMillisecond);

void BM_Sihks(benchmark::State& state) {
  const auto* m = mesh_for(state);
  if (!m) return;
  const auto s = bsc::laplace_spectrum(m->V, m->F, 100);
  for (auto _ : state) {
    auto d = bsc::scale_invariant_hks(s);
    benchmark::DoNotOptimize(d.data());
  }
}
BENCHMARK(BM_Sihks)->Apply(resolutions);

void BM_FastMarchingSetup(benchmark::State& state) {
  const auto* m = mesh_for(state);
  if (!m) return;
  for (auto _ : state) {
    bsc::FastMarching fmm(m->V, m->F);
    benchmark::DoNotOptimize(fmm.num_split_obtuse_corners());
  }
}
BENCHMARK(BM_FastMarchingSetup)->Apply(resolutions);

void BM_FastMarchingOneSource(benchmark::State& state) {
  const auto* m = mesh_for(state);
  if (!m) return;
  const bsc::FastMarching fmm(m->V, m->F);
  int source = 0;
  for (auto _ : state) {
    auto d = fmm.distance({source});
    source = (source + 7919) % static_cast<int>(m->V.rows());
    benchmark::DoNotOptimize(d.data());
  }
}
BENCHMARK(BM_FastMarchingOneSource)->Apply(resolutions);

// Heat method setup from built operators: factorisation of M + tL reusing the symbolic
// analysis, per-face gradients.
void BM_HeatSetup(benchmark::State& state) {
  const auto* m = mesh_for(state);
  if (!m) return;
  auto ops = std::make_shared<const bsc::MeshOperators>(bsc::mesh_operators(m->V, m->F));
  for (auto _ : state) {
    bsc::HeatGeodesicSolver heat(m->V, m->F, ops);
    benchmark::DoNotOptimize(heat.time());
  }
}
BENCHMARK(BM_HeatSetup)->Apply(resolutions);

// Arg 1: sources solved together (one column each).
void BM_HeatSources(benchmark::State& state) {
  const auto* m = mesh_for(state);
  if (!m) return;
  const bsc::HeatGeodesicSolver heat(m->V, m->F);
  std::vector<int> sources;
  for (int i = 0; i < state.range(1); ++i)
    sources.push_back((i * 7919 + 5) % static_cast<int>(m->V.rows()));
  for (auto _ : state) {
    auto d = heat.distances(sources);
    benchmark::DoNotOptimize(d.data());
  }
  state.counters["sources"] = static_cast<double>(state.range(1));
}
BENCHMARK(BM_HeatSources)->ArgsProduct({{0, 1, 2, 3}, {1, 10}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_HeatSources)->ArgsProduct({{1}, {30}})->Unit(benchmark::kMillisecond);

void BM_FarthestPointSampling(benchmark::State& state) {
  const auto* m = mesh_for(state);
  if (!m) return;
  const bsc::FastMarching fmm(m->V, m->F);
  for (auto _ : state) {
    auto s = bsc::farthest_point_sampling(fmm, static_cast<int>(state.range(1)), -1);
    benchmark::DoNotOptimize(s.samples.data());
  }
}
BENCHMARK(BM_FarthestPointSampling)
    ->ArgsProduct({{0, 1, 2, 3}, {200}})
    ->Unit(benchmark::kMillisecond);

// What the correspondence stage does per target frame: operators, 50 eigenpairs, SIHKS,
// heat geodesics from 20 sources.
void BM_PerFrameGeometry(benchmark::State& state) {
  const auto* m = mesh_for(state);
  if (!m) return;
  std::vector<int> sources;
  for (int i = 0; i < 20; ++i) sources.push_back((i * 7919 + 5) % static_cast<int>(m->V.rows()));
  for (auto _ : state) {
    auto ops = std::make_shared<const bsc::MeshOperators>(bsc::mesh_operators(m->V, m->F));
    const auto s = bsc::laplace_spectrum(*ops, static_cast<int>(state.range(1)));
    const auto d = bsc::scale_invariant_hks(s);
    const bsc::HeatGeodesicSolver heat(m->V, m->F, ops);
    const auto g = heat.distances(sources);
    benchmark::DoNotOptimize(d.data());
    benchmark::DoNotOptimize(g.data());
  }
}
BENCHMARK(BM_PerFrameGeometry)->ArgsProduct({{1}, {30, 50, 100}})->Unit(benchmark::kMillisecond);

}  // namespace

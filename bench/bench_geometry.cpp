// Geometry core on the crane frame: operators, factorisation, spectrum, SIHKS, geodesics.
#include <cmath>
#include <map>
#include <memory>

#include "bench_support.h"
#include "operators.h"
#include "spectrum.h"
#include "validation.h"

namespace {

const bsc::Mesh* crane(benchmark::State& state) {
  static std::unique_ptr<bsc::Mesh> mesh;
  if (!mesh) {
    const auto dir = bsc::bench::shared_data(state, "vlasic-crane/mesh_0000.obj");
    if (dir.empty()) return nullptr;
    mesh = std::make_unique<bsc::Mesh>(bsc::load_mesh(dir).mesh);
  }
  return mesh.get();
}

void BM_LaplacianAndMass(benchmark::State& state) {
  const auto* m = crane(state);
  if (!m) return;
  for (auto _ : state) {
    auto L = bsc::cotangent_laplacian(m->V, m->F);
    auto M = bsc::lumped_mass(m->V, m->F);
    benchmark::DoNotOptimize(L.valuePtr());
    benchmark::DoNotOptimize(M.data());
  }
}
BENCHMARK(BM_LaplacianAndMass)->Unit(benchmark::kMillisecond);

void BM_Factorize(benchmark::State& state) {
  const auto* m = crane(state);
  if (!m) return;
  auto L = bsc::cotangent_laplacian(m->V, m->F);
  auto M = bsc::lumped_mass(m->V, m->F);
  bsc::SparseMatrix A = L + 1e-4 * bsc::diagonal_matrix(M);
  bsc::CholeskyOptions o;
  o.method = static_cast<bsc::CholeskyMethod>(state.range(0));
  long nnz = 0;
  for (auto _ : state) {
    bsc::SparseCholesky c(A, o);
    nnz = c.factor_nonzeros();
    benchmark::DoNotOptimize(nnz);
  }
  state.counters["nnzL"] = static_cast<double>(nnz);
}
BENCHMARK(BM_Factorize)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

void BM_Solve(benchmark::State& state) {
  const auto* m = crane(state);
  if (!m) return;
  auto L = bsc::cotangent_laplacian(m->V, m->F);
  auto M = bsc::lumped_mass(m->V, m->F);
  bsc::SparseMatrix A = L + 1e-4 * bsc::diagonal_matrix(M);
  bsc::CholeskyOptions o;
  o.method = static_cast<bsc::CholeskyMethod>(state.range(0));
  bsc::SparseCholesky c(A, o);
  const int cols = static_cast<int>(state.range(1));
  Eigen::MatrixXd B = Eigen::MatrixXd::Random(A.rows(), cols), X(A.rows(), cols);
  for (auto _ : state) {
    c.solve(B.data(), X.data(), cols);
    benchmark::DoNotOptimize(X.data());
  }
}
BENCHMARK(BM_Solve)->ArgsProduct({{1, 2}, {1, 8, 32}})->Unit(benchmark::kMicrosecond);

void BM_Spectrum(benchmark::State& state) {
  const auto* m = crane(state);
  if (!m) return;
  bsc::OperatorOptions oo;
  oo.cholesky.method = bsc::CholeskyMethod::Simplicial;
  const auto ops = bsc::mesh_operators(m->V, m->F, oo);
  bsc::SpectrumOptions so;
  so.ncv = static_cast<int>(state.range(1));
  so.tolerance = std::pow(10.0, -static_cast<double>(state.range(2)));
  bsc::Spectrum s;
  for (auto _ : state) {
    s = bsc::laplace_spectrum(ops, static_cast<int>(state.range(0)), so);
    benchmark::DoNotOptimize(s.values.data());
  }
  state.counters["restarts"] = s.restarts;
  state.counters["solves"] = s.solves;
}
BENCHMARK(BM_Spectrum)->ArgsProduct({{30, 100}, {0}, {8}})->Unit(benchmark::kMillisecond);

}  // namespace

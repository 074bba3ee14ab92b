// The source skeleton stage: contraction + connectivity surgery + joint skeleton on one
// crane frame (10k vertices), and how it grows from 2.5k to 160k vertices (the crane
// decimated with OpenMesh's quadric decimater, subdivided with Loop subdivision).
// Run: bsc-bench --benchmark_filter=Skeleton --benchmark_repetitions=5
//      --benchmark_report_aggregates_only=true   (medians are what to quote)
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>
#include <OpenMesh/Tools/Subdivider/Uniform/LoopT.hh>
#include <map>

#include "bench_support.h"
#include "contraction.h"
#include "curve_skeleton.h"
#include "joint_skeleton.h"
#include "source_skeleton.h"
#include "validation.h"
#include "winding_number.h"

namespace {

struct DoubleTraits : public OpenMesh::DefaultTraits {
  typedef OpenMesh::Vec3d Point;
  typedef OpenMesh::Vec3d Normal;
};
using TriMesh = OpenMesh::TriMesh_ArrayKernelT<DoubleTraits>;

TriMesh to_openmesh(const bsc::Mesh& m) {
  TriMesh t;
  std::vector<TriMesh::VertexHandle> vh;
  for (int v = 0; v < m.num_vertices(); ++v) vh.push_back(t.add_vertex(TriMesh::Point(m.V(v, 0), m.V(v, 1), m.V(v, 2))));
  for (int f = 0; f < m.num_faces(); ++f) t.add_face(vh[m.F(f, 0)], vh[m.F(f, 1)], vh[m.F(f, 2)]);
  return t;
}

bsc::Mesh from_openmesh(TriMesh& t) {
  t.garbage_collection();
  bsc::Mesh m;
  m.V.resize(t.n_vertices(), 3);
  for (auto v : t.vertices()) {
    const auto p = t.point(v);
    m.V.row(v.idx()) << p[0], p[1], p[2];
  }
  m.F.resize(t.n_faces(), 3);
  for (auto f : t.faces()) {
    int k = 0;
    for (auto v : t.fv_range(f)) m.F(f.idx(), k++) = v.idx();
  }
  return m;
}

// The crane frame 0 at about `vertices` vertices (2.5k, 10k, 40k, 160k).
const bsc::Mesh* crane_at(benchmark::State& state, int vertices) {
  static std::map<int, bsc::Mesh> cache;
  if (auto it = cache.find(vertices); it != cache.end()) return &it->second;
  const auto file = bsc::bench::shared_data(state, "vlasic-crane/mesh_0000.obj");
  if (file.empty()) return nullptr;
  const bsc::Mesh original = bsc::load_mesh(file).mesh;
  TriMesh t = to_openmesh(original);
  if (vertices < original.num_vertices()) {
    t.request_vertex_status();
    t.request_edge_status();
    t.request_face_status();
    OpenMesh::Decimater::DecimaterT<TriMesh> decimater(t);
    OpenMesh::Decimater::ModQuadricT<TriMesh>::Handle quadric;
    decimater.add(quadric);
    decimater.initialize();
    decimater.decimate_to(vertices);
  } else {
    OpenMesh::Subdivider::Uniform::LoopT<TriMesh> loop;
    int steps = 0;
    for (int n = original.num_vertices(); n * 3 < vertices; n *= 4) ++steps;
    loop.attach(t);
    loop(steps);
    loop.detach();
  }
  return &cache.emplace(vertices, from_openmesh(t)).first->second;
}

void BM_SkeletonExtraction(benchmark::State& state) {
  const bsc::Mesh* mesh = crane_at(state, static_cast<int>(state.range(0)));
  if (!mesh) return;
  std::map<std::string, double> stage_sum;
  int joints = 0, iterations = 0;
  for (auto _ : state) {
    const bsc::SourceSkeleton s = bsc::extract_source_skeleton(*mesh);
    for (const auto& [stage, ms] : s.timings_ms) stage_sum[stage] += ms;
    joints = s.skeleton.size();
    benchmark::DoNotOptimize(s.vertex_joint.data());
  }
  for (const auto& [stage, ms] : stage_sum) state.counters[stage + "_ms"] = ms / static_cast<double>(state.iterations());
  state.counters["vertices"] = mesh->num_vertices();
  state.counters["joints"] = joints;
  (void)iterations;
}
BENCHMARK(BM_SkeletonExtraction)
    ->Arg(2500)->Arg(10000)->Arg(40000)->Arg(160000)
    ->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime()->Iterations(1);

void BM_SkeletonContraction(benchmark::State& state) {
  const bsc::Mesh* mesh = crane_at(state, static_cast<int>(state.range(0)));
  if (!mesh) return;
  int iterations = 0;
  for (auto _ : state) iterations = bsc::contract_mesh(*mesh).iterations;
  state.counters["steps"] = iterations;
}
BENCHMARK(BM_SkeletonContraction)->Arg(10000)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

void BM_SkeletonSurgery(benchmark::State& state) {
  const bsc::Mesh* mesh = crane_at(state, static_cast<int>(state.range(0)));
  if (!mesh) return;
  const bsc::ContractionResult c = bsc::contract_mesh(*mesh);
  int nodes = 0;
  for (auto _ : state) nodes = bsc::collapse_to_curve_skeleton(c.V, mesh->F).num_nodes();
  state.counters["nodes"] = nodes;
}
BENCHMARK(BM_SkeletonSurgery)->Arg(10000)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

// The metric's inside check: ~20 joints against a 20k-face frame; x 175 frames.
void BM_WindingNumbersPerFrame(benchmark::State& state) {
  const bsc::Mesh* mesh = crane_at(state, 10000);
  if (!mesh) return;
  const bsc::SourceSkeleton s = bsc::extract_source_skeleton(*mesh);
  const bsc::Vertices joints = s.skeleton.positions();
  for (auto _ : state) benchmark::DoNotOptimize(bsc::winding_numbers(mesh->V, mesh->F, joints, 1).data());
  state.counters["joints"] = joints.rows();
  state.counters["faces"] = mesh->num_faces();
}
BENCHMARK(BM_WindingNumbersPerFrame)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

}  // namespace

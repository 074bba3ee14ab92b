// glTF export (and read-back) of a crane-sized rig: 10k vertices, 20 joints, 175 frames.
#include <unistd.h>

#include <cmath>

#include "bench_support.h"
#include "gltf_export.h"
#include "gltf_import.h"

namespace {

// A 1.8 m tube of 100 rings x 100 segments (10,000 vertices) on a 20-joint chain, Gaussian
// weights on the four nearest joints, every joint swinging in every frame.
bsc::Rig crane_sized_rig() {
  constexpr int kRings = 100, kSegments = 100, kJoints = 20, kFrames = 175;
  constexpr double kHeight = 1.8, kRadius = 0.15;
  bsc::Rig rig;
  rig.source_file = "bench/tube.obj";
  rig.fps = 30;
  rig.bind_mesh.V.resize(kRings * kSegments, 3);
  for (int r = 0; r < kRings; ++r)
    for (int s = 0; s < kSegments; ++s) {
      const double phi = 2 * M_PI * s / kSegments;
      rig.bind_mesh.V.row(r * kSegments + s) << kRadius * std::cos(phi), kHeight * r / (kRings - 1),
          kRadius * std::sin(phi);
    }
  rig.bind_mesh.F.resize(2 * (kRings - 1) * kSegments, 3);
  int f = 0;
  for (int r = 0; r + 1 < kRings; ++r)
    for (int s = 0; s < kSegments; ++s) {
      const int a = r * kSegments + s, b = r * kSegments + (s + 1) % kSegments;
      rig.bind_mesh.F.row(f++) << a, a + kSegments, b + kSegments;
      rig.bind_mesh.F.row(f++) << a, b + kSegments, b;
    }
  const double segment = kHeight / kJoints;
  for (int j = 0; j < kJoints; ++j)
    rig.skeleton.joints.push_back(
        {"joint_" + std::to_string(j), j - 1, Eigen::Vector3d(0, j * segment, 0)});
  const int n = rig.bind_mesh.num_vertices();
  rig.weights.joints.setZero(n, bsc::kMaxInfluences);
  rig.weights.weights.setZero(n, bsc::kMaxInfluences);
  for (int i = 0; i < n; ++i) {
    const double u = rig.bind_mesh.V(i, 1) / segment - 0.5;
    const int first = std::clamp(static_cast<int>(std::floor(u)) - 1, 0, kJoints - 4);
    double sum = 0;
    for (int k = 0; k < 4; ++k) {
      const double d = u - (first + k);
      rig.weights.joints(i, k) = first + k;
      sum += rig.weights.weights(i, k) = std::exp(-d * d);
    }
    rig.weights.weights.row(i) /= sum;
  }
  for (int k = 0; k < kFrames; ++k) {
    bsc::RigFrame frame;
    frame.file = "bench/frame_" + std::to_string(k) + ".obj";
    for (int j = 0; j < kJoints; ++j) {
      const Eigen::Quaterniond local(
          Eigen::AngleAxisd(0.3 * std::sin(0.1 * k + j), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(0.2 * std::cos(0.07 * k - j), Eigen::Vector3d::UnitX()));
      const bsc::RigidTransform offset{
          local, j == 0 ? rig.skeleton.joints[0].position : Eigen::Vector3d(0, segment, 0)};
      frame.global.push_back(j == 0 ? offset : frame.global[j - 1] * offset);
    }
    rig.frames.push_back(std::move(frame));
  }
  return rig;
}

std::filesystem::path bench_dir() {
  const auto dir =
      std::filesystem::temp_directory_path() / ("bsc-bench-gltf-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

void BM_ExportRig(benchmark::State& state) {
  const bsc::Rig rig = crane_sized_rig();
  const auto dir = bench_dir();
  const auto out = dir / (state.range(0) ? "rig.gltf" : "rig.glb");
  for (auto _ : state) bsc::export_rig_gltf(rig, out);
  state.counters["MB"] =
      static_cast<double>(std::filesystem::file_size(out) +
                          (state.range(0) ? std::filesystem::file_size(dir / "rig.bin") : 0)) /
      1e6;
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_ExportRig)
    ->ArgName("gltf")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_ImportRig(benchmark::State& state) {
  const auto dir = bench_dir();
  bsc::export_rig_gltf(crane_sized_rig(), dir / "rig.glb");
  for (auto _ : state) benchmark::DoNotOptimize(bsc::import_rig_gltf(dir / "rig.glb"));
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_ImportRig)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

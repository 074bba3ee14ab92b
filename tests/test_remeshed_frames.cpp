// Frames that share nothing with the source but the body: the bundled walk's frames each
// decimated to a vertex count of their own (a new triangulation) and every vertex left slid
// part of the way along one of its original edges (new positions, still on the original
// surface). The rig is bound to the source mesh, so it can still be skinned and compared
// with the original frames: it must reproduce them about as well as the rig found from the
// original frames themselves, with the same skeleton in every frame.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "mesh_io.h"
#include "remesh.h"
#include "test_support.h"
#include "validation.h"

namespace bsc {
namespace {

namespace fs = std::filesystem;

// A copy of `mesh` with about `vertices` vertices: decimated, then each vertex moved a random
// 0-40 % of the way to a neighbour it had in `mesh` (a point of the original surface).
Mesh remeshed_copy(const Mesh& mesh, int vertices, unsigned seed) {
  Decimation coarse = decimate(mesh, vertices);
  std::vector<int> next_in_face(mesh.num_vertices(), -1);
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int c = 0; c < 3; ++c) next_in_face[mesh.F(f, c)] = mesh.F(f, (c + 1) % 3);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> share(0.0, 0.4);
  for (int i = 0; i < coarse.mesh.num_vertices(); ++i) {
    const int original = coarse.kept[i], neighbour = next_in_face[original];
    if (neighbour < 0) continue;
    const double u = share(rng);
    coarse.mesh.V.row(i) = (1 - u) * mesh.V.row(original) + u * mesh.V.row(neighbour);
  }
  return coarse.mesh;
}

TEST(RemeshedFrames, GiveTheRigOfTheOriginalFrames) {
  const fs::path bundled = test::source_dir() / "assets" / "cesiumman" / "frames";
  test::TempDir dir;
  const fs::path originals = dir / "originals", remeshed = dir / "remeshed";
  fs::create_directories(originals);
  fs::create_directories(remeshed);
  int source_vertices = 0;
  for (int k = 0; k < 24; k += 3) {
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%03d.obj", k);
    fs::create_symlink(bundled / name, originals / name);
    const Mesh mesh = load_mesh(bundled / name).mesh;
    if (k == 0) source_vertices = mesh.num_vertices();
    // 70-95 % of the source's vertex count, a different count in every frame.
    const int target = mesh.num_vertices() * (70 + 25 * ((k * 7) % 24) / 24) / 100;
    const Mesh copy = remeshed_copy(mesh, target, static_cast<unsigned>(k));
    ASSERT_LT(copy.num_vertices(), mesh.num_vertices());
    write_obj(remeshed / name, copy);
  }
  const fs::path source = bundled / "frame_000.obj";
  const auto on_originals =
      test::rig_and_evaluate(source, originals, originals, dir / "rig_originals");
  const auto on_remeshed =
      test::rig_and_evaluate(source, remeshed, originals, dir / "rig_remeshed");
  const double rmse_originals = on_originals["skinning_rmse_percent_of_diagonal"].get<double>();
  const double rmse_remeshed = on_remeshed["skinning_rmse_percent_of_diagonal"].get<double>();
  std::cout
      << "[ info ] skinning RMSE against the original frames (% of the diagonal): rig from them "
      << rmse_originals << ", from their remeshed copies " << rmse_remeshed << " (source "
      << source_vertices << " vertices)\n";
  EXPECT_EQ(on_remeshed["frames"].get<int>(), 8);
  EXPECT_LT(rmse_remeshed, 1.3 * rmse_originals + 0.05);
  EXPECT_LT(on_remeshed["bone_length_cv_max"].get<double>(),
            on_originals["bone_length_cv_max"].get<double>() + 0.02);
  // Inside is judged against the original frames, whose surface the copies' chords cut
  // slightly inside of; the job keeps joints inside the frames it was given (measured: one
  // joint of 176 just outside an original frame; two since the tolerances' length scale
  // became the principal box diagonal, mesh.h).
  EXPECT_GE(on_remeshed["inside_rate"].get<double>(), 0.98);
}

}  // namespace
}  // namespace bsc

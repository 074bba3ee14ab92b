// Unusual but readable input through `bsc skeleton`, `bsc correspond` and `bsc rig`:
// several components, holes, zero-area faces, point clouds, other units, frames with
// another vertex count, shapes that are not people. Each gives a result with the problem
// reported (notes) or exit 2 with a message naming the file; never a crash or a hang.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "bad_corpus.h"
#include "mesh_io.h"
#include "remesh.h"
#include "skeleton.h"
#include "test_support.h"
#include "validation.h"
#include "voxel_shapes.h"

namespace bsc {
namespace {

namespace fs = std::filesystem;

Mesh join(const Mesh& a, const Mesh& b) {
  Mesh m;
  m.V.resize(a.V.rows() + b.V.rows(), 3);
  m.V << a.V, b.V;
  m.F.resize(a.F.rows() + b.F.rows(), 3);
  m.F << a.F, b.F.array() + static_cast<int>(a.V.rows());
  return m;
}

Mesh without_faces(const Mesh& m, const std::vector<int>& drop) {
  Mesh out{m.V, Faces(m.F.rows() - static_cast<Eigen::Index>(drop.size()), 3)};
  for (int f = 0, k = 0; f < m.F.rows(); ++f)
    if (std::find(drop.begin(), drop.end(), f) == drop.end()) out.F.row(k++) = m.F.row(f);
  return out;
}

// A chair: seat, back and four legs of voxels (one connected surface, not a person).
Mesh chair() {
  test::VoxelGrid g(9, 16, 9);
  g.fill(1, 6, 1, 8, 8, 8);     // seat
  g.fill(1, 8, 6, 8, 15, 8);    // back
  for (int x : {1, 6})
    for (int z : {1, 6}) g.fill(x, 0, z, x + 2, 6, z + 2);  // legs
  return test::voxel_surface(g, 1, 0.05);
}

// A run that either succeeded (exit 0) or refused the input with exit 2 and a message
// naming the file. Anything else (a signal, a timeout, an internal error) fails.
void expect_result_or_refusal(const test::CommandResult& r, const std::string& file, const std::string& what) {
  EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 2) << what << ": exit " << r.exit_code << "\n" << r.err;
  if (r.exit_code == 2) {
    EXPECT_TRUE(test::contains_text(r.err, file)) << what << ": " << r.err;
  }
}

struct Shape {
  std::string name;
  Mesh mesh;
};

std::vector<Shape> odd_shapes() {
  const Mesh sphere = test::icosphere(3);
  Mesh far_sphere = test::icosphere(2, 0.3);
  far_sphere.V.col(0).array() += 4.0;
  return {{"sphere", sphere},
          {"torus", test::torus(48, 24, 1.0, 0.35)},
          {"chair", chair()},
          {"two_components", join(sphere, far_sphere)},
          {"holes", without_faces(sphere, {0, 1, 2, 100, 400, 401})},
          {"open_grid", test::grid(20)}};
}

TEST(BadInputShapes, SkeletonGivesAResultOrAClearRefusal) {
  test::TempDir dir;
  for (const auto& shape : odd_shapes()) {
    const auto file = dir / (shape.name + ".obj");
    write_obj(file, shape.mesh);
    const auto out = dir / (shape.name + ".skeleton.json");
    const auto r = test::run_bsc({"skeleton", file.string(), "--out", out.string(), "--json"}, 300);
    expect_result_or_refusal(r, file.string(), "skeleton " + shape.name);
    if (r.exit_code != 0) continue;
    const Skeleton s = read_skeleton(out);  // a valid skeleton file (one root, no cycle)
    EXPECT_GE(s.size(), 1) << shape.name;
    const auto summary = nlohmann::json::parse(r.out);
    // Not a person: that is reported, not hidden.
    if (shape.name == "sphere" || shape.name == "torus") {
      EXPECT_FALSE(summary.value("human", false)) << shape.name << ": " << r.out;
    }
    if (shape.name == "two_components") {
      EXPECT_TRUE(test::contains_text(summary["notes"].dump(), "component")) << r.out;
    }
  }
}

TEST(BadInputShapes, RigOnNonHumanShapesGivesAResultOrAClearRefusal) {
  test::TempDir dir;
  for (const auto& shape : odd_shapes()) {
    if (shape.name == "open_grid" || shape.name == "holes") continue;  // covered by skeleton
    const auto file = dir / (shape.name + ".obj");
    write_obj(file, shape.mesh);
    const auto out = dir / ("rig_" + shape.name);
    const auto r = test::run_bsc(
        {"rig", "--quiet", "--source", file.string(), "--frames", file.string(), "--out", out.string()}, 600);
    expect_result_or_refusal(r, file.string(), "rig " + shape.name);
    if (r.exit_code == 0) {
      const auto report = nlohmann::json::parse(test::read_text(out / "report.json"));
      EXPECT_TRUE(report.contains("source")) << shape.name;
    }
  }
}

TEST(BadInputShapes, RepairableFilesAreRepairedAndReported) {
  test::TempDir dir;
  // A sphere with zero-area faces (a repeated corner) and a duplicate face added.
  Mesh m = test::icosphere(3);
  Faces extra(m.F.rows() + 2, 3);
  extra << m.F, m.F(0, 0), m.F(0, 0), m.F(0, 1), m.F.row(5);
  m.F = extra;
  const auto file = dir / "degenerate.obj";
  write_obj(file, m);
  auto r = test::run_bsc({"skeleton", file.string(), "--out", (dir / "s.json").string(), "--json"}, 300);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto notes = nlohmann::json::parse(r.out)["notes"].dump();
  EXPECT_TRUE(test::contains_text(notes, "removed")) << notes;
}

// Point sets are targets (point_set_target.h), never sources; a point-set target needs
// enough points for its one-rings and spectrum.
TEST(BadInputShapes, PointCloudsAreRefusedAsSourcesAndTooSmallAsFrames) {
  test::TempDir dir;
  const Mesh sphere = test::icosphere(2);
  const auto cloud = dir / "cloud.xyz", small = dir / "small.xyz";
  {
    std::ofstream out(cloud), out_small(small);
    for (int v = 0; v < sphere.V.rows(); ++v) {
      out << sphere.V(v, 0) << ' ' << sphere.V(v, 1) << ' ' << sphere.V(v, 2) << '\n';
      if (v < 50) out_small << sphere.V(v, 0) << ' ' << sphere.V(v, 1) << ' ' << sphere.V(v, 2) << '\n';
    }
  }
  const auto good = dir / "good.obj";
  write_obj(good, sphere);
  auto r = test::run_bsc({"skeleton", cloud.string(), "--out", (dir / "s.json").string()}, 60);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(test::contains_text(r.err, "no faces")) << r.err;
  r = test::run_bsc({"correspond", cloud.string(), good.string(), "--out", (dir / "m.txt").string()}, 60);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(test::contains_text(r.err, "no faces")) << r.err;
  r = test::run_bsc({"correspond", good.string(), small.string(), "--out", (dir / "m.txt").string()}, 60);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(test::contains_text(r.err, small.string())) << r.err;
  EXPECT_TRUE(test::contains_text(r.err, "no faces")) << r.err;
  r = test::run_bsc({"info", cloud.string()}, 60);
  EXPECT_EQ(r.exit_code, 2) << r.err;  // info reports the file as a point set (no faces)
  EXPECT_TRUE(test::contains_text(r.out, "vertices        " + std::to_string(sphere.V.rows()))) << r.out;
}

// `bsc correspond` writes one map line per vertex of the source file, also when the loader
// dropped some (here an unreferenced last vertex): those lines are -1.
TEST(BadInputShapes, CorrespondWritesALinePerSourceFileVertex) {
  test::TempDir dir;
  Mesh sphere = test::icosphere(3);
  const auto target = dir / "target.obj", source = dir / "source.obj";
  write_obj(target, sphere);
  const Eigen::Index n = sphere.V.rows();
  sphere.V.conservativeResize(n + 1, 3);
  sphere.V.row(n) << 5, 5, 5;  // in no face
  write_obj(source, sphere);
  const auto map = dir / "m.txt";
  const auto r =
      test::run_bsc({"correspond", source.string(), target.string(), "--out", map.string()}, 300);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(map);
  std::vector<int> lines;
  for (int v; in >> v;) lines.push_back(v);
  ASSERT_EQ(static_cast<Eigen::Index>(lines.size()), n + 1);
  EXPECT_EQ(lines.back(), -1);
  for (Eigen::Index v = 0; v < n; ++v) {
    EXPECT_GE(lines[v], 0) << v;
    EXPECT_LT(lines[v], n) << v;
  }
}

// The pipeline is scale-invariant: the same pose in millimetres gives the same skeleton
// (scaled) and the same correspondence.
TEST(BadInputShapes, AFrameInMillimetresGivesTheScaledSkeletonAndTheSameMap) {
  BSC_REQUIRE_SHARED(metres, "cesiumman/frames/frame_000.obj");
  BSC_REQUIRE_SHARED(target, "cesiumman/frames/frame_010.obj");
  test::TempDir dir;
  const LoadedMesh loaded = load_mesh(metres);
  Mesh mm = loaded.mesh;
  mm.V *= 1000.0;
  const auto mm_file = dir / "frame_000_mm.obj";
  write_obj(mm_file, mm);
  const auto m_file = dir / "frame_000_m.obj";  // the same vertex order as mm_file
  write_obj(m_file, loaded.mesh);

  auto r = test::run_bsc({"skeleton", m_file.string(), "--out", (dir / "m.json").string()}, 300);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = test::run_bsc({"skeleton", mm_file.string(), "--out", (dir / "mm.json").string()}, 300);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Skeleton sm = read_skeleton(dir / "m.json"), smm = read_skeleton(dir / "mm.json");
  ASSERT_EQ(sm.size(), smm.size());
  const double diagonal = (loaded.mesh.V.colwise().maxCoeff() - loaded.mesh.V.colwise().minCoeff()).norm();
  for (int j = 0; j < sm.size(); ++j) {
    EXPECT_EQ(sm.joints[j].name, smm.joints[j].name);
    EXPECT_EQ(sm.joints[j].parent, smm.joints[j].parent);
    EXPECT_LT((smm.joints[j].position / 1000.0 - sm.joints[j].position).norm(), 0.01 * diagonal) << sm.joints[j].name;
  }

  // The same pair in millimetres gives the same map (every stage is scale-invariant).
  const LoadedMesh target_loaded = load_mesh(target);
  Mesh target_mm = target_loaded.mesh;
  target_mm.V *= 1000.0;
  const auto target_m_file = dir / "target_m.obj", target_mm_file = dir / "target_mm.obj";
  write_obj(target_m_file, target_loaded.mesh);
  write_obj(target_mm_file, target_mm);
  auto read_map = [](const fs::path& p) {
    std::vector<int> map;
    std::ifstream in(p);
    for (int x = 0; in >> x;) map.push_back(x);
    return map;
  };
  auto agreement = [](const std::vector<int>& a, const std::vector<int>& b) {
    int same = 0;
    for (size_t i = 0; i < std::min(a.size(), b.size()); ++i) same += a[i] == b[i];
    return same;
  };
  r = test::run_bsc({"correspond", m_file.string(), target_m_file.string(), "--out", (dir / "m.map").string()}, 300);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = test::run_bsc({"correspond", mm_file.string(), target_mm_file.string(), "--out", (dir / "mm.map").string()}, 300);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto m_map = read_map(dir / "m.map"), mm_map = read_map(dir / "mm.map");
  ASSERT_EQ(m_map.size(), static_cast<size_t>(loaded.mesh.num_vertices()));
  ASSERT_EQ(mm_map.size(), m_map.size());
  EXPECT_GT(agreement(m_map, mm_map), 0.99 * m_map.size());

  // Mixed units (a millimetre source, a metre target) must still give a complete map.
  r = test::run_bsc({"correspond", mm_file.string(), target_m_file.string(), "--out", (dir / "mixed.map").string()}, 300);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto mixed = read_map(dir / "mixed.map");
  ASSERT_EQ(mixed.size(), m_map.size());
  for (int t : mixed) ASSERT_TRUE(t >= 0 && t < target_loaded.mesh.num_vertices());
  std::cout << "[ info ] mixed units (mm source, m target): the map agrees with the metre one at "
            << agreement(m_map, mixed) << " of " << m_map.size() << " vertices\n";
}

TEST(BadInputShapes, FramesWithAnotherVertexCountAreProcessed) {
  BSC_REQUIRE_SHARED(source, "cesiumman/frames/frame_000.obj");
  BSC_REQUIRE_SHARED(other, "cesiumman/frames/frame_012.obj");
  test::TempDir dir;
  const auto frames = dir / "frames";
  fs::create_directories(frames);
  fs::copy_file(other, frames / "frame_012.obj");
  const Decimation coarse = decimate(load_mesh(other).mesh, 1500);  // another triangulation and count
  write_obj(frames / "frame_012_coarse.obj", coarse.mesh);
  const Mesh fine = loop_subdivide(load_mesh(other).mesh, 1);
  write_obj(frames / "frame_012_fine.obj", fine);
  const auto out = dir / "out";
  const auto r = test::run_bsc({"rig", "--quiet", "--source", source.string(), "--frames", frames.string(), "--out",
                                out.string()},
                               600);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto report = nlohmann::json::parse(test::read_text(out / "report.json"));
  EXPECT_EQ(report["quality"]["skipped_frames"].get<int>(), 0) << report.dump(1);
  const auto skeletons = nlohmann::json::parse(test::read_text(out / "skeletons.json"));
  EXPECT_EQ(skeletons["frames"].size(), 3u);
}

}  // namespace
}  // namespace bsc

// Point-set targets end to end (issue 10): `bsc rig` on crane frames given as points only
// (faces dropped, order shuffled, half the points removed) against the same run on the full
// meshes, both rigs evaluated on the full meshes (`bsc eval-rig --truth`).
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numeric>
#include <random>

#include "bad_corpus.h"
#include "errors.h"
#include "mesh_io.h"
#include "point_set_target.h"
#include "test_support.h"
#include "validation.h"

namespace bsc {
namespace {

namespace fs = std::filesystem;

// Half the vertices of `mesh`, in random order, as an .xyz file.
void write_half_shuffled_points(const Mesh& mesh, const fs::path& file, unsigned seed) {
  std::vector<int> order(mesh.num_vertices());
  std::iota(order.begin(), order.end(), 0);
  std::mt19937 rng(seed);
  std::shuffle(order.begin(), order.end(), rng);
  std::ofstream out(file);
  out.precision(9);
  for (size_t i = 0; i < order.size() / 2; ++i)
    out << mesh.V(order[i], 0) << ' ' << mesh.V(order[i], 1) << ' ' << mesh.V(order[i], 2) << '\n';
}

nlohmann::json joints_of(const fs::path& rig_dir) {
  return nlohmann::json::parse(test::read_text(rig_dir / "skeletons.json"))["frames"];
}

nlohmann::json evaluate(const fs::path& rig_dir, const fs::path& truth) {
  const auto r =
      test::run_bsc({"eval-rig", rig_dir.string(), "--truth", truth.string(), "--json"}, 300);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return nlohmann::json::parse(r.out);
}

TEST(PointSetRig, CraneFramesAsHalfShuffledPointsRigLikeTheMeshes) {
  BSC_REQUIRE_SHARED(source, "vlasic-crane/mesh_0000.obj");
  test::TempDir dir;
  const fs::path meshes = dir / "meshes", points = dir / "points";
  fs::create_directories(meshes);
  fs::create_directories(points);
  double height = 0;
  for (int frame : {0, 30, 80, 100}) {
    char name[32];
    std::snprintf(name, sizeof name, "mesh_%04d", frame);
    BSC_REQUIRE_SHARED(file, std::string("vlasic-crane/") + name + ".obj");
    fs::copy_file(file, meshes / (std::string(name) + ".obj"));
    const Mesh mesh = load_mesh(file).mesh;
    write_half_shuffled_points(mesh, points / (std::string(name) + ".xyz"), 100 + frame);
    if (frame == 0) height = mesh.V.col(1).maxCoeff() - mesh.V.col(1).minCoeff();
  }
  for (const auto& [frames, out] :
       {std::pair{meshes, dir / "rig_meshes"}, std::pair{points, dir / "rig_points"}}) {
    const auto r = test::run_bsc({"rig", "--quiet", "--threads", "2", "--source", source.string(),
                                  "--frames", frames.string(), "--out", out.string()},
                                 900);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(test::contains_text(r.out, "rigged 4 of 4 frames")) << r.out;
  }
  const auto report = nlohmann::json::parse(test::read_text(dir / "rig_points" / "report.json"));
  for (const auto& f : report["frames"]) {
    EXPECT_TRUE(f.value("point_set", false)) << f.dump();
    EXPECT_EQ(f["vertices"].get<int>(), 5001) << f.dump();
  }

  // The skeletons transferred onto the points lie where those transferred onto the meshes do.
  const auto mesh_joints = joints_of(dir / "rig_meshes"),
             point_joints = joints_of(dir / "rig_points");
  ASSERT_EQ(mesh_joints.size(), point_joints.size());
  double sum = 0;
  int count = 0;
  for (size_t f = 0; f < mesh_joints.size(); ++f) {
    const auto &a = mesh_joints[f]["positions"], &b = point_joints[f]["positions"];
    ASSERT_EQ(a.size(), b.size());
    for (size_t j = 0; j < a.size(); ++j, ++count) {
      double d2 = 0;
      for (int c = 0; c < 3; ++c) d2 += std::pow(a[j][c].get<double>() - b[j][c].get<double>(), 2);
      sum += std::sqrt(d2);
    }
  }
  const double mean_distance = sum / std::max(1, count);
  std::cout << "mean joint distance, points vs meshes: " << mean_distance / height
            << " of the body height\n";
  EXPECT_LT(mean_distance, 0.03 * height);

  // Both rigs played back onto the full meshes: the point-set rig about as good, with its
  // joints inside the true surfaces about as often.
  const auto on_meshes = evaluate(dir / "rig_meshes", meshes),
             on_points = evaluate(dir / "rig_points", meshes);
  const double rmse_meshes = on_meshes["skinning_rmse_percent_of_diagonal"].get<double>();
  const double rmse_points = on_points["skinning_rmse_percent_of_diagonal"].get<double>();
  std::cout << "skinning RMSE on the full meshes (% of the diagonal): mesh targets " << rmse_meshes
            << ", point-set targets " << rmse_points << "\n";
  EXPECT_LT(rmse_points, 1.5 * rmse_meshes + 0.5);
  EXPECT_LT(on_points["bone_length_cv_max"].get<double>(), 0.03);
  EXPECT_GT(on_points["inside_rate"].get<double>(), on_meshes["inside_rate"].get<double>() - 0.15);
}

TEST(PointSetRig, TargetsLoadAsPointsWhenAskedOrWithoutFaces) {
  test::TempDir dir;
  const Mesh sphere = test::icosphere(3);
  write_obj(dir / "sphere.obj", sphere);
  EXPECT_FALSE(load_target(dir / "sphere.obj", {}).mesh.is_point_set());
  const LoadedMesh points = load_target(dir / "sphere.obj", {}, true);
  EXPECT_TRUE(points.mesh.is_point_set());
  EXPECT_EQ(points.mesh.num_vertices(), sphere.num_vertices());
  Mesh few;
  few.V = sphere.V.topRows(kMinPointSetTargetPoints - 1);
  write_obj(dir / "few.obj", few);
  try {
    load_target(dir / "few.obj", {});
    ADD_FAILURE() << "too few points accepted";
  } catch (const InputError& e) {
    EXPECT_TRUE(test::contains_text(e.what(), "no faces")) << e.what();
    EXPECT_TRUE(test::contains_text(e.what(), "few.obj")) << e.what();
  }
  // A point set is never a source.
  const auto r =
      test::run_bsc({"rig", "--quiet", "--source", (dir / "few.obj").string(), "--frames",
                     (dir / "sphere.obj").string(), "--out", (dir / "rig").string()},
                    120);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(test::contains_text(r.err, "no faces")) << r.err;
}

}  // namespace
}  // namespace bsc

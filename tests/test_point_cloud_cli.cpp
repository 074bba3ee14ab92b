// `bsc points`: outputs and exit codes.
#include <gtest/gtest.h>

#include <fstream>

#include "mesh_io.h"
#include "one_rings.h"
#include "point_samples.h"
#include "test_support.h"
#include "validation.h"

namespace bsc {
namespace {

using test::read_rows;

std::filesystem::path write_xyz(const test::TempDir& dir, const Vertices& P) {
  const auto path = dir / "points.xyz";
  std::ofstream out(path);
  out.precision(17);
  out << "# a sphere\n";
  for (Eigen::Index i = 0; i < P.rows(); ++i)
    out << P(i, 0) << ' ' << P(i, 1) << ' ' << P(i, 2) << '\n';
  return path;
}

TEST(PointsCli, WritesRingsMeshNormalsAndSihks) {
  test::TempDir dir;
  const Vertices P = test::fibonacci_sphere_points(1500);
  const auto xyz = write_xyz(dir, P);
  const auto r = test::run_bsc({"points", xyz.string(), "--out-rings", (dir / "rings.txt").string(),
                                "--out-mesh", (dir / "rings.obj").string(), "--out-normals",
                                (dir / "normals.txt").string(), "--sihks",
                                (dir / "sihks.txt").string(), "--eigenpairs", "30"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("closed rings       1500 (100 %)"), std::string::npos) << r.out;

  const auto rings = read_rows(dir / "rings.txt");
  ASSERT_EQ(rings.size(), 1500u);
  for (size_t i = 0; i < rings.size(); ++i) {
    ASSERT_GE(rings[i].size(), 5u) << "line " << i;
    EXPECT_EQ(rings[i][0], "closed") << "line " << i;
    for (size_t a = 1; a < rings[i].size(); ++a) {
      const int j = std::stoi(rings[i][a]);
      EXPECT_TRUE(j >= 0 && j < 1500 && j != static_cast<int>(i)) << "line " << i;
    }
  }
  // The ring mesh of an even sample of a sphere is a closed surface on every point.
  const LoadedMesh mesh = load_mesh(dir / "rings.obj");
  EXPECT_EQ(mesh.mesh.num_vertices(), 1500);
  EXPECT_TRUE(mesh.report.stats.closed);
  EXPECT_EQ(mesh.report.stats.genus, 0);

  const auto normals = read_rows(dir / "normals.txt");
  ASSERT_EQ(normals.size(), 1500u);
  for (size_t i = 0; i < normals.size(); ++i) {
    ASSERT_EQ(normals[i].size(), 6u);
    double dot = 0;
    for (int c = 0; c < 3; ++c) dot += std::stod(normals[i][c]) * std::stod(normals[i][c + 3]);
    EXPECT_GT(dot, 0.99) << "normal " << i << " not outward";
  }
  const auto sihks = read_rows(dir / "sihks.txt");
  ASSERT_EQ(sihks.size(), 1500u);
  for (const auto& row : sihks) ASSERT_EQ(row.size(), 16u);
}

TEST(PointsCli, MeshFilesNeedAsPoints) {
  test::TempDir dir;
  const Mesh sphere = test::icosphere(3);
  write_obj(dir / "sphere.obj", sphere);
  const auto refused = test::run_bsc({"points", (dir / "sphere.obj").string()});
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("--as-points"), std::string::npos) << refused.err;
  const auto accepted = test::run_bsc({"points", (dir / "sphere.obj").string(), "--as-points",
                                       "--out-rings", (dir / "r.txt").string()});
  EXPECT_EQ(accepted.exit_code, 0) << accepted.err;
  EXPECT_EQ(read_rows(dir / "r.txt").size(), static_cast<size_t>(sphere.num_vertices()));
}

TEST(PointsCli, BadInputsExitWithCode2) {
  test::TempDir dir;
  test::write_text(dir / "few.xyz", "0 0 0\n1 0 0\n0 1 0\n");
  const auto few = test::run_bsc({"points", (dir / "few.xyz").string()});
  EXPECT_EQ(few.exit_code, 2) << few.err;
  test::write_text(dir / "bad.xyz", "0 0 0\n1 zero 0\n");
  EXPECT_EQ(test::run_bsc({"points", (dir / "bad.xyz").string()}).exit_code, 2);
  EXPECT_EQ(test::run_bsc({"points", (dir / "missing.xyz").string()}).exit_code, 2);
  test::write_text(dir / "flat.xyz",
                   "0 0 0\n1 0 0\n2 0 0\n3 0 0\n4 0 0\n5 0 0\n6 0 0\n7 0 0\n8 0 0\n9 0 0\n");
  const auto line =
      test::run_bsc({"points", (dir / "flat.xyz").string(), "--sihks", (dir / "s.txt").string()});
  EXPECT_EQ(line.exit_code, 2) << line.err;
}

}  // namespace
}  // namespace bsc

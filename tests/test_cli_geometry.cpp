// `bsc sihks` and `bsc geodesic`: output format and exit codes.
#include <gtest/gtest.h>

#include <fstream>

#include "test_support.h"

namespace bsc {
namespace {

using test::read_rows;

// A torus written as OBJ, optionally with one unreferenced vertex in front (file vertex 0),
// which the loader drops: every output must still have one line per file vertex.
std::filesystem::path write_torus(const test::TempDir& dir, bool stray_vertex) {
  const Mesh t = test::torus(30, 16, 1.0, 0.3);
  const auto path = dir / (stray_vertex ? "stray.obj" : "torus.obj");
  std::ofstream out(path);
  out.precision(17);
  const int offset = stray_vertex ? 1 : 0;
  if (stray_vertex) out << "v 9 9 9\n";
  for (int v = 0; v < t.V.rows(); ++v)
    out << "v " << t.V(v, 0) << ' ' << t.V(v, 1) << ' ' << t.V(v, 2) << '\n';
  for (int f = 0; f < t.F.rows(); ++f)
    out << "f " << t.F(f, 0) + 1 + offset << ' ' << t.F(f, 1) + 1 + offset << ' '
        << t.F(f, 2) + 1 + offset << '\n';
  return path;
}

TEST(CliGeometry, SihksWritesOneLinePerVertex) {
  test::TempDir dir;
  const auto mesh = write_torus(dir, false);
  const auto r = test::run_bsc({"sihks", mesh.string(), "--out", (dir / "s.txt").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto rows = read_rows(dir / "s.txt");
  ASSERT_EQ(rows.size(), 480u);
  for (const auto& row : rows) ASSERT_EQ(row.size(), 16u);
  EXPECT_GT(std::stod(rows[0][0]), 0.0);
  const auto r8 = test::run_bsc({"sihks", mesh.string(), "--out", (dir / "s8.txt").string(),
                                 "--frequencies", "8", "--eigenpairs", "40"});
  ASSERT_EQ(r8.exit_code, 0) << r8.err;
  EXPECT_EQ(read_rows(dir / "s8.txt")[0].size(), 8u);
}

TEST(CliGeometry, GeodesicBothMethodsZeroAtTheSource) {
  test::TempDir dir;
  const auto mesh = write_torus(dir, false);
  std::vector<std::vector<double>> values;
  for (const std::string method : {"fmm", "heat"}) {
    const auto out = dir / ("g-" + method + ".txt");
    const auto r = test::run_bsc(
        {"geodesic", mesh.string(), "--from", "7", "--method", method, "--out", out.string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto rows = read_rows(out);
    ASSERT_EQ(rows.size(), 480u) << method;
    EXPECT_EQ(std::stod(rows[7][0]), 0.0) << method;
    values.emplace_back();
    for (const auto& row : rows) {
      ASSERT_EQ(row.size(), 1u);
      values.back().push_back(std::stod(row[0]));
    }
  }
  // The two methods describe the same distance.
  double sum = 0, largest = 0;
  for (size_t v = 0; v < values[0].size(); ++v) {
    sum += std::abs(values[0][v] - values[1][v]);
    largest = std::max(largest, values[0][v]);
  }
  EXPECT_GT(largest, 1.0);
  EXPECT_LT(sum / values[0].size(), 0.05 * largest);
  // Without --method: fast marching.
  EXPECT_EQ(
      test::run_bsc({"geodesic", mesh.string(), "--from", "0", "--out", (dir / "d.txt").string()})
          .exit_code,
      0);
}

TEST(CliGeometry, FileVertexIndicesSurviveDroppedVertices) {
  test::TempDir dir;
  const auto mesh = write_torus(dir, true);
  const auto r =
      test::run_bsc({"geodesic", mesh.string(), "--from", "8", "--out", (dir / "g.txt").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto rows = read_rows(dir / "g.txt");
  ASSERT_EQ(rows.size(), 481u);
  EXPECT_EQ(rows[0][0], "inf");  // the unreferenced vertex
  EXPECT_EQ(std::stod(rows[8][0]), 0.0);
  // Same distances as the clean file shifted by one line.
  const auto clean = write_torus(dir, false);
  ASSERT_EQ(
      test::run_bsc({"geodesic", clean.string(), "--from", "7", "--out", (dir / "c.txt").string()})
          .exit_code,
      0);
  const auto clean_rows = read_rows(dir / "c.txt");
  for (size_t i = 0; i < clean_rows.size(); ++i)
    EXPECT_NEAR(std::stod(rows[i + 1][0]), std::stod(clean_rows[i][0]), 1e-9);
  const auto s = test::run_bsc({"sihks", mesh.string(), "--out", (dir / "s.txt").string()});
  ASSERT_EQ(s.exit_code, 0) << s.err;
  const auto srows = read_rows(dir / "s.txt");
  ASSERT_EQ(srows.size(), 481u);
  EXPECT_EQ(srows[0][0], "nan");
  // The dropped vertex cannot be a source.
  const auto bad =
      test::run_bsc({"geodesic", mesh.string(), "--from", "0", "--out", (dir / "x.txt").string()});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--from 0"), std::string::npos) << bad.err;
}

TEST(CliGeometry, BadInputExitsTwo) {
  test::TempDir dir;
  const auto mesh = write_torus(dir, false);
  const auto out = (dir / "o.txt").string();
  for (const std::string from : {"-1", "480", "99999999999", "x"}) {
    const auto r = test::run_bsc({"geodesic", mesh.string(), "--from", from, "--out", out});
    EXPECT_EQ(r.exit_code, 2) << from << "\n" << r.err;
    EXPECT_FALSE(r.err.empty());
  }
  const auto too_far = test::run_bsc({"geodesic", mesh.string(), "--from", "480", "--out", out});
  EXPECT_NE(too_far.err.find("480 vertices"), std::string::npos) << too_far.err;
  EXPECT_EQ(test::run_bsc(
                {"geodesic", mesh.string(), "--from", "1", "--method", "dijkstra", "--out", out})
                .exit_code,
            2);
  EXPECT_EQ(test::run_bsc({"geodesic", mesh.string(), "--out", out}).exit_code, 2);
  EXPECT_EQ(test::run_bsc({"geodesic", "/no/such.obj", "--from", "1", "--out", out}).exit_code, 2);
  EXPECT_EQ(test::run_bsc({"sihks", "/no/such.obj", "--out", out}).exit_code, 2);
  EXPECT_EQ(test::run_bsc({"sihks", mesh.string()}).exit_code, 2);
  EXPECT_EQ(test::run_bsc({"sihks", mesh.string(), "--out", "/no/such/dir/o.txt"}).exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(CliGeometry, CraneFrameHasOneLinePerFileVertex) {
  BSC_REQUIRE_SHARED(path, "vlasic-crane/mesh_0000.obj");
  test::TempDir dir;
  const auto r = test::run_bsc({"geodesic", path.string(), "--from", "10001", "--method", "heat",
                                "--out", (dir / "g.txt").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_rows(dir / "g.txt").size(), 10002u);
  const auto s = test::run_bsc({"sihks", path.string(), "--out", (dir / "s.txt").string()});
  ASSERT_EQ(s.exit_code, 0) << s.err;
  EXPECT_EQ(read_rows(dir / "s.txt").size(), 10002u);
  EXPECT_EQ(test::run_bsc(
                {"geodesic", path.string(), "--from", "10002", "--out", (dir / "x.txt").string()})
                .exit_code,
            2);
}

}  // namespace
}  // namespace bsc

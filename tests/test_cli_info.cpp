// `bsc info` and the exit-code contract of the command line.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "test_support.h"

namespace bsc {
namespace {

TEST(CliInfo, HelpAndVersionExitZero) {
  EXPECT_EQ(test::run_bsc({"--help"}).exit_code, 0);
  const auto v = test::run_bsc({"--version"});
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_NE(v.out.find("bsc "), std::string::npos);
}

TEST(CliInfo, UsageErrorsExitTwo) {
  EXPECT_EQ(test::run_bsc({}).exit_code, 2);
  EXPECT_EQ(test::run_bsc({"no-such-command"}).exit_code, 2);
  EXPECT_EQ(test::run_bsc({"info"}).exit_code, 2);
  EXPECT_EQ(test::run_bsc({"info", "--no-such-flag", "x.obj"}).exit_code, 2);
}

TEST(CliInfo, EveryBadFileExitsTwoWithOneMessageNamingIt) {
  int checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(test::test_data("bad"))) {
    const auto r = test::run_bsc({"info", entry.path().string()}, 30);
    EXPECT_EQ(r.exit_code, 2) << entry.path() << "\n" << r.err;
    EXPECT_NE(r.err.find(entry.path().string()), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    ++checked;
  }
  EXPECT_GE(checked, 15);
  const auto missing = test::run_bsc({"info", "/no/such/mesh.obj"});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("no such file"), std::string::npos);
}

TEST(CliInfo, GoodGeneratedMeshExitsZeroWithJson) {
  test::TempDir dir;
  const Mesh t = test::torus(20, 10, 1, 0.25);
  std::ofstream out(dir / "torus.obj");
  for (int v = 0; v < t.V.rows(); ++v) out << "v " << t.V(v, 0) << ' ' << t.V(v, 1) << ' ' << t.V(v, 2) << '\n';
  for (int f = 0; f < t.F.rows(); ++f) out << "f " << t.F(f, 0) + 1 << ' ' << t.F(f, 1) + 1 << ' ' << t.F(f, 2) + 1 << '\n';
  out.close();
  const auto r = test::run_bsc({"info", "--json", (dir / "torus.obj").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["files"][0]["vertices"], 200);
  EXPECT_EQ(j["files"][0]["genus"], 1);
  EXPECT_EQ(j["files"][0]["closed"], true);
}

TEST(CliInfo, CraneFrameReportsItsTopology) {
  BSC_REQUIRE_SHARED(path, "vlasic-crane/mesh_0000.obj");
  const auto r = test::run_bsc({"info", "--json", path.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto f = nlohmann::json::parse(r.out)["files"][0];
  EXPECT_EQ(f["vertices"], 10002);
  EXPECT_EQ(f["faces"], 20000);
  EXPECT_EQ(f["components"], 1);
  EXPECT_EQ(f["genus"], 0);
  EXPECT_EQ(f["boundary_loops"], 0);
  EXPECT_EQ(f["closed"], true);
  EXPECT_TRUE(f["findings"].empty());
  const auto text = test::run_bsc({"info", path.string()});
  EXPECT_NE(text.out.find("10002"), std::string::npos);
  EXPECT_NE(text.out.find("(closed)"), std::string::npos);
}

TEST(CliInfo, MixedGoodAndBadFilesExitTwoAndReportBoth) {
  BSC_REQUIRE_SHARED(path, "cesiumman/frames/frame_000.obj");
  const auto r = test::run_bsc({"info", "--json", path.string(), test::test_data("bad/nan.obj").string()});
  EXPECT_EQ(r.exit_code, 2);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["files"].size(), 2u);
  EXPECT_EQ(j["files"][0]["valid"], true);
  EXPECT_EQ(j["files"][1]["valid"], false);
}

}  // namespace
}  // namespace bsc

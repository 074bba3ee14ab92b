// Loaders: every format on generated meshes, validation findings on crafted files, the
// real data when it is present.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>

#include "errors.h"
#include "mesh_headers.h"
#include "mesh_io.h"
#include "test_support.h"
#include "validation.h"

namespace bsc {
namespace {

bool has_finding(const MeshReport& r, const std::string& code) {
  for (const auto& f : r.findings)
    if (f.code == code) return true;
  return false;
}

void write_off(const std::filesystem::path& p, const Mesh& m) {
  std::ofstream out(p);
  out << "OFF\n" << m.V.rows() << ' ' << m.F.rows() << " 0\n";
  for (int v = 0; v < m.V.rows(); ++v) out << m.V(v, 0) << ' ' << m.V(v, 1) << ' ' << m.V(v, 2) << '\n';
  for (int f = 0; f < m.F.rows(); ++f) out << "3 " << m.F(f, 0) << ' ' << m.F(f, 1) << ' ' << m.F(f, 2) << '\n';
}

void write_ply_binary(const std::filesystem::path& p, const Mesh& m) {
  std::ofstream out(p, std::ios::binary);
  out << "ply\nformat binary_little_endian 1.0\nelement vertex " << m.V.rows()
      << "\nproperty float x\nproperty float y\nproperty float z\nelement face " << m.F.rows()
      << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (int v = 0; v < m.V.rows(); ++v)
    for (int k = 0; k < 3; ++k) {
      const float x = static_cast<float>(m.V(v, k));
      out.write(reinterpret_cast<const char*>(&x), 4);
    }
  for (int f = 0; f < m.F.rows(); ++f) {
    const unsigned char three = 3;
    out.write(reinterpret_cast<const char*>(&three), 1);
    for (int k = 0; k < 3; ++k) {
      const int i = m.F(f, k);
      out.write(reinterpret_cast<const char*>(&i), 4);
    }
  }
}

void write_stl_ascii(const std::filesystem::path& p, const Mesh& m) {
  std::ofstream out(p);
  out << "solid test\n";
  for (int f = 0; f < m.F.rows(); ++f) {
    out << "facet normal 0 0 0\nouter loop\n";
    for (int k = 0; k < 3; ++k)
      out << "vertex " << m.V(m.F(f, k), 0) << ' ' << m.V(m.F(f, k), 1) << ' ' << m.V(m.F(f, k), 2) << '\n';
    out << "endloop\nendfacet\n";
  }
  out << "endsolid test\n";
}

class EveryFormat : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryFormat, ReadsAGeneratedSphereBackExactly) {
  const Mesh sphere = test::icosphere(2);
  test::TempDir dir;
  const auto path = dir / ("sphere." + GetParam());
  if (GetParam() == "obj") write_obj(path, sphere);
  if (GetParam() == "off") write_off(path, sphere);
  if (GetParam() == "ply") write_ply_binary(path, sphere);
  if (GetParam() == "stl") write_stl_ascii(path, sphere);
  const LoadedMesh loaded = load_mesh(path);
  EXPECT_EQ(loaded.mesh.num_vertices(), sphere.num_vertices());
  EXPECT_EQ(loaded.mesh.num_faces(), sphere.num_faces());
  EXPECT_EQ(loaded.report.stats.components, 1);
  ASSERT_TRUE(loaded.report.stats.genus.has_value());
  EXPECT_EQ(*loaded.report.stats.genus, 0);
  EXPECT_TRUE(loaded.report.stats.closed);
  EXPECT_FALSE(loaded.report.has_errors());
  EXPECT_NEAR(surface_area(loaded.mesh.V, loaded.mesh.F), surface_area(sphere.V, sphere.F), 1e-4);
  if (GetParam() != "stl") {  // STL has no shared vertices: its order is the reader's
    EXPECT_LT((loaded.mesh.V - sphere.V).cwiseAbs().maxCoeff(), 1e-5);
    EXPECT_EQ(loaded.mesh.F, sphere.F);
  }
}

INSTANTIATE_TEST_SUITE_P(Formats, EveryFormat, ::testing::Values("obj", "off", "ply", "stl"));

TEST(Validation, TorusHasGenusOne) {
  const Mesh t = test::torus(24, 12, 1.0, 0.3);
  test::TempDir dir;
  write_obj(dir / "torus.obj", t);
  const auto loaded = load_mesh(dir / "torus.obj");
  ASSERT_TRUE(loaded.report.stats.genus);
  EXPECT_EQ(*loaded.report.stats.genus, 1);
  EXPECT_TRUE(loaded.report.stats.closed);
}

TEST(Validation, GridIsOpenWithOneBoundaryLoop) {
  const Mesh g = test::grid(8);
  test::TempDir dir;
  write_obj(dir / "grid.obj", g);
  const auto loaded = load_mesh(dir / "grid.obj");
  EXPECT_FALSE(loaded.report.stats.closed);
  EXPECT_EQ(loaded.report.stats.boundary_loops, 1);
  EXPECT_EQ(*loaded.report.stats.genus, 0);
  EXPECT_TRUE(has_finding(loaded.report, "boundary"));
}

TEST(Validation, KeepsTheLargestComponentAndWarns) {
  Mesh big = test::icosphere(2), small = test::icosphere(0, 0.1);
  Mesh both;
  both.V.resize(big.V.rows() + small.V.rows(), 3);
  both.V << small.V.array() + 5.0, big.V;  // small first, so kept indices must shift
  both.F.resize(big.F.rows() + small.F.rows(), 3);
  both.F << small.F, big.F.array() + static_cast<int>(small.V.rows());
  test::TempDir dir;
  write_obj(dir / "two.obj", both);
  const auto loaded = load_mesh(dir / "two.obj");
  EXPECT_EQ(loaded.report.stats.components, 2);
  EXPECT_TRUE(has_finding(loaded.report, "multiple_components"));
  EXPECT_EQ(loaded.mesh.num_vertices(), big.num_vertices());
  EXPECT_EQ(loaded.mesh.num_faces(), big.num_faces());
  EXPECT_EQ(loaded.file_index.front(), small.num_vertices());
  EXPECT_LT((loaded.mesh.V - big.V).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(Validation, FlipsAnInwardClosedSurface) {
  Mesh s = test::icosphere(1);
  s.F.col(1).swap(s.F.col(2));
  test::TempDir dir;
  write_obj(dir / "inward.obj", s);
  const auto loaded = load_mesh(dir / "inward.obj");
  EXPECT_TRUE(has_finding(loaded.report, "inward_orientation"));
  EXPECT_GT(signed_volume(loaded.mesh.V, loaded.mesh.F), 0);
}

TEST(Validation, PolygonsAreTriangulated) {
  test::TempDir dir;
  test::write_text(dir / "quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n");
  const auto loaded = load_mesh(dir / "quad.obj");
  EXPECT_EQ(loaded.mesh.num_faces(), 2);
  EXPECT_TRUE(has_finding(loaded.report, "polygons"));
}

TEST(Validation, PointSetAcceptedOnlyWhenAsked) {
  const auto path = test::test_data("bad/only_vertices.obj");
  EXPECT_THROW(load_mesh(path), InputError);
  LoadOptions options;
  options.allow_point_set = true;
  const auto loaded = load_mesh(path, options);
  EXPECT_EQ(loaded.mesh.num_vertices(), 5);
  EXPECT_TRUE(loaded.mesh.is_point_set());
}

TEST(Validation, RepairRemovesDegenerateFacesOnlyWhenAllowed) {
  const auto path = test::test_data("bad/zero_area_face.obj");
  LoadOptions strict;
  strict.repair = false;
  EXPECT_THROW(load_mesh(path, strict), InputError);
  const auto repaired = load_mesh(path);  // repair is the default for the pipeline
  EXPECT_EQ(repaired.mesh.num_faces(), 4);
  EXPECT_TRUE(has_finding(repaired.report, "degenerate_faces"));
}

// Two spheres touching at one vertex (a bow-tie): repair gives each fan of faces its own
// copy of the vertex, so every vertex is manifold again, and both copies map back to the
// file's vertex.
TEST(Validation, RepairSplitsABowTieVertexIntoOnePerFan) {
  // b: a mirrored about the plane through a's rightmost vertex, which both then share.
  const Mesh a = test::icosphere(2);
  Eigen::Index tip = 0;
  a.V.col(0).maxCoeff(&tip);
  Mesh b = a;
  b.V.col(0) = (2 * a.V(tip, 0) - a.V.col(0).array()).matrix();
  b.F.col(1).swap(b.F.col(2));  // the mirror turned its faces inward
  RawMesh raw;
  for (const Mesh& m : {a, b})
    for (int v = 0; v < m.num_vertices(); ++v) raw.points.push_back(m.V.row(v).transpose());
  const int offset = a.num_vertices();
  for (int f = 0; f < a.num_faces(); ++f)
    raw.triangles.push_back({a.F(f, 0), a.F(f, 1), a.F(f, 2)});
  auto index = [&](int v) { return v == tip ? static_cast<int>(tip) : v + offset; };
  for (int f = 0; f < b.num_faces(); ++f)
    raw.triangles.push_back({index(b.F(f, 0)), index(b.F(f, 1)), index(b.F(f, 2))});
  ASSERT_TRUE(has_finding(inspect_mesh(raw, "touching.obj"), "non_manifold_vertex"));
  EXPECT_THROW(clean_mesh(raw, "touching.obj", LoadOptions{.repair = false}), InputError);

  LoadOptions keep_both;
  keep_both.keep_largest_component = false;
  const LoadedMesh repaired = clean_mesh(raw, "touching.obj", keep_both);
  EXPECT_EQ(repaired.file_vertices, static_cast<int>(raw.points.size()));
  // b's own copy of the tip was in no face: dropped; the split gives the tip back to b.
  EXPECT_EQ(repaired.mesh.num_vertices(), 2 * a.num_vertices());
  EXPECT_EQ(repaired.mesh.num_faces(), 2 * a.num_faces());
  const auto& findings = repaired.report.findings;
  const auto split = std::find_if(findings.begin(), findings.end(),
                                  [](const Finding& f) { return f.code == "non_manifold_vertex"; });
  ASSERT_NE(split, findings.end());
  EXPECT_EQ(split->severity, Severity::Warning);
  EXPECT_EQ(split->count, 1);
  EXPECT_EQ(
      std::count(repaired.file_index.begin(), repaired.file_index.end(), static_cast<int>(tip)), 2);
  // The split mesh is a valid input: two closed manifold surfaces.
  RawMesh again;
  for (int v = 0; v < repaired.mesh.num_vertices(); ++v)
    again.points.push_back(repaired.mesh.V.row(v).transpose());
  for (int f = 0; f < repaired.mesh.num_faces(); ++f)
    again.triangles.push_back(
        {repaired.mesh.F(f, 0), repaired.mesh.F(f, 1), repaired.mesh.F(f, 2)});
  const MeshReport report = inspect_mesh(again, "split.obj");
  EXPECT_FALSE(report.has_errors()) << report.first_error();
  EXPECT_TRUE(report.stats.closed);
}

// Every crafted bad file triggers its own finding (or read error) with a clear message.
struct BadFile {
  const char* file;
  const char* expect;  // finding code, or a phrase of the read error
};

class BadCorpus : public ::testing::TestWithParam<BadFile> {};

TEST_P(BadCorpus, IsRefusedWithItsProblemNamed) {
  const auto path = test::test_data(std::string("bad/") + GetParam().file);
  std::string message;
  MeshReport report;
  try {
    report = inspect_mesh(read_raw_mesh(path), path.string());
  } catch (const InputError& e) {
    message = e.what();
  }
  if (message.empty()) {
    EXPECT_TRUE(report.has_errors()) << GetParam().file;
    EXPECT_TRUE(has_finding(report, GetParam().expect)) << GetParam().file << ": " << report.first_error();
    EXPECT_THROW(load_mesh(path, LoadOptions{.repair = false}), InputError);
  } else {
    EXPECT_NE(message.find(GetParam().expect), std::string::npos) << message;
    EXPECT_NE(message.find(path.string()), std::string::npos) << "message must name the file: " << message;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Files, BadCorpus,
    ::testing::Values(BadFile{"empty.obj", "empty"}, BadFile{"truncated.ply", "truncated"},
                      BadFile{"text_garbage.obj", "no vertices"}, BadFile{"binary_junk.off", "does not start with OFF"},
                      BadFile{"binary_junk.stl", "not a valid .stl"}, BadFile{"truncated_binary.stl", "truncated"},
                      BadFile{"binary_junk.obj", "no vertices"}, BadFile{"binary_junk.ply", "'ply'"},
                      BadFile{"binary_junk.xyz", "not a number"}, BadFile{"huge_count.ply", "2000000000"},
                      BadFile{"huge_count.off", "2000000000"}, BadFile{"truncated.off", "truncated"},
                      BadFile{"truncated_binary.off", "truncated"}, BadFile{"truncated_ascii.ply", "truncated"},
                      BadFile{"truncated_header.ply", "end_header"}, BadFile{"no_magic.off", "OFF"},
                      BadFile{"truncated.obj", "three coordinates"}, BadFile{"nan.ply", "non_finite_coordinates"},
                      BadFile{"inf.stl", "non-finite"}, BadFile{"index_out_of_range.ply", "index_out_of_range"},
                      BadFile{"fuzz_ascii_off_hang.off", "three coordinates"},
                      BadFile{"fuzz_binary_off_hang.off", "no vertices"},
                      BadFile{"fuzz_obj_abort.obj", "bad face corner"},
                      BadFile{"fuzz_ply_header_loop.ply", "not text"},
                      BadFile{"fuzz_ply_huge_index.ply", "out of range"},
                      BadFile{"fuzz_ply_negative_list.ply", "list length"},
                      BadFile{"nan.obj", "non-finite"}, BadFile{"inf.off", "non-finite"},
                      BadFile{"index_out_of_range.obj", "index_out_of_range"},
                      BadFile{"negative_index.off", "index_out_of_range"},
                      BadFile{"non_manifold_edge.obj", "non_manifold_edge"},
                      BadFile{"non_manifold_vertex.obj", "non_manifold_vertex"},
                      BadFile{"zero_area_face.obj", "degenerate_faces"},
                      BadFile{"repeated_corner.off", "degenerate_faces"},
                      BadFile{"only_vertices.obj", "no_faces"}, BadFile{"duplicate_face.obj", "duplicate_faces"},
                      BadFile{"inconsistent_orientation.obj", "inconsistent_orientation"},
                      BadFile{"a_directory.obj", "is a directory"}, BadFile{"unknown_format.dat", "unknown mesh format"},
                      BadFile{"bad_number.xyz", "not a number"}, BadFile{"no_such_file.obj", "no such file"}));

// Binary OFF in both byte orders (the format's big-endian and the host order some writers
// use), with a comment line before the magic.
TEST(OffBinary, ReadsBothByteOrders) {
  const Mesh sphere = test::icosphere(2);
  for (bool big : {true, false}) {
    std::string bytes = "# written by a test\nOFF BINARY\n";
    auto word = [&](uint32_t w) {
      for (int k = 0; k < 4; ++k) bytes += static_cast<char>(big ? w >> (24 - 8 * k) : w >> (8 * k));
    };
    word(static_cast<uint32_t>(sphere.V.rows()));
    word(static_cast<uint32_t>(sphere.F.rows()));
    word(0);
    for (int v = 0; v < sphere.V.rows(); ++v)
      for (int k = 0; k < 3; ++k) {
        const float x = static_cast<float>(sphere.V(v, k));
        uint32_t w;
        std::memcpy(&w, &x, 4);
        word(w);
      }
    for (int f = 0; f < sphere.F.rows(); ++f) {
      word(3);
      for (int k = 0; k < 3; ++k) word(static_cast<uint32_t>(sphere.F(f, k)));
      word(0);  // no colour
    }
    test::TempDir dir;
    test::write_text(dir / "b.off", bytes);
    const LoadedMesh loaded = load_mesh(dir / "b.off");
    EXPECT_EQ(loaded.mesh.F, sphere.F) << (big ? "big" : "little") << "-endian";
    EXPECT_LT((loaded.mesh.V - sphere.V).cwiseAbs().maxCoeff(), 1e-6);
    test::write_text(dir / "cut.off", bytes.substr(0, bytes.size() - 7));
    EXPECT_THROW(read_raw_mesh(dir / "cut.off"), InputError);
  }
}

// The hard limit and a caller's limit: refused with the limit named, before the vertices
// past it are stored.
TEST(Limits, FilesAboveTheVertexLimitAreRefused) {
  test::TempDir dir;
  const Mesh sphere = test::icosphere(3);  // 642 vertices
  write_obj(dir / "s.obj", sphere);
  write_off(dir / "s.off", sphere);
  write_ply_binary(dir / "s.ply", sphere);
  for (const char* name : {"s.obj", "s.off", "s.ply"}) {
    EXPECT_NO_THROW(read_raw_mesh(dir / name, 642)) << name;
    try {
      read_raw_mesh(dir / name, 641);
      ADD_FAILURE() << name << " was read past its limit";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("641"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
    LoadOptions options;
    options.max_vertices = 100;
    EXPECT_THROW(load_mesh(dir / name, options), InputError);
  }
}

// The header checks on their own: consistent files pass, each kind of inconsistency is named.
TEST(HeaderChecks, NameTheProblem) {
  auto problem = [](const std::string& ext, const std::string& bytes, long long max = kMaxFileVertices) {
    try {
      check_mesh_header("f." + ext, ext, bytes, bytes.size(), max);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(problem("off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"), "");
  EXPECT_EQ(problem("off", "# comment\nCOFF 3 1 0\n0 0 0 1 1 1 1\n1 0 0 1 1 1 1\n0 1 0 1 1 1 1\n3 0 1 2\n"), "");
  EXPECT_NE(problem("off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", 2).find("limit of 2"), std::string::npos);
  EXPECT_NE(problem("off", "OFF\n3 x 0\n").find("face count"), std::string::npos);
  EXPECT_NE(problem("off", "OFF\n-3 1 0\n").find("vertex count"), std::string::npos);
  const std::string ply = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                          "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                          "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  EXPECT_EQ(problem("ply", ply), "");
  EXPECT_NE(problem("ply", ply.substr(0, ply.size() - 20)).find("truncated"), std::string::npos);
  EXPECT_NE(problem("ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty quux x\nend_header\n").find("quux"),
            std::string::npos);
  EXPECT_NE(problem("ply", "ply\nformat xml 1.0\nend_header\n").find("format"), std::string::npos);
  // Headers whose counts bound nothing (fuzz_mesh_ply: OpenMesh stepped through 2e9
  // vertices of no bytes): a property-less element, an element or format given twice.
  const std::string binary = "ply\nformat binary_little_endian 1.0\n";
  EXPECT_NE(
      problem("ply", binary + "element vertex 2000000000\nend_header\n").find("without properties"),
      std::string::npos);
  EXPECT_NE(
      problem("ply",
              binary + "element vertex 2000000000\nelement vertex 1\nproperty float x\nend_header\n"
                       "0000")
          .find("declared twice"),
      std::string::npos);
  EXPECT_NE(problem("ply", binary + "format ascii 1.0\nend_header\n").find("second format"),
            std::string::npos);
  EXPECT_EQ(problem("ply", binary + "element vertex 0\nend_header\n"), "");
  std::string stl(84 + 50, '\0');
  stl[80] = 1;
  EXPECT_EQ(problem("stl", stl), "");
  EXPECT_NE(problem("stl", stl + "x").find("truncated"), std::string::npos);
  EXPECT_EQ(problem("stl", "  solid x\nendsolid x\n"), "");
  EXPECT_NE(problem("stl", "hello").find("too short"), std::string::npos);
  stl[80] = 0;
  stl[82] = 1;  // 65536 triangles
  EXPECT_NE(problem("stl", std::string(84 + 50 * 65536, '\0').replace(80, 4, stl.substr(80, 4)), 1000).find("limit"),
            std::string::npos);
}

TEST(RealData, CraneFrameZero) {
  BSC_REQUIRE_SHARED(path, "vlasic-crane/mesh_0000.obj");
  const auto loaded = load_mesh(path);
  EXPECT_EQ(loaded.mesh.num_vertices(), 10002);
  EXPECT_EQ(loaded.mesh.num_faces(), 20000);
  EXPECT_EQ(loaded.report.stats.components, 1);
  EXPECT_EQ(*loaded.report.stats.genus, 0);
  EXPECT_TRUE(loaded.report.stats.closed);
  EXPECT_TRUE(loaded.report.findings.empty());
}

TEST(RealData, CesiumManFrameZero) {
  BSC_REQUIRE_SHARED(path, "cesiumman/frames/frame_000.obj");
  const auto loaded = load_mesh(path);
  EXPECT_EQ(loaded.mesh.num_vertices(), 2338);
  EXPECT_EQ(loaded.mesh.num_faces(), 4672);
  EXPECT_TRUE(loaded.report.stats.closed);
}

}  // namespace
}  // namespace bsc

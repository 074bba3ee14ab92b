// Large meshes matched as decimated copies (JobOptions::matching_vertices, `bsc rig
// --match-vertices`): the bundled walk's frames Loop-subdivided once (about 9,300 vertices
// each, every other frame) are rigged through copies of 2,400 and of 5,000 vertices, each
// frame decimated on its own, and the rig bound to the subdivided source. Every frame must
// reproduce the subdivided frames about as well as the rig found at full resolution: the
// left/right choice must hold on each copy.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "gltf_import.h"
#include "json_file.h"
#include "mesh_io.h"
#include "remesh.h"
#include "test_support.h"

namespace bsc {
namespace {

namespace fs = std::filesystem;

// Whole sequence and worst frame within 1.5x (+ 0.1) of the full-resolution rig's.
void expect_about_as_good(const nlohmann::json& matched, const nlohmann::json& full,
                          const char* what) {
  for (const char* figure :
       {"skinning_rmse_percent_of_diagonal", "skinning_rmse_worst_frame_percent"}) {
    std::cout << "[ info ] " << what << ": " << figure << " " << matched[figure] << " (full "
              << full[figure] << ")\n";
    EXPECT_LT(matched[figure].get<double>(), 1.5 * full[figure].get<double>() + 0.1)
        << what << ": " << figure;
  }
}

TEST(MatchingResolution, DecimatedCopiesGiveTheRigOfTheFullFrames) {
  const fs::path bundled = test::source_dir() / "assets" / "cesiumman" / "frames";
  test::TempDir dir;
  const fs::path fine = dir / "fine";
  fs::create_directories(fine);
  int fine_vertices = 0;
  for (int k = 0; k < 24; k += 2) {
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%03d.obj", k);
    const Mesh subdivided = loop_subdivide(load_mesh(bundled / name).mesh, 1);
    fine_vertices = subdivided.num_vertices();
    write_obj(fine / name, subdivided);
  }
  ASSERT_GT(fine_vertices, 9000);
  const fs::path source = fine / "frame_000.obj";
  const auto full = test::rig_and_evaluate(source, fine, fine, dir / "rig_full");
  const auto matched =
      test::rig_and_evaluate(source, fine, fine, dir / "rig_matched", {"--match-vertices", "2400"});
  // A walk's mid-stride pose is nearly symmetric, and on a 2,400-vertex copy even the final
  // alignment did not tell its legs apart: frame 10 took the other labelling (23 %; whole
  // sequence 6.85 %) until temporal repair found such a frame again near its neighbour's
  // placement (refind_frame_near).
  expect_about_as_good(matched, full, "2,400-vertex copies");
  EXPECT_EQ(matched["frames"].get<int>(), 12);
  // The source frame is its own copy: the rig bound to the full source reproduces it.
  EXPECT_LT(matched["skinning_rmse_percent_per_frame"][0].get<double>(), 0.05);
  EXPECT_GE(matched["inside_rate"].get<double>(), 0.98);

  // At 5,000 vertices a screening of the left/right hypotheses by too few registration
  // steps took the mirror in 2 of the 12 frames (whole-sequence RMSE 5.35 %, worst frame
  // 16.7 %, against 0.84 % at full resolution).
  const auto finer = test::rig_and_evaluate(source, fine, fine, dir / "rig_matched_5000",
                                            {"--match-vertices", "5000"});
  expect_about_as_good(finer, full, "5,000-vertex copies");

  // The rig is bound to the subdivided source, vertex for vertex.
  const Rig rig = import_rig_gltf(dir / "rig_matched" / "rig.glb");
  EXPECT_EQ(rig.bind_mesh.num_vertices(), fine_vertices);
  EXPECT_EQ(validate_rig(rig), "");
  // Every frame was matched as a copy; the report keeps the files' counts.
  const auto report = read_json_file(dir / "rig_matched" / "report.json", "report");
  EXPECT_EQ(report["source"]["vertices"].get<int>(), fine_vertices);
  EXPECT_NEAR(report["source"]["matched_as_vertices"].get<int>(), 2400, 10);
  for (const auto& frame : report["frames"]) {
    EXPECT_EQ(frame["vertices"].get<int>(), fine_vertices);
    EXPECT_EQ(frame["quality"]["decimated_from"].get<int>(), fine_vertices);
  }
}

}  // namespace
}  // namespace bsc

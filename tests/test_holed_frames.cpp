// Frames with holes: the bundled walk with two patches (each within 4 % of the diagonal of a
// random vertex) cut out of every other frame but the source, faces and vertices alike, as
// a scanner's gaps would leave them. The rig is bound to the whole source, so it can be
// compared with the whole original frames: with the holes capped for matching
// (JobOptions::cap_holes) it must reproduce them about as well as the rig found
// from the whole frames (measured: 0.82 % against 0.55 % of the diagonal, and 1.14 % with
// the holes left open, `--open-holes`).
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "gltf_import.h"
#include "json_file.h"
#include "mesh_io.h"
#include "test_support.h"
#include "topology.h"

namespace bsc {
namespace {

namespace fs = std::filesystem;

// `mesh` with `holes` patches cut out (test::cut_hole), each within `radius` of a random
// vertex.
Mesh with_holes(const Mesh& mesh, int holes, double radius, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> pick(0, mesh.num_vertices() - 1);
  std::vector<Eigen::Vector3d> centres;
  for (int h = 0; h < holes; ++h) centres.push_back(mesh.V.row(pick(rng)).transpose());
  Mesh out = mesh;
  for (const auto& centre : centres) out = test::cut_hole(out, centre, radius);
  return out;
}

// Holes, not cut-off parts: with_holes drawn again (seed, seed + step, ...) until the copy
// is in one piece and lost more than `min_lost` vertices.
Mesh with_holes_in_one_piece(const Mesh& mesh, int holes, double radius, unsigned seed,
                             unsigned step, int min_lost = 0) {
  for (;; seed += step) {
    Mesh copy = with_holes(mesh, holes, radius, seed);
    std::vector<int> label;
    if (connected_components(copy.num_vertices(), copy.F, label) == 1 &&
        copy.num_vertices() < mesh.num_vertices() - min_lost)
      return copy;
  }
}

// Each vertex of `holed` (cut from `whole` by cut_hole, which keeps the order): its index
// in `whole`.
std::vector<int> original_vertices(const Mesh& whole, const Mesh& holed) {
  std::vector<int> original(holed.num_vertices(), -1);
  for (int v = 0, u = 0; v < holed.num_vertices(); ++v) {
    while ((whole.V.row(u) - holed.V.row(v)).norm() > 1e-12) ++u;
    original[v] = u++;
  }
  return original;
}

TEST(HoledFrames, GiveTheRigOfTheWholeFrames) {
  const fs::path bundled = test::source_dir() / "assets" / "cesiumman" / "frames";
  test::TempDir dir;
  const fs::path originals = dir / "originals", holed = dir / "holed";
  fs::create_directories(originals);
  fs::create_directories(holed);
  const fs::path source = bundled / "frame_000.obj";
  for (int k = 0; k < 24; k += 2) {
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%03d.obj", k);
    fs::create_symlink(bundled / name, originals / name);
    if (k == 0) {
      fs::create_symlink(bundled / name, holed / name);
      continue;
    }
    const Mesh mesh = load_mesh(bundled / name).mesh;
    const double diagonal = bounding_box(mesh.V).diagonal();
    const Mesh copy = with_holes_in_one_piece(mesh, 2, 0.04 * diagonal, k, 100);
    ASSERT_LT(copy.num_vertices(), mesh.num_vertices() - 20);
    write_obj(holed / name, copy);
  }
  const auto on_originals =
      test::rig_and_evaluate(source, originals, originals, dir / "rig_originals");
  const auto on_holed = test::rig_and_evaluate(source, holed, originals, dir / "rig_holed");
  const double rmse_originals = on_originals["skinning_rmse_percent_of_diagonal"].get<double>();
  const double rmse_holed = on_holed["skinning_rmse_percent_of_diagonal"].get<double>();
  std::cout << "[ info ] skinning RMSE against the whole frames (% of the diagonal): rig from "
               "them "
            << rmse_originals << ", from their holed copies " << rmse_holed << "\n";
  EXPECT_EQ(on_holed["frames"].get<int>(), 12);
  EXPECT_LT(rmse_holed, 1.5 * rmse_originals + 0.1);
  EXPECT_LT(on_holed["bone_length_cv_max"].get<double>(),
            on_originals["bone_length_cv_max"].get<double>() + 0.02);
  EXPECT_GE(on_holed["inside_rate"].get<double>(), 0.98);
}

// `bsc correspond` onto a holed target: the map is read off the capped target, so it is
// about as close as the map onto the whole target; a source vertex that lands on a cap
// gets -1, and only vertices near a hole do (measured on the walk's frame 12, mean error
// x diagonal: 0.0024 onto the whole frame, 0.0087 onto the capped holed copy, 2026-12-22;
// 0.0044, 0.0104 and 0.0090 with `--open-holes` before the final maps read the normals'
// bends; 0.0070, 0.0105 and 0.0101 with the normals at half their weight, 2026-12-21).
TEST(HoledFrames, CorrespondMapsOntoAHoledTargetAndMarksTheHoles) {
  const fs::path bundled = test::source_dir() / "assets" / "cesiumman" / "frames";
  test::TempDir dir;
  const fs::path source = bundled / "frame_000.obj", whole = bundled / "frame_012.obj";
  const Mesh truth = load_mesh(whole).mesh;
  const double diagonal = bounding_box(truth.V).diagonal(), radius = 0.04 * diagonal;
  const Mesh holed = with_holes_in_one_piece(truth, 2, radius, 1, 1, 20);
  const std::vector<int> original = original_vertices(truth, holed);
  std::vector<char> kept(truth.num_vertices(), 0);
  for (int u : original) kept[u] = 1;
  write_obj(dir / "holed.obj", holed);
  auto mean_error = [&](const fs::path& target, bool renumbered, int* unmatched) {
    const auto r = test::run_bsc(
        {"correspond", source.string(), target.string(), "--out", (dir / "map.txt").string()});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    const auto rows = test::read_rows(dir / "map.txt");
    EXPECT_EQ(static_cast<int>(rows.size()), truth.num_vertices());
    double sum = 0;
    int count = 0;
    *unmatched = 0;
    for (size_t i = 0; i < rows.size(); ++i) {
      const int m = std::stoi(rows[i].at(0));
      if (m < 0) {
        ++*unmatched;
        double nearest = 1e300;  // from the nearest vertex the holes took
        for (int u = 0; u < truth.num_vertices(); ++u)
          if (!kept[u]) nearest = std::min(nearest, (truth.V.row(u) - truth.V.row(i)).norm());
        EXPECT_LT(nearest, 0.05 * diagonal) << "source vertex " << i << " is not near a hole";
        continue;
      }
      const int t = renumbered ? original.at(m) : m;
      sum += (truth.V.row(t) - truth.V.row(i)).norm();
      ++count;
    }
    return sum / std::max(count, 1) / diagonal;
  };
  int unmatched_whole = 0, unmatched_holed = 0;
  const double error_whole = mean_error(whole, false, &unmatched_whole);
  const double error_holed = mean_error(dir / "holed.obj", true, &unmatched_holed);
  std::cout << "[ info ] mean map error (x diagonal): onto the whole frame " << error_whole
            << ", onto the holed copy " << error_holed << " (" << unmatched_holed
            << " source vertices over its holes, -1)\n";
  EXPECT_EQ(unmatched_whole, 0);
  EXPECT_GT(unmatched_holed, 0);
  EXPECT_LE(unmatched_holed, truth.num_vertices() - holed.num_vertices() + 50);
  // The holes may add to the mean error a quarter of their radius, no more.
  EXPECT_LT(error_holed, error_whole + 0.25 * radius / diagonal);
}

// `bsc correspond` from a holed source: the source is matched capped, and its map lines
// are its file's vertices' (the caps' own are not written). The map onto a whole frame must
// be about as close as the whole source's and clearly closer than with the holes open.
TEST(HoledSource, CorrespondMapsFromACappedSource) {
  const fs::path bundled = test::source_dir() / "assets" / "cesiumman" / "frames";
  test::TempDir dir;
  const Mesh whole_source = load_mesh(bundled / "frame_000.obj").mesh;
  const fs::path target = bundled / "frame_012.obj";
  const Mesh truth = load_mesh(target).mesh;
  const double diagonal = bounding_box(truth.V).diagonal();
  const Mesh holed = with_holes_in_one_piece(whole_source, 2, 0.04 * diagonal, 2, 100, 20);
  const std::vector<int> original = original_vertices(whole_source, holed);
  write_obj(dir / "holed.obj", holed);
  // Mean distance (x diagonal) of each source vertex's image from its true one.
  auto mean_error = [&](const fs::path& source, const std::vector<int>& true_vertex,
                        const std::vector<std::string>& extra, nlohmann::json* summary) {
    std::vector<std::string> arguments = {
        "correspond", source.string(), target.string(), "--out", (dir / "map.txt").string(),
        "--json"};
    arguments.insert(arguments.end(), extra.begin(), extra.end());
    const auto r = test::run_bsc(arguments);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    *summary = nlohmann::json::parse(r.out);
    const auto rows = test::read_rows(dir / "map.txt");
    EXPECT_EQ(rows.size(), true_vertex.size());
    double sum = 0;
    for (size_t i = 0; i < rows.size() && i < true_vertex.size(); ++i) {
      const int m = std::stoi(rows[i].at(0));
      EXPECT_GE(m, 0);
      if (m >= 0) sum += (truth.V.row(m) - truth.V.row(true_vertex[i])).norm();
    }
    return sum / std::max<size_t>(1, rows.size()) / diagonal;
  };
  std::vector<int> identity(whole_source.num_vertices());
  for (size_t i = 0; i < identity.size(); ++i) identity[i] = static_cast<int>(i);
  nlohmann::json whole_summary, capped_summary, open_summary;
  const double error_whole = mean_error(bundled / "frame_000.obj", identity, {}, &whole_summary);
  const double error_capped = mean_error(dir / "holed.obj", original, {}, &capped_summary);
  const double error_open =
      mean_error(dir / "holed.obj", original, {"--open-holes"}, &open_summary);
  std::cout << "[ info ] mean map error (x diagonal) onto frame 12: whole source " << error_whole
            << ", holed source capped " << error_capped << ", left open " << error_open << "\n";
  EXPECT_EQ(capped_summary["source_holes_capped"].get<int>(), 2);
  EXPECT_EQ(open_summary["source_holes_capped"].get<int>(), 0);
  EXPECT_LT(error_capped, 2.0 * error_whole + 0.002);
  EXPECT_LT(error_capped, 0.5 * error_open);
}

// `bsc skeleton` on a holed mesh: contracted and grouped with its holes capped, as `bsc rig`
// does with its source, so it comes out as the whole mesh's skeleton (the same joints, about
// where they were); every vertex of the file gets a joint and no group holds a cap's vertex.
// Measured over 9 draws of two holes: capped, the same joints every time, 0.010-0.027 of the
// diagonal from the whole mesh's; left open, other joints twice (this draw among them) and
// 0.022-0.044 otherwise.
TEST(HoledSource, SkeletonIsExtractedWithTheHolesCapped) {
  const fs::path bundled = test::source_dir() / "assets" / "cesiumman" / "frames";
  test::TempDir dir;
  const Mesh whole = load_mesh(bundled / "frame_000.obj").mesh;
  const double diagonal = bounding_box(whole.V).diagonal();
  const Mesh holed = with_holes_in_one_piece(whole, 2, 0.04 * diagonal, 5, 100, 20);
  write_obj(dir / "holed.obj", holed);
  auto skeleton = [&](const fs::path& mesh, const std::string& out,
                      const std::vector<std::string>& extra) {
    std::vector<std::string> arguments = {"skeleton", mesh.string(), "--out", (dir / out).string()};
    arguments.insert(arguments.end(), extra.begin(), extra.end());
    const auto r = test::run_bsc(arguments);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return read_json_file(dir / out, "skeleton");
  };
  const auto from_whole = skeleton(bundled / "frame_000.obj", "whole.json", {});
  const auto capped = skeleton(dir / "holed.obj", "capped.json", {});
  const auto open = skeleton(dir / "holed.obj", "open.json", {"--open-holes"});
  auto names = [](const nlohmann::json& s) {
    std::vector<std::string> n;
    for (const auto& j : s["joints"]) n.push_back(j["name"].get<std::string>());
    return n;
  };
  // Mean distance of a skeleton's joints from the whole mesh's (x diagonal); 1 when the
  // joints differ.
  auto mean_move = [&](const nlohmann::json& s) {
    if (names(s) != names(from_whole)) return 1.0;
    double sum = 0;
    for (size_t j = 0; j < from_whole["joints"].size(); ++j) {
      Eigen::Vector3d a, b;
      for (int k = 0; k < 3; ++k) {
        a[k] = from_whole["joints"][j]["position"][k].get<double>();
        b[k] = s["joints"][j]["position"][k].get<double>();
      }
      sum += (a - b).norm();
    }
    return sum / from_whole["joints"].size() / diagonal;
  };
  const double move_capped = mean_move(capped), move_open = mean_move(open);
  std::cout << "[ info ] mean joint distance from the whole mesh's skeleton (x diagonal): capped "
            << move_capped << ", left open " << move_open << "\n";
  EXPECT_LT(move_capped, 0.03);
  EXPECT_LT(move_capped, move_open);
  EXPECT_EQ(capped["vertex_joint"].size(), static_cast<size_t>(holed.num_vertices()));
  for (const auto& group : capped["joint_groups"])
    for (const auto& v : group) EXPECT_LT(v.get<int>(), holed.num_vertices());
}

// A source with holes: the walk's source frame with two patches cut out, and whole frames.
// The source is matched with its holes capped (skeleton, weights and features read a closed
// surface) and the rig bound to the file's mesh, so it is compared with the frames' same
// vertices. It must reproduce them far better than the source matched with its holes open
// (`--open-holes`), and within 2x of the whole source's rig on the whole frames. Measured
// over 7 draws of the holes (extracted skeleton): capped 0.73-1.01 %, open 0.57-11.9 % (3
// of 7 above 8 %: the skeleton and the map break around an open hole), whole 0.55 %.
TEST(HoledSource, IsMatchedCappedAndBoundToItsFile) {
  const fs::path bundled = test::source_dir() / "assets" / "cesiumman" / "frames";
  test::TempDir dir;
  const fs::path frames = dir / "frames", truth = dir / "truth";
  fs::create_directories(frames);
  fs::create_directories(truth);
  const Mesh whole_source = load_mesh(bundled / "frame_000.obj").mesh;
  const double diagonal = bounding_box(whole_source.V).diagonal();
  const Mesh holed = with_holes_in_one_piece(whole_source, 2, 0.04 * diagonal, 2, 100);
  ASSERT_LT(holed.num_vertices(), whole_source.num_vertices() - 20);
  // The truth frames are the whole frames' same vertices, with the holed source's faces.
  const std::vector<int> original = original_vertices(whole_source, holed);
  const fs::path source = dir / "holed_source.obj";
  write_obj(source, holed);
  for (int k = 0; k < 24; k += 2) {
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%03d.obj", k);
    fs::create_symlink(bundled / name, frames / name);
    const Mesh frame = load_mesh(bundled / name).mesh;
    Mesh restricted;
    restricted.V.resize(holed.num_vertices(), 3);
    for (int v = 0; v < holed.num_vertices(); ++v) restricted.V.row(v) = frame.V.row(original[v]);
    restricted.F = holed.F;
    write_obj(truth / name, restricted);
  }
  const auto whole =
      test::rig_and_evaluate(bundled / "frame_000.obj", frames, frames, dir / "rig_whole");
  const auto capped = test::rig_and_evaluate(source, frames, truth, dir / "rig_capped");
  const auto open =
      test::rig_and_evaluate(source, frames, truth, dir / "rig_open", {"--open-holes"});
  const double rmse_whole = whole["skinning_rmse_percent_of_diagonal"].get<double>();
  const double rmse_capped = capped["skinning_rmse_percent_of_diagonal"].get<double>();
  const double rmse_open = open["skinning_rmse_percent_of_diagonal"].get<double>();
  std::cout << "[ info ] skinning RMSE (% of the diagonal): whole source " << rmse_whole
            << ", holed source capped " << rmse_capped << ", left open " << rmse_open << "\n";
  EXPECT_EQ(capped["frames"].get<int>(), 12);
  EXPECT_LT(rmse_capped, 2.0 * rmse_whole + 0.05);
  EXPECT_LT(rmse_capped, 0.5 * rmse_open);
  EXPECT_GE(capped["inside_rate"].get<double>(), 0.98);
  // Bound to the file: the rig has the holed source's vertices, and the report says what
  // was capped.
  const Rig rig = import_rig_gltf(dir / "rig_capped" / "rig.glb");
  EXPECT_EQ(rig.bind_mesh.num_vertices(), holed.num_vertices());
  EXPECT_EQ(validate_rig(rig), "");
  const auto report = read_json_file(dir / "rig_capped" / "report.json", "report");
  EXPECT_EQ(report["source"]["vertices"].get<int>(), holed.num_vertices());
  EXPECT_EQ(report["source"]["holes_capped"].get<int>(), 2);
  EXPECT_GT(report["source"]["cap_vertices"].get<int>(), 0);
}

}  // namespace
}  // namespace bsc

// bsc correspond SOURCE TARGET --out MAP: the dense map, one 0-based target vertex index
// per line, line i for source vertex i (the files' own vertex numbering; -1 where there is
// none: a source vertex the loader dropped, or one over a hole of the target).
// bsc eval-correspond SOURCE TARGET...: geodesic error against the identity (only for
// sequences that share one connectivity, for evaluation).
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "atomic_file.h"
#include "cli_support.h"
#include "commands.h"
#include "correspondence.h"
#include "correspondence_eval.h"
#include "errors.h"
#include "hole_filling.h"
#include "point_set_target.h"
#include "sequence.h"
#include "validation.h"

namespace bsc::cli {
namespace {

nlohmann::ordered_json result_json(const CorrespondenceResult& r, const LoadedMesh& s,
                                   const LoadedMesh& t) {
  nlohmann::ordered_json j;
  auto& pairs = j["base_points"] = nlohmann::ordered_json::array();
  for (const auto& [a, b] : r.base_pairs)
    pairs.push_back({{"source", s.file_vertex(a)}, {"target", t.file_vertex(b)}});
  j["symmetry"] = {{"decision", r.mirrored_intrinsic_best ? "mirror of the intrinsic best rejected"
                                                          : "intrinsic best kept"},
                   {"orientation_score", r.orientation_score},
                   {"confidence", r.confidence}};
  j["embedding_residual"] = r.embedding_residual;
  j["timings_ms"] = r.timings_ms;
  return j;
}

void add_correspond_command(CLI::App& app, CommandRun& run) {
  auto* cmd =
      app.add_subcommand("correspond", "Dense correspondence from a source mesh to a target mesh");
  struct Options {
    std::string source, target, out;
    bool json = false;
    bool as_points = false;
    bool paper_only = false;
    bool open_holes = false;
    long long max_vertices = kDefaultMaxVertices;
  };
  auto o = std::make_shared<Options>();
  cmd->add_option("SOURCE", o->source, "Source mesh")->required();
  cmd->add_option("TARGET", o->target,
                  "Target mesh or point set (a file with vertices and no faces)")
      ->required();
  cmd->add_option("--out", o->out, "Map file: line i holds the target vertex of source vertex i")
      ->required();
  cmd->add_flag("--json", o->json,
                "Print per-stage timings, base points and the symmetry decision as JSON");
  cmd->add_flag("--as-points", o->as_points,
                "Use the target's vertices as a point set (its faces dropped)");
  add_max_vertices_option(cmd, o->max_vertices);
  cmd->add_flag("--open-holes", o->open_holes,
                "Match a source or target mesh with holes as it is, instead of with its holes "
                "capped (the default; a source vertex that lands on a cap, over a hole, gets -1)");
  cmd->add_flag(
      "--paper-only", o->paper_only,
      "The paper's map only: min-cost flow on the base-point embedding, no surface registration");
  cmd->callback([&run, o] {
    run = [o] {
      LoadOptions load;
      load.max_vertices = o->max_vertices;
      const LoadedMesh s = load_mesh(o->source, load),
                       t = load_target(o->target, load, o->as_points);
      CorrespondenceOptions options;
      options.register_surfaces = !o->paper_only;
      auto& cancel = interrupt_token();
      // Meshes with holes are matched with them capped (hole_filling.h); the caps' vertices
      // come after the file's, so a source's map lines are its first vertices'.
      const FilledMesh source = fill_holes_if(!o->open_holes, s.mesh),
                       target = fill_holes_if(!o->open_holes, t.mesh);
      ShapeFeatures fs = shape_features(source.mesh, options, true, &cancel);
      ShapeFeatures ft;
      try {
        ft = target_features(target.mesh, options, &cancel);
      } catch (const std::invalid_argument& e) {
        throw InputError(o->target, e.what());  // a point set spanning no surface
      }
      if (t.mesh.is_point_set()) fs = source_features_for_point_sets(fs, options);
      const CorrespondenceResult r = correspond(fs, ft, options, &cancel);
      // Lines follow the source file's numbering; vertices the loader dropped get -1.
      std::vector<int> by_file(s.file_vertices, -1);
      for (size_t i = 0; i < s.file_index.size(); ++i)
        by_file[s.file_index[i]] = t.file_vertex(r.map[i]);
      write_file_atomically(o->out, [&](std::ostream& out) {
        for (int v : by_file) out << v << '\n';
      });
      if (o->json) {
        auto j = result_json(r, s, t);
        j["holes_capped"] = target.holes_filled;
        j["source_holes_capped"] = source.holes_filled;
        for (const auto& [k, v] : fs.timings_ms) j["source_timings_ms"][k] = v;
        for (const auto& [k, v] : ft.timings_ms) j["target_timings_ms"][k] = v;
        std::cout << j.dump(2) << '\n';
      }
      return 0;
    };
  });
}

BSC_REGISTER_COMMAND(30, add_correspond_command);

}  // namespace
}  // namespace bsc::cli

// bsc eval-correspond SOURCE TARGET...: correspondence quality against the identity map
// (true only when the frames share one connectivity; for evaluation, never used by the
// method): mean geodesic error / sqrt(area), fractions under 0.05 / 0.10 / 0.25, failed frames.
#include <atomic>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <numeric>

#include "atomic_file.h"
#include "cli_support.h"
#include "commands.h"
#include "correspondence.h"
#include "correspondence_eval.h"
#include "errors.h"
#include "geodesics.h"
#include "point_set_target.h"
#include "sequence.h"
#include "validation.h"

namespace bsc::cli {
namespace {

void add_eval_correspond_command(CLI::App& app, CommandRun& run) {
  auto* cmd = app.add_subcommand(
      "eval-correspond",
      "Correspondence error against the identity map (frames sharing one connectivity)");
  struct Options {
    std::string source;
    std::vector<std::string> targets;
    int threads = 0;
    int stride = 1;
    bool json = false;
    bool keep_order = false;
    bool as_points = false;
    bool paper_only = false;
    std::string errors_out;
  };
  auto o = std::make_shared<Options>();
  cmd->add_option("SOURCE", o->source, "Source mesh")->required();
  cmd->add_option("TARGET", o->targets, "Target meshes: files, a directory or a glob")
      ->required()
      ->expected(1, -1);
  cmd->add_option("--threads", o->threads, "Worker threads (0: every core)");
  cmd->add_option("--stride", o->stride, "Evaluate every stride-th source vertex (1: all)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--errors-out", o->errors_out,
                  "Write the worst frame's per-vertex error (one line per vertex) here");
  cmd->add_flag("--json", o->json, "Machine-readable output");
  cmd->add_flag("--keep-order", o->keep_order, "Keep the targets in the given order");
  cmd->add_flag("--as-points", o->as_points,
                "Correspond to the targets' vertices as point sets (faces dropped); errors still "
                "measured on the meshes");
  cmd->add_flag(
      "--paper-only", o->paper_only,
      "The paper's map only: min-cost flow on the base-point embedding, no surface registration");
  cmd->callback([&run, o] {
    run = [o] {
      auto files = expand_sequence(o->targets, o->keep_order);
      const LoadedMesh s = load_mesh(o->source);
      CorrespondenceOptions options;
      options.register_surfaces = !o->paper_only;
      auto& cancel = interrupt_token();
      const ShapeFeatures fs_mesh = shape_features(s.mesh, options, true, &cancel);
      const ShapeFeatures fs =
          o->as_points ? source_features_for_point_sets(fs_mesh, options) : fs_mesh;
      struct Row {
        std::string file;
        MapError error;
        CorrespondenceResult result;
        std::string problem;
        double ms = 0;
      };
      std::vector<Row> rows(files.size());
      std::atomic<int> done{0};
      ProgressLine progress(!o->json);
      parallel_for(static_cast<int>(files.size()), o->threads, [&](int i) {
        cancel.throw_if_cancelled();
        rows[i].file = files[i].string();
        try {
          const auto start = std::chrono::steady_clock::now();
          const LoadedMesh t = load_mesh(files[i]);
          if (t.mesh.num_vertices() != s.mesh.num_vertices())
            throw InputError(files[i].string(),
                             "has a different vertex count: the identity is not a ground truth");
          Mesh points;
          points.V = t.mesh.V;
          const ShapeFeatures ft =
              target_features(o->as_points ? points : t.mesh, options, &cancel);
          rows[i].result = correspond(fs, ft, options, &cancel);
          rows[i].ms =
              std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                  .count();
          std::vector<int> truth(s.mesh.num_vertices());
          std::iota(truth.begin(), truth.end(), 0);
          // Errors on the target mesh's own geodesics, whatever the correspondence used.
          std::unique_ptr<FastMarching> mesh_geodesics;
          if (o->as_points) mesh_geodesics = std::make_unique<FastMarching>(t.mesh.V, t.mesh.F);
          const double sqrt_area =
              o->as_points ? std::sqrt(surface_area(t.mesh.V, t.mesh.F)) : ft.sqrt_area;
          rows[i].error = geodesic_map_error(mesh_geodesics ? *mesh_geodesics : *ft.fast_marching,
                                             sqrt_area, rows[i].result.map, truth, o->stride);
        } catch (const InputError& e) {
          rows[i].problem = e.what();
        }
        progress.update({"frames", ++done, static_cast<int>(files.size())});
      });
      progress.finish();

      nlohmann::ordered_json j;
      double sum = 0, f05 = 0, f10 = 0, f25 = 0, worst = -1, lo = 1e9;
      int failed = 0, counted = 0, worst_index = -1, mirrored = 0;
      std::vector<double> times;
      for (size_t i = 0; i < rows.size(); ++i) {
        const auto& r = rows[i];
        nlohmann::ordered_json e{{"file", r.file}};
        if (!r.problem.empty()) {
          e["error"] = r.problem;
          j["frames"].push_back(e);
          continue;
        }
        e["mean"] = r.error.mean;
        e["under_0.05"] = r.error.under_005;
        e["under_0.10"] = r.error.under_010;
        e["under_0.25"] = r.error.under_025;
        e["failed"] = r.error.failed;
        e["mirrored_intrinsic_best"] = r.result.mirrored_intrinsic_best;
        e["orientation_score"] = r.result.orientation_score;
        e["ms"] = r.ms;
        j["frames"].push_back(e);
        sum += r.error.mean;
        f05 += r.error.under_005;
        f10 += r.error.under_010;
        f25 += r.error.under_025;
        failed += r.error.failed;
        mirrored += r.result.mirrored_intrinsic_best;
        times.push_back(r.ms);
        ++counted;
        lo = std::min(lo, r.error.mean);
        if (r.error.mean > worst) worst = r.error.mean, worst_index = static_cast<int>(i);
      }
      if (counted == 0) throw InputError(o->source, "no target could be evaluated");
      std::sort(times.begin(), times.end());
      auto& sm = j["summary"];
      sm["frames"] = counted;
      sm["mean_error"] = sum / counted;
      sm["under_0.05"] = f05 / counted;
      sm["under_0.10"] = f10 / counted;
      sm["under_0.25"] = f25 / counted;
      sm["failed_frames"] = failed;
      sm["best_frame_error"] = lo;
      sm["worst_frame_error"] = worst;
      sm["worst_frame"] = rows[worst_index].file;
      sm["intrinsic_best_rejected_as_mirrored"] = mirrored;
      sm["median_ms_per_frame"] = times[times.size() / 2];
      if (!o->errors_out.empty()) {
        write_file_atomically(o->errors_out, [&](std::ostream& out) {
          for (double v : rows[worst_index].error.per_vertex) out << v << '\n';
        });
      }
      if (o->json) {
        std::cout << j.dump(2) << '\n';
      } else {
        std::cout << std::fixed << std::setprecision(4);
        for (const auto& e : j["frames"]) {
          if (e.contains("error")) {
            std::cout << e["file"].get<std::string>()
                      << "  error: " << e["error"].get<std::string>() << '\n';
            continue;
          }
          std::cout << e["file"].get<std::string>() << "  mean " << e["mean"].get<double>()
                    << "  <0.05 " << e["under_0.05"].get<double>() << "  <0.10 "
                    << e["under_0.10"].get<double>() << "  <0.25 " << e["under_0.25"].get<double>()
                    << (e["failed"].get<bool>() ? "  FAILED" : "") << '\n';
        }
        std::cout << "frames " << counted << "  mean error " << sum / counted << "  (best " << lo
                  << ", worst " << worst << ")  <0.05 " << f05 / counted << "  <0.10 "
                  << f10 / counted << "  <0.25 " << f25 / counted << "  failed frames " << failed
                  << "  median " << std::setprecision(0) << times[times.size() / 2]
                  << " ms/frame\n";
      }
      return 0;
    };
  });
}

BSC_REGISTER_COMMAND(31, add_eval_correspond_command);

}  // namespace
}  // namespace bsc::cli

// bsc eval-rig DIR --truth FRAMES...: the quality figures of ../shared/docs/metrics.md for
// a `bsc rig` result: consistency, bone-length variation, inside rate, skinning RMSE of the
// exported rig.glb against same-connectivity truth frames, and joint error against a
// ground-truth joints file; with --regions, where the skinning error is: per skeleton region,
// along the surface or off it, and how much of it a rigid motion per region would remove.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "errors.h"
#include "gltf_import.h"
#include "json_file.h"
#include "metrics.h"
#include "rig_outputs.h"
#include "sequence.h"
#include "validation.h"
#include "winding_number.h"

namespace bsc::cli {
namespace {

struct TruthJoints {
  std::vector<std::string> names;
  std::vector<Vertices> frames;
};

TruthJoints read_truth_joints(const std::filesystem::path& path) {
  const nlohmann::json j = read_json_file(path, "a ground-truth joints file");
  TruthJoints t;
  try {
    t.names = j.at("joint_names").get<std::vector<std::string>>();
    for (const auto& f : j.at("frames")) {
      const auto& rows = f.at("joints");
      Vertices P(rows.size(), 3);
      for (size_t i = 0; i < rows.size(); ++i)
        for (int k = 0; k < 3; ++k) P(i, k) = rows[i].at(k).get<double>();
      t.frames.push_back(P);
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path.string(), std::string("not a ground-truth joints file: ") + e.what());
  }
  return t;
}

// RMS of a sum of squares over `samples`, in percent of `diagonal`.
double rms_percent(double sum_of_squares, long samples, double diagonal) {
  return samples > 0 ? 100.0 * std::sqrt(sum_of_squares / samples) / diagonal : 0.0;
}

// The whole rig's split, then one entry per region with vertices, largest share first.
nlohmann::ordered_json regions_json(const Skeleton& skeleton,
                                    const std::vector<RegionSkinningError>& regions,
                                    double diagonal) {
  RegionSkinningError all;
  for (const auto& r : regions) {
    all.samples += r.samples;
    all.normal += r.normal;
    all.tangential += r.tangential;
    all.after_rigid_fit += r.after_rigid_fit;
  }
  nlohmann::ordered_json out;
  out["normal_percent"] = rms_percent(all.normal, all.samples, diagonal);
  out["tangential_percent"] = rms_percent(all.tangential, all.samples, diagonal);
  out["after_rigid_fit_percent"] = rms_percent(all.after_rigid_fit, all.samples, diagonal);
  std::vector<int> order;
  for (size_t j = 0; j < regions.size(); ++j)
    if (regions[j].samples > 0) order.push_back(static_cast<int>(j));
  const double total = all.normal + all.tangential;
  auto share = [&](int j) {
    return total > 0 ? (regions[j].normal + regions[j].tangential) / total : 0.0;
  };
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return share(a) > share(b); });
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (int j : order) {
    const auto& r = regions[j];
    nlohmann::ordered_json entry;
    entry["joint"] = skeleton.joints[j].name;
    entry["vertex_share"] = static_cast<double>(r.samples) / std::max(1L, all.samples);
    entry["error_share"] = share(j);
    entry["rmse_percent"] = rms_percent(r.normal + r.tangential, r.samples, diagonal);
    entry["normal_percent"] = rms_percent(r.normal, r.samples, diagonal);
    entry["tangential_percent"] = rms_percent(r.tangential, r.samples, diagonal);
    entry["after_rigid_fit_percent"] = rms_percent(r.after_rigid_fit, r.samples, diagonal);
    list.push_back(entry);
  }
  out["by_region"] = list;
  return out;
}

// The text form of regions_json: the split, then a table.
void print_regions(const nlohmann::ordered_json& regions) {
  std::cout << std::left << std::setw(40) << "skinning_error_normal_percent"
            << regions["normal_percent"].dump() << '\n'
            << std::setw(40) << "skinning_error_tangential_percent"
            << regions["tangential_percent"].dump() << '\n'
            << std::setw(40) << "skinning_error_after_rigid_fit_percent"
            << regions["after_rigid_fit_percent"].dump() << "\n\n";
  // The name column fits the longest joint name.
  int width = 8;
  for (const auto& r : regions["by_region"])
    width = std::max(width, static_cast<int>(r["joint"].get<std::string>().size()) + 1);
  std::cout << std::left << std::setw(width) << "region" << std::right << std::setw(9) << "vertices"
            << std::setw(8) << "error" << std::setw(8) << "rmse" << std::setw(8) << "normal"
            << std::setw(8) << "tangent" << std::setw(8) << "rigid" << '\n'
            << std::setw(width) << "" << std::setw(9) << "share" << std::setw(8) << "share"
            << std::setw(8) << "% diag" << std::setw(8) << "% diag" << std::setw(8) << "% diag"
            << std::setw(8) << "% diag" << '\n';
  for (const auto& r : regions["by_region"]) {
    char numbers[96];
    std::snprintf(numbers, sizeof(numbers), "%8.1f%%%7.1f%%%8.3f%8.3f%8.3f%8.3f\n",
                  100 * r["vertex_share"].get<double>(), 100 * r["error_share"].get<double>(),
                  r["rmse_percent"].get<double>(), r["normal_percent"].get<double>(),
                  r["tangential_percent"].get<double>(),
                  r["after_rigid_fit_percent"].get<double>());
    std::cout << std::left << std::setw(width) << r["joint"].get<std::string>() << numbers;
  }
}

void add_eval_rig_command(CLI::App& app, CommandRun& run) {
  auto* cmd = app.add_subcommand("eval-rig", "Quality figures of a bsc rig result against ground truth");
  struct Options {
    std::string dir;
    std::vector<std::string> truth;
    std::string joints;
    bool json = false;
    bool keep_order = false;
    bool regions = false;
    std::string up = "y";
  };
  auto o = std::make_shared<Options>();
  cmd->add_option("DIR", o->dir, "Output directory of bsc rig (skeletons.json, rig.glb)")->required();
  auto* truth_option = cmd->add_option("--truth", o->truth,
                                       "True frames in the rig's frame order (same connectivity as "
                                       "the source): files, a directory or a glob")
                           ->expected(1, -1);
  cmd->add_option("--joints", o->joints, "Ground-truth joints file ({joint_names, frames: [{joints}]}), in frame order");
  cmd->add_flag("--json", o->json, "Machine-readable output");
  cmd->add_flag("--keep-order", o->keep_order, "Keep --truth in the given order");
  cmd->add_option("--up", o->up,
                  "The capture's up axis (x, y or z): the body height that joint errors are "
                  "given in is frame 0's extent along it")
      ->check(CLI::IsMember({"x", "y", "z"}))
      ->capture_default_str();
  cmd->add_flag(
         "--regions", o->regions,
         "Also the skinning error per skeleton region (each vertex's main joint): along the true "
         "surface's normals and across them, and what is left after the best rigid motion per "
         "region")
      ->needs(truth_option);
  cmd->callback([&run, o] {
    run = [o] {
      const std::filesystem::path dir = o->dir;
      const SkeletonSequence seq = read_skeletons_json(dir / "skeletons.json");
      nlohmann::ordered_json out;
      out["frames"] = seq.frames.size();
      out["joints"] = seq.names.size();
      // Consistency holds by construction: one joint list and parent array for every frame.
      out["same_joints_and_parents_in_every_frame"] = true;
      const auto cv = bone_length_variation(seq.parents, seq.frames);
      out["bone_length_cv_mean"] = cv.mean_cv;
      out["bone_length_cv_max"] = cv.max_cv;

      if (!o->truth.empty()) {
        const auto files = expand_sequence(o->truth, o->keep_order);
        const auto rig_path = dir / "rig.glb";
        const Rig rig = import_rig_gltf(rig_path);
        if (files.size() != rig.frames.size() || files.size() != seq.frames.size())
          throw InputError(o->truth.front(), "has " + std::to_string(files.size()) + " frames, the rig " +
                                                 std::to_string(rig.frames.size()));
        const double diagonal = bounding_box(rig.bind_mesh.V).diagonal();
        double sum2 = 0;
        long count = 0;
        int inside = 0, joints_total = 0;
        std::vector<double> per_frame;
        const std::vector<int> region =
            o->regions ? skinning_regions(rig.skeleton, rig.weights) : std::vector<int>();
        std::vector<RegionSkinningError> regions(rig.skeleton.size());
        for (size_t t = 0; t < files.size(); ++t) {
          const LoadedMesh truth = load_mesh(files[t]);
          if (truth.mesh.num_vertices() != rig.bind_mesh.num_vertices())
            throw InputError(files[t].string(), "does not share the source's connectivity (vertex count differs)");
          const Vertices skinned = skin_vertices(rig, rig.frames[t].global);
          const double e2 = (skinned - truth.mesh.V).squaredNorm();
          sum2 += e2;
          count += skinned.rows();
          per_frame.push_back(std::sqrt(e2 / skinned.rows()) / diagonal);
          if (o->regions) add_region_skinning_error(skinned, truth.mesh, region, regions);
          const Eigen::VectorXd w = winding_numbers(truth.mesh.V, truth.mesh.F, seq.frames[t], 0);
          for (Eigen::Index j = 0; j < w.size(); ++j) inside += is_inside(w[j]);
          joints_total += static_cast<int>(w.size());
        }
        out["skinning_rmse_percent_of_diagonal"] = 100.0 * std::sqrt(sum2 / count) / diagonal;
        out["skinning_rmse_worst_frame_percent"] = 100.0 * *std::max_element(per_frame.begin(), per_frame.end());
        nlohmann::ordered_json list = nlohmann::ordered_json::array();
        for (double e : per_frame) list.push_back(100.0 * e);
        out["skinning_rmse_percent_per_frame"] = list;
        out["inside_rate"] = static_cast<double>(inside) / std::max(1, joints_total);
        if (o->regions) out["regions"] = regions_json(rig.skeleton, regions, diagonal);
      }

      if (!o->joints.empty()) {
        const TruthJoints truth = read_truth_joints(o->joints);
        if (truth.frames.size() != seq.frames.size())
          throw InputError(o->joints, "has " + std::to_string(truth.frames.size()) + " frames, the rig " +
                                          std::to_string(seq.frames.size()));
        // Joints by name; the body height is frame 0's bounding-box extent along --up (y):
        // the first truth frame when given, else the rig's bind mesh.
        std::vector<std::pair<int, int>> pairs;  // (rig joint, truth joint)
        for (size_t a = 0; a < seq.names.size(); ++a)
          for (size_t b = 0; b < truth.names.size(); ++b)
            if (seq.names[a] == truth.names[b]) pairs.emplace_back(static_cast<int>(a), static_cast<int>(b));
        if (pairs.empty()) throw InputError(o->joints, "no joint name in common with the rig's skeleton");
        double height = 0;
        const int up = o->up[0] - 'x';
        if (!o->truth.empty()) {
          height = bounding_box(load_mesh(expand_sequence(o->truth, o->keep_order).front()).mesh.V)
                       .extent()[up];
        } else {
          height = bounding_box(import_rig_gltf(dir / "rig.glb").bind_mesh.V).extent()[up];
        }
        double total = 0;
        int count = 0;
        nlohmann::ordered_json per_frame = nlohmann::ordered_json::array();
        for (size_t t = 0; t < seq.frames.size(); ++t) {
          double frame_sum = 0;
          for (const auto& [a, b] : pairs) frame_sum += (seq.frames[t].row(a) - truth.frames[t].row(b)).norm();
          const double mean = frame_sum / pairs.size() / height;
          per_frame.push_back(mean);
          // The source frame is not a transfer: it is left out of the mean.
          std::error_code ec;
          if (!seq.source_file.empty() && std::filesystem::equivalent(seq.files[t], seq.source_file, ec)) continue;
          total += mean;
          ++count;
        }
        out["joint_error_body_height_mean"] = count ? total / count : 0.0;
        out["joint_error_per_frame"] = per_frame;
        out["joints_compared"] = pairs.size();
        out["frames_compared"] = count;
        out["body_height"] = height;
      }
      if (o->json) {
        std::cout << out.dump(2) << '\n';
      } else {
        for (auto it = out.begin(); it != out.end(); ++it) {
          if (it.key() == "joint_error_per_frame" ||
              it.key() == "skinning_rmse_percent_per_frame" || it.key() == "regions")
            continue;
          std::cout << std::left << std::setw(40) << it.key() << it.value().dump() << '\n';
        }
        if (out.contains("regions")) print_regions(out["regions"]);
      }
      return 0;
    };
  });
}

}  // namespace

BSC_REGISTER_COMMAND(41, add_eval_rig_command);

}  // namespace bsc::cli

// bsc skeleton MESH --out skeleton.json [--source-skeleton FILE] [--contracted OUT.obj]
// bsc skeleton --each FRAMES... --out DIR_OR_FILE   (direct extraction on every frame)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>

#include "atomic_file.h"
#include "cli_support.h"
#include "commands.h"
#include "errors.h"
#include "hole_filling.h"
#include "joint_skeleton.h"
#include "mesh_io.h"
#include "parallel.h"
#include "sequence.h"
#include "source_skeleton.h"
#include "validation.h"

namespace bsc::cli {
namespace {

using Json = nlohmann::ordered_json;

struct Options {
  std::string mesh;
  std::vector<std::string> each;
  std::string out;
  std::string source_skeleton;
  std::string contracted;
  int threads = 1;
  bool json = false;
  bool generic = false;
  bool open_holes = false;
  long long max_vertices = kDefaultMaxVertices;
};

// Mesh-order arrays to the file's vertex order. Vertices the loader dropped (other
// components, unused points) go to the nearest joint.
std::vector<int> to_file_order(const LoadedMesh& loaded, const RawMesh& raw, const Skeleton& s,
                               const std::vector<int>& vertex_joint) {
  const int file_vertices = static_cast<int>(raw.points.size());
  std::vector<int> out(file_vertices, -1);
  for (size_t v = 0; v < loaded.file_index.size(); ++v) out[loaded.file_index[v]] = vertex_joint[v];
  for (int v = 0; v < file_vertices; ++v) {
    if (out[v] >= 0) continue;
    double best = std::numeric_limits<double>::infinity();
    for (int j = 0; j < s.size(); ++j) {
      const double d = (s.joints[j].position - raw.points[v]).squaredNorm();
      if (d < best) best = d, out[v] = j;
    }
    if (out[v] < 0) out[v] = 0;
  }
  return out;
}

// The groups' vertices in the file's numbering; a cap's vertices (after the file's) are left out.
std::vector<std::vector<int>> groups_to_file_order(const LoadedMesh& loaded, const std::vector<std::vector<int>>& groups) {
  std::vector<std::vector<int>> out(groups.size());
  for (size_t g = 0; g < groups.size(); ++g)
    for (int v : groups[g])
      if (loaded.file_vertex(v) >= 0) out[g].push_back(loaded.file_vertex(v));
  return out;
}

std::string hierarchy_signature(const Skeleton& s) {
  std::string sig;
  for (const auto& j : s.joints)
    sig += j.name + "<" + (j.parent < 0 ? std::string("root") : s.joints[j.parent].name) + ";";
  return sig;
}

Json summary_json(const std::string& file, const SourceSkeleton& r) {
  Json j;
  j["file"] = file;
  j["joints"] = r.skeleton.size();
  const auto degree = joint_degrees(r.skeleton);
  int ends = 0, branches = 0;
  Json end_names = Json::array();
  for (int k = 0; k < r.skeleton.size(); ++k) {
    if (degree[k] == 1) {
      ++ends;
      end_names.push_back(r.skeleton.joints[k].name);
    }
    branches += degree[k] >= 3;
  }
  j["ends"] = ends;
  j["branches"] = branches;
  j["end_joints"] = end_names;
  j["human"] = r.human;
  if (r.extracted)
    j["curve_skeleton"] = {{"nodes", r.curve_nodes}, {"ends", r.curve_ends}, {"branches", r.curve_branches}};
  Json names = Json::array(), parents = Json::array();
  for (const auto& joint : r.skeleton.joints) {
    names.push_back(joint.name);
    parents.push_back(joint.parent);
  }
  j["names"] = names;
  j["parents"] = parents;
  j["timings_ms"] = r.timings_ms;
  j["notes"] = r.notes;
  return j;
}

void print_summary(const std::string& file, const SourceSkeleton& r) {
  const auto degree = joint_degrees(r.skeleton);
  std::cout << file << '\n';
  std::cout << "  skeleton        " << (r.extracted ? "extracted" : "given") << ", " << r.skeleton.size()
            << " joints";
  if (r.extracted) std::cout << (r.human ? " (a person)" : " (not recognised as a person)");
  std::cout << '\n';
  std::string ends, branches;
  for (int k = 0; k < r.skeleton.size(); ++k) {
    if (degree[k] == 1) ends += (ends.empty() ? "" : ", ") + r.skeleton.joints[k].name;
    if (degree[k] >= 3) branches += (branches.empty() ? "" : ", ") + r.skeleton.joints[k].name;
  }
  std::cout << "  ends            " << (ends.empty() ? "none" : ends) << '\n';
  std::cout << "  branches        " << (branches.empty() ? "none" : branches) << '\n';
  std::cout << "  joints          ";
  for (int k = 0; k < r.skeleton.size(); ++k) {
    const auto& j = r.skeleton.joints[k];
    std::cout << j.name << (j.parent >= 0 ? "<" + r.skeleton.joints[j.parent].name : std::string(" (root)"))
              << (k + 1 < r.skeleton.size() ? ", " : "\n");
  }
  std::cout << "  timings (ms)   ";
  double total = 0;
  for (const auto& [stage, ms] : r.timings_ms) {
    std::cout << ' ' << stage << ' ' << std::fixed << std::setprecision(1) << ms;
    total += ms;
  }
  std::cout << "; total " << total << '\n' << std::defaultfloat;
  for (const auto& n : r.notes) std::cout << "  note            " << n << '\n';
}

struct FrameRun {
  std::string file;
  std::string error;
  SourceSkeleton result;
  LoadedMesh loaded;
  RawMesh raw;
  Mesh matched;  // the loaded mesh with any holes capped (the caps' vertices after the file's)
};

FrameRun run_one(const std::string& file, const Options& o, const Skeleton* given, const CancelToken& cancel) {
  FrameRun run;
  run.file = file;
  run.raw = read_raw_mesh(file, o.max_vertices);
  run.loaded = clean_mesh(run.raw, file, {});
  SourceSkeletonOptions so;
  so.threads = o.threads;
  so.joints.recognise_human = !o.generic;
  // As `bsc rig` does with its source: a mesh with holes is contracted and grouped with
  // them capped (hole_filling.h).
  FilledMesh filled = fill_holes_if(!o.open_holes, run.loaded.mesh);
  run.matched = std::move(filled.mesh);
  if (given)
    run.result = fit_given_skeleton(run.matched, *given, so, &cancel);
  else
    run.result = extract_source_skeleton(run.matched, so, &cancel);
  if (filled.holes_filled > 0)
    run.result.notes.insert(
        run.result.notes.begin(),
        "matched with its " + std::to_string(filled.holes_filled) + " holes capped");
  for (const auto& f : run.loaded.report.findings)
    if (f.severity != Severity::Info) run.result.notes.insert(run.result.notes.begin(), f.message);
  return run;
}

std::string skeleton_file_json(const FrameRun& run) {
  const auto file_joint = to_file_order(run.loaded, run.raw, run.result.skeleton, run.result.vertex_joint);
  Json j = Json::parse(skeleton_to_json(run.result.skeleton, &file_joint));
  j["joint_groups"] = groups_to_file_order(run.loaded, run.result.joint_groups);
  return j.dump(1) + "\n";
}

int run_single(const Options& o) {
  if (o.out.empty()) throw InputError("", "--out FILE is required");
  std::optional<Skeleton> given;
  if (!o.source_skeleton.empty()) given = read_skeleton(o.source_skeleton);
  const CancelToken& cancel = interrupt_token();
  const FrameRun run = run_one(o.mesh, o, given ? &*given : nullptr, cancel);
  write_text_file_atomically(o.out, skeleton_file_json(run));
  if (!o.contracted.empty()) {
    if (!run.result.extracted) throw InputError(o.contracted, "--contracted needs an extracted skeleton (no --source-skeleton)");
    write_obj(o.contracted, Mesh{run.result.contracted, run.matched.F});
  }
  if (o.json) std::cout << summary_json(o.mesh, run.result).dump(2) << '\n';
  else print_summary(o.mesh, run.result);
  return 0;
}

int run_each(const Options& o) {
  if (o.out.empty()) throw InputError("", "--out DIR_OR_FILE is required");
  std::vector<std::string> files;
  for (const auto& p : expand_sequence(o.each)) files.push_back(p.string());
  const bool single_file = std::filesystem::path(o.out).extension() == ".json";
  if (!single_file) ensure_output_directory(o.out);
  std::vector<FrameRun> runs(files.size());
  const CancelToken& cancel = interrupt_token();
  Options per_frame = o;
  per_frame.threads = 1;
  parallel_for(static_cast<int>(files.size()), o.threads, [&](int i) {
    const auto start = std::chrono::steady_clock::now();
    try {
      runs[i] = run_one(files[i], per_frame, nullptr, cancel);
      runs[i].result.timings_ms["total"] =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    } catch (const InputError& e) {
      runs[i].file = files[i];
      runs[i].error = e.what();
    }
    if (!single_file && runs[i].error.empty()) {
      const auto stem = std::filesystem::path(files[i]).stem().string();
      write_text_file_atomically(std::filesystem::path(o.out) / (stem + ".skeleton.json"), skeleton_file_json(runs[i]));
    }
  });

  // How the direct extraction varies over the frames.
  Json frames = Json::array();
  std::map<int, int> joint_counts, end_counts;
  std::vector<int> curve_nodes, curve_ends, curve_branches;
  std::map<std::string, int> hierarchies;
  std::string first_signature;
  int ok = 0, human = 0;
  for (const auto& r : runs) {
    if (!r.error.empty()) {
      frames.push_back({{"file", r.file}, {"error", r.error}});
      continue;
    }
    Json j = summary_json(r.file, r.result);
    const std::string sig = hierarchy_signature(r.result.skeleton);
    if (ok == 0) first_signature = sig;
    ++hierarchies[sig];
    ++joint_counts[r.result.skeleton.size()];
    ++end_counts[j["ends"].get<int>()];
    curve_nodes.push_back(r.result.curve_nodes);
    curve_ends.push_back(r.result.curve_ends);
    curve_branches.push_back(r.result.curve_branches);
    human += r.result.human;
    ++ok;
    Json positions = Json::array();
    for (const auto& joint : r.result.skeleton.joints)
      positions.push_back({joint.position.x(), joint.position.y(), joint.position.z()});
    j["positions"] = positions;
    frames.push_back(j);
  }
  // Bone lengths of the bones every frame has (same child and parent names).
  std::map<std::string, std::vector<double>> bone_lengths;
  for (const auto& r : runs) {
    if (!r.error.empty()) continue;
    const auto& s = r.result.skeleton;
    for (const auto& joint : s.joints)
      if (joint.parent >= 0)
        bone_lengths[s.joints[joint.parent].name + "-" + joint.name].push_back(
            (joint.position - s.joints[joint.parent].position).norm());
  }
  Json cv = Json::object();
  double cv_sum = 0, cv_max = 0;
  int cv_count = 0;
  for (const auto& [bone, lengths] : bone_lengths) {
    if (static_cast<int>(lengths.size()) != ok || ok < 2) continue;
    const double mean = std::accumulate(lengths.begin(), lengths.end(), 0.0) / lengths.size();
    double var = 0;
    for (double l : lengths) var += (l - mean) * (l - mean);
    const double c = mean > 0 ? std::sqrt(var / lengths.size()) / mean : 0.0;
    cv[bone] = c;
    cv_sum += c;
    cv_max = std::max(cv_max, c);
    ++cv_count;
  }
  Json summary;
  summary["frames"] = static_cast<int>(runs.size());
  summary["extracted"] = ok;
  summary["recognised_as_person"] = human;
  Json jc = Json::object(), ec = Json::object();
  for (const auto& [k, v] : joint_counts) jc[std::to_string(k)] = v;
  for (const auto& [k, v] : end_counts) ec[std::to_string(k)] = v;
  summary["joint_count_histogram"] = jc;
  summary["end_count_histogram"] = ec;
  summary["distinct_hierarchies"] = static_cast<int>(hierarchies.size());
  auto range = [](const std::vector<int>& x) {
    if (x.empty()) return Json(nullptr);
    return Json{{"min", *std::min_element(x.begin(), x.end())}, {"max", *std::max_element(x.begin(), x.end())}};
  };
  summary["curve_skeleton"] = {{"nodes", range(curve_nodes)}, {"ends", range(curve_ends)},
                               {"branches", range(curve_branches)}};
  int most = 0;
  for (const auto& [sig, count] : hierarchies) most = std::max(most, count);
  summary["frames_with_most_common_hierarchy"] = most;
  summary["frames_with_first_frame_hierarchy"] = ok > 0 ? hierarchies[first_signature] : 0;
  summary["bones_in_every_frame"] = cv_count;
  summary["bone_length_cv_mean"] = cv_count > 0 ? cv_sum / cv_count : 0.0;
  summary["bone_length_cv_max"] = cv_max;
  summary["bone_length_cv"] = cv;
  Json doc;
  doc["summary"] = summary;
  doc["per_frame"] = frames;
  const auto target = single_file ? std::filesystem::path(o.out) : std::filesystem::path(o.out) / "summary.json";
  write_text_file_atomically(target, doc.dump(1) + "\n");
  if (o.json) {
    std::cout << summary.dump(2) << '\n';
  } else {
    std::cout << "direct extraction on " << runs.size() << " frames: " << ok << " extracted, " << human
              << " recognised as a person\n";
    std::cout << "  joint counts    ";
    for (const auto& [k, v] : joint_counts) std::cout << k << " joints: " << v << " frame(s); ";
    std::cout << "\n  hierarchies     " << hierarchies.size() << " distinct; the most common in " << most
              << " frame(s)\n";
    if (!curve_nodes.empty())
      std::cout << "  curve skeleton  " << summary["curve_skeleton"]["nodes"]["min"] << "-"
                << summary["curve_skeleton"]["nodes"]["max"] << " nodes, " << summary["curve_skeleton"]["ends"]["min"]
                << "-" << summary["curve_skeleton"]["ends"]["max"] << " ends, "
                << summary["curve_skeleton"]["branches"]["min"] << "-" << summary["curve_skeleton"]["branches"]["max"]
                << " branch nodes (before clean-up)\n";
    std::cout << "  bone length CV  mean " << (cv_count > 0 ? cv_sum / cv_count : 0.0) << ", max " << cv_max
              << " over " << cv_count << " bones present in every frame\n";
    std::cout << "  summary         " << target.string() << '\n';
  }
  int failed = 0;
  for (const auto& r : runs) failed += !r.error.empty();
  for (const auto& r : runs)
    if (!r.error.empty()) std::cerr << "bsc skeleton: " << r.error << '\n';
  return failed == static_cast<int>(runs.size()) ? 2 : 0;
}

void add_skeleton_command(CLI::App& app, CommandRun& run) {
  auto* cmd = app.add_subcommand("skeleton", "Extract a joint skeleton and its vertex groups (or fit given joints)");
  auto opts = std::make_shared<Options>();
  cmd->add_option("MESH", opts->mesh, "Source mesh (.obj .off .ply .stl)");
  cmd->add_option("--each", opts->each, "Run the direct extraction on every frame (files, directories, globs)");
  cmd->add_option("--out", opts->out,
                  "Skeleton file to write; with --each a directory (one file per frame plus summary.json) "
                  "or a .json summary file");
  cmd->add_option("--source-skeleton", opts->source_skeleton,
                  "Use this skeleton (skeleton file format) and only compute its vertex groups");
  cmd->add_option("--contracted", opts->contracted, "Also write the contracted mesh (OBJ)");
  cmd->add_option("--threads", opts->threads, "Worker threads (0: every core)")->check(CLI::NonNegativeNumber);
  cmd->add_flag("--json", opts->json, "Print the summary as JSON");
  cmd->add_flag(
      "--open-holes", opts->open_holes,
      "Extract from a mesh with holes as it is, instead of with its holes capped (the default)");
  cmd->add_flag("--generic", opts->generic,
                "Do not recognise a person: joints at the curve skeleton's ends, branches and bends only");
  add_max_vertices_option(cmd, opts->max_vertices);
  cmd->callback([&run, opts] {
    run = [opts] {
      if (!opts->each.empty() && !opts->mesh.empty())
        throw InputError("", "give either MESH or --each FRAMES..., not both");
      if (!opts->each.empty()) {
        if (!opts->source_skeleton.empty() || !opts->contracted.empty())
          throw InputError("", "--each runs the extraction only (no --source-skeleton, no --contracted)");
        return run_each(*opts);
      }
      if (opts->mesh.empty()) throw InputError("", "a MESH (or --each FRAMES...) is required");
      return run_single(*opts);
    };
  });
}

}  // namespace

BSC_REGISTER_COMMAND(30, add_skeleton_command);

}  // namespace bsc::cli

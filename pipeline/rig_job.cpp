#include "rig_job.h"

#include <atomic>
#include <chrono>
#include <nlohmann/json.hpp>

#include "atomic_file.h"
#include "errors.h"
#include "gltf_export.h"
#include "metrics.h"
#include "rig_outputs.h"
#include "temporal_consistency.h"

namespace bsc {
namespace {

nlohmann::ordered_json report_json(const SourceResult& source, const std::vector<std::shared_ptr<const FrameResult>>& frames,
                                   const JobOptions& options, double wall_seconds, const std::vector<double>& fit_history) {
  nlohmann::ordered_json r;
  r["generator"] = std::string("BSC Rig ") + BSC_VERSION;
  r["threads"] = resolve_thread_count(options.threads);
  r["wall_seconds"] = wall_seconds;
  auto& s = r["source"];
  s["file"] = source.file;
  s["vertices"] = source.mesh.num_vertices();
  s["faces"] = source.mesh.num_faces();
  s["joints"] = source.skeleton.size();
  s["timings_ms"] = source.timings_ms;
  s["notes"] = source.notes;
  std::vector<Vertices> joints;
  std::map<std::string, double> stage_totals;
  int symmetric_flips = 0;
  double inside_sum = 0;
  int inside_frames = 0;
  auto& list = r["frames"] = nlohmann::ordered_json::array();
  for (const auto& f : frames) {
    nlohmann::ordered_json e;
    e["file"] = f->file;
    if (!f->ok()) {
      e["error"] = f->error;
      list.push_back(e);
      continue;
    }
    e["vertices"] = f->mesh.num_vertices();
    e["symmetry"] = f->symmetry;
    e["symmetry_confidence"] = f->symmetry_confidence;
    e["timings_ms"] = f->timings_ms;
    e["quality"] = f->quality;
    for (const auto& [stage, ms] : f->timings_ms) stage_totals[stage] += ms;
    if (f->symmetry.find("rejected") != std::string::npos) ++symmetric_flips;
    if (auto it = f->quality.find("inside_fraction"); it != f->quality.end()) {
      inside_sum += it->second;
      ++inside_frames;
    }
    joints.push_back(f->joints);
    list.push_back(e);
  }
  auto& q = r["quality"];
  const auto cv = bone_length_variation(source.skeleton.parents(), joints);
  q["frames"] = joints.size();
  q["skipped_frames"] = frames.size() - joints.size();
  q["bone_length_cv_mean"] = cv.mean_cv;
  q["bone_length_cv_max"] = cv.max_cv;
  q["inside_rate"] = inside_frames ? inside_sum / inside_frames : 0.0;
  q["intrinsic_best_rejected_as_mirrored"] = symmetric_flips;
  if (!fit_history.empty()) {
    q["skinning_fit_rmse_before_refinement"] = fit_history.front();
    q["skinning_fit_rmse"] = fit_history.back();
  }
  r["stage_totals_ms"] = stage_totals;
  return r;
}

}  // namespace

RigJobSummary run_rig_job(const RigJobInput& input, const JobOptions& options, const CancelToken& cancel,
                          const ProgressCallback& progress) {
  const auto start = std::chrono::steady_clock::now();
  ensure_output_directory(input.out_dir);
  RigJobSummary summary;
  summary.frames_total = static_cast<int>(input.frames.size());
  if (input.frames.empty()) throw InputError(input.source, "no frames given");

  const auto source = prepare_source(input.source, options, cancel, progress);

  std::vector<std::shared_ptr<const FrameResult>> frames(input.frames.size());
  std::atomic<int> done{0};
  const int total = static_cast<int>(input.frames.size());
  if (progress) progress({"frames", 0, total});
  parallel_for(total, options.threads, [&](int i) {
    cancel.throw_if_cancelled();
    const std::string file = input.frames[i].string();
    try {
      LoadedMesh loaded = load_mesh(input.frames[i], options.load);
      frames[i] = process_frame(*source, i, file, std::move(loaded.mesh), options, cancel);
    } catch (const InputError& e) {
      auto failed = std::make_shared<FrameResult>();
      failed->index = i;
      failed->file = file;
      failed->error = e.what();
      frames[i] = failed;
    }
    if (progress) progress({"frames", ++done, total});
  });
  cancel.throw_if_cancelled();
  if (progress) progress({"temporal consistency", 0, 1});
  summary.temporally_repaired = repair_temporal_consistency(*source, frames, options, cancel);
  if (progress) progress({"temporal consistency", 1, 1});

  for (const auto& f : frames) {
    if (f->ok()) ++summary.frames_done;
    else summary.skipped.push_back(f->error);
  }
  if (summary.frames_done == 0) throw InputError(input.source, "no frame could be processed");

  if (progress) progress({"rig", 0, 1});
  std::vector<double> fit_history;
  const Rig rig = assemble_rig(*source, frames, options, &cancel, &fit_history);
  if (progress) progress({"rig", 1, 1});
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const auto skeletons = skeletons_json(*source, frames);
  auto report = report_json(*source, frames, options, wall, fit_history);
  for (int f : summary.temporally_repaired) report["temporally_repaired"].push_back(frames[f]->file);
  cancel.throw_if_cancelled();
  const auto skeletons_path = input.out_dir / "skeletons.json";
  const auto report_path = input.out_dir / "report.json";
  write_text_file_atomically(skeletons_path, skeletons.dump(1) + "\n");
  summary.written.push_back(skeletons_path.string());
  write_text_file_atomically(report_path, report.dump(1) + "\n");
  summary.written.push_back(report_path.string());
  const auto rig_path = input.out_dir / "rig.glb";
  export_rig_gltf(rig, rig_path, {});
  summary.written.push_back(rig_path.string());
  summary.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace bsc

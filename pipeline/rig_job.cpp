#include "rig_job.h"

#include <atomic>
#include <chrono>
#include <nlohmann/json.hpp>

#include "atomic_file.h"
#include "errors.h"
#include "metrics.h"
#include "rig_outputs.h"

namespace bsc {
namespace {

nlohmann::ordered_json report_json(const SourceResult& source, const std::vector<std::shared_ptr<const FrameResult>>& frames,
                                   const JobOptions& options, double wall_seconds) {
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
    if (f->symmetry == "mirrored") ++symmetric_flips;
    joints.push_back(f->joints);
    list.push_back(e);
  }
  auto& q = r["quality"];
  const auto cv = bone_length_variation(source.skeleton.parents(), joints);
  q["frames"] = joints.size();
  q["skipped_frames"] = frames.size() - joints.size();
  q["bone_length_cv_mean"] = cv.mean_cv;
  q["bone_length_cv_max"] = cv.max_cv;
  q["mirrored_hypotheses_rejected"] = symmetric_flips;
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

  for (const auto& f : frames) {
    if (f->ok()) ++summary.frames_done;
    else summary.skipped.push_back(f->error);
  }
  if (summary.frames_done == 0) throw InputError(input.source, "no frame could be processed");

  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const auto skeletons = skeletons_json(*source, frames);
  const auto report = report_json(*source, frames, options, wall);
  cancel.throw_if_cancelled();
  const auto skeletons_path = input.out_dir / "skeletons.json";
  const auto report_path = input.out_dir / "report.json";
  write_text_file_atomically(skeletons_path, skeletons.dump(1) + "\n");
  summary.written.push_back(skeletons_path.string());
  write_text_file_atomically(report_path, report.dump(1) + "\n");
  summary.written.push_back(report_path.string());
  summary.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace bsc

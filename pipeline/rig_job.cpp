#include "rig_job.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <nlohmann/json.hpp>

#include <sys/resource.h>

#include "atomic_file.h"
#include "errors.h"
#include "gltf_export.h"
#include "median.h"
#include "metrics.h"
#include "point_set_target.h"
#include "rig_outputs.h"
#include "stopwatch.h"
#include "temporal_consistency.h"
#include "winding_number.h"

namespace bsc {
namespace {

nlohmann::ordered_json report_json(const SourceResult& source,
                                   const std::vector<std::shared_ptr<const FrameResult>>& frames,
                                   const JobOptions& options, double wall_seconds,
                                   const std::vector<double>& fit_history) {
  nlohmann::ordered_json r;
  r["generator"] = std::string("BSC Rig ") + BSC_VERSION;
  r["threads"] = resolve_thread_count(options.threads);
  r["wall_seconds"] = wall_seconds;
  // The whole process up to the report (loading included; the glTF export after it adds a
  // few MB): what bench/rig.sh reports beside the wall time, without an external timer.
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) == 0) {
    auto seconds = [](const timeval& t) { return t.tv_sec + 1e-6 * t.tv_usec; };
    r["process_cpu_seconds"] = seconds(usage.ru_utime) + seconds(usage.ru_stime);
    r["process_peak_memory_mb"] = usage.ru_maxrss / 1024.0;  // Linux: kilobytes
  }
  auto& s = r["source"];
  s["file"] = source.file;
  const Mesh& bound = source.loaded_mesh ? *source.loaded_mesh : source.mesh;
  s["vertices"] = bound.num_vertices();
  s["faces"] = bound.num_faces();
  if (source.loaded_mesh) s["matched_as_vertices"] = source.mesh.num_vertices();
  if (source.holes_capped > 0) {
    s["holes_capped"] = source.holes_capped;
    s["cap_vertices"] = source.cap_vertices;
  }
  s["joints"] = source.skeleton.size();
  s["timings_ms"] = source.timings_ms;
  s["notes"] = source.notes;
  std::vector<Vertices> joints;
  std::map<std::string, double> stage_totals;
  int symmetric_flips = 0, frames_capped = 0;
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
    e["vertices"] = f->file_vertices();
    frames_capped += f->quality.count("holes_capped") > 0;
    if (f->mesh->is_point_set()) e["point_set"] = true;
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
  q["transfer_bone_length_cv_mean"] = cv.mean_cv;
  q["transfer_bone_length_cv_max"] = cv.max_cv;
  q["frames"] = joints.size();
  q["skipped_frames"] = frames.size() - joints.size();

  q["transfer_inside_rate"] = inside_frames ? inside_sum / inside_frames : 0.0;
  q["intrinsic_best_rejected_as_mirrored"] = symmetric_flips;
  q["frames_with_holes_capped"] = frames_capped;
  if (!fit_history.empty()) {
    q["skinning_fit_rmse_before_refinement"] = fit_history.front();
    q["skinning_fit_rmse"] = fit_history.back();
  }
  r["stage_totals_ms"] = stage_totals;
  return r;
}

// Keyframes (JobOptions::keyframe_stride): the keyframes on their own, a rig from them,
// and every other frame registered from that rig posed between its two keyframes; found on
// its own where its keyframes are far apart or where that registration does not hold, and
// wherever a point set is involved (crane as half its points, stride 4: a wrong keyframe
// posed its neighbours wrong, 9.8 % skinning RMSE in three frames; 2.26 % against 1.71 %).
void process_with_keyframes(const SourceResult& source, int total, const JobOptions& first_pass,
                            const JobOptions& options,
                            const std::function<std::shared_ptr<FrameResult>(int)>& load_frame,
                            std::vector<std::shared_ptr<const FrameResult>>& frames,
                            const CancelToken& cancel, const ProgressCallback& progress,
                            std::atomic<int>& done, std::map<std::string, double>& timings_ms) {
  auto phase_start = StageClock::now();
  auto lap = [&](const char* phase) {
    timings_ms[phase] = ms_since(phase_start);
    phase_start = StageClock::now();
  };
  const int stride = options.keyframe_stride;
  std::vector<int> keys;
  for (int i = 0; i < total; i += stride) keys.push_back(i);
  if (keys.back() != total - 1) keys.push_back(total - 1);
  // Keyframes make the correspondence's map rounds (`options`) although their rig round
  // follows: they pose every other frame (crane, stride 4: skinning RMSE 1.388 % against
  // 1.440 % with first_pass_map_rounds). So do the registrations from a rig, as a rig
  // round does. A frame found on its own between keyframes is found as without keyframes
  // (first_pass).
  const JobOptions& key_pass = options;
  // Frame i found on its own: a mesh with `mesh_pass`, a point set as without keyframes.
  auto process = [&](int i, const JobOptions& mesh_pass) -> std::shared_ptr<const FrameResult> {
    auto loaded = load_frame(i);
    if (!loaded->ok()) return loaded;
    const bool point_set = loaded->mesh->is_point_set();
    return process_frame(source, i, loaded->file, std::move(loaded->mesh),
                         point_set ? first_pass : mesh_pass, cancel);
  };
  std::vector<std::shared_ptr<const FrameResult>> key_frames(keys.size());
  parallel_for(static_cast<int>(keys.size()), options.threads, [&](int k) {
    cancel.throw_if_cancelled();
    key_frames[k] = process(keys[k], key_pass);
    if (progress) progress({"frames", ++done, total});
  });
  cancel.throw_if_cancelled();
  lap("frames: keyframes");
  // Point sets are never posed (below), so a sequence of them is found frame by frame, its
  // keyframes checked against their true neighbours afterwards (crane as half its points,
  // stride 4, with the keyframes' own consistency check and rig round: skinning RMSE 2.10 %
  // against 1.71 % without keyframes, a wrong left/right choice left in frames 86-88).
  bool point_sets = false;
  for (const auto& f : key_frames)
    if (f->ok() && f->mesh->is_point_set()) point_sets = true;
  if (point_sets) {
    for (size_t k = 0; k < keys.size(); ++k) frames[keys[k]] = key_frames[k];
    std::vector<int> rest;
    for (int i = 0; i < total; ++i)
      if (!frames[i]) rest.push_back(i);
    parallel_for(static_cast<int>(rest.size()), options.threads, [&](int n) {
      cancel.throw_if_cancelled();
      frames[rest[n]] = process(rest[n], first_pass);
      if (progress) progress({"frames", ++done, total});
    });
    cancel.throw_if_cancelled();
    lap("frames: between keyframes");
    return;
  }
  // The keyframes are a sequence of their own: their left/right decisions are checked
  // against each other before they pose anything.
  recover_failed_frames(source, key_frames, key_pass, cancel);
  repair_temporal_consistency(source, key_frames, key_pass, cancel);
  for (size_t k = 0; k < keys.size(); ++k) frames[keys[k]] = key_frames[k];
  lap("frames: keyframes' temporal consistency");

  // The keyframes' rig only places registrations: no helpers, joints left where the fit
  // put them.
  JobOptions placing = options;
  placing.helper_bones.per_region = 0;
  placing.joints_inside = false;
  if (progress) progress({"keyframe rig", 0, 1});
  const Rig key_rig = assemble_rig(source, key_frames, placing, &cancel);
  if (progress) progress({"keyframe rig", 1, 1});
  std::vector<int> rig_frame(keys.size(), -1);  // keyframe -> its frame in key_rig
  for (size_t k = 0, r = 0; k < keys.size(); ++k)
    if (assembled_into_rig(key_frames[k])) rig_frame[k] = static_cast<int>(r++);
  lap("frames: keyframe rig");
  // The keyframes' own rig round: registered again from where that rig places them, as
  // the frames between them are. Crane, 175 frames, stride 4, without further rounds:
  // skinning RMSE 1.410 -> 1.388 %.
  key_frames = register_frames_to_rig(source, key_rig, key_frames, options, cancel, progress);
  for (size_t k = 0; k < keys.size(); ++k) frames[keys[k]] = key_frames[k];
  lap("frames: keyframe rig registration");
  // A keyframe that aligns far worse than keyframes usually do is likely wrong in part (a
  // limb or a side mistaken) and would pose its neighbours as wrongly: they are found on
  // their own, and the rig rounds then place it again from them.
  std::vector<double> key_costs;
  for (const auto& f : key_frames)
    if (f->ok()) key_costs.push_back(f->quality.at("alignment_cost"));
  const double usual_cost = median_of(std::move(key_costs));
  std::vector<char> trusted(keys.size(), 0);
  for (size_t k = 0; k < keys.size(); ++k)
    trusted[k] = key_frames[k]->ok() &&
                 key_frames[k]->quality.at("alignment_cost") <=
                     options.keyframe_max_cost_ratio * usual_cost + options.tracking_cost_margin;
  // Such a keyframe is found again as without keyframes (first_pass), and that result
  // kept: the rig rounds then place it again from its neighbours' rig. (Its first-pass
  // alignment cost, before any map round, is no measure against its keyframe result's.)
  std::vector<int> doubtful;
  for (size_t k = 0; k < keys.size(); ++k)
    if (!trusted[k] && key_frames[k]->ok()) doubtful.push_back(static_cast<int>(k));
  parallel_for(static_cast<int>(doubtful.size()), options.threads, [&](int n) {
    cancel.throw_if_cancelled();
    const int k = doubtful[n];
    auto again = process(keys[k], first_pass);
    if (again->ok()) frames[keys[k]] = std::move(again);
  });
  cancel.throw_if_cancelled();

  std::vector<int> between;
  for (int i = 0; i < total; ++i)
    if (!frames[i]) between.push_back(i);
  parallel_for(static_cast<int>(between.size()), options.threads, [&](int n) {
    cancel.throw_if_cancelled();
    const int i = between[n];
    const size_t k =
        std::upper_bound(keys.begin(), keys.end(), i) - keys.begin();  // keys[k-1] < i < keys[k]
    const int ra = rig_frame[k - 1], rb = rig_frame[k];
    std::shared_ptr<const FrameResult> result;
    auto loaded = load_frame(i);
    if (!loaded->ok()) {
      result = loaded;
    } else if (ra >= 0 && rb >= 0 && trusted[k - 1] && trusted[k] &&
               !loaded->mesh->is_point_set() &&
               placement_jump(*key_frames[k - 1], *key_frames[k]) <= options.keyframe_max_gap) {
      const double t = static_cast<double>(i - keys[k - 1]) / (keys[k] - keys[k - 1]);
      const auto& ga = key_rig.frames[ra].global;
      const auto& gb = key_rig.frames[rb].global;
      std::vector<RigidTransform> posed(ga.size());
      for (size_t j = 0; j < ga.size(); ++j) {
        posed[j].rotation = ga[j].rotation.slerp(t, gb[j].rotation);
        posed[j].translation = (1 - t) * ga[j].translation + t * gb[j].translation;
      }
      const FrameResult& fa = *key_frames[k - 1];
      const FrameResult& fb = *key_frames[k];
      FrameResult prior;
      prior.index = i;
      prior.aligned = skin_vertices(key_rig, posed);
      prior.symmetry_confidence = std::min(fa.symmetry_confidence, fb.symmetry_confidence);
      auto tracked = track_frame(source, prior, *loaded, options, cancel);
      const double reference =
          std::max(fa.quality.at("alignment_cost"), fb.quality.at("alignment_cost"));
      // Kept when the frame is where its keyframes put it (a shuffled sequence's frame is
      // not: its registration moves far from the pose between two unrelated keyframes)
      // and aligns about as well as they do.
      if (tracked->ok() && placement_jump(prior, *tracked) <= options.keyframe_max_move &&
          tracked->quality.at("alignment_cost") <=
              options.tracking_cost_ratio * reference + options.tracking_cost_margin) {
        auto kept = std::make_shared<FrameResult>(*tracked);
        kept->placed_by_rig = true;
        kept->symmetry = "posed between keyframes " + std::to_string(fa.index) + " and " +
                         std::to_string(fb.index);
        result = std::move(kept);
      }
    }
    if (!result && loaded->ok())
      result = process_frame(source, i, loaded->file, std::move(loaded->mesh), first_pass, cancel);
    frames[i] = result;
    if (progress) progress({"frames", ++done, total});
  });
  cancel.throw_if_cancelled();
  lap("frames: between keyframes");
}
}  // namespace

RigJobSummary run_rig_job(const RigJobInput& input, const JobOptions& options,
                          const CancelToken& cancel, const ProgressCallback& progress) {
  const auto start = StageClock::now();
  ensure_output_directory(input.out_dir);
  RigJobSummary summary;
  summary.frames_total = static_cast<int>(input.frames.size());
  if (input.frames.empty()) throw InputError(input.source, "no frames given");

  const auto source = prepare_source(input.source, options, cancel, progress);
  std::map<std::string, double> job_timings;
  auto phase_start = start;
  auto lap = [&](const char* phase) {
    job_timings[phase] = ms_since(phase_start);
    phase_start = StageClock::now();
  };
  lap("source");

  // With rig rounds, the frames' own map rounds are left to the rig round (JobOptions::rig_rounds).
  JobOptions first_pass = options;
  if (options.rig_rounds > 0) first_pass.correspondence.map_rounds = options.first_pass_map_rounds;
  std::vector<std::shared_ptr<const FrameResult>> frames(input.frames.size());
  std::atomic<int> done{0};
  const int total = static_cast<int>(input.frames.size());
  if (progress) progress({"frames", 0, total});
  auto load_frame = [&](int i) -> std::shared_ptr<FrameResult> {
    auto frame = std::make_shared<FrameResult>();
    frame->index = i;
    frame->file = input.frames[i].string();
    try {
      frame->mesh = std::make_shared<const Mesh>(
          load_target(input.frames[i], options.load, options.frames_as_points).mesh);
    } catch (const InputError& e) {
      frame->error = e.what();
    }
    return frame;
  };
  if (options.keyframe_stride >= 2 && total >= 2 * options.keyframe_stride) {
    process_with_keyframes(*source, total, first_pass, options, load_frame, frames, cancel,
                           progress, done, job_timings);
  } else if (!options.tracking || total < 4) {
    // Every frame on its own, in parallel.
    parallel_for(total, options.threads, [&](int i) {
      cancel.throw_if_cancelled();
      auto loaded = load_frame(i);
      frames[i] = loaded->ok() ? process_frame(*source, i, loaded->file, std::move(loaded->mesh),
                                               first_pass, cancel)
                               : std::shared_ptr<const FrameResult>(loaded);
      if (progress) progress({"frames", ++done, total});
    });
  } else {
    // Tracking: contiguous chunks, one per worker. A chunk's first frame is found on its
    // own; each next frame starts from where the source sat on the previous one (cheap:
    // no base points), and is found on its own again when tracking aligns poorly, and
    // every `recheck_every` frames to keep drift in check (the better alignment wins).
    const int chunks = std::max(1, std::min(resolve_thread_count(options.threads), total / 2));
    parallel_for(chunks, chunks, [&](int c) {
      const int begin = c * total / chunks, end = (c + 1) * total / chunks;
      std::shared_ptr<const FrameResult> previous;
      int since_check = 0;
      for (int i = begin; i < end; ++i) {
        cancel.throw_if_cancelled();
        auto loaded = load_frame(i);
        std::shared_ptr<const FrameResult> result;
        if (!loaded->ok()) {
          result = loaded;
        } else {
          if (previous && previous->ok() && since_check < options.tracking_recheck_every) {
            auto tracked = track_frame(*source, *previous, *loaded, first_pass, cancel);
            const double cost = tracked->ok() ? tracked->quality.at("alignment_cost") : 1e9;
            const double reference = previous->quality.at("alignment_cost");
            if (tracked->ok() &&
                cost <= options.tracking_cost_ratio * reference + options.tracking_cost_margin) {
              result = tracked;
              ++since_check;
            }
          }
          if (!result) {
            result = process_frame(*source, i, loaded->file, loaded->mesh, first_pass, cancel);
            since_check = 0;
          }
        }
        frames[i] = result;
        if (result->ok()) previous = result;
        if (progress) progress({"frames", ++done, total});
      }
    });
  }
  cancel.throw_if_cancelled();
  lap("frames");
  if (progress) progress({"temporal consistency", 0, 1});
  summary.recovered = recover_failed_frames(*source, frames, first_pass, cancel);
  summary.temporally_repaired = repair_temporal_consistency(*source, frames, first_pass, cancel);
  if (progress) progress({"temporal consistency", 1, 1});
  lap("temporal consistency");

  for (const auto& f : frames) {
    if (f->ok())
      ++summary.frames_done;
    else
      summary.skipped.push_back(f->error);
  }
  if (summary.frames_done == 0) throw InputError(input.source, "no frame could be processed");

  std::vector<double> fit_history;
  RigRoundsSummary rounds;
  Rig rig = rig_with_rounds(*source, frames, options, cancel, progress, &fit_history, &job_timings,
                            &rounds);
  phase_start = StageClock::now();
  const double wall = 1e-3 * ms_since(start);
  std::vector<Vertices> rig_joints(frames.size());
  const bool write_rig_joints =
      options.joint_output == JobOptions::JointOutput::Rig && options.refine_rig;
  if (write_rig_joints) {
    size_t r = 0;
    for (size_t k = 0; k < frames.size() && r < rig.frames.size(); ++k) {
      if (!assembled_into_rig(frames[k])) continue;
      // The skeleton's joints only: helper bones are no joints of the skeleton.
      Vertices P(rig.skeleton.skeleton_size(), 3);
      for (int j = 0; j < P.rows(); ++j) P.row(j) = rig.frames[r].global[j].translation.transpose();
      rig_joints[k] = std::move(P);
      ++r;
    }
  }
  const Skeleton rig_skeleton = rig.skeleton.without_helpers();
  const auto skeletons =
      skeletons_json(*source, frames, &rig_joints, write_rig_joints ? &rig_skeleton : nullptr);
  auto report = report_json(*source, frames, options, wall, fit_history);
  {
    // Figures of the skeletons as written: bone-length variation and inside rate.
    std::vector<Vertices> written;
    std::vector<int> written_frame;
    for (size_t k = 0; k < frames.size(); ++k) {
      if (!frames[k]->ok()) continue;
      written.push_back(rig_joints[k].rows() ? rig_joints[k] : frames[k]->joints);
      written_frame.push_back(static_cast<int>(k));
    }
    const auto cv = bone_length_variation(source->skeleton.parents(), written);
    std::vector<double> inside(written.size(), 0.0);
    parallel_for(static_cast<int>(written.size()), options.threads, [&](int w) {
      const FrameResult& frame = *frames[written_frame[w]];
      const Mesh& mesh = frame.surface_or_mesh();
      if (mesh.num_faces() == 0) return;
      const Eigen::VectorXd wn = winding_numbers(mesh.V, mesh.F, written[w], 1);
      for (Eigen::Index j = 0; j < wn.size(); ++j)
        inside[w] += is_inside(wn[j]) / static_cast<double>(wn.size());
    });
    double inside_rate = 0;
    for (double v : inside) inside_rate += v / std::max<size_t>(1, inside.size());
    report["quality"]["joints_written"] =
        options.joint_output == JobOptions::JointOutput::Rig && options.refine_rig
            ? "rig (articulated)"
            : "transfer";
    report["quality"]["bone_length_cv_mean"] = cv.mean_cv;
    report["quality"]["bone_length_cv_max"] = cv.max_cv;
    report["quality"]["inside_rate"] = inside_rate;
    report["quality"]["helper_bones"] = rig.skeleton.size() - rig.skeleton.skeleton_size();
    report["quality"]["rig_rounds_run"] = rounds.rounds_run;
    report["quality"]["rig_rounds_kept"] = rounds.rounds_kept;
    report["quality"]["rig_round_fit_rmse"] = rounds.fit_rmse;
  }
  lap("written skeletons' figures");
  // Wall time of the job's phases (the frames' own stages are under each frame).
  report["job_timings_ms"] = job_timings;
  for (int f : summary.recovered) report["recovered_from_neighbours"].push_back(frames[f]->file);
  for (int f : summary.temporally_repaired)
    report["temporally_repaired"].push_back(frames[f]->file);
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
  summary.wall_seconds = 1e-3 * ms_since(start);
  return summary;
}

}  // namespace bsc

#include "job.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numeric>
#include <optional>

#include "bone_transforms.h"
#include "errors.h"
#include "hole_filling.h"
#include "joint_pivots.h"
#include "joints_inside.h"
#include "point_set_target.h"
#include "remesh.h"
#include "source_skeleton.h"
#include "stopwatch.h"
#include "weight_interpolation.h"
#include "winding_number.h"

namespace bsc {

std::shared_ptr<const SourceResult> prepare_source(const std::string& source_file,
                                                   const JobOptions& options,
                                                   const CancelToken& cancel,
                                                   const ProgressCallback& progress) {
  auto source = std::make_shared<SourceResult>();
  source->file = source_file;
  const auto start = StageClock::now();
  if (progress) progress({"load source", 0, 1});
  LoadedMesh loaded = load_mesh(source_file, options.load);
  for (const auto& f : loaded.report.findings)
    if (f.severity != Severity::Info) source->notes.push_back(source_file + ": " + f.message);
  // A source with holes is matched (skeleton, weights, features) as that mesh with its
  // holes capped, as frames are, and bound to the file's mesh at the end: its caps'
  // vertices come after the file's, so each file vertex keeps its own weights.
  const int file_vertices = loaded.mesh.num_vertices();
  std::optional<Mesh> capped;
  if (options.cap_holes) {
    FilledMesh filled = fill_holes(loaded.mesh);
    if (filled.holes_filled > 0) {
      source->holes_capped = filled.holes_filled;
      source->cap_vertices = filled.mesh.num_vertices() - file_vertices;
      source->notes.push_back(source_file + ": matched with its " +
                              std::to_string(filled.holes_filled) + " holes capped (" +
                              std::to_string(source->cap_vertices) + " vertices)");
      capped = std::move(filled.mesh);
    }
  }
  const Mesh& matched = capped ? *capped : loaded.mesh;
  Decimation copy;
  bool decimated = false;
  if (matched_decimated(matched, options)) {
    try {
      copy = decimate(matched, options.matching_vertices);
      decimated = true;
    } catch (const std::exception& e) {
      source->notes.push_back(source_file + ": matched at its own resolution (" + e.what() + ")");
    }
  }
  if (decimated) {
    source->file_index.resize(copy.kept.size());
    for (size_t i = 0; i < copy.kept.size(); ++i)
      source->file_index[i] = loaded.file_vertex(copy.kept[i]);
    source->notes.push_back(source_file + ": matched as a decimated copy of " +
                            std::to_string(copy.mesh.num_vertices()) + " of its " +
                            std::to_string(file_vertices) + " vertices");
    source->mesh = std::move(copy.mesh);
    copy.nearest.resize(file_vertices);  // the caps' vertices are not bound
    source->loaded_mesh_nearest = std::move(copy.nearest);
  } else if (capped) {
    source->file_index.resize(capped->num_vertices());
    for (int v = 0; v < capped->num_vertices(); ++v) source->file_index[v] = loaded.file_vertex(v);
    source->mesh = std::move(*capped);
    source->loaded_mesh_nearest.resize(file_vertices);
    std::iota(source->loaded_mesh_nearest.begin(), source->loaded_mesh_nearest.end(), 0);
  } else {
    source->mesh = std::move(loaded.mesh);
    source->file_index = std::move(loaded.file_index);
  }
  if (decimated || capped)
    source->loaded_mesh = std::make_shared<const Mesh>(std::move(loaded.mesh));
  source->timings_ms["load"] = ms_since(start);
  if (progress) progress({"load source", 1, 1});
  cancel.throw_if_cancelled();

  // The skeleton stage: extracted (contraction, surgery, joints), or the given skeleton's
  // vertex groups.
  SourceSkeletonOptions skeleton_options;
  skeleton_options.threads = options.threads;
  SourceSkeleton skeleton;
  if (options.source_skeleton_file.empty()) {
    skeleton = extract_source_skeleton(source->mesh, skeleton_options, &cancel,
                                       [&](const std::string& stage, int done, int total) {
                                         if (progress)
                                           progress({"skeleton: " + stage, done, total});
                                       });
  } else {
    if (progress) progress({"skeleton: vertex groups", 0, 1});
    std::vector<int> file_vertex_joint;
    const Skeleton given = read_skeleton(options.source_skeleton_file, &file_vertex_joint);
    skeleton = fit_given_skeleton(source->mesh, given, skeleton_options, &cancel);
    if (!file_vertex_joint.empty())
      skeleton.notes.push_back(options.source_skeleton_file +
                               ": its vertex_joint is not used; the vertex groups are computed");
    if (progress) progress({"skeleton: vertex groups", 1, 1});
  }
  source->skeleton = std::move(skeleton.skeleton);
  source->vertex_joint = std::move(skeleton.vertex_joint);
  source->joint_groups = std::move(skeleton.joint_groups);
  for (auto& note : skeleton.notes) source->notes.push_back(std::move(note));
  for (const auto& [stage, ms] : skeleton.timings_ms) source->timings_ms["skeleton: " + stage] = ms;
  Eigen::VectorXf joint_field(source->vertex_joint.size());
  for (size_t v = 0; v < source->vertex_joint.size(); ++v)
    joint_field[v] = static_cast<float>(source->vertex_joint[v]);
  source->fields["joint"] = std::move(joint_field);
  cancel.throw_if_cancelled();

  // Skinning weights from the joint-to-surface map.
  auto t = StageClock::now();
  if (progress) progress({"skinning weights", 0, 1});
  source->bone_region = bone_regions(source->mesh.V, source->skeleton, source->vertex_joint);
  source->weights = skin_weights_by_diffusion(source->mesh.V, source->mesh.F, source->bone_region,
                                              source->skeleton.size(), options.skinning);
  source->timings_ms["skinning weights"] = ms_since(t);
  if (progress) progress({"skinning weights", 1, 1});
  cancel.throw_if_cancelled();

  // What correspondence needs of the source, computed once for every frame.
  t = StageClock::now();
  if (progress) progress({"source features", 0, 1});
  auto features = std::make_shared<ShapeFeatures>(
      shape_features(source->mesh, options.correspondence, true, &cancel));
  for (const auto& [stage, ms] : features->timings_ms)
    source->timings_ms["features: " + stage] = ms;
  source->base_points = features->base.vertices;
  source->fields["sihks"] = features->base_summary.cast<float>();
  source->features = std::move(features);
  source->timings_ms["source features"] = ms_since(t);
  if (progress) progress({"source features", 1, 1});
  return source;
}

Vertices rig_fit_targets(const FrameResult& frame, const JobOptions& options) {
  const Vertices& target_V = frame.mesh->V;  // what the map indexes (a point set: its points)
  if (!options.fit_to_map || frame.map.size() != static_cast<size_t>(frame.aligned.rows()))
    return frame.aligned;
  Vertices targets(frame.aligned.rows(), 3);
  for (Eigen::Index i = 0; i < targets.rows(); ++i) {
    const int t = frame.map[i];
    targets.row(i) = t >= 0 && t < target_V.rows() ? target_V.row(t) : frame.aligned.row(i);
  }
  return targets;
}

namespace {

// Transfer, bone transforms and quality figures of a frame whose correspondence is known.
void finish_frame(const SourceResult& source, FrameResult& frame, CorrespondenceResult r,
                  const JobOptions& options) {
  for (const auto& [stage, ms] : r.timings_ms) frame.timings_ms["correspondence: " + stage] = ms;
  frame.map = std::move(r.map);
  frame.aligned = std::move(r.aligned);
  frame.base_points.clear();
  for (const auto& pair : r.base_pairs) frame.base_points.push_back(pair.second);
  frame.symmetry_confidence = r.confidence;
  frame.quality["orientation_score"] = r.orientation_score;
  frame.quality["registration_residual"] = r.registration_residual;
  frame.quality["alignment_cost"] = r.alignment_cost;

  auto t = StageClock::now();
  frame.joints = transfer_joints(source.skeleton, source.mesh.V, source.joint_groups, frame.map,
                                 frame.mesh->V, options.transfer);
  const Vertices fit_targets = rig_fit_targets(frame, options);
  frame.global = bone_transforms(source.skeleton, source.mesh.V, fit_targets, source.bone_region,
                                 frame.joints);
  frame.timings_ms["transfer"] = ms_since(t);
  const Mesh& surface = frame.surface_or_mesh();
  if (surface.num_faces() > 0) {
    const Eigen::VectorXd winding = winding_numbers(surface.V, surface.F, frame.joints, 1);
    int inside = 0;
    for (Eigen::Index j = 0; j < winding.size(); ++j) inside += is_inside(winding[j]);
    frame.quality["inside_fraction"] =
        static_cast<double>(inside) / std::max<Eigen::Index>(1, winding.size());
  }
  // How much the per-frame transforms alone explain: skinning error against the aligned source.
  Rig probe;
  probe.bind_mesh = source.mesh;
  probe.skeleton = source.skeleton;
  probe.weights = source.weights;
  const Vertices skinned = skin_vertices(probe, frame.global);
  const double diagonal = bounding_box(source.mesh.V).diagonal();
  frame.quality["skinning_fit_rmse"] =
      std::sqrt((skinned - fit_targets).squaredNorm() / std::max<Eigen::Index>(1, skinned.rows())) /
      diagonal;
}

// The source's features for point-set targets, made once (by whichever frame comes first).
const ShapeFeatures& point_set_source_features(const SourceResult& source,
                                               const CorrespondenceOptions& options) {
  auto& lazy = *source.point_set_source;
  std::call_once(lazy.once, [&] {
    lazy.features = std::make_shared<const ShapeFeatures>(
        source_features_for_point_sets(*source.features, options));
  });
  return *lazy.features;
}

std::shared_ptr<FrameResult> new_frame(int index, const std::string& file,
                                       std::shared_ptr<const Mesh> target) {
  auto frame = std::make_shared<FrameResult>();
  frame->index = index;
  frame->file = file;
  frame->mesh = std::move(target);
  return frame;
}

}  // namespace

int FrameResult::file_vertices() const {
  const auto count = [&](const char* key) {
    const auto it = quality.find(key);
    return it != quality.end() ? static_cast<int>(it->second) : 0;
  };
  const int decimated_from = count("decimated_from");
  return (decimated_from > 0 ? decimated_from : mesh->num_vertices()) - count("cap_vertices");
}

bool matched_decimated(const Mesh& mesh, const JobOptions& options) {
  return options.matching_vertices > 0 && !mesh.is_point_set() &&
         mesh.num_vertices() > options.matching_vertices;
}

std::shared_ptr<const Mesh> frame_mesh_for_matching(std::shared_ptr<const Mesh> mesh,
                                                    const JobOptions& options,
                                                    MatchingMeshChanges* changes) {
  if (changes) *changes = {};
  if (!mesh || mesh->is_point_set()) return mesh;
  if (options.cap_holes) {
    FilledMesh filled = fill_holes(*mesh);
    if (filled.holes_filled > 0) {
      if (changes) {
        changes->holes = filled.holes_filled;
        changes->cap_vertices = filled.mesh.num_vertices() - filled.original_vertices;
      }
      mesh = std::make_shared<const Mesh>(std::move(filled.mesh));
    }
  }
  if (matched_decimated(*mesh, options)) {
    try {
      auto copy = std::make_shared<const Mesh>(decimate(*mesh, options.matching_vertices).mesh);
      if (changes) changes->undecimated = std::move(mesh);
      mesh = std::move(copy);
    } catch (const std::exception&) {
      // A mesh OpenMesh cannot hold or decimate (loading refuses non-manifold edges, so
      // hardly ever): matched at its own resolution.
    }
  }
  return mesh;
}

namespace {

void record_matching_changes(const MatchingMeshChanges& changes, FrameResult& frame) {
  if (changes.holes > 0) {
    frame.quality["holes_capped"] = changes.holes;
    frame.quality["cap_vertices"] = changes.cap_vertices;
  }
  if (changes.undecimated) {
    frame.quality["decimated_from"] = changes.undecimated->num_vertices();
    frame.surface = changes.undecimated;
  }
}

// What a frame's later results (rig rounds, repairs) keep of its first one.
void keep_matching_changes(const FrameResult& from, FrameResult& to) {
  for (const char* key : {"holes_capped", "cap_vertices", "decimated_from"})
    if (auto it = from.quality.find(key); it != from.quality.end()) to.quality[key] = it->second;
}

}  // namespace

std::shared_ptr<const FrameResult> process_frame(const SourceResult& source, int index,
                                                 const std::string& file, Mesh target,
                                                 const JobOptions& options,
                                                 const CancelToken& cancel) {
  return process_frame(source, index, file, std::make_shared<const Mesh>(std::move(target)),
                       options, cancel);
}

namespace {

// Features of the frame's mesh, its correspondence (near `near_placement` when given, see
// correspond) and the rest of the frame. Never throws but for a cancel.
void find_frame(const SourceResult& source, FrameResult& frame, const JobOptions& options,
                const CancelToken& cancel, const Vertices* near_placement = nullptr) {
  cancel.throw_if_cancelled();
  if (!source.features || source.skeleton.size() == 0) {
    frame.error = frame.file + ": the source has no skeleton or features to transfer";
    return;
  }
  try {
    const auto start = StageClock::now();
    const ShapeFeatures features = target_features(*frame.mesh, options.correspondence, &cancel);
    for (const auto& [stage, ms] : features.timings_ms) frame.timings_ms["features: " + stage] = ms;
    const ShapeFeatures* source_features = source.features.get();
    if (frame.mesh->is_point_set()) {
      frame.surface = std::make_shared<const Mesh>(features.mesh);
      source_features = &point_set_source_features(source, options.correspondence);
    }
    CorrespondenceResult r =
        correspond(*source_features, features, options.correspondence, &cancel, near_placement);
    frame.symmetry =
        r.mirrored_intrinsic_best ? "intrinsic best rejected (mirror)" : "intrinsic best kept";
    cancel.throw_if_cancelled();
    finish_frame(source, frame, std::move(r), options);
    frame.timings_ms["total"] = ms_since(start);
  } catch (const Cancelled&) {
    throw;
  } catch (const std::exception& e) {
    frame.error = frame.file + ": " + e.what();
  }
}

// A new result for `frame_in`'s frame, on its mesh as matched. A frame straight from its
// file (between keyframes) has its holes capped and is decimated here; one from
// process_frame is so already (a decimation may stop above matching_vertices, and must
// not run again).
std::shared_ptr<FrameResult> frame_again(const FrameResult& frame_in, const JobOptions& options) {
  MatchingMeshChanges changes;
  const bool decimated = frame_in.quality.count("decimated_from") > 0;
  auto frame = new_frame(
      frame_in.index, frame_in.file,
      decimated ? frame_in.mesh : frame_mesh_for_matching(frame_in.mesh, options, &changes));
  frame->surface = frame_in.surface;
  keep_matching_changes(frame_in, *frame);
  record_matching_changes(changes, *frame);
  return frame;
}

}  // namespace

std::shared_ptr<const FrameResult> process_frame(const SourceResult& source, int index,
                                                 const std::string& file,
                                                 std::shared_ptr<const Mesh> target,
                                                 const JobOptions& options,
                                                 const CancelToken& cancel) {
  MatchingMeshChanges changes;
  auto frame =
      new_frame(index, file,
                frame_mesh_for_matching(target ? std::move(target) : std::make_shared<const Mesh>(),
                                        options, &changes));
  record_matching_changes(changes, *frame);
  find_frame(source, *frame, options, cancel);
  return frame;
}

std::shared_ptr<const FrameResult> refind_frame_near(const SourceResult& source,
                                                     const FrameResult& neighbour,
                                                     const FrameResult& frame_in,
                                                     const JobOptions& options,
                                                     const CancelToken& cancel) {
  auto frame = frame_again(frame_in, options);
  find_frame(source, *frame, options, cancel, &neighbour.aligned);
  if (frame->ok())
    frame->symmetry += ", nearest neighbouring frame " + std::to_string(neighbour.index);
  return frame;
}

std::shared_ptr<const FrameResult> track_frame(const SourceResult& source,
                                               const FrameResult& neighbour,
                                               const FrameResult& frame_in,
                                               const JobOptions& options,
                                               const CancelToken& cancel) {
  auto frame = frame_again(frame_in, options);
  try {
    const auto start = StageClock::now();
    const bool point_set = frame->mesh->is_point_set();
    if (point_set && !frame->surface)
      frame->surface = std::make_shared<const Mesh>(point_set_surface(frame->mesh->V));
    CorrespondenceResult r = correspond_from_prior(
        point_set ? point_set_source_features(source, options.correspondence) : *source.features,
        point_set ? *frame->surface : *frame->mesh, neighbour.aligned, options.correspondence,
        &cancel);
    r.confidence = neighbour.symmetry_confidence;
    frame->symmetry = "from neighbouring frame " + std::to_string(neighbour.index);
    finish_frame(source, *frame, std::move(r), options);
    frame->timings_ms["total"] = ms_since(start);
  } catch (const Cancelled&) {
    throw;
  } catch (const std::exception& e) {
    frame->error = frame_in.file + ": " + e.what();
  }
  return frame;
}

std::vector<std::shared_ptr<const FrameResult>> register_frames_to_rig(
    const SourceResult& source, const Rig& rig,
    const std::vector<std::shared_ptr<const FrameResult>>& frames, const JobOptions& options,
    const CancelToken& cancel, const ProgressCallback& progress, bool skip_placed_by_rig) {
  // rig.frames holds, in order, the frames assemble_rig used.
  std::vector<int> used;
  for (size_t k = 0; k < frames.size(); ++k)
    if (assembled_into_rig(frames[k])) used.push_back(static_cast<int>(k));
  if (used.size() != rig.frames.size())
    throw std::logic_error("register_frames_to_rig: the rig was not assembled from these frames");
  std::vector<std::shared_ptr<const FrameResult>> result = frames;
  std::vector<int> todo;  // positions in `used` (and rig.frames)
  for (size_t r = 0; r < used.size(); ++r)
    if (!skip_placed_by_rig || !frames[used[r]]->placed_by_rig) todo.push_back(static_cast<int>(r));
  std::atomic<int> done{0};
  const int total = static_cast<int>(todo.size());
  // The rig's placement is mapped as it is (JobOptions::rig_round_registration_iterations).
  JobOptions round = options;
  round.correspondence.tracking_iterations = options.rig_round_registration_iterations;
  if (progress) progress({"rig registration", 0, total});
  parallel_for(total, options.threads, [&](int n) {
    cancel.throw_if_cancelled();
    const int r = todo[n];
    const FrameResult& old = *frames[used[r]];
    FrameResult prior;
    prior.index = old.index;
    prior.aligned = skin_vertices(rig, rig.frames[r].global);
    prior.symmetry_confidence = old.symmetry_confidence;
    auto tracked = track_frame(source, prior, old, round, cancel);
    const double old_cost =
        old.quality.count("alignment_cost") ? old.quality.at("alignment_cost") : 0;
    if (tracked->ok() &&
        tracked->quality.at("alignment_cost") <=
            options.tracking_cost_ratio * old_cost + options.tracking_cost_margin) {
      auto merged = std::make_shared<FrameResult>(*tracked);
      // The left/right decision is the first pass's; its timings stay beside the round's.
      merged->symmetry = old.symmetry;
      merged->placed_by_rig = true;
      merged->timings_ms = old.timings_ms;
      for (const auto& [stage, ms] : tracked->timings_ms)
        merged->timings_ms["rig round: " + stage] += ms;
      result[used[r]] = std::move(merged);
    }
    if (progress) progress({"rig registration", ++done, total});
  });
  cancel.throw_if_cancelled();
  return result;
}

Rig assemble_rig(const SourceResult& source,
                 const std::vector<std::shared_ptr<const FrameResult>>& frames,
                 const JobOptions& options, const CancelToken* cancel,
                 std::vector<double>* fit_history, std::map<std::string, double>* timings_ms) {
  auto phase_start = StageClock::now();
  auto lap = [&](const char* stage) {
    if (timings_ms) (*timings_ms)[stage] = ms_since(phase_start);
    phase_start = StageClock::now();
  };
  Rig rig;
  rig.source_file = source.file;
  rig.bind_mesh = source.mesh;
  rig.skeleton = source.skeleton;
  rig.weights = source.weights;
  rig.fps = options.fps;
  std::vector<RigFitFrame> fit;
  std::vector<const FrameResult*> used;
  for (const auto& f : frames) {
    if (!assembled_into_rig(f)) continue;
    rig.frames.push_back({f->file, f->global});
    used.push_back(f.get());
    if (options.refine_rig) {
      RigFitFrame frame;
      frame.targets = rig_fit_targets(*f, options);
      frame.surface = f->surface                 ? f->surface.get()
                      : f->mesh->num_faces() > 0 ? f->mesh.get()
                                                 : nullptr;
      frame.joints = f->joints;
      frame.global = f->global;
      fit.push_back(std::move(frame));
    }
  }
  const bool pivots = options.joint_pivots == JobOptions::JointPivots::Always ||
                      (options.joint_pivots == JobOptions::JointPivots::Extracted &&
                       options.source_skeleton_file.empty());
  if (pivots && used.size() >= 2) {
    std::vector<std::vector<RigidTransform>> globals;
    for (const auto& frame : rig.frames) globals.push_back(frame.global);
    const Vertices old = rig.skeleton.positions();
    const Vertices moved =
        estimate_joint_pivots(rig.skeleton, globals, source.mesh, options.pivots);
    std::vector<std::vector<RigidTransform>*> anchored;
    for (auto& frame : rig.frames) anchored.push_back(&frame.global);
    for (auto& frame : fit) anchored.push_back(&frame.global);
    move_rest_joints(rig.skeleton, anchored, moved);
    // The weights follow the moved joints: each vertex's bone is the nearest segment of
    // the skeleton the rig uses. Measured with the bone-by-bone refinement alone
    // (RigRefineOptions::subtree_rotations off): CesiumMan (scripts/run-default.sh) skinning
    // RMSE 1.37 -> 1.25 %; crane 1.730 -> 1.732 %, CV max 3.55 -> 4.08 %.
    if (options.reweight_after_pivots) {
      const auto region = bone_regions(source.mesh.V, rig.skeleton, source.vertex_joint);
      rig.weights = skin_weights_by_diffusion(source.mesh.V, source.mesh.F, region,
                                              rig.skeleton.size(), options.skinning);
    }
    // The refinement ties each joint to its transferred position: that moves with it.
    for (size_t t = 0; t < fit.size(); ++t)
      for (int j = 0; j < rig.skeleton.size(); ++j)
        fit[t].joints.row(j) +=
            (fit[t].global[j].rotation * (moved.row(j) - old.row(j)).transpose()).transpose();
  }
  lap("joint pivots");
  if (options.refine_rig && !fit.empty()) {
    RigRefineOptions refine = options.refine;
    refine.threads = options.threads;
    const auto history = refine_rig(source.mesh.V, rig.skeleton, rig.weights, fit, refine, cancel);
    for (size_t t = 0; t < fit.size(); ++t) rig.frames[t].global = std::move(fit[t].global);
    if (fit_history) {
      const double diagonal = bounding_box(source.mesh.V).diagonal();
      for (double h : history) fit_history->push_back(h / diagonal);
    }
  }
  lap("rig refinement");
  if (options.joints_inside) {
    const std::vector<int> parents = source.skeleton.parents();
    parallel_for(static_cast<int>(used.size()), options.threads, [&](int t) {
      const FrameResult& f = *used[t];
      const Mesh& surface = f.surface_or_mesh();
      // A point set's surface is an estimate from its rings: thin parts (a hand, a foot
      // of half the points) test "outside" more often than they are, and shortening bones
      // to them made the written bone lengths vary (crane as half its points: CV 3.1 %).
      pull_joints_inside(rig.frames[t].global, f.joints, surface, parents, f.mesh->is_point_set());
    });
  }
  lap("joints inside");
  if (options.refine_rig && !fit.empty() && options.helper_bones.per_region > 0) {
    HelperBoneOptions helpers = options.helper_bones;
    helpers.threads = options.threads;
    // The refinement's surface search, with the helpers' own surface share.
    helpers.surface = surface_target_options(options.refine);
    helpers.surface.surface_weight = options.helper_bones.surface.surface_weight;
    for (size_t t = 0; t < fit.size(); ++t) fit[t].global = rig.frames[t].global;
    add_helper_bones(source.mesh.V, rig.skeleton, rig.weights, fit, helpers, cancel);
    for (size_t t = 0; t < fit.size(); ++t) rig.frames[t].global = std::move(fit[t].global);
  }
  lap("helper bones");
  return rig;
}

Rig rig_with_rounds(const SourceResult& source,
                    std::vector<std::shared_ptr<const FrameResult>>& frames,
                    const JobOptions& options, const CancelToken& cancel,
                    const ProgressCallback& progress, std::vector<double>* fit_history,
                    std::map<std::string, double>* timings_ms, RigRoundsSummary* summary) {
  // A rig that a round follows only places the round's registrations: its joints are not
  // written, so they need not be pulled inside the frames. `bsc rig` skinning RMSE: crane
  // 1.5097 -> 1.5097 % (2-2.5 s of wall time saved), CesiumMan extracted 1.156 -> 1.140 %,
  // with its given skeleton unchanged.
  // Frames a rig placed already (keyframes) need no first round; when that is all of
  // them, the first round is left out.
  bool all_placed = true;
  for (const auto& f : frames)
    if (assembled_into_rig(f) && !f->placed_by_rig) all_placed = false;
  const int first_round = all_placed ? 2 : 1;
  JobOptions placing = options;
  if (options.rig_rounds >= first_round) placing.joints_inside = false;
  RigRoundsSummary local_summary;
  RigRoundsSummary& rounds = summary ? *summary : local_summary;
  rounds = {};
  std::vector<double> history;
  if (progress) progress({"rig", 0, 1});
  bool placing_rig = options.rig_rounds >= first_round;
  Rig rig =
      assemble_rig(source, frames, placing_rig ? placing : options, &cancel, &history, timings_ms);
  if (progress) progress({"rig", 1, 1});
  if (!history.empty()) rounds.fit_rmse.push_back(history.back());
  for (int round = first_round; round <= options.rig_rounds; ++round) {
    const std::string prefix = "rig round " + std::to_string(round) + ": ";
    const auto start = StageClock::now();
    auto registered =
        register_frames_to_rig(source, rig, frames, options, cancel, progress, round == 1);
    if (timings_ms) (*timings_ms)[prefix + "registration"] = ms_since(start);
    if (progress) progress({"rig", 0, 1});
    // From the second round on, the last rig was fitted to maps made as this round's are
    // (from a rig's placement), so the two fits compare: a round that fits worse is undone.
    // A round that cannot be undone lets the last frames go at once (their meshes).
    const bool judged = round >= 2 && !history.empty();
    if (!judged) frames = std::move(registered);
    std::map<std::string, double> round_timings;
    std::vector<double> round_history;
    const bool last = round == options.rig_rounds;
    Rig next = assemble_rig(source, judged ? registered : frames, last ? options : placing, &cancel,
                            &round_history, &round_timings);
    if (timings_ms)
      for (const auto& [stage, ms] : round_timings) (*timings_ms)[prefix + stage] = ms;
    if (progress) progress({"rig", 1, 1});
    ++rounds.rounds_run;
    if (!round_history.empty()) rounds.fit_rmse.push_back(round_history.back());
    if (judged && !round_history.empty() && !(round_history.back() < history.back())) break;
    if (judged) frames = std::move(registered);
    rig = std::move(next);
    history = std::move(round_history);
    placing_rig = !last;
    ++rounds.rounds_kept;
  }
  // The rig kept placed a round that was undone: assembled again as the final rig (joints
  // pulled inside), from the same frames.
  if (placing_rig) {
    if (progress) progress({"rig", 0, 1});
    std::map<std::string, double> final_timings;
    history.clear();
    rig = assemble_rig(source, frames, options, &cancel, &history, &final_timings);
    if (timings_ms)
      for (const auto& [stage, ms] : final_timings) (*timings_ms)["final rig: " + stage] = ms;
    if (progress) progress({"rig", 1, 1});
  }
  if (fit_history) *fit_history = history;
  if (source.loaded_mesh) {
    rig.weights = interpolate_weights(source.loaded_mesh->V, source.mesh,
                                      source.loaded_mesh_nearest, rig.weights);
    rig.bind_mesh = *source.loaded_mesh;
  }
  return rig;
}

}  // namespace bsc

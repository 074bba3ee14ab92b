#pragma once
// The pipeline as stages a driver (the `bsc rig` command, the viewer's worker thread)
// calls in order: prepare the source once, process every frame against it (frames are
// independent: any order, any thread), then assemble the rig. Each stage polls a
// CancelToken and reports progress; results are immutable once published.
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "correspondence.h"
#include "helper_bones.h"
#include "joint_pivots.h"
#include "parallel.h"
#include "rig.h"
#include "rig_refine.h"
#include "skeleton.h"
#include "skinning.h"
#include "transfer.h"
#include "validation.h"

namespace bsc {

// Progress of a named stage: done out of total units (frames, iterations...).
struct StageProgress {
  std::string stage;
  int done = 0;
  int total = 0;
};
using ProgressCallback = std::function<void(const StageProgress&)>;

struct JobOptions {
  int threads = 0;  // 0: every core
  double fps = 30.0;
  std::string source_skeleton_file;  // given skeleton instead of extraction (may be empty)
  LoadOptions load;
  // Frames (run_rig_job) are read as point sets: a mesh's faces are dropped. Frames without
  // faces are point sets anyway; the source always stays a mesh.
  bool frames_as_points = false;
  // A frame mesh with holes is matched, registered and fitted as that mesh with its holes
  // capped (hole_filling.h); FrameResult::mesh is the capped mesh, whose first vertices
  // are the file's. A holed source is matched capped too (SourceResult::loaded_mesh).
  // Off: the holes are left open.
  bool cap_holes = true;
  // Meshes with more vertices than this, the source and frame meshes alike, are matched as
  // decimated copies of about this many vertices (remesh.h decimate, after any capping):
  // skeleton, correspondence, rig fit and rounds all run on the copies, and the finished
  // rig (rig_with_rounds) is bound to the source as loaded, its weights interpolated from
  // the copy's (weight_interpolation.h). Point-set frames are matched as they are. 0: every
  // mesh at its own resolution. The default leaves meshes of the size the method was tuned
  // on alone (crane 10k, SCAPE 12.5k) and caps the cost of larger ones: the crane
  // Loop-subdivided to 40k vertices, 175 frames, skinning RMSE / CV max / wall / peak: at
  // full resolution 1.173 % / 4.4 % / 399 s / 2.19 GB; through 16k copies 1.146 % / 3.5 % /
  // 269 s / 1.59 GB; through 5k copies 1.147 % / 0.9 % / 177 s / 1.16 GB. Coarser copies
  // of smaller meshes are less stable: the bundled walk subdivided to 9.3k vertices swaps
  // two of its 12 frames' left and right through 2.4k and 5k copies (none at full
  // resolution, 3k or 4k).
  int matching_vertices = 16000;
  // The least matching_vertices other than 0 the drivers accept: a coarser copy of a body
  // loses its hands and feet.
  static constexpr int kMinMatchingVertices = 500;
  CorrespondenceOptions correspondence;
  TransferOptions transfer;
  SkinningOptions skinning;
  // Refine weights and transforms against the whole sequence (assemble_rig).
  bool refine_rig = true;
  RigRefineOptions refine;
  // Helper bones (helper_bones.h) added to the refined rig, fitted to the frames' surfaces
  // (per_region 0: none); also in the rigs a round follows, whose skinning is the round's
  // prior. bsc rig, skinning RMSE with and without: crane, 175 frames 1.392 / 1.510 % (the
  // skeletons' CV and inside rate unchanged or better; +8 s wall); crane as half its points
  // 1.714 / 1.80 %; CesiumMan with its given skeleton 0.433 / 0.477 %, extracted 0.976 /
  // 1.140 %. With the true correspondence (rigexp): 0.978 -> 0.470 %.
  HelperBoneOptions helper_bones;
  // What the rig is fitted to, per source vertex: the target vertex the final map gives
  // it, or its position on the registered (aligned) source. The final map is a min-cost
  // flow that shares the target's vertices out evenly, which undoes much of the
  // registration's local sliding (crane, 175 frames: skinning RMSE 1.91 % against 2.12 %
  // of the diagonal, CV max 4.1 % against 4.3 %; CesiumMan RMSE 0.74 % against 0.97 %).
  bool fit_to_map = true;
  // Joint positions reported per frame (skeletons.json): the rig's articulated joints
  // (constant bone lengths, placed by the refined fit) or the raw transfer (centroids of
  // the mapped joint groups, paper eq. 12).
  enum class JointOutput { Rig, Transfer } joint_output = JointOutput::Rig;
  // A rig joint the fit left outside its frame's surface moves towards its transferred
  // position until it is inside (joints_inside.h).
  bool joints_inside = true;
  // Re-estimate the rig's joints as the points their bones turn about over the sequence
  // (joint_pivots.h), before the refinement: for an extracted skeleton only by default
  // (a given skeleton is kept where it was put).
  enum class JointPivots { Never, Extracted, Always };
  JointPivots joint_pivots = JointPivots::Extracted;
  JointPivotOptions pivots;
  // After the pivots moved the joints, bone regions and diffusion weights are derived again
  // from the moved skeleton (the refinement then starts from and is pulled towards them).
  bool reweight_after_pivots = true;
  // Sequences (run_rig_job): track each frame from the previous one where that aligns
  // about as well as the previous frame did (ratio x its alignment cost + margin), and
  // find every `tracking_recheck_every`-th frame on its own anyway.
  bool tracking = false;  // off: surface alignment alone does not catch a drifting map (measured)
  double tracking_cost_ratio = 2.0;
  double tracking_cost_margin = 0.002;
  int tracking_recheck_every = 12;
  // Sequences (run_rig_job): rounds of "the rig as the registration's prior". Once the rig
  // is assembled, every frame is registered again from where the rig's skinned source sits
  // on it (register_frames_to_rig) and the rig assembled again. The rig pools the whole
  // sequence, so it starts each frame's registration nearer the truth than that frame's own
  // map did. With rounds, the frames' first pass makes `first_pass_map_rounds` map rounds
  // (CorrespondenceOptions::map_rounds) instead of the correspondence's own count: the
  // rig round does them from the better start. Measured on the crane, 175 frames (skinning
  // RMSE against the truth; frames' CPU time, both cores):
  //   no round, 2 map rounds (the old default):  1.653 %, first pass 57.6 s
  //   1 round, first pass 0 map rounds:           1.578 %, 37.0 + 23.7 s
  //   1 round, first pass 2 map rounds:           1.509 %, 57.6 + 26.8 s
  //   2 rounds, first pass 2 map rounds:          1.441 %, 57.6 + 2 x 24 s
  // Since 2026-12-21 a round maps each frame straight from the rig's placement
  // (rig_round_registration_iterations), and rounds pay again: crane 1 / 2 / 3 rounds
  // 1.302 / 1.209 / 1.165 %, each round about 34 s of wall time; CesiumMan with its given
  // skeleton 0.394 / 0.346 / 0.330 %. From the second round on, a round is kept only when
  // the refined rig fits the round's maps more closely than the last rig fitted its own
  // (RigRefineOptions' fit RMSE): the rounds alternate rig and maps, and a round that
  // leaves them further apart has stopped converging. CesiumMan with the extracted skeleton,
  // whose rig cannot follow the walk as well: fit 0.00804 / 0.00852 / 0.00890 (x diagonal),
  // skinning RMSE 0.981 / 1.078 / 1.219 %, so its second round is not kept; crane fit
  // 0.00944 / 0.00906 / 0.00895.
  int rig_rounds = 2;
  int first_pass_map_rounds = 0;
  // Registration steps of a rig round from the rig's placement before its map (the
  // correspondence's map rounds follow either way). The rig pools the whole sequence and
  // places a frame better along its surface than the registration then moves it: crane, one
  // round, 20 / 10 / 3 / 1 / 0 steps: skinning RMSE 1.344 / 1.319 / 1.303 / 1.303 / 1.302 %;
  // CesiumMan with its given skeleton 0.415 -> 0.394 % (10 -> 0), extracted 0.986 -> 0.981 %.
  int rig_round_registration_iterations = 0;
  // Sequences (run_rig_job): keyframes. Every `keyframe_stride`-th frame (and the last) is
  // found on its own, and a rig is assembled from those alone; every frame between two
  // keyframes starts its registration from that rig posed between them (each bone's
  // transform interpolated) instead of finding base points and a left/right choice anew.
  // It keeps that result when the registration left it near that pose (the upper-quartile
  // move, placement_jump, at most `keyframe_max_move` x sqrt(area)) and it aligns about as
  // well as its keyframes (tracking_cost_ratio x the worse of theirs + tracking_cost_margin);
  // otherwise it is found on its own, as is every point-set frame. Crane, 175 frames,
  // stride 4: skinning RMSE 1.388 % (1.392 % without), the first rig round left out (every
  // frame was registered from a rig already). CesiumMan (24 frames, 7 keyframes): 0.976 ->
  // 1.136 %, with its given skeleton 0.433 -> 0.579 %. The frames between keyframes moved
  // 0.0006-0.026 from their posed start; the same frames shuffled (the keyframes then
  // unrelated poses) 0.041-0.71. 0 or 1: every frame on its own. Since 2026-12-21 a
  // keyframe that aligns far worse than the others (keyframe_max_cost_ratio) poses nothing
  // and is found again as without keyframes: crane, stride 4, two rig rounds: 1.17-1.30 %
  // (frame 48 posed from a wrong keyframe: 5.8 %) -> 1.092 % (worst frame 1.89 %; 1.116 %
  // without keyframes); CesiumMan 0.636 % (0.578 % without).
  int keyframe_stride = 0;
  double keyframe_max_move = 0.035;
  // Two keyframes whose placements differ by more than this (placement_jump, x sqrt(area))
  // are not posed between at all: their frames are found on their own at once (crane,
  // stride 4: 0.32 at most in order, and 0.46 or more for three quarters of the gaps
  // between shuffled frames).
  double keyframe_max_gap = 0.3;
  // A keyframe whose alignment cost exceeds this many times the keyframes' median (plus
  // tracking_cost_margin) poses no frame: the frames on either side of it are found on
  // their own.
  double keyframe_max_cost_ratio = 1.5;
};

// Everything computed on the source pose, shared read-only by every frame.
struct SourceResult {
  std::string file;
  Mesh mesh;
  std::vector<int> file_index;    // mesh vertex -> vertex in the file
  // When the source is matched as another mesh than its file's (its holes capped,
  // JobOptions::cap_holes, or a decimated copy, JobOptions::matching_vertices),
  // `mesh` is that one and this the mesh as loaded, which the finished rig is bound to,
  // with its vertices' nearest vertex of `mesh` (remesh.h Decimation::nearest; a capped
  // mesh starts with the file's vertices); else null, empty.
  std::shared_ptr<const Mesh> loaded_mesh;
  std::vector<int> loaded_mesh_nearest;
  int holes_capped = 0;           // the source's holes capped for matching
  int cap_vertices = 0;           // the vertices their caps added
  Skeleton skeleton;              // empty until the skeleton stage has run
  std::vector<int> vertex_joint;  // each vertex's joint (the joint-to-surface map)
  // Per joint, the "core" vertices whose centroid is the joint: a ring around the limb at
  // the joint (the whole extremity at an end joint). Transfer carries these through the
  // correspondence: target joint = centroid of the mapped core (paper eq. 12).
  std::vector<std::vector<int>> joint_groups;
  SkinWeights weights;
  std::vector<int> bone_region;  // each vertex's driving joint (skinning.h bone_regions)
  std::vector<int> base_points;  // vertex indices
  std::shared_ptr<const ShapeFeatures> features;  // what correspondence needs of the source
  // `features` as point-set targets need them (point_set_target.h
  // source_features_for_point_sets): made by the first point-set frame, shared by all.
  struct LazyFeatures {
    std::once_flag once;
    std::shared_ptr<const ShapeFeatures> features;
  };
  std::shared_ptr<LazyFeatures> point_set_source = std::make_shared<LazyFeatures>();
  // Named per-vertex scalar fields for display (e.g. "sihks", "weights:<joint>").
  std::map<std::string, Eigen::VectorXf> fields;
  std::map<std::string, double> timings_ms;
  std::vector<std::string> notes;  // problems found and reported, not fatal
};

struct FrameResult {
  int index = 0;  // position in the input sequence
  std::string file;
  // The frame as matched (frame_mesh_for_matching: as loaded, capped or decimated; a point
  // set, no faces, for a point-set target), never null: shared by the frame's successive
  // results (rig rounds, repairs), which only read it.
  std::shared_ptr<const Mesh> mesh = std::make_shared<const Mesh>();
  // A point-set target's surface: the points with the mesh reconstructed from their
  // one-rings (for closest-point fits and inside tests); for a mesh matched as a decimated
  // copy (JobOptions::matching_vertices), the mesh before; null for other mesh targets.
  std::shared_ptr<const Mesh> surface;
  // What closest-point fits and inside tests measure against: `surface`, else the mesh.
  const Mesh& surface_or_mesh() const { return surface ? *surface : *mesh; }
  std::string error;                   // set when this frame was skipped
  std::vector<int> map;                // source vertex -> target vertex
  Vertices aligned;                    // each source vertex's position on the target
  Vertices joints;                     // transferred joint positions (one row per joint)
  std::vector<RigidTransform> global;  // bone transforms (rig.h convention)
  std::vector<int> base_points;
  std::string symmetry;  // the left/right decision taken
  double symmetry_confidence = 0;
  // Registered from a rig's skinned placement (a rig round, or posed between keyframes):
  // the first rig round leaves it as it is.
  bool placed_by_rig = false;
  std::map<std::string, double> timings_ms;
  std::map<std::string, double> quality;
  bool ok() const { return error.empty(); }
  // The file's vertex count: a frame matched with its holes capped has the caps' vertices
  // after the file's (quality "cap_vertices"), one matched as a decimated copy records the
  // count before (quality "decimated_from"; frame_mesh_for_matching).
  int file_vertices() const;
};

// Loads and validates the source and builds its skeleton, groups and weights.
std::shared_ptr<const SourceResult> prepare_source(const std::string& source_file,
                                                   const JobOptions& options,
                                                   const CancelToken& cancel,
                                                   const ProgressCallback& progress = {});

// `mesh` with its holes capped when `options.cap_holes` asks for it and it has any
// (hole_filling.h), then decimated when it has more than `options.matching_vertices`;
// else `mesh` itself. `changes`, when given, receives how many holes were capped, how
// many vertices the caps added (after the file's own) and, when decimated, the mesh before
// (capped), which the frame's closest-point fits and inside tests then measure against
// (FrameResult::surface).
struct MatchingMeshChanges {
  int holes = 0;
  int cap_vertices = 0;
  std::shared_ptr<const Mesh> undecimated;  // null: not decimated
};
std::shared_ptr<const Mesh> frame_mesh_for_matching(std::shared_ptr<const Mesh> mesh,
                                                    const JobOptions& options,
                                                    MatchingMeshChanges* changes = nullptr);

// Whether `mesh` (not a point set) is matched as a decimated copy under `options`.
bool matched_decimated(const Mesh& mesh, const JobOptions& options);

// Correspondence, transfer and bone transforms of one target, a mesh or a point set (no
// faces). Never throws for a bad frame: the problem goes into FrameResult::error.
std::shared_ptr<const FrameResult> process_frame(const SourceResult& source, int index,
                                                 const std::string& file, Mesh target,
                                                 const JobOptions& options,
                                                 const CancelToken& cancel);
// The same for a mesh already held (FrameResult::mesh), which the result then shares.
std::shared_ptr<const FrameResult> process_frame(const SourceResult& source, int index,
                                                 const std::string& file,
                                                 std::shared_ptr<const Mesh> target,
                                                 const JobOptions& options,
                                                 const CancelToken& cancel);

// Re-does `frame` starting from where the source sat on `neighbour` (an adjacent frame of
// an ordered sequence): registration from that placement, no base points. For temporal
// repair of a frame whose left/right or placement disagrees with its neighbours.
std::shared_ptr<const FrameResult> track_frame(const SourceResult& source,
                                               const FrameResult& neighbour,
                                               const FrameResult& frame, const JobOptions& options,
                                               const CancelToken& cancel);

// Finds `frame` again on its own (features, base points, left/right trials), taking of
// the hypotheses that align about as well as the best the one nearest where the source
// sat on `neighbour` (correspond's near_placement). For temporal repair where tracking
// from the neighbour does not hold (a pose too far from the neighbour's to register from).
std::shared_ptr<const FrameResult> refind_frame_near(const SourceResult& source,
                                                     const FrameResult& neighbour,
                                                     const FrameResult& frame,
                                                     const JobOptions& options,
                                                     const CancelToken& cancel);

// A frame assemble_rig takes into the rig: processed, with bone transforms.
inline bool assembled_into_rig(const std::shared_ptr<const FrameResult>& frame) {
  return frame && frame->ok() && !frame->global.empty();
}

// Collects the frames that succeeded, in input order, into a rig; with
// options.refine_rig, refines weights and transforms against all of them (the fit's
// RMSE before and after, / bbox diagonal, goes to *fit_history when given).
// Where the rig fit wants each source vertex in a frame (JobOptions::fit_to_map).
Vertices rig_fit_targets(const FrameResult& frame, const JobOptions& options);

Rig assemble_rig(const SourceResult& source,
                 const std::vector<std::shared_ptr<const FrameResult>>& frames,
                 const JobOptions& options, const CancelToken* cancel = nullptr,
                 std::vector<double>* fit_history = nullptr,
                 std::map<std::string, double>* timings_ms = nullptr);

// One rig round (JobOptions::rig_rounds): every frame the rig was assembled from is mapped
// again from the rig's skinned source on it (track_frame, with
// JobOptions::rig_round_registration_iterations registration steps), and keeps the new
// result unless it aligns far worse (tracking_cost_ratio / margin) or fails. Other frames
// are returned as they were. `rig` must come from assemble_rig(source, frames, ...).
std::vector<std::shared_ptr<const FrameResult>> register_frames_to_rig(
    const SourceResult& source, const Rig& rig,
    const std::vector<std::shared_ptr<const FrameResult>>& frames, const JobOptions& options,
    const CancelToken& cancel, const ProgressCallback& progress = {},
    bool skip_placed_by_rig = false);

// The sequence's rig: assemble_rig, then options.rig_rounds rig rounds, each
// register_frames_to_rig and assemble_rig again. The first round registers only the frames
// not yet placed by a rig (FrameResult::placed_by_rig), and is left out when there is none.
// `frames` ends as the frames the returned rig was assembled from. Progress: a "rig" stage per
// assembly and the rounds' "rig registration". *fit_history gets the returned rig's fit;
// *timings_ms the first assembly's stages, then each round's prefixed "rig round N: " (its
// registration as "rig round N: registration"). The rig returned is bound to the source as
// loaded (SourceResult::loaded_mesh, when the source was matched decimated: the rounds' rigs
// are the copy's). A round from the second on that does not
// bring rig and maps closer (JobOptions::rig_rounds) is undone, and no further round runs.
struct RigRoundsSummary {
  int rounds_run = 0;            // rounds made, including one undone
  int rounds_kept = 0;           // rounds whose frames and rig were kept
  std::vector<double> fit_rmse;  // refined fit (x diagonal) of each assembly, in order
};
Rig rig_with_rounds(const SourceResult& source,
                    std::vector<std::shared_ptr<const FrameResult>>& frames,
                    const JobOptions& options, const CancelToken& cancel,
                    const ProgressCallback& progress = {},
                    std::vector<double>* fit_history = nullptr,
                    std::map<std::string, double>* timings_ms = nullptr,
                    RigRoundsSummary* summary = nullptr);

}  // namespace bsc

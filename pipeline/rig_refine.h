#pragma once
// Refinement of the rig against the whole sequence (method.md section 7, SSDR-style):
// alternately fit every frame's bone transforms with the weights fixed, and every
// vertex's weights with the transforms fixed, so that linear blend skinning of the
// source reproduces the mapped target positions. Joints stay tied to their transferred
// positions through a pivot term, so the animated skeleton remains the consistent one.
#include <vector>

#include "mesh.h"
#include "parallel.h"
#include "rig.h"
#include "skeleton.h"
#include "surface_targets.h"

namespace bsc {

struct RigRefineOptions {
  // Alternations of transforms and weights. With subtree_pivot_weight 2.0, 5 against 10:
  // crane, 175 frames: skinning RMSE 1.366 / 1.341 %; CesiumMan with its given skeleton
  // 0.442 / 0.420 %, with the extracted one 0.983 / 0.974 %. Each costs ~1 s per rig
  // assembly on the crane.
  int iterations = 10;
  // Bones a vertex may draw weight from: its current influences plus the bones of the
  // regions around it, up to this many; at most kMaxInfluences survive.
  int candidates = 8;
  // Weight of "joint j lands on its transferred position" in bone j's fit, as a fraction
  // of the bone's total vertex weight.
  double joint_pivot_weight = 0.25;
  // Pull of each vertex's weights towards the initial (diffusion) weights, relative to
  // the data term of one frame (fit_vertex_weights): keeps weights smooth where the data is
  // noisy. Since 2026-12-20 in units of the body's size (rms_radius), about twice the old
  // value in position units: crane 175 frames skinning RMSE 1.342 -> 1.318 %, CesiumMan
  // given skeleton 0.420 -> 0.413 % (joint error 0.31 -> 0.30 %), extracted 0.974 -> 0.987 %.
  double weight_prior = 0.1;
  bool refine_weights = true;
  // In the weight fit, a frame whose residual exceeds this many times the median frame's
  // counts with weight (limit / residual)^2 (0: every frame alike). Crane as half its
  // points (runs of frames with a wrong left/right choice): skinning RMSE 2.63 -> 2.59 %;
  // on the meshes no frame exceeds it.
  double outlier_frame_ratio = 2.0;
  // Articulated skeleton: every joint but the root stays where its parent's transform
  // carries its bind position, so bones keep their length in every frame (a skeleton an
  // animator can use); only rotations are fitted for them. Off: every joint is a free
  // rigid transform tied to its transferred position by the pivot term.
  bool rigid_bones = true;
  // Articulated: after the bone-by-bone fit, a second pass in which each joint turns its
  // whole subtree about it (the root moves it all), fitted to every vertex the subtree
  // drives and to its joints' transferred positions: a descent step of the skinning error,
  // which the bone-by-bone fit is not (turning a bone moves its children, which its fit
  // ignores). Crane, 175 frames: skinning RMSE 1.73 -> 1.65 %, CV max 3.6 -> 2.1 %;
  // CesiumMan (run-default.sh) 1.25 -> 1.23 %; CesiumMan with its given skeleton: joint
  // error 0.38 -> 0.36 %, RMSE 0.68 -> 0.67 %.
  bool subtree_rotations = true;
  // The same tie as joint_pivot_weight in the subtree pass. The transferred joints are
  // centroids of mapped vertex groups, which average the map's sliding along the surface
  // out; tying the subtrees to them firmly keeps a limb from sliding along itself with
  // the map. Measured against 0.25 (10 iterations): crane, 175 frames: skinning RMSE 1.380
  // -> 1.341 % (4.0: 1.337 %); CesiumMan with its given skeleton: RMSE 0.421 -> 0.420 %,
  // joint error 0.31 %; with the extracted skeleton 0.947 -> 0.974 % (4.0: 0.997 %).
  double subtree_pivot_weight = 2.0;
  // With surfaces: the share of each target taken from the closest surface point (the
  // rest stays with the map's target), and the largest accepted distance (x the bind mesh's
  // principal box diagonal, mesh.h).
  // 0 leaves the surfaces unread. Measured with 0.7 against 0, the rig fitted to the final
  // map's target vertices (JobOptions::fit_to_map): crane, 175 frames: skinning RMSE 1.83 /
  // 1.82 %, CV max 4.9 / 3.9 %, refinement 4.3 / 1.1 s (k-d tree search); crane as half its points:
  // RMSE ratio 1.49 / 1.47; CesiumMan with its given skeleton: RMSE 0.68 / 0.77 %; CesiumMan with
  // the extracted skeleton (scripts/run-default.sh): RMSE 1.76 / 2.25 %. Kept on.
  double surface_weight = 0.7;
  double surface_max_distance = 0.04;
  double surface_min_normal_dot = 0.5;
  // Closest surface points by a walk along the surface's edges from the last one (from the
  // map target's vertex at first) instead of the 4 nearest vertices from a k-d tree. Crane,
  // 175 frames, walk against tree: refinement 2.5 / 4.2 s, skinning RMSE 1.815 / 1.832 %,
  // CV max 4.89 / 4.87 %; crane as half its points: RMSE 2.715 / 2.722 %; CesiumMan
  // (run-default.sh): RMSE 1.773 / 1.756 %.
  bool walk_closest_points = true;
  int threads = 0;
};

struct RigFitFrame {
  Vertices targets;  // n x 3: where each source vertex should go (mapped target positions)
  // The frame's surface (optional): the fit then also pulls each skinned vertex onto its
  // closest compatible surface point (skeleton-driven ICP), so errors of the map that
  // the rig cannot explain (a limb's twist, sliding) are corrected by the shape itself.
  const Mesh* surface = nullptr;
  Vertices joints;                     // J x 3: transferred joint positions
  std::vector<RigidTransform> global;  // in: initial transforms; out: refined
};

// Refines `frames[t].global` and `weights` in place. Returns the RMSE of the skinned
// source against the given (map) targets after each iteration (first entry: before
// refinement). With surfaces, `targets` are left as given.
std::vector<double> refine_rig(const Vertices& bind_V, const Skeleton& skeleton,
                               SkinWeights& weights, std::vector<RigFitFrame>& frames,
                               const RigRefineOptions& options = {},
                               const CancelToken* cancel = nullptr);

// RMS distance of skinned positions (one n x 3 per frame) from the frames' targets.
double rmse_to_targets(const std::vector<Vertices>& skinned,
                       const std::vector<RigFitFrame>& frames);

// One vertex's weights over `candidates` (non-negative, one per candidate; not yet
// normalised): least squares of skinning vertex i with every frame's transforms onto its
// fit target (frame t's rows scaled by sqrt(frame_weight[t]); empty: all 1), with a
// sum-to-one row and a pull towards its weights in `prior_weights` of `prior`, relative to
// one frame's data term for a body of size `length` (rms_radius of bind_V, mesh.h).
// rotations[t][j]: frames[t].global[j]'s rotation matrix.
Eigen::VectorXd fit_vertex_weights(const Vertices& bind_V, int i, const Skeleton& skeleton,
                                   const std::vector<int>& candidates,
                                   const std::vector<RigFitFrame>& frames,
                                   const std::vector<std::vector<Eigen::Matrix3d>>& rotations,
                                   const std::vector<Vertices>& fit_targets,
                                   const std::vector<double>& frame_weight,
                                   const SkinWeights& prior_weights, double prior, double length);

// Surface targets (surface_targets.h) over the frames' surfaces and map targets; the frames
// must outlive it.
SurfaceTargets surface_targets_of(const std::vector<RigFitFrame>& frames, double diagonal,
                                  const SurfaceTargetOptions& options, int threads);

// The surface-target part of the options.
SurfaceTargetOptions surface_target_options(const RigRefineOptions& options);

}  // namespace bsc

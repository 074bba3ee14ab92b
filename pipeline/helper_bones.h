#pragma once
// Helper bones: free rigid bones added to the articulated rig where it cannot follow the
// surface (loose clothing, muscles, the shoulder's sliding), fitted SSDR-style (Le & Deng
// 2012) to the same targets as the rig. Each hangs below the skeleton joint whose region
// it serves; the skeleton's joints, hierarchy and animation stay as they were, so the
// consistent skeleton (skeletons.json) is unchanged and only the skinning gets richer.
#include <vector>

#include "parallel.h"
#include "rig_refine.h"
#include "skeleton.h"
#include "surface_targets.h"

namespace bsc {

struct HelperBoneOptions {
  // Helpers per skeleton region (vertices whose main influence is that joint); a region
  // gets them only when it holds at least this share of the vertices (and 10 of them), so
  // that the bone count does not grow with the mesh's resolution.
  int per_region = 1;
  double min_region_share = 0.005;
  // Alternations of weights and helper transforms. Crane, 175 frames (bsc rig): skinning
  // RMSE 1.410 % with 6, 1.394 % with 10, 1.374 % with 16; each costs ~0.4 s per assembly.
  int iterations = 10;
  // Pull of each vertex's weights towards its articulated weights, relative to one frame's
  // data term (as RigRefineOptions::weight_prior, in units of the body's size).
  double weight_prior = 0.04;
  // Frames with a surface: the helpers fit targets on it (from each skinned vertex's closest
  // surface point), not the map's own, so that they follow the shape and not the map's
  // errors along it.
  SurfaceTargetOptions surface{1.0};
  int threads = 0;
};

// Appends helper joints to `skeleton` (Joint::helper set, parent = the region's joint, bind
// position = the centroid of the vertices they first serve), their transforms to every
// frame's `global`, and refits `weights` over the old and new bones. Returns the RMSE
// against the targets after each iteration (first entry: before helpers).
std::vector<double> add_helper_bones(const Vertices& bind_V, Skeleton& skeleton,
                                     SkinWeights& weights, std::vector<RigFitFrame>& frames,
                                     const HelperBoneOptions& options = {},
                                     const CancelToken* cancel = nullptr);

}  // namespace bsc

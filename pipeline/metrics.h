#pragma once
// Quality figures as defined in ../shared/docs/metrics.md (kept here so every report of
// the project uses one definition).
#include <vector>

#include "mesh.h"
#include "rig.h"
#include "skeleton.h"

namespace bsc {

struct BoneLengthStats {
  std::vector<double> cv;  // per bone (joint with a parent, in joint order): std / mean over frames
  double mean_cv = 0;
  double max_cv = 0;
};

// frames: one J x 3 joint matrix per frame.
BoneLengthStats bone_length_variation(const std::vector<int>& parents, const std::vector<Vertices>& frames);

// RMSE between skinned and true positions over all vertices and frames, divided by the
// bounding-box diagonal of the source (as a fraction; x100 for percent).
double skinning_rmse(const std::vector<Vertices>& skinned, const std::vector<Vertices>& truth, double diagonal);

// Mean distance between corresponding joints over frames, divided by `height`.
double mean_joint_error(const std::vector<Vertices>& joints, const std::vector<Vertices>& truth, double height);

// Each vertex's region: the joint of its largest weight, a helper bone standing for its
// nearest ancestor that is not a helper (the skeleton's own joints are the regions).
std::vector<int> skinning_regions(const Skeleton& skeleton, const SkinWeights& weights);

// One region's skinning error, as sums of squares over its vertices in every frame added:
// along the true surface's vertex normals, across them (tangential: the skin sliding along
// the surface, which the surface itself barely shows), and what is left once the region's
// skinned vertices are moved onto their true ones by the best rigid motion (what no better
// bone transform could remove: the blend's shape, or the skin stretching).
struct RegionSkinningError {
  long samples = 0;  // vertices x frames
  double normal = 0;
  double tangential = 0;
  double after_rigid_fit = 0;
};

// Adds one frame's error to `regions` (one entry per joint; `region` from skinning_regions).
// `skinned` and `truth` share the vertex order.
void add_region_skinning_error(const Vertices& skinned, const Mesh& truth,
                               const std::vector<int>& region,
                               std::vector<RegionSkinningError>& regions);

}  // namespace bsc

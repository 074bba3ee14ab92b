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

}  // namespace bsc

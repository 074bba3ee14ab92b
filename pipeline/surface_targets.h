#pragma once
// Fit targets that follow the frames' surfaces (skeleton-driven ICP): each skinned vertex's
// target is its map target blended with the closest compatible point of the frame's surface,
// so that what the map gets wrong across the surface is corrected by the shape itself.
// State per frame (search structures, and where each vertex's last closest point was) is
// kept between calls, as the rig fits call it once per iteration.
#include <memory>
#include <vector>

#include "kdtree.h"
#include "mesh.h"
#include "topology.h"

namespace bsc {

struct SurfaceTargetOptions {
  // Share of each target taken from the closest surface point (the rest stays with the
  // map's target); 0 leaves the surfaces unread.
  double surface_weight = 0.7;
  // Largest accepted distance to the surface point, x the bind mesh's principal box
  // diagonal (mesh.h).
  double max_distance = 0.04;
  // The surface point's normal must agree this well with the normal at the map target.
  double min_normal_dot = 0.5;
  // Closest points by a walk along the surface's edges from the last one (from the map
  // target's nearest vertex at first) instead of the 4 nearest vertices from a k-d tree.
  bool walk = true;
};

class SurfaceTargets {
 public:
  // surfaces[t] may be null (that frame keeps its map targets). map_targets[t]: n x 3.
  SurfaceTargets(std::vector<const Mesh*> surfaces, std::vector<const Vertices*> map_targets,
                 double diagonal, const SurfaceTargetOptions& options, int threads);
  SurfaceTargets(SurfaceTargets&&) noexcept;
  ~SurfaceTargets();

  // Targets of frame t for the skinned positions x (n x 3). Calls for different frames may
  // run in parallel; one frame's calls must not.
  Vertices targets(int t, const Vertices& x);

 private:
  struct Frame;
  std::vector<const Mesh*> surfaces_;
  std::vector<const Vertices*> map_targets_;
  double max_distance_;
  SurfaceTargetOptions options_;
  std::vector<std::unique_ptr<Frame>> frames_;
};

}  // namespace bsc

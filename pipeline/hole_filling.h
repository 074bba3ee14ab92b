#pragma once
// Caps over a mesh's holes, for the intrinsic features of a frame that lost part of its
// surface (a scan's gap, an occluded patch). Heat kernel signatures, geodesics and the
// registration all read the surface; across a hole the geodesics detour round its rim
// and the rim pulls the registered source into the gap, so one missing patch can turn a
// frame's whole map (crane frames with three holes of 4 % of the diagonal each: mean map
// error 1.1 -> 3-25 % of the diagonal). A cap stands in for the missing patch: rings
// from the rim towards its centroid, about the rim's edge length apart and spaced along
// as the rim is (so shorter rings have fewer vertices), then smoothed with the rim held:
// the capped surface is closed and about as densely sampled as the mesh. (Rings that all
// kept the rim's vertex count, crowding towards the centre, gave twice the cap vertices
// for the same figures within noise: crane subsample with holes 1.456 against 1.472 %,
// CesiumMan 0.770 against 0.817 %, a map 0.0113 against 0.0105.)
#include <vector>

#include "mesh.h"

namespace bsc {

struct HoleFillingOptions {
  // Holes whose rim has more than this share of the mesh's vertices are left open (a
  // mesh cut in half is not a hole to cap).
  double max_rim_share = 0.2;
  int smoothing_steps = 20;
};

struct FilledMesh {
  Mesh mesh;                  // the input's vertices first (same indices), then the caps'
  int original_vertices = 0;  // vertices before the caps'
  int holes_filled = 0;
  int holes_left = 0;  // rims that could not be walked (non-manifold) or too long
};

// The mesh with every boundary loop capped (the input unchanged when it has none).
FilledMesh fill_holes(const Mesh& mesh, const HoleFillingOptions& options = {});
// The same when `cap` (a command's default), else `mesh` as it is (`--open-holes`).
FilledMesh fill_holes_if(bool cap, const Mesh& mesh, const HoleFillingOptions& options = {});

}  // namespace bsc

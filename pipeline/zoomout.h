#pragma once
// Spectral refinement of a point map (ZoomOut, Melzi et al. 2019): alternate between the
// functional map that a point map induces on the first k Laplace-Beltrami eigenfunctions
// and the point map that functional map induces, growing k. Low frequencies are fitted
// by the whole body at once, so a part whose position around its own axis the distance
// embedding left ambiguous (a head, a foot) is turned the way the rest of the body says.
//
// Works on samples of both shapes (the point maps are between sample sets), which is
// all a following registration needs and keeps the nearest-neighbour steps small.
#include <vector>

#include "mesh.h"

namespace bsc {

struct Spectrum;

struct ZoomOutOptions {
  int start = 8;   // first basis size
  int step = 4;    // basis growth per iteration
  int end = 0;     // last basis size (0: every eigenpair available)
};

// source_rows / target_rows: sample vertices of each shape; map[i]: index into
// target_rows of the image of source_rows[i]. Returns the refined map in the same form.
std::vector<int> zoomout(const Spectrum& source, const Spectrum& target, const std::vector<int>& source_rows,
                         const std::vector<int>& target_rows, std::vector<int> map, const ZoomOutOptions& options = {});

}  // namespace bsc

#pragma once
// Delaunay triangulation of a small planar point set (Bowyer-Watson), for the local
// triangulations of point-cloud neighbourhoods (one_rings.h): ~30 points each, so the
// simple O(n^2) insertion is faster than any search structure would be.
#include <Eigen/Core>

#include "mesh.h"

namespace bsc {

using Points2 = Eigen::Matrix<double, Eigen::Dynamic, 2>;

// Counter-clockwise triangles (indices into `points`) of the Delaunay triangulation of the
// points' convex hull. Robust to the inputs it is meant for, not exact: coordinates are
// normalised to the unit box and the predicates run in double precision, so for (nearly)
// cocircular points one of the valid triangulations is returned; a point coinciding with an
// earlier one (or closer than ~1e-12 of the extent) is left out of every triangle.
Faces delaunay_triangulation_2d(const Points2& points);

// Sign of the orientation of (a, b, c): > 0 counter-clockwise.
double orientation_2d(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c);
// > 0 when d lies strictly inside the circle through the counter-clockwise triangle (a, b, c).
double in_circle_2d(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                    const Eigen::Vector2d& d);

}  // namespace bsc

#pragma once
// Generalised winding number (Jacobson et al. 2013) of points with respect to a triangle
// mesh: the sum of the signed solid angles its triangles subtend at the point, over 4 pi.
// For a closed, outward-oriented surface it is 1 inside and 0 outside; on a surface with
// holes or self-intersections it degrades gracefully, so "inside" means w > 0.5.
#include "mesh.h"

namespace bsc {

// Signed solid angle of triangle (a, b, c) seen from p (Van Oosterom & Strackee 1983).
double solid_angle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                   const Eigen::Vector3d& c);

double winding_number(const Vertices& V, const Faces& F, const Eigen::Vector3d& point);

// One winding number per row of `points`; `threads` as parallel_for (0 = every core).
// Cost is points x faces solid angles (about 10 ns each).
Eigen::VectorXd winding_numbers(const Vertices& V, const Faces& F, const Vertices& points,
                                int threads = 1);

// True when the point is inside the surface (winding number > 0.5).
inline bool is_inside(double winding) { return winding > 0.5; }

}  // namespace bsc

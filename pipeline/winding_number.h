#pragma once
// Generalised winding number (Jacobson et al. 2013) of points with respect to a triangle
// mesh: the sum of the signed solid angles its triangles subtend at the point, over 4 pi.
// For a closed, outward-oriented surface it is 1 inside and 0 outside; on a surface with
// holes or self-intersections it degrades gracefully, so "inside" means w > 0.5.
#include <utility>
#include <vector>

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

// The same for many points against one surface, by a bounding-box hierarchy over its
// triangles (Jacobson et al. 2013, section 3.3): seen from outside its box, a cluster of
// triangles subtends the same solid angle as any surface with the same boundary, such as
// the fan of its boundary edges from one boundary vertex, which lies in the box too (the
// cluster minus the fan is closed, so its winding number outside the box is 0). The
// answer is the brute-force sum's up to rounding, at the cost of the boundaries met.
class WindingNumberTree {
 public:
  WindingNumberTree(const Vertices& V, const Faces& F);
  double operator()(const Eigen::Vector3d& point) const;
  Eigen::VectorXd operator()(const Vertices& points, int threads = 1) const;

 private:
  struct Node {
    Eigen::Vector3d lo, hi;
    int first = 0, count = 0;  // triangles [first, first + count) of triangles_
    int left = -1, right = -1;
    bool use_fan = false;  // outside the box, the fan stands in for the triangles
    int fan_first = 0, fan_count = 0;
  };
  std::vector<std::pair<int, int>> build(const Vertices& V, const Faces& F, std::vector<int>& order,
                                         int first, int count);
  std::vector<double> triangles_;  // 9 per face, in tree order
  std::vector<double> fans_;       // 9 per fan triangle
  std::vector<Node> nodes_;
  std::vector<Eigen::Vector3d> face_lo_, face_hi_, centroid_;  // while building
};

// True when the point is inside the surface (winding number > 0.5).
inline bool is_inside(double winding) { return winding > 0.5; }

}  // namespace bsc

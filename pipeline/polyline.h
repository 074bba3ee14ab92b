#pragma once
// A 3D polyline with arclength: interpolation, projection, Douglas-Peucker simplification
// and a local bend measure. Used on the chains of a curve skeleton.
#include <Eigen/Core>
#include <vector>

namespace bsc {

struct Polyline {
  std::vector<Eigen::Vector3d> points;
  std::vector<double> arclength;  // cumulative, arclength[0] = 0; filled by update()

  void update();
  double length() const { return arclength.empty() ? 0.0 : arclength.back(); }
  // Point at arclength s (clamped to [0, length]).
  Eigen::Vector3d at(double s) const;
  // Closest point to p on segments [first, last) (segment k joins points k and k+1);
  // returns its arclength and writes the distance.
  double project(const Eigen::Vector3d& p, int first, int last, double* distance = nullptr) const;
  // Distance of the point at arclength s from the chord between s - h and s + h (both
  // clamped to the polyline): how much the curve bends there at scale h.
  double bend(double s, double h) const;
};

// Douglas-Peucker: indices of the points kept (always the first and the last) so that no
// dropped point is farther than `tolerance` from the simplified polyline.
std::vector<int> douglas_peucker(const std::vector<Eigen::Vector3d>& points, double tolerance);

// Distance from p to the segment [a, b]; t receives the segment parameter in [0, 1].
double point_segment_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                              const Eigen::Vector3d& b, double* t = nullptr);

}  // namespace bsc

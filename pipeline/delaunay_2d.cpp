#include "delaunay_2d.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace bsc {

double orientation_2d(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                      const Eigen::Vector2d& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

double in_circle_2d(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                    const Eigen::Vector2d& d) {
  const double adx = a.x() - d.x(), ady = a.y() - d.y();
  const double bdx = b.x() - d.x(), bdy = b.y() - d.y();
  const double cdx = c.x() - d.x(), cdy = c.y() - d.y();
  const double alift = adx * adx + ady * ady;
  const double blift = bdx * bdx + bdy * bdy;
  const double clift = cdx * cdx + cdy * cdy;
  return alift * (bdx * cdy - bdy * cdx) + blift * (cdx * ady - cdy * adx) +
         clift * (adx * bdy - ady * bdx);
}

namespace {

// A counter-clockwise triangle and, per corner k, the triangle across the edge opposite it
// (the edge v[k+1] -> v[k+2]), or -1.
struct Triangle {
  std::array<int, 3> v;
  std::array<int, 3> across;
  bool alive = true;
};

}  // namespace

Faces delaunay_triangulation_2d(const Points2& points) {
  const int n = static_cast<int>(points.rows());
  if (n < 3) return Faces(0, 3);
  // Normalise to [-1, 1]^2 so the tolerances below are relative to the extent.
  const Eigen::Vector2d lo = points.colwise().minCoeff(), hi = points.colwise().maxCoeff();
  const Eigen::Vector2d centre = 0.5 * (lo + hi);
  const double half = 0.5 * (hi - lo).maxCoeff();
  if (!(half > 0) || !std::isfinite(half)) return Faces(0, 3);
  std::vector<Eigen::Vector2d> p(n + 3);
  for (int i = 0; i < n; ++i) p[i] = (points.row(i).transpose() - centre) / half;
  // A super-triangle far outside the box: its corners' circles only reach the real points'
  // triangles when those are slivers along the convex hull.
  const double far = 1e3;
  p[n] = {-far, -far};
  p[n + 1] = {far, -far};
  p[n + 2] = {0.0, far};

  std::vector<Triangle> tris;
  tris.reserve(8 * static_cast<size_t>(n) + 8);
  tris.push_back({{n, n + 1, n + 2}, {-1, -1, -1}, true});
  const double coincident2 = 1e-24;  // squared, in normalised units

  std::vector<int> cavity, stack;
  std::vector<char> in_cavity;
  struct BoundaryEdge {
    int a, b, outside;
  };
  std::vector<BoundaryEdge> boundary;
  std::vector<int> starting_at(n + 3, -1);

  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d& q = p[i];
    // The triangle containing q (the one whose smallest edge orientation is largest).
    int home = -1;
    double best = -std::numeric_limits<double>::infinity();
    for (int t = 0; t < static_cast<int>(tris.size()); ++t) {
      if (!tris[t].alive) continue;
      const auto& v = tris[t].v;
      const double o =
          std::min({orientation_2d(p[v[0]], p[v[1]], q), orientation_2d(p[v[1]], p[v[2]], q),
                    orientation_2d(p[v[2]], p[v[0]], q)});
      if (o > best) {
        best = o;
        home = t;
        if (o >= 0) break;
      }
    }
    bool duplicate = false;
    for (int k = 0; k < 3; ++k)
      duplicate = duplicate || (p[tris[home].v[k]] - q).squaredNorm() < coincident2;
    if (duplicate) continue;

    // The cavity: triangles whose circumcircle holds q, grown from `home` across edges so it
    // stays connected (and star-shaped from q) even where rounding misjudges a test.
    in_cavity.assign(tris.size(), 0);
    cavity.assign(1, home);
    stack.assign(1, home);
    in_cavity[home] = 1;
    boundary.clear();
    while (!stack.empty()) {
      const int t = stack.back();
      stack.pop_back();
      for (int k = 0; k < 3; ++k) {
        const int a = tris[t].v[(k + 1) % 3], b = tris[t].v[(k + 2) % 3];
        const int u = tris[t].across[k];
        if (u >= 0 && in_cavity[u]) continue;
        bool inside = false;
        if (u >= 0) {
          const auto& w = tris[u].v;
          // Also take the far triangle when q does not lie strictly left of a -> b: the new
          // triangle (a, b, q) would be flat or clockwise.
          inside =
              in_circle_2d(p[w[0]], p[w[1]], p[w[2]], q) > 0 || orientation_2d(p[a], p[b], q) <= 0;
        }
        if (inside) {
          in_cavity[u] = 1;
          cavity.push_back(u);
          stack.push_back(u);
        } else {
          boundary.push_back({a, b, u});
        }
      }
    }
    // Edges of the cavity's boundary seen from inside the cavity may include one whose far
    // triangle joined the cavity later (found before it was added): drop those.
    boundary.erase(std::remove_if(boundary.begin(), boundary.end(),
                                  [&](const BoundaryEdge& e) {
                                    return e.outside >= 0 && in_cavity[e.outside];
                                  }),
                   boundary.end());
    for (int t : cavity) tris[t].alive = false;
    // Fan the boundary to q: triangle (a, b, q) per boundary edge a -> b.
    const int first_new = static_cast<int>(tris.size());
    for (const auto& e : boundary) {
      const int t = static_cast<int>(tris.size());
      // Corner 2 is q: the edge opposite it is a -> b, across from `outside`.
      tris.push_back({{e.a, e.b, i}, {-1, -1, e.outside}, true});
      if (e.outside >= 0) {
        auto& o = tris[e.outside];
        for (int k = 0; k < 3; ++k)
          if (o.v[(k + 1) % 3] == e.b && o.v[(k + 2) % 3] == e.a) o.across[k] = t;
      }
      starting_at[e.a] = t;
    }
    // Triangle (a, b, q): across the edge b -> q (opposite a) lies the new triangle starting
    // at b; across q -> a (opposite b), the one ending at a, which links back the same way.
    for (int t = first_new; t < static_cast<int>(tris.size()); ++t) {
      const int b = tris[t].v[1];
      const int next = starting_at[b];
      if (next >= first_new && next < static_cast<int>(tris.size())) {
        tris[t].across[0] = next;
        tris[next].across[1] = t;
      }
    }
    for (const auto& e : boundary) starting_at[e.a] = -1;
  }

  std::vector<std::array<int, 3>> out;
  for (const auto& t : tris)
    if (t.alive && t.v[0] < n && t.v[1] < n && t.v[2] < n) out.push_back(t.v);
  Faces F(out.size(), 3);
  for (size_t f = 0; f < out.size(); ++f) F.row(f) << out[f][0], out[f][1], out[f][2];
  return F;
}

}  // namespace bsc

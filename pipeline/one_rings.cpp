#include "one_rings.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>

#include <Eigen/Geometry>

#include "delaunay_2d.h"
#include "topology.h"

namespace bsc {

std::vector<int> one_ring(const PointCloud& cloud, int i, bool* closed) {
  if (closed) *closed = false;
  const int k = cloud.knn.k;
  const Eigen::Vector3d n = cloud.normals.row(i).transpose();
  if (k < 2 || !(n.squaredNorm() > 0)) return {};
  Eigen::Vector3d u, v;
  tangent_frame(n, u, v);
  const Eigen::Vector3d c = cloud.P.row(i).transpose();
  const int* nb = cloud.knn.of(i);
  const double reach2 = (cloud.P.row(nb[k - 1]).transpose() - c).squaredNorm();
  const double max_slope =
      std::tan(cloud.options.ring_max_elevation * 3.14159265358979323846 / 180.0);
  Points2 Q(k + 1, 2);
  std::vector<int> global(k + 1, i);
  Q.row(0).setZero();
  int m = 1;
  for (int a = 0; a < k; ++a) {
    const int j = nb[a];
    const Eigen::Vector3d d = cloud.P.row(j).transpose() - c;
    if (d.squaredNorm() <= 1e-20 * reach2) continue;  // a duplicate of the centre
    const Eigen::Vector2d t(d.dot(u), d.dot(v));
    if (std::abs(d.dot(n)) > max_slope * t.norm()) continue;  // the far side of a thin part
    Q.row(m) = t.transpose();
    global[m++] = j;
  }
  if (m < 3) return {};
  const Faces F = delaunay_triangulation_2d(Q.topRows(m));
  // The centre's fan: next[a] = b for each triangle (centre, a, b).
  std::vector<int> next(m, -1), prev(m, -1);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int r = 0; r < 3; ++r)
      if (F(f, r) == 0) {
        const int a = F(f, (r + 1) % 3), b = F(f, (r + 2) % 3);
        next[a] = b;
        prev[b] = a;
      }
  // Walk the fan: from a neighbour without a predecessor (open), else from any (closed).
  // Rounding can, rarely, split an open fan in two: keep the longer chain.
  std::vector<int> best;
  bool best_closed = false;
  std::vector<char> seen(m, 0);
  auto walk = [&](int start) {
    std::vector<int> chain;
    int a = start;
    bool round = false;
    while (a >= 0 && !seen[a]) {
      seen[a] = 1;
      chain.push_back(a);
      a = next[a];
      if (a == start) round = true;
    }
    if (chain.size() > best.size()) best = std::move(chain), best_closed = round;
  };
  for (int a = 1; a < m; ++a)
    if (next[a] >= 0 && prev[a] < 0) walk(a);
  for (int a = 1; a < m; ++a)
    if (next[a] >= 0 && !seen[a]) walk(a);
  std::vector<int> ring(best.size());
  for (size_t r = 0; r < best.size(); ++r) ring[r] = global[best[r]];
  if (closed) *closed = best_closed;
  return ring;
}

OneRings one_rings(const PointCloud& cloud) {
  const int n = cloud.num_points();
  std::vector<std::vector<int>> rings(n);
  OneRings out;
  out.closed.assign(n, 0);
  for (int i = 0; i < n; ++i) {
    bool closed = false;
    rings[i] = one_ring(cloud, i, &closed);
    out.closed[i] = closed;
  }
  out.offsets.assign(n + 1, 0);
  for (int i = 0; i < n; ++i)
    out.offsets[i + 1] = out.offsets[i] + static_cast<int>(rings[i].size());
  out.neighbors.reserve(out.offsets[n]);
  for (const auto& r : rings) out.neighbors.insert(out.neighbors.end(), r.begin(), r.end());
  return out;
}

RingTriangles ring_triangles(const OneRings& rings) {
  // Key: sorted corners; value: stars holding it, and how many see it as the even
  // permutation of the sorted order.
  struct Seen {
    int stars = 0, even = 0;
  };
  std::map<std::array<int, 3>, Seen> seen;
  for (int i = 0; i < rings.num_points(); ++i) {
    const int s = rings.size(i);
    const int* r = rings.ring(i);
    const int fans = rings.closed[i] ? s : s - 1;
    for (int a = 0; a < fans; ++a) {
      const std::array<int, 3> t = {i, r[a], r[(a + 1) % s]};
      std::array<int, 3> key = t;
      std::sort(key.begin(), key.end());
      if (key[0] == key[1] || key[1] == key[2]) continue;
      // (i, x, y) is an even permutation of the sorted triple iff it is one of its rotations.
      const bool even = (t[0] == key[0] && t[1] == key[1]) || (t[0] == key[1] && t[1] == key[2]) ||
                        (t[0] == key[2] && t[1] == key[0]);
      auto& e = seen[key];
      ++e.stars;
      e.even += even;
    }
  }
  RingTriangles out;
  out.faces.resize(seen.size(), 3);
  out.multiplicity.reserve(seen.size());
  out.agreeing.reserve(seen.size());
  int f = 0;
  for (const auto& [key, e] : seen) {
    const bool even = 2 * e.even >= e.stars;
    if (even)
      out.faces.row(f) << key[0], key[1], key[2];
    else
      out.faces.row(f) << key[0], key[2], key[1];
    out.multiplicity.push_back(e.stars);
    out.agreeing.push_back(even ? e.even : e.stars - e.even);
    ++f;
  }
  return out;
}

Faces ring_mesh(const RingTriangles& triangles, const Vertices& P, bool complete) {
  std::vector<std::array<int, 3>> kept;
  std::set<std::pair<int, int>> used;  // directed edges of kept faces
  auto fits = [&](int a, int b, int c) {
    return !used.count({a, b}) && !used.count({b, c}) && !used.count({c, a});
  };
  auto keep = [&](int a, int b, int c) {
    kept.push_back({a, b, c});
    used.insert({a, b});
    used.insert({b, c});
    used.insert({c, a});
  };
  std::vector<int> rest;
  for (int f = 0; f < triangles.num_faces(); ++f) {
    const int a = triangles.faces(f, 0), b = triangles.faces(f, 1), c = triangles.faces(f, 2);
    if (triangles.multiplicity[f] == 3 && triangles.agreeing[f] == 3 && fits(a, b, c))
      keep(a, b, c);
    else
      rest.push_back(f);
  }
  if (complete) {
    // Smallest angle's sine, as a shape measure: 2 area / (product of the two longer sides).
    auto quality = [&](int f) {
      const Eigen::Vector3d a = P.row(triangles.faces(f, 0)), b = P.row(triangles.faces(f, 1)),
                            c = P.row(triangles.faces(f, 2));
      double l[3] = {(b - c).norm(), (c - a).norm(), (a - b).norm()};
      std::sort(l, l + 3);
      const double twice_area = (b - a).cross(c - a).norm();
      return l[1] * l[2] > 0 ? twice_area / (l[1] * l[2]) : 0.0;
    };
    std::vector<double> q(triangles.num_faces(), 0.0);
    for (int f : rest) q[f] = quality(f);
    std::stable_sort(rest.begin(), rest.end(), [&](int x, int y) {
      if (triangles.multiplicity[x] != triangles.multiplicity[y])
        return triangles.multiplicity[x] > triangles.multiplicity[y];
      return q[x] > q[y];
    });
    // A triangle joins only where it continues the fans at its corners: each corner is
    // either still bare or shares one of the triangle's edges there with a kept face. That
    // keeps one fan per vertex (no second sheet overlapping the first). Passes repeat
    // while holes keep shrinking.
    std::vector<int> faces_at(P.rows(), 0);
    for (const auto& t : kept)
      for (int v : t) ++faces_at[v];
    auto continues = [&](int a, int b, int c) {
      const int t[3] = {a, b, c};
      for (int k = 0; k < 3; ++k) {
        const int v = t[k], next = t[(k + 1) % 3], prev = t[(k + 2) % 3];
        if (faces_at[v] > 0 && !used.count({v, prev}) && !used.count({next, v})) return false;
      }
      return true;
    };
    auto add = [&](int a, int b, int c) {
      keep(a, b, c);
      ++faces_at[a], ++faces_at[b], ++faces_at[c];
    };
    for (bool grew = true; grew;) {
      grew = false;
      std::vector<int> left;
      for (int f : rest) {
        const int a = triangles.faces(f, 0), b = triangles.faces(f, 1), c = triangles.faces(f, 2);
        if (fits(a, b, c) && continues(a, b, c)) {
          add(a, b, c);
          grew = true;
        } else if (triangles.agreeing[f] < triangles.multiplicity[f] && fits(a, c, b) &&
                   continues(a, c, b)) {
          add(a, c, b);  // the fans were split on its orientation: the other one fits
          grew = true;
        } else {
          left.push_back(f);
        }
      }
      rest.swap(left);
    }
  }
  Faces F(kept.size(), 3);
  for (size_t r = 0; r < kept.size(); ++r) F.row(r) << kept[r][0], kept[r][1], kept[r][2];
  return F;
}

RingTriangles without_shortcuts(const RingTriangles& soup, const Faces& mesh, int num_points,
                                int max_hops) {
  const VertexAdjacency adjacency = vertex_adjacency(num_points, mesh);
  // Breadth-first search from a, at most max_hops deep: is b reached?
  std::vector<int> depth(num_points, -1), frontier, next, touched;
  auto near = [&](int a, int b) {
    for (int v : touched) depth[v] = -1;
    touched.assign(1, a);
    frontier.assign(1, a);
    depth[a] = 0;
    for (int d = 1; d <= max_hops && !frontier.empty(); ++d) {
      next.clear();
      for (int v : frontier)
        for (int e = adjacency.offsets[v]; e < adjacency.offsets[v + 1]; ++e) {
          const int u = adjacency.neighbors[e];
          if (depth[u] >= 0) continue;
          if (u == b) return true;
          depth[u] = d;
          touched.push_back(u);
          next.push_back(u);
        }
      frontier.swap(next);
    }
    return false;
  };
  std::vector<char> kept(soup.num_faces(), 0);
  for (int f = 0; f < soup.num_faces(); ++f) {
    bool ok = true;
    for (int k = 0; k < 3 && ok; ++k) ok = near(soup.faces(f, k), soup.faces(f, (k + 1) % 3));
    kept[f] = ok;
  }
  // (a) Points left with less than half their triangles get them all back.
  std::vector<int> before(num_points, 0), after(num_points, 0);
  for (int f = 0; f < soup.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      ++before[soup.faces(f, k)];
      after[soup.faces(f, k)] += kept[f];
    }
  std::vector<char> restore(soup.num_faces(), 0);
  for (int f = 0; f < soup.num_faces(); ++f)
    for (int k = 0; k < 3 && !kept[f]; ++k) {
      const int v = soup.faces(f, k);
      if (after[v] < std::max(3, (before[v] + 1) / 2)) restore[f] = 1;
    }
  for (int f = 0; f < soup.num_faces(); ++f) kept[f] = kept[f] || restore[f];
  // (b) Points cut off from the main piece get their triangles back too.
  auto kept_faces = [&] {
    std::vector<int> keep;
    for (int f = 0; f < soup.num_faces(); ++f)
      if (kept[f]) keep.push_back(f);
    return keep;
  };
  std::vector<int> keep = kept_faces();
  Faces pruned(keep.size(), 3);
  for (size_t r = 0; r < keep.size(); ++r) pruned.row(r) = soup.faces.row(keep[r]);
  std::vector<int> label;
  connected_components(num_points, pruned, label);
  std::vector<int> size(num_points, 0);
  for (int v = 0; v < num_points; ++v) ++size[label[v]];
  const int main_piece =
      static_cast<int>(std::max_element(size.begin(), size.end()) - size.begin());
  for (int f = 0; f < soup.num_faces(); ++f)
    for (int k = 0; k < 3 && !kept[f]; ++k)
      if (label[soup.faces(f, k)] != main_piece) kept[f] = 1;
  keep = kept_faces();
  RingTriangles out;
  out.faces.resize(keep.size(), 3);
  for (size_t r = 0; r < keep.size(); ++r) {
    out.faces.row(r) = soup.faces.row(keep[r]);
    out.multiplicity.push_back(soup.multiplicity[keep[r]]);
    out.agreeing.push_back(soup.agreeing[keep[r]]);
  }
  return out;
}

RingMeshStats ring_mesh_stats(int num_points, const Faces& F) {
  RingMeshStats s;
  s.faces = static_cast<int>(F.rows());
  std::vector<char> covered(num_points, 0);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) covered[F(f, k)] = 1;
  s.covered_points = static_cast<int>(std::count(covered.begin(), covered.end(), 1));
  const auto edges = edge_uses(F);
  for (const auto& e : edges) {
    if (e.faces == 1) ++s.boundary_edges;
    if (e.faces > 2) ++s.non_manifold_edges;
    if (e.faces == 2 && e.forward != 1) ++s.misoriented_edges;
  }
  std::vector<int> label;
  const int all = connected_components(num_points, F, label);
  s.components = all - (num_points - s.covered_points);  // uncovered points are their own labels
  s.euler_characteristic = s.covered_points - static_cast<int>(edges.size()) + s.faces;
  return s;
}

}  // namespace bsc

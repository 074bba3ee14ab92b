#include "intrinsic_delaunay.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <vector>

namespace bsc {
namespace {

// Halfedge h = 3f + k runs from F(f, k) to F(f, k + 1); it is the edge opposite corner k + 2.
inline int next(int h) { return h % 3 == 2 ? h - 2 : h + 1; }
inline int prev(int h) { return h % 3 == 0 ? h + 2 : h - 1; }

// Cotangent of the angle opposite the side of length a in a triangle with sides a, b, c.
double cot_opposite(double a, double b, double c, double area) {
  return area > 0 ? (b * b + c * c - a * a) / (4 * area) : 0.0;
}

}  // namespace

IntrinsicTriangulation intrinsic_delaunay(int num_vertices, const Faces& F_in,
                                          const EdgeLengths& lengths) {
  const int m = static_cast<int>(F_in.rows());
  if (lengths.rows() != m)
    throw std::invalid_argument("intrinsic_delaunay: one row of lengths per face");
  IntrinsicTriangulation out;
  out.F = F_in;
  Faces& F = out.F;
  const int nh = 3 * m;
  std::vector<double> len(nh);
  for (int f = 0; f < m; ++f)
    for (int k = 0; k < 3; ++k) len[3 * f + k] = lengths(f, (k + 2) % 3);
  auto tail = [&](int h) { return F(h / 3, h % 3); };
  auto head = [&](int h) { return F(h / 3, (h % 3 + 1) % 3); };

  // Twins: an edge with exactly two halfedges of opposite direction is interior; anything
  // else (boundary, non-manifold, inconsistently oriented) stays put. Halfedges bucketed by
  // tail vertex: the twin of a->b is the one b->a in b's bucket.
  std::vector<int> twin(nh, -1);
  {
    std::vector<int> tails(nh), heads(nh);
    for (int f = 0; f < m; ++f)
      for (int k = 0; k < 3; ++k) {
        tails[3 * f + k] = F(f, k);
        heads[3 * f + k] = F(f, (k + 1) % 3);
      }
    std::vector<int> offsets(num_vertices + 1, 0);
    for (int h = 0; h < nh; ++h) ++offsets[tails[h] + 1];
    for (int v = 0; v < num_vertices; ++v) offsets[v + 1] += offsets[v];
    // by_tail holds each bucket's heads and halfedge ids side by side.
    std::vector<std::pair<int, int>> by_tail(nh);
    std::vector<int> fill(offsets.begin(), offsets.end() - 1);
    for (int h = 0; h < nh; ++h) by_tail[fill[tails[h]]++] = {heads[h], h};
    for (int h = 0; h < nh; ++h) {
      const int a = tails[h], b = heads[h];
      int match = -1, same = 0, opposite = 0;
      for (int i = offsets[b]; i < offsets[b + 1]; ++i)
        if (by_tail[i].first == a) {
          match = by_tail[i].second;
          ++opposite;
        }
      for (int i = offsets[a]; i < offsets[a + 1]; ++i) same += by_tail[i].first == b;
      if (opposite == 1 && same == 1 && match != h) twin[h] = match;
    }
  }

  // Locally Delaunay: cot of the two angles opposite the edge sum to >= 0 (with a small
  // relative tolerance so that co-circular quads do not flip back and forth).
  std::vector<double> area(m);
  for (int f = 0; f < m; ++f) area[f] = triangle_area(len[3 * f], len[3 * f + 1], len[3 * f + 2]);
  auto non_delaunay = [&](int h) {
    const int t = twin[h];
    if (t < 0) return false;
    const double c1 = cot_opposite(len[h], len[next(h)], len[prev(h)], area[h / 3]);
    const double c2 = cot_opposite(len[t], len[next(t)], len[prev(t)], area[t / 3]);
    return c1 + c2 < -1e-10 * (std::abs(c1) + std::abs(c2));
  };

  std::vector<int> stack;
  std::vector<char> queued(nh, 0);
  stack.reserve(nh / 2);
  for (int h = 0; h < nh; ++h)
    if (twin[h] > h) {
      stack.push_back(h);
      queued[h] = 1;
    }
  // queued[s]: slot s is on the stack. A popped slot is checked with whatever edge it holds
  // by then, so an edge with either slot queued needs no second entry.
  auto push = [&](int h) {
    if (twin[h] < 0 || queued[h] || queued[twin[h]]) return;
    queued[h] = 1;
    stack.push_back(h);
  };
  // Every flip removes a non-Delaunay edge and terminates in finitely many steps in exact
  // arithmetic; the cap guards against round-off cycling.
  const long max_flips = 50L * std::max(nh, 1);
  while (!stack.empty() && out.flips < max_flips) {
    const int h = stack.back();
    stack.pop_back();
    queued[h] = 0;
    if (twin[h] < 0 || !non_delaunay(h)) continue;
    const int t = twin[h];
    // Face f1 = (a, b, c) holds h = a->b; face f2 = (b, a, d) holds t = b->a.
    const int f1 = h / 3, f2 = t / 3;
    if (f1 == f2) continue;  // an edge glued to itself cannot be flipped
    const int n1 = next(h), p1 = prev(h), n2 = next(t), p2 = prev(t);
    const int a = tail(h), b = head(h), c = head(n1), d = head(n2);
    const double l_ab = len[h], l_bc = len[n1], l_ca = len[p1], l_ad = len[n2], l_db = len[p2];
    // Lay the quad out in the plane: a at the origin, b on the x axis, c above, d below.
    const double xc = (l_ab * l_ab + l_ca * l_ca - l_bc * l_bc) / (2 * l_ab);
    const double yc = std::sqrt(std::max(0.0, l_ca * l_ca - xc * xc));
    const double xd = (l_ab * l_ab + l_ad * l_ad - l_db * l_db) / (2 * l_ab);
    const double yd = -std::sqrt(std::max(0.0, l_ad * l_ad - xd * xd));
    const double l_cd = std::hypot(xc - xd, yc - yd);
    const int tw_bc = twin[n1], tw_ca = twin[p1], tw_ad = twin[n2], tw_db = twin[p2];
    // New faces f1 = (d, b, c), f2 = (c, a, d); halfedge slots rewritten in place.
    F(f1, 0) = d, F(f1, 1) = b, F(f1, 2) = c;
    F(f2, 0) = c, F(f2, 1) = a, F(f2, 2) = d;
    const int db = 3 * f1, bc = 3 * f1 + 1, cd = 3 * f1 + 2;
    const int ca = 3 * f2, ad = 3 * f2 + 1, dc = 3 * f2 + 2;
    len[db] = l_db, len[bc] = l_bc, len[cd] = l_cd;
    len[ca] = l_ca, len[ad] = l_ad, len[dc] = l_cd;
    // In the layout, c = (xc, yc) and d = (xd, yd) with yc > 0 > yd; the new triangles
    // (d, b, c) and (c, a, d) split the quad along cd.
    area[f1] = triangle_area(l_db, l_bc, l_cd);
    area[f2] = triangle_area(l_ca, l_ad, l_cd);
    auto link = [&](int x, int y) {
      twin[x] = y;
      if (y >= 0) twin[y] = x;
    };
    link(db, tw_db);
    link(bc, tw_bc);
    link(ca, tw_ca);
    link(ad, tw_ad);
    link(cd, dc);
    // The four outer edges may have stopped being Delaunay; the new diagonal is.
    for (int s : {db, bc, ca, ad}) push(s);
    ++out.flips;
  }
  out.lengths.resize(m, 3);
  for (int f = 0; f < m; ++f)
    for (int k = 0; k < 3; ++k) out.lengths(f, (k + 2) % 3) = len[3 * f + k];
  return out;
}

}  // namespace bsc

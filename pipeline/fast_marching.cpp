// Fast marching on triangle meshes (Kimmel & Sethian 1998).
//
// Every face corner C with its two other corners P, Q becomes an "update triangle": when P
// and Q are both frozen, C receives the value through PQ, provided the characteristic
// arrives through the edge PQ. The update is the point-source form (Novotni & Klein 2002:
// the virtual source at distances T_P, T_Q from P, Q), exact on flat regions, rather than
// the planar-front form, whose O(h) error near a point source spreads across the mesh. An obtuse
// corner breaks the monotone ordering this relies on, so it is split: the strip of faces beyond PQ
// is unfolded into C's plane until a vertex D lands in the section where both angles PCD and DCQ
// are acute, and (C; P, D), (C; D, Q) replace (C; P, Q). D is a real vertex; |CD| is its distance
// in the unfolding, the length of a straight path inside the strip.
#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>

#include "geodesics.h"
#include "topology.h"

namespace bsc {
namespace {

using Vec2 = Eigen::Vector2d;

// C at the origin of its plane, P and Q as 2D vectors, and the frame of the edge PQ.
struct UpdateTriangle {
  int target = 0;
  int p = 0, q = 0;
  double lp = 0, lq = 0;  // |CP|, |CQ|
  double length = 0;      // |PQ|
  double cx = 0, cy = 0;  // C in the frame of PQ: x along P->Q from P, y > 0 towards C
  bool planar = false;    // false: degenerate, edge updates only
  bool obtuse = false;    // an obtuse corner that could not be split (unfolding hit a boundary)
};

// The value at C from a point source S in C's plane at distance tp from P and tq from Q,
// on the far side of PQ (exact on a flat mesh for a point source, unlike a planar front,
// whose error near the source spreads), accepted only if the ray from S to C crosses PQ.
// Returns infinity when no such source exists.
double point_source_update(const UpdateTriangle& tri, double tp, double tq) {
  const double inf = std::numeric_limits<double>::infinity();
  const double L = tri.length;
  const double x = ((tp - tq) * (tp + tq) + L * L) / (2 * L);
  const double y2 = (tp - x) * (tp + x);
  if (!(y2 >= 0)) return inf;
  const double y = std::sqrt(y2);  // S = (x, -y) in the PQ frame
  // Where the segment S -> C crosses the line PQ (y = 0).
  const double lambda = y / (y + tri.cy);
  const double cross = x + lambda * (tri.cx - x);
  if (cross < 0 || cross > L) return inf;
  const double dx = tri.cx - x, dy = tri.cy + y;
  return std::sqrt(dx * dx + dy * dy);
}

// Most unfolding steps tried for one obtuse corner; beyond that the corner keeps its
// original (obtuse) triangle, guarded by the causality test.
constexpr int kMaxUnfoldSteps = 24;
// Stamp of a vertex frozen and then reopened in the current run (never a run number).
constexpr unsigned kReopened = ~0u;

UpdateTriangle make_triangle(int target, int p, int q, const Vec2& P, const Vec2& Q) {
  UpdateTriangle t;
  t.target = target;
  t.p = p;
  t.q = q;
  t.lp = P.norm();
  t.lq = Q.norm();
  const Vec2 e = Q - P;
  t.length = e.norm();
  if (t.length <= 0) return t;
  const Vec2 ex = e / t.length;
  t.cx = -P.dot(ex);
  t.cy = std::abs(-P.x() * ex.y() + P.y() * ex.x());  // |cross(ex, -P)|: height of C over PQ
  // A (nearly) collinear triangle has no interior for a ray to cross: edge updates only.
  t.planar = t.cy > 1e-9 * std::max(t.lp, t.lq);
  return t;
}

// The vertex of face f that is neither u nor v.
int third_vertex(const Faces& F, int f, int u, int v) {
  for (int k = 0; k < 3; ++k) {
    const int w = F(f, k);
    if (w != u && w != v) return w;
  }
  return -1;
}

}  // namespace

struct FastMarching::Impl {
  int n = 0;
  std::vector<UpdateTriangle> triangles;
  // Vertex -> update triangles in which it is P or Q (CSR).
  std::vector<int> offsets;
  std::vector<int> incident;
  int split_corners = 0;
  std::vector<double> longest_edge;  // per vertex: its longest incident edge

  struct Workspace {
    std::vector<double> value;
    std::vector<unsigned> seen;       // == run: value is set in this run
    std::vector<unsigned> frozen;     // == run: value is final in this run
    std::vector<unsigned> corrected;  // == run: lowered after being frozen in this run
    std::vector<int> origin;          // which source the current value comes from
    std::vector<std::pair<double, int>> heap;
    unsigned run = 0;
    void prepare(int n) {
      if (static_cast<int>(value.size()) != n) {
        value.assign(n, 0.0);
        seen.assign(n, 0);
        frozen.assign(n, 0);
        corrected.assign(n, 0);
        origin.assign(n, 0);
        run = 0;
      }
      if (++run == kReopened) {  // wrapped: clear the stamps once every 2^32 runs
        std::fill(seen.begin(), seen.end(), 0);
        std::fill(frozen.begin(), frozen.end(), 0);
        std::fill(corrected.begin(), corrected.end(), 0);
        run = 1;
      }
      heap.clear();
    }
  };
  mutable std::mutex workspace_mutex;
  mutable Workspace workspace;

  Impl(const Vertices& V, const Faces& F);
  int march(const std::vector<int>& sources, double max_distance, Workspace& w,
            Eigen::VectorXd& distance, bool lower_only, std::vector<int>* nearest, int label) const;
};

FastMarching::Impl::Impl(const Vertices& V, const Faces& F) : n(static_cast<int>(V.rows())) {
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (F(f, k) < 0 || F(f, k) >= n)
        throw std::invalid_argument("FastMarching: face index out of range");
  const VertexAdjacency vf = vertex_faces(n, F);
  // The face across edge (u, v) from face f, or -1 (boundary or non-manifold edge).
  auto across = [&](int f, int u, int v) {
    int other = -1, count = 0;
    for (int i = vf.offsets[u]; i < vf.offsets[u + 1]; ++i) {
      const int g = vf.neighbors[i];
      if (g == f) continue;
      if (F(g, 0) == v || F(g, 1) == v || F(g, 2) == v) {
        other = g;
        ++count;
      }
    }
    return count == 1 ? other : -1;
  };
  longest_edge.assign(n, 0.0);
  // Three corners per face, and at most one of them obtuse (split in two).
  triangles.reserve(static_cast<size_t>(F.rows()) * 4);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int c = F(f, k), p = F(f, (k + 1) % 3), q = F(f, (k + 2) % 3);
      const Eigen::Vector3d ep = V.row(p) - V.row(c), eq = V.row(q) - V.row(c);
      const double lp = ep.norm(), lq = eq.norm();
      longest_edge[c] = std::max(longest_edge[c], std::max(lp, lq));
      if (lp <= 0 || lq <= 0) continue;
      const double cos_c = std::clamp(ep.dot(eq) / (lp * lq), -1.0, 1.0);
      const Vec2 P(lp, 0.0), Q(lq * cos_c, lq * std::sqrt(std::max(0.0, 1 - cos_c * cos_c)));
      if (cos_c >= 0) {
        triangles.push_back(make_triangle(c, p, q, P, Q));
        continue;
      }
      // Obtuse at C: unfold the strip beyond PQ until a vertex falls in the acute section
      // {x : x.P > 0, x.Q > 0}. Invariant: edge (u, v) spans the section, u on P's side.
      int u = p, v = q, face = static_cast<int>(f);
      Vec2 U = P, W = Q;
      int found = -1;
      Vec2 D;
      for (int step = 0; step < kMaxUnfoldSteps; ++step) {
        const int g = across(face, u, v);
        if (g < 0) break;
        const int d = third_vertex(F, g, u, v);
        if (d < 0 || d == c) break;
        const double lud = (V.row(d) - V.row(u)).norm(), lvd = (V.row(d) - V.row(v)).norm();
        const Vec2 e = W - U;
        const double le = e.norm();
        if (le <= 0) break;
        const Vec2 ex = e / le;
        Vec2 ey(-ex.y(), ex.x());
        if (ey.dot(U) < 0) ey = -ey;  // away from C (the origin)
        const double x = (lud * lud - lvd * lvd + le * le) / (2 * le);
        const double y = std::sqrt(std::max(0.0, lud * lud - x * x));
        const Vec2 Dd = U + x * ex + y * ey;
        const double dp = Dd.dot(P), dq = Dd.dot(Q);
        if (dp > 0 && dq > 0) {
          found = d;
          D = Dd;
          break;
        }
        if (dq <= 0 && dp <= 0) break;
        if (dq <= 0) {  // d lies beyond the section on P's side: continue across (d, v)
          u = d;
          U = Dd;
        } else {
          v = d;
          W = Dd;
        }
        face = g;
      }
      if (found >= 0) {
        triangles.push_back(make_triangle(c, p, found, P, D));
        triangles.push_back(make_triangle(c, found, q, D, Q));
        ++split_corners;
      } else {
        triangles.push_back(make_triangle(c, p, q, P, Q));
        triangles.back().obtuse = true;
      }
    }
  }
  offsets.assign(n + 1, 0);
  for (const auto& t : triangles) {
    ++offsets[t.p + 1];
    ++offsets[t.q + 1];
  }
  for (int i = 0; i < n; ++i) offsets[i + 1] += offsets[i];
  incident.resize(offsets.back());
  std::vector<int> fill(offsets.begin(), offsets.end() - 1);
  for (int i = 0; i < static_cast<int>(triangles.size()); ++i) {
    incident[fill[triangles[i].p]++] = i;
    incident[fill[triangles[i].q]++] = i;
  }
}

int FastMarching::Impl::march(const std::vector<int>& sources, double max_distance, Workspace& w,
                              Eigen::VectorXd& distance, bool lower_only, std::vector<int>* nearest,
                              int label) const {
  w.prepare(n);
  const unsigned run = w.run;
  auto heap_less = [](const std::pair<double, int>& x, const std::pair<double, int>& y) {
    return x.first > y.first;
  };
  auto push = [&](double t, int v) {
    w.heap.emplace_back(t, v);
    std::push_heap(w.heap.begin(), w.heap.end(), heap_less);
  };
  for (size_t j = 0; j < sources.size(); ++j) {
    const int s = sources[j];
    if (lower_only && !(distance[s] > 0)) continue;
    w.value[s] = 0;
    w.seen[s] = run;
    w.origin[s] = static_cast<int>(j);
    push(0.0, s);
  }
  int lowered = 0;
  while (!w.heap.empty()) {
    std::pop_heap(w.heap.begin(), w.heap.end(), heap_less);
    const auto [t, v] = w.heap.back();
    w.heap.pop_back();
    if (w.frozen[v] == run || t > w.value[v]) continue;  // stale entry
    if (t > max_distance) break;
    // Lowering: the new front stops where the old distance is smaller, but only a band of
    // two edges beyond that, so that the vertices next to the bisector are still updated
    // through whole triangles of the new front rather than through its edges alone.
    if (lower_only && t >= distance[v] + 2 * longest_edge[v]) continue;
    const bool first_time = w.frozen[v] != kReopened;
    w.frozen[v] = run;
    if (t < distance[v]) {
      if (first_time) ++lowered;
      distance[v] = t;
      if (nearest) (*nearest)[v] = label;
    }
    // A corrected vertex passes its correction on to vertices frozen from its old value.
    const bool cascade = w.corrected[v] == run;
    for (int i = offsets[v]; i < offsets[v + 1]; ++i) {
      const UpdateTriangle& tri = triangles[incident[i]];
      const int c = tri.target;
      // Through an obtuse corner the front can reach C before Q: then C was frozen too early
      // and is reopened if the late update lowers it (label correcting, only at the few
      // corners unfolding could not split, and downstream of a correction).
      if (w.frozen[c] == run && !tri.obtuse && !cascade) continue;
      const bool v_is_p = tri.p == v;
      const int other = v_is_p ? tri.q : tri.p;
      double candidate = t + (v_is_p ? tri.lp : tri.lq);
      // Two fronts meeting in a triangle do not form one point source: edge updates only.
      if (tri.planar && w.frozen[other] == run && w.origin[other] == w.origin[v]) {
        const double tp = v_is_p ? t : w.value[other];
        const double tq = v_is_p ? w.value[other] : t;
        candidate = std::min(candidate, point_source_update(tri, tp, tq));
      }
      if (w.frozen[c] == run) {
        if (candidate < w.value[c] * (1 - 1e-12)) {
          w.frozen[c] = kReopened;
          w.corrected[c] = run;
          w.value[c] = candidate;
          w.origin[c] = w.origin[v];
          push(candidate, c);
        }
        continue;
      }
      if (w.seen[c] != run || candidate < w.value[c]) {
        w.seen[c] = run;
        w.value[c] = candidate;
        w.origin[c] = w.origin[v];
        push(candidate, c);
      }
    }
  }
  return lowered;
}

FastMarching::FastMarching(const Vertices& V, const Faces& F)
    : impl_(std::make_unique<Impl>(V, F)) {}
FastMarching::~FastMarching() = default;
FastMarching::FastMarching(FastMarching&&) noexcept = default;
FastMarching& FastMarching::operator=(FastMarching&&) noexcept = default;

int FastMarching::num_vertices() const { return impl_->n; }
int FastMarching::num_split_obtuse_corners() const { return impl_->split_corners; }

Eigen::VectorXd FastMarching::distance(const std::vector<int>& sources, double max_distance) const {
  check_sources(sources, impl_->n);
  Eigen::VectorXd d = Eigen::VectorXd::Constant(impl_->n, std::numeric_limits<double>::infinity());
  std::unique_lock lock(impl_->workspace_mutex, std::try_to_lock);
  if (lock.owns_lock()) {
    impl_->march(sources, max_distance, impl_->workspace, d, false, nullptr, -1);
  } else {
    Impl::Workspace local;
    impl_->march(sources, max_distance, local, d, false, nullptr, -1);
  }
  return d;
}

int FastMarching::lower_distance(const std::vector<int>& sources, Eigen::VectorXd& distance,
                                 std::vector<int>* nearest, int label) const {
  check_sources(sources, impl_->n);
  if (distance.size() != impl_->n)
    throw std::invalid_argument("FastMarching::lower_distance: size mismatch");
  if (nearest && static_cast<int>(nearest->size()) != impl_->n)
    throw std::invalid_argument("FastMarching::lower_distance: label size mismatch");
  const double inf = std::numeric_limits<double>::infinity();
  std::unique_lock lock(impl_->workspace_mutex, std::try_to_lock);
  if (lock.owns_lock())
    return impl_->march(sources, inf, impl_->workspace, distance, true, nearest, label);
  Impl::Workspace local;
  return impl_->march(sources, inf, local, distance, true, nearest, label);
}

Eigen::VectorXd fast_marching_distance(const Vertices& V, const Faces& F,
                                       const std::vector<int>& sources) {
  return FastMarching(V, F).distance(sources);
}

}  // namespace bsc

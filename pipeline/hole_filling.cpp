#include "hole_filling.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "topology.h"

namespace bsc {
namespace {

// Boundary loops as vertex cycles in the faces' direction (each face traverses its
// boundary edge a -> b; the cap must traverse it b -> a). A rim vertex with more than one
// outgoing boundary edge (two holes touching, a bow-tie) makes its loop ambiguous: such
// loops are reported as empty.
std::vector<std::vector<int>> boundary_loops(const Faces& F, int num_vertices) {
  std::vector<int> next(num_vertices, -1);
  std::vector<char> ambiguous(num_vertices, 0);
  for (const auto& e : edge_uses(F)) {
    if (e.faces != 1) continue;
    const int from = e.forward ? e.a : e.b, to = e.forward ? e.b : e.a;
    if (next[from] >= 0) ambiguous[from] = 1;
    next[from] = to;
  }
  std::vector<std::vector<int>> loops;
  std::vector<char> visited(num_vertices, 0);
  for (int start = 0; start < num_vertices; ++start) {
    if (next[start] < 0 || visited[start]) continue;
    std::vector<int> loop;
    bool ok = true;
    int v = start;
    while (!visited[v]) {
      visited[v] = 1;
      ok = ok && !ambiguous[v];
      loop.push_back(v);
      v = next[v];
      if (v < 0) {
        ok = false;
        break;
      }
    }
    if (v != start) ok = false;  // ran into another loop's vertex or an open chain
    loops.push_back(ok && loop.size() >= 3 ? std::move(loop) : std::vector<int>());
  }
  return loops;
}

}  // namespace

FilledMesh fill_holes(const Mesh& mesh, const HoleFillingOptions& options) {
  FilledMesh out;
  out.mesh = mesh;
  out.original_vertices = mesh.num_vertices();
  if (mesh.is_point_set()) return out;
  const auto loops = boundary_loops(mesh.F, mesh.num_vertices());
  std::vector<Eigen::RowVector3d> points;
  std::vector<Eigen::RowVector3i> faces;
  // Each cap vertex's neighbours, for the smoothing (rim vertices stay).
  std::unordered_map<int, std::vector<int>> cap_neighbours;
  int next_vertex = mesh.num_vertices();
  for (const auto& loop : loops) {
    const int m = static_cast<int>(loop.size());
    if (m == 0 || m > options.max_rim_share * mesh.num_vertices()) {
      ++out.holes_left;
      continue;
    }
    // The rim parametrised by arc length (0 at loop[0], 1 all the way round).
    std::vector<double> at(m + 1, 0.0);
    Eigen::RowVector3d centroid = Eigen::RowVector3d::Zero();
    for (int i = 0; i < m; ++i) {
      centroid += mesh.V.row(loop[i]);
      at[i + 1] = at[i] + (mesh.V.row(loop[(i + 1) % m]) - mesh.V.row(loop[i])).norm();
    }
    centroid /= m;
    const double rim_length = at[m];
    if (!(rim_length > 0)) {
      ++out.holes_left;
      continue;
    }
    for (double& u : at) u /= rim_length;
    auto rim_point = [&](double u) {  // the rim at parameter u in [0, 1)
      const int i = static_cast<int>(std::upper_bound(at.begin(), at.end(), u) - at.begin()) - 1;
      const int k = std::clamp(i, 0, m - 1);
      const double span = at[k + 1] - at[k], t = span > 0 ? (u - at[k]) / span : 0.0;
      return Eigen::RowVector3d((1 - t) * mesh.V.row(loop[k]) + t * mesh.V.row(loop[(k + 1) % m]));
    };
    double radius = 0;
    for (int v : loop) radius += (mesh.V.row(v) - centroid).norm();
    radius /= m;
    const double edge = rim_length / m;
    // Rings about an edge length apart, each with as many vertices as its length takes at
    // the rim's spacing, so the cap is about as dense as the mesh around it.
    const int rings = std::clamp(static_cast<int>(std::lround(radius / edge)) - 1, 0, 32);
    std::vector<int> previous(loop.begin(), loop.end());
    std::vector<double> previous_at(at.begin(), at.end() - 1);
    auto link = [&](int a, int b) {
      if (a >= mesh.num_vertices()) cap_neighbours[a].push_back(b);
      if (b >= mesh.num_vertices()) cap_neighbours[b].push_back(a);
    };
    auto triangle = [&](int a, int b, int c) {
      faces.emplace_back(a, b, c);
      link(a, b);
      link(b, c);
      link(c, a);
    };
    // Triangles between two closed rings (parameters increasing from about 0), oriented as
    // the cap: each rim edge a -> b is traversed b -> a.
    auto zip = [&](const std::vector<int>& outer, const std::vector<double>& outer_at,
                   const std::vector<int>& inner, const std::vector<double>& inner_at) {
      const int a = static_cast<int>(outer.size()), b = static_cast<int>(inner.size());
      int i = 0, j = 0;
      while (i < a || j < b) {
        const double next_outer = i < a ? (i + 1 < a ? outer_at[i + 1] : 1.0 + outer_at[0]) : 2.0;
        const double next_inner = j < b ? (j + 1 < b ? inner_at[j + 1] : 1.0 + inner_at[0]) : 2.0;
        if (next_outer <= next_inner) {
          triangle(outer[(i + 1) % a], outer[i % a], inner[j % b]);
          ++i;
        } else {
          triangle(outer[i % a], inner[j % b], inner[(j + 1) % b]);
          ++j;
        }
      }
    };
    for (int k = 1; k <= rings; ++k) {
      const double s = static_cast<double>(k) / (rings + 1);
      const int count = std::max(3, static_cast<int>(std::lround(m * (1 - s))));
      std::vector<int> ring(count);
      std::vector<double> ring_at(count);
      for (int j = 0; j < count; ++j) {
        ring_at[j] = static_cast<double>(j) / count;
        ring[j] = next_vertex++;
        points.push_back((1 - s) * rim_point(ring_at[j]) + s * centroid);
      }
      zip(previous, previous_at, ring, ring_at);
      previous = std::move(ring);
      previous_at = std::move(ring_at);
    }
    const int centre = next_vertex++;
    points.push_back(centroid);
    const int last = static_cast<int>(previous.size());
    for (int i = 0; i < last; ++i) triangle(previous[(i + 1) % last], previous[i], centre);
    ++out.holes_filled;
  }
  if (points.empty()) return out;
  Vertices V(next_vertex, 3);
  V.topRows(mesh.num_vertices()) = mesh.V;
  for (size_t p = 0; p < points.size(); ++p) V.row(mesh.num_vertices() + p) = points[p];
  // Umbrella smoothing of the cap vertices with the rim held: the cone of straight rings
  // relaxes towards an even, membrane-like patch.
  for (int step = 0; step < options.smoothing_steps; ++step) {
    Vertices moved = V;
    for (const auto& [v, around] : cap_neighbours) {
      Eigen::RowVector3d mean = Eigen::RowVector3d::Zero();
      for (int u : around) mean += V.row(u);
      moved.row(v) = mean / static_cast<double>(around.size());
    }
    V = std::move(moved);
  }
  Faces F(mesh.num_faces() + static_cast<int>(faces.size()), 3);
  F.topRows(mesh.num_faces()) = mesh.F;
  for (size_t f = 0; f < faces.size(); ++f) F.row(mesh.num_faces() + f) = faces[f];
  out.mesh.V = std::move(V);
  out.mesh.F = std::move(F);
  return out;
}

FilledMesh fill_holes_if(bool cap, const Mesh& mesh, const HoleFillingOptions& options) {
  return cap ? fill_holes(mesh, options) : FilledMesh{mesh, mesh.num_vertices(), 0, 0};
}

}  // namespace bsc

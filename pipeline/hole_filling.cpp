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
    Eigen::RowVector3d centroid = Eigen::RowVector3d::Zero();
    double rim_length = 0;
    for (int i = 0; i < m; ++i) {
      centroid += mesh.V.row(loop[i]);
      rim_length += (mesh.V.row(loop[(i + 1) % m]) - mesh.V.row(loop[i])).norm();
    }
    centroid /= m;
    double radius = 0;
    for (int v : loop) radius += (mesh.V.row(v) - centroid).norm();
    radius /= m;
    const double edge = rim_length / m;
    // Rings at about the rim's edge length apart; each keeps the rim's vertex count.
    const int rings =
        edge > 0 ? std::clamp(static_cast<int>(std::lround(radius / edge)) - 1, 0, 32) : 0;
    std::vector<int> previous(loop.begin(), loop.end());
    auto link = [&](int a, int b) {
      if (a >= mesh.num_vertices()) cap_neighbours[a].push_back(b);
      if (b >= mesh.num_vertices()) cap_neighbours[b].push_back(a);
    };
    for (int k = 1; k <= rings; ++k) {
      const double s = static_cast<double>(k) / (rings + 1);
      std::vector<int> ring(m);
      for (int i = 0; i < m; ++i) {
        ring[i] = next_vertex++;
        points.push_back((1 - s) * mesh.V.row(loop[i]) + s * centroid);
      }
      for (int i = 0; i < m; ++i) {
        const int j = (i + 1) % m;
        faces.emplace_back(previous[j], previous[i], ring[i]);
        faces.emplace_back(previous[j], ring[i], ring[j]);
        link(previous[i], ring[i]);
        link(previous[j], ring[i]);
        link(ring[i], ring[j]);
      }
      previous = std::move(ring);
    }
    const int centre = next_vertex++;
    points.push_back(centroid);
    for (int i = 0; i < m; ++i) {
      faces.emplace_back(previous[(i + 1) % m], previous[i], centre);
      link(previous[i], centre);
    }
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

}  // namespace bsc

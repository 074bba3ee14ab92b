// Source checks, Dijkstra on the edge graph and the method dispatch; fast marching and the
// heat method live in fast_marching.cpp and heat_method.cpp.
#include "geodesics.h"

#include <algorithm>
#include <queue>
#include <stdexcept>
#include <string>

#include "topology.h"

namespace bsc {

void check_sources(const std::vector<int>& sources, int num_vertices) {
  if (sources.empty()) throw std::invalid_argument("geodesic distance: no source vertex given");
  for (int s : sources)
    if (s < 0 || s >= num_vertices)
      throw std::invalid_argument("geodesic distance: source vertex " + std::to_string(s) +
                                  " is out of range (the mesh has " + std::to_string(num_vertices) +
                                  " vertices)");
}

Eigen::VectorXd edge_graph_distance(const Vertices& V, const Faces& F,
                                    const std::vector<int>& sources) {
  const int n = static_cast<int>(V.rows());
  check_sources(sources, n);
  const VertexAdjacency adj = vertex_adjacency(n, F);
  Eigen::VectorXd d = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::infinity());
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap;
  for (int s : sources) {
    d[s] = 0;
    heap.emplace(0.0, s);
  }
  while (!heap.empty()) {
    const auto [t, v] = heap.top();
    heap.pop();
    if (t > d[v]) continue;
    for (int i = adj.offsets[v]; i < adj.offsets[v + 1]; ++i) {
      const int w = adj.neighbors[i];
      const double c = t + (V.row(w) - V.row(v)).norm();
      if (c < d[w]) {
        d[w] = c;
        heap.emplace(c, w);
      }
    }
  }
  return d;
}

Eigen::VectorXd geodesic_distance(const Vertices& V, const Faces& F,
                                  const std::vector<int>& sources, GeodesicMethod method) {
  switch (method) {
    case GeodesicMethod::FastMarching:
      return fast_marching_distance(V, F, sources);
    case GeodesicMethod::Heat:
      return heat_distance(V, F, sources);
  }
  throw std::invalid_argument("geodesic_distance: unknown method");
}

}  // namespace bsc

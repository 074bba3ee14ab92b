#include "topology.h"

#include <algorithm>
#include <numeric>

namespace bsc {

DisjointSets::DisjointSets(int n) : parent_(n), size_(n, 1) {
  std::iota(parent_.begin(), parent_.end(), 0);
}

int DisjointSets::find(int x) {
  while (parent_[x] != x) {
    parent_[x] = parent_[parent_[x]];
    x = parent_[x];
  }
  return x;
}

bool DisjointSets::unite(int a, int b) {
  a = find(a);
  b = find(b);
  if (a == b) return false;
  if (size_[a] < size_[b]) std::swap(a, b);
  parent_[b] = a;
  size_[a] += size_[b];
  return true;
}

std::vector<EdgeUse> edge_uses(const Faces& F) {
  // Bucket half-edges by their smaller endpoint (counting sort), then sort each small
  // bucket by the other endpoint: linear in the face count, unlike a global sort.
  struct HalfEdge {
    int b, face;
    bool forward;
  };
  const int m = static_cast<int>(F.rows());
  int n = 0;
  for (int f = 0; f < m; ++f) n = std::max(n, F.row(f).maxCoeff() + 1);
  std::vector<int> offsets(n + 1, 0);
  for (int f = 0; f < m; ++f)
    for (int k = 0; k < 3; ++k) ++offsets[std::min(F(f, k), F(f, (k + 1) % 3)) + 1];
  std::partial_sum(offsets.begin(), offsets.end(), offsets.begin());
  std::vector<HalfEdge> halves(offsets.back());
  std::vector<int> fill(offsets.begin(), offsets.end() - 1);
  for (int f = 0; f < m; ++f) {
    for (int k = 0; k < 3; ++k) {
      const int u = F(f, k), v = F(f, (k + 1) % 3);
      halves[fill[std::min(u, v)]++] = {std::max(u, v), f, u < v};
    }
  }
  std::vector<EdgeUse> edges;
  edges.reserve(halves.size() / 2 + 1);
  for (int a = 0; a < n; ++a) {
    const auto begin = halves.begin() + offsets[a], end = halves.begin() + offsets[a + 1];
    std::sort(begin, end, [](const HalfEdge& x, const HalfEdge& y) { return x.b < y.b; });
    for (auto it = begin; it != end;) {
      EdgeUse e;
      e.a = a;
      e.b = it->b;
      for (; it != end && it->b == e.b; ++it) {
        ++e.faces;
        e.forward += it->forward ? 1 : 0;
        if (e.first_face < 0)
          e.first_face = it->face;
        else if (e.second_face < 0)
          e.second_face = it->face;
      }
      edges.push_back(e);
    }
  }
  return edges;
}

Eigen::Matrix<int, Eigen::Dynamic, 2> unique_edges(const Faces& F) {
  const auto uses = edge_uses(F);
  Eigen::Matrix<int, Eigen::Dynamic, 2> E(uses.size(), 2);
  for (size_t i = 0; i < uses.size(); ++i) E.row(i) << uses[i].a, uses[i].b;
  return E;
}

VertexAdjacency vertex_adjacency(int num_vertices, const Faces& F) {
  VertexAdjacency adj;
  const auto E = unique_edges(F);
  adj.offsets.assign(num_vertices + 1, 0);
  for (int e = 0; e < E.rows(); ++e) {
    ++adj.offsets[E(e, 0) + 1];
    ++adj.offsets[E(e, 1) + 1];
  }
  std::partial_sum(adj.offsets.begin(), adj.offsets.end(), adj.offsets.begin());
  adj.neighbors.resize(adj.offsets.back());
  std::vector<int> fill(adj.offsets.begin(), adj.offsets.end() - 1);
  for (int e = 0; e < E.rows(); ++e) {
    adj.neighbors[fill[E(e, 0)]++] = E(e, 1);
    adj.neighbors[fill[E(e, 1)]++] = E(e, 0);
  }
  return adj;
}

VertexAdjacency vertex_faces(int num_vertices, const Faces& F) {
  VertexAdjacency adj;
  adj.offsets.assign(num_vertices + 1, 0);
  for (int f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) ++adj.offsets[F(f, k) + 1];
  std::partial_sum(adj.offsets.begin(), adj.offsets.end(), adj.offsets.begin());
  adj.neighbors.resize(adj.offsets.back());
  std::vector<int> fill(adj.offsets.begin(), adj.offsets.end() - 1);
  for (int f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) adj.neighbors[fill[F(f, k)]++] = f;
  return adj;
}

int connected_components(int num_vertices, const Faces& F, std::vector<int>& label) {
  DisjointSets sets(num_vertices);
  for (int f = 0; f < F.rows(); ++f) {
    sets.unite(F(f, 0), F(f, 1));
    sets.unite(F(f, 0), F(f, 2));
  }
  label.assign(num_vertices, -1);
  std::vector<int> root_label(num_vertices, -1);
  int count = 0;
  for (int v = 0; v < num_vertices; ++v) {
    const int r = sets.find(v);
    if (root_label[r] < 0) root_label[r] = count++;
    label[v] = root_label[r];
  }
  return count;
}

std::pair<int, double> descend_to_nearest(const Vertices& points,
                                          const Eigen::Matrix<double, Eigen::Dynamic, 3>& normals,
                                          const VertexAdjacency& adjacency, int start,
                                          const Eigen::Vector3d& x, const Eigen::Vector3d& normal,
                                          double min_dot) {
  int j = start;
  double best = (points.row(j) - x.transpose()).squaredNorm();
  for (bool moved = true; moved;) {
    moved = false;
    const int from = j;
    for (int e = adjacency.offsets[from]; e < adjacency.offsets[from + 1]; ++e) {
      const int k = adjacency.neighbors[e];
      const double dk = (points.row(k) - x.transpose()).squaredNorm();
      if (dk < best && normals.row(k).dot(normal.transpose()) >= min_dot) {
        best = dk;
        j = k;
        moved = true;
      }
    }
  }
  return {j, best};
}

}  // namespace bsc

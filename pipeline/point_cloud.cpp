#include "point_cloud.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <queue>
#include <stdexcept>

#include "kdtree.h"
#include "topology.h"

namespace bsc {

int neighborhood_size(int num_points, const PointCloudOptions& options) {
  if (options.min_neighbors < 1 || options.max_neighbors < options.min_neighbors ||
      !(options.size >= 0))
    throw std::invalid_argument("point cloud: neighbourhood bounds must satisfy 1 <= min <= max");
  const int k = static_cast<int>(std::lround(options.size * num_points));
  return std::clamp(k, options.min_neighbors, options.max_neighbors);
}

NearestNeighbors nearest_neighbors(const Vertices& P, int k) {
  const int n = static_cast<int>(P.rows());
  NearestNeighbors out;
  out.k = std::max(0, std::min(k, n - 1));
  if (out.k == 0) return out;
  const KdTree tree{Eigen::MatrixXd(P)};
  out.index.resize(static_cast<size_t>(n) * out.k);
  std::vector<int> idx;
  std::vector<double> d2;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d q = P.row(i).transpose();
    tree.nearest(q.data(), out.k + 1, idx, d2);
    // The point itself is normally first; with coincident points it may come later.
    auto self = std::find(idx.begin(), idx.end(), i);
    if (self != idx.end())
      idx.erase(self);
    else
      idx.pop_back();
    std::copy(idx.begin(), idx.begin() + out.k, out.index.begin() + static_cast<size_t>(i) * out.k);
  }
  return out;
}

Normals pca_normals(const Vertices& P, const NearestNeighbors& knn) {
  const int n = static_cast<int>(P.rows());
  Normals N = Normals::Zero(n, 3);
  for (int i = 0; i < n && knn.k > 0; ++i) {
    const int* nb = knn.of(i);
    Eigen::Vector3d mean = P.row(i).transpose();
    for (int a = 0; a < knn.k; ++a) mean += P.row(nb[a]).transpose();
    mean /= knn.k + 1;
    Eigen::Matrix3d C = (P.row(i).transpose() - mean) * (P.row(i).transpose() - mean).transpose();
    for (int a = 0; a < knn.k; ++a) {
      const Eigen::Vector3d d = P.row(nb[a]).transpose() - mean;
      C += d * d.transpose();
    }
    if (!(C.trace() > 0)) continue;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(C);
    N.row(i) = eig.eigenvectors().col(0).normalized().transpose();  // least variance
  }
  return N;
}

void tangent_frame(const Eigen::Vector3d& n, Eigen::Vector3d& u, Eigen::Vector3d& v) {
  Eigen::Index axis;
  n.cwiseAbs().minCoeff(&axis);
  u = Eigen::Vector3d::Unit(axis).cross(n).normalized();
  v = n.cross(u);
}

double outward_fraction(const Vertices& P, const Normals& N) {
  if (P.rows() == 0) return 0;
  const Eigen::RowVector3d c = P.colwise().mean();
  int out = 0;
  for (Eigen::Index i = 0; i < P.rows(); ++i) out += (P.row(i) - c).dot(N.row(i)) > 0;
  return static_cast<double>(out) / P.rows();
}

namespace {

// The kNN graph made symmetric (i ~ j when either lists the other), as adjacency lists.
VertexAdjacency symmetric_knn_graph(const NearestNeighbors& knn) {
  const int n = knn.num_points();
  std::vector<std::vector<int>> lists(n);
  for (int i = 0; i < n; ++i)
    for (int a = 0; a < knn.k; ++a) {
      const int j = knn.of(i)[a];
      lists[i].push_back(j);
      lists[j].push_back(i);
    }
  VertexAdjacency g;
  g.offsets.assign(n + 1, 0);
  for (int i = 0; i < n; ++i) {
    std::sort(lists[i].begin(), lists[i].end());
    lists[i].erase(std::unique(lists[i].begin(), lists[i].end()), lists[i].end());
    g.offsets[i + 1] = g.offsets[i] + static_cast<int>(lists[i].size());
  }
  g.neighbors.reserve(g.offsets[n]);
  for (auto& l : lists) g.neighbors.insert(g.neighbors.end(), l.begin(), l.end());
  return g;
}

void orient_along_spanning_tree(const Vertices& P, const NearestNeighbors& knn, Normals& N) {
  const int n = static_cast<int>(P.rows());
  const VertexAdjacency g = symmetric_knn_graph(knn);
  DisjointSets sets(n);
  for (int i = 0; i < n; ++i)
    for (int e = g.offsets[i]; e < g.offsets[i + 1]; ++e) sets.unite(i, g.neighbors[e]);
  // Per piece: centroid, then its farthest point as the seed.
  std::vector<Eigen::Vector3d> centroid(n, Eigen::Vector3d::Zero());
  std::vector<int> count(n, 0), seed(n, -1);
  for (int i = 0; i < n; ++i) {
    centroid[sets.find(i)] += P.row(i).transpose();
    ++count[sets.find(i)];
  }
  std::vector<double> farthest(n, -1.0);
  for (int i = 0; i < n; ++i) {
    const int r = sets.find(i);
    const double d = (P.row(i).transpose() - centroid[r] / count[r]).squaredNorm();
    if (d > farthest[r]) farthest[r] = d, seed[r] = i;
  }
  // Prim's algorithm from each seed; a point is oriented when it leaves the queue, from the
  // tree neighbour that offered it the cheapest edge.
  std::vector<char> done(n, 0);
  using Entry = std::pair<double, std::pair<int, int>>;  // cost, (point, parent)
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
  for (int r = 0; r < n; ++r) {
    if (seed[r] < 0) continue;
    const int s = seed[r];
    if ((P.row(s).transpose() - centroid[r] / count[r]).dot(N.row(s).transpose()) < 0)
      N.row(s) *= -1;
    queue.push({0.0, {s, -1}});
    while (!queue.empty()) {
      const auto [cost, edge] = queue.top();
      queue.pop();
      const auto [v, parent] = edge;
      if (done[v]) continue;
      done[v] = 1;
      if (parent >= 0 && N.row(v).dot(N.row(parent)) < 0) N.row(v) *= -1;
      for (int e = g.offsets[v]; e < g.offsets[v + 1]; ++e) {
        const int u = g.neighbors[e];
        if (!done[u]) queue.push({1.0 - std::abs(N.row(u).dot(N.row(v))), {u, v}});
      }
    }
  }
}

// A spanning tree attaches some points through one bad edge (a sharp crease, a fingertip
// whose PCA plane is poor): each then disagrees with its whole neighbourhood. Flip every
// point whose neighbours near its tangent plane (not the far side of a thin part, which
// legitimately faces the other way) mostly point the other way; a few passes.
void flip_against_neighbourhood(const Vertices& P, const NearestNeighbors& knn, Normals& N) {
  const int n = static_cast<int>(P.rows());
  const double max_slope = 1.0;  // 45 degrees, as the one-rings use
  for (int pass = 0; pass < 3; ++pass) {
    std::vector<int> flip;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d ni = N.row(i).transpose(), c = P.row(i).transpose();
      double vote = 0;
      for (int a = 0; a < knn.k; ++a) {
        const int j = knn.of(i)[a];
        const Eigen::Vector3d d = P.row(j).transpose() - c;
        const double h = d.dot(ni);
        if (std::abs(h) > max_slope * std::sqrt(std::max(0.0, d.squaredNorm() - h * h))) continue;
        vote += ni.dot(N.row(j).transpose());
      }
      if (vote < 0) flip.push_back(i);
    }
    if (flip.empty()) break;
    for (int i : flip) N.row(i) *= -1;
  }
}

}  // namespace

void orient_normals(const Vertices& P, const NearestNeighbors& knn, Normals& N,
                    NormalOrientation orientation) {
  if (P.rows() == 0) return;
  if (orientation == NormalOrientation::SpanningTree && knn.k > 0) {
    orient_along_spanning_tree(P, knn, N);
    flip_against_neighbourhood(P, knn, N);
  } else {
    const Eigen::RowVector3d c = P.colwise().mean();
    for (Eigen::Index i = 0; i < P.rows(); ++i)
      if ((P.row(i) - c).dot(N.row(i)) < 0) N.row(i) *= -1;
  }
  if (outward_fraction(P, N) < 0.5) N *= -1;
}

PointCloud point_cloud(const Vertices& P, const PointCloudOptions& options) {
  if (P.rows() < 4) throw std::invalid_argument("point cloud: needs at least 4 points");
  if (!P.allFinite()) throw std::invalid_argument("point cloud: non-finite coordinates");
  PointCloud pc;
  pc.options = options;
  pc.P = P;
  pc.knn = nearest_neighbors(P, neighborhood_size(static_cast<int>(P.rows()), options));
  pc.normals = pca_normals(P, pc.knn);
  orient_normals(P, pc.knn, pc.normals, options.orientation);
  return pc;
}

}  // namespace bsc

#include "curve_skeleton.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cstdint>
#include <limits>
#include <queue>

#include "topology.h"

namespace bsc {
namespace {

using Quadric = Eigen::Matrix4d;

// K^T K for the line through p with unit direction a: p'^T (K^T K) p' is the squared
// distance of p' (homogeneous) to the line (Au et al. eq. 6).
Quadric line_quadric(const Eigen::Vector3d& p, const Eigen::Vector3d& a) {
  Eigen::Matrix<double, 3, 4> K;
  const Eigen::Vector3d b = a.cross(p);
  K << 0, -a.z(), a.y(), -b.x(),  //
      a.z(), 0, -a.x(), -b.y(),   //
      -a.y(), a.x(), 0, -b.z();
  return K.transpose() * K;
}

class Surgery {
 public:
  Surgery(const Vertices& V, const Faces& F, const CurveSkeletonOptions& options)
      : options_(options), n_(static_cast<int>(V.rows())) {
    p_.resize(n_);
    for (int i = 0; i < n_; ++i) p_[i] = V.row(i).transpose();
    Q_.assign(n_, Quadric::Zero());
    neighbors_.resize(n_);
    vertex_faces_.resize(n_);
    ring_.assign(n_, 0.0);
    version_.assign(n_, 0);
    alive_.assign(n_, 1);
    into_.assign(n_, -1);
    faces_.resize(F.rows());
    face_alive_.assign(F.rows(), 1);
    alive_faces_ = static_cast<int>(F.rows());
    for (const auto& e : edge_uses(F)) {
      neighbors_[e.a].push_back({e.b, e.faces});
      neighbors_[e.b].push_back({e.a, e.faces});
      const Eigen::Vector3d d = p_[e.b] - p_[e.a];
      const double len = d.norm();
      if (len > 0) {
        const Quadric q = line_quadric(p_[e.a], d / len);
        Q_[e.a] += q;
        Q_[e.b] += q;
      }
    }
    for (int f = 0; f < F.rows(); ++f) {
      faces_[f] = {F(f, 0), F(f, 1), F(f, 2)};
      for (int k = 0; k < 3; ++k) vertex_faces_[F(f, k)].push_back(f);
    }
    for (int i = 0; i < n_; ++i) update_ring(i);
  }

  void run(const CancelToken* cancel) {
    std::vector<Entry> storage;
    storage.reserve(static_cast<size_t>(n_) * 4);
    queue_ = Queue(std::greater<Entry>(), std::move(storage));
    for (int i = 0; i < n_; ++i) push_best(i);
    long collapses = 0;
    while (alive_faces_ > 0 && !queue_.empty()) {
      const Entry e = queue_.top();
      queue_.pop();
      // Stale unless nothing the cost depends on has changed since it was queued.
      if (!alive_[e.from] || version_[e.from] != e.from_version) continue;
      collapse(e.from, e.to);
      if (cancel && (++collapses & 1023) == 0) cancel->throw_if_cancelled();
    }
  }

  CurveSkeleton result() const {
    CurveSkeleton s;
    std::vector<int> index(n_, -1);
    for (int i = 0; i < n_; ++i)
      if (alive_[i]) {
        index[i] = static_cast<int>(s.node_vertex.size());
        s.node_vertex.push_back(i);
      }
    const int m = static_cast<int>(s.node_vertex.size());
    s.contracted.resize(m, 3);
    for (int k = 0; k < m; ++k) s.contracted.row(k) = p_[s.node_vertex[k]].transpose();
    s.nodes = s.contracted;
    for (int k = 0; k < m; ++k)
      for (const Adjacent& a : neighbors_[s.node_vertex[k]])
        if (alive_[a.v] && index[a.v] > k) s.edges.push_back({k, index[a.v]});
    std::sort(s.edges.begin(), s.edges.end());
    s.vertex_node.resize(n_);
    for (int i = 0; i < n_; ++i) {
      int r = i;
      while (into_[r] >= 0) r = into_[r];
      s.vertex_node[i] = index[r];
    }
    return s;
  }

 private:
  // The cheapest collapse out of one vertex. A vertex has one live entry at a time: its
  // version bumps whenever anything its collapse costs depend on changes (its ring, its
  // quadric, or the quadric of a neighbour), which makes older entries stale.
  struct Entry {
    double cost;
    int from, to;
    int from_version;
    bool operator>(const Entry& o) const { return cost > o.cost; }
  };
  using Queue = std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>>;
  // A neighbour and how many live faces the edge to it carries.
  struct Adjacent {
    int v;
    int faces;
  };

  Adjacent* find(int a, int b) {
    for (Adjacent& x : neighbors_[a])
      if (x.v == b) return &x;
    return nullptr;
  }
  bool has_face(int a, int b) const {
    for (const Adjacent& x : neighbors_[a])
      if (x.v == b) return x.faces > 0;
    return false;
  }
  void add_edge_faces(const std::array<int, 3>& f, int delta) {
    for (int k = 0; k < 3; ++k) {
      const int a = f[k], b = f[(k + 1) % 3];
      find(a, b)->faces += delta;
      find(b, a)->faces += delta;
    }
  }

  void update_ring(int i) {
    double ring = 0;
    for (const Adjacent& x : neighbors_[i]) ring += (p_[i] - p_[x.v]).norm();
    ring_[i] = ring;
  }

  double cost(int i, int j) const {
    Eigen::Vector4d pj;
    pj << p_[j], 1.0;
    const double shape = pj.dot((Q_[i] + Q_[j]) * pj);
    const double sampling = (p_[i] - p_[j]).norm() * ring_[i];
    return options_.shape_weight * std::max(shape, 0.0) + options_.sampling_weight * sampling;
  }

  // Queues the cheapest collapsible halfedge out of i (an edge is collapsible while it
  // has a face): one entry per vertex keeps the heap small.
  void push_best(int i) {
    double best = std::numeric_limits<double>::infinity();
    int to = -1;
    for (const Adjacent& x : neighbors_[i])
      if (x.faces > 0) {
        const double c = cost(i, x.v);
        if (c < best) best = c, to = x.v;
      }
    if (to >= 0) queue_.push({best, i, to, version_[i]});
  }

  static bool same_face(const std::array<int, 3>& a, const std::array<int, 3>& b) {
    auto x = a, y = b;
    std::sort(x.begin(), x.end());
    std::sort(y.begin(), y.end());
    return x == y;
  }

  void kill_face(int f) {
    face_alive_[f] = 0;
    --alive_faces_;
    add_edge_faces(faces_[f], -1);
  }

  // Halfedge collapse: i disappears into j, j keeps its position.
  void collapse(int i, int j) {
    // j inherits i's neighbours (edges first, so that re-pointed faces find them).
    for (const Adjacent& x : neighbors_[i]) {
      if (x.v == j || find(j, x.v)) continue;
      neighbors_[j].push_back({x.v, 0});
      neighbors_[x.v].push_back({j, 0});
    }
    for (int f : vertex_faces_[i]) {
      if (!face_alive_[f]) continue;
      auto& face = faces_[f];
      if (face[0] == j || face[1] == j || face[2] == j) {
        kill_face(f);
        continue;
      }
      add_edge_faces(face, -1);
      for (int& v : face)
        if (v == i) v = j;
      add_edge_faces(face, +1);
      bool duplicate = false;
      for (int g : vertex_faces_[j])
        if (face_alive_[g] && same_face(faces_[g], face)) duplicate = true;
      if (duplicate) kill_face(f);
      else vertex_faces_[j].push_back(f);
    }
    vertex_faces_[i].clear();
    auto& fj = vertex_faces_[j];
    fj.erase(std::remove_if(fj.begin(), fj.end(), [&](int f) { return !face_alive_[f]; }), fj.end());
    for (const Adjacent& x : neighbors_[i]) {
      auto& nk = neighbors_[x.v];
      nk.erase(std::remove_if(nk.begin(), nk.end(), [&](const Adjacent& y) { return y.v == i; }), nk.end());
    }
    neighbors_[i].clear();
    Q_[j] += Q_[i];
    alive_[i] = 0;
    into_[i] = j;

    // What changed: j's quadric and the rings of j and its neighbours, so the best
    // collapse of each of them: bump their versions and queue them anew.
    ++version_[j];
    update_ring(j);
    for (const Adjacent& x : neighbors_[j]) {
      ++version_[x.v];
      update_ring(x.v);
    }
    push_best(j);
    for (const Adjacent& x : neighbors_[j]) push_best(x.v);
  }

  CurveSkeletonOptions options_;
  int n_;
  std::vector<Eigen::Vector3d> p_;
  std::vector<Quadric> Q_;
  std::vector<std::vector<Adjacent>> neighbors_;
  std::vector<std::vector<int>> vertex_faces_;
  std::vector<double> ring_;
  std::vector<int> version_;  // bumps when the vertex's best collapse may have changed
  std::vector<char> alive_;
  std::vector<int> into_;
  std::vector<std::array<int, 3>> faces_;
  std::vector<char> face_alive_;
  int alive_faces_ = 0;
  Queue queue_;
};

}  // namespace

std::vector<std::vector<int>> CurveSkeleton::adjacency() const {
  std::vector<std::vector<int>> adj(nodes.rows());
  for (const auto& e : edges) {
    adj[e[0]].push_back(e[1]);
    adj[e[1]].push_back(e[0]);
  }
  return adj;
}

int CurveSkeleton::cycle_count() const {
  DisjointSets sets(num_nodes());
  int cycles = 0;
  for (const auto& e : edges)
    if (!sets.unite(e[0], e[1])) ++cycles;
  return cycles;
}

CurveSkeleton collapse_to_curve_skeleton(const Vertices& contracted, const Faces& F,
                                         const CurveSkeletonOptions& options, const CancelToken* cancel) {
  Surgery surgery(contracted, F, options);
  surgery.run(cancel);
  return surgery.result();
}

void refine_embedding(CurveSkeleton& skeleton, const Vertices& original, const Vertices& contracted,
                      const Faces& F) {
  Eigen::VectorXd weight = Eigen::VectorXd::Zero(original.rows());
  const Eigen::VectorXd area = face_areas(original, F);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) weight[F(f, k)] += area[f] / 3.0;
  const int m = skeleton.num_nodes();
  Vertices shift = Vertices::Zero(m, 3);
  Eigen::VectorXd total = Eigen::VectorXd::Zero(m);
  for (Eigen::Index v = 0; v < original.rows(); ++v) {
    const int node = skeleton.vertex_node[v];
    if (node < 0) continue;
    shift.row(node) += weight[v] * (original.row(v) - contracted.row(v));
    total[node] += weight[v];
  }
  skeleton.nodes = skeleton.contracted;
  for (int k = 0; k < m; ++k)
    if (total[k] > 0) skeleton.nodes.row(k) += shift.row(k) / total[k];
}

}  // namespace bsc

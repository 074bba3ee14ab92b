#include "nonrigid_registration.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "geodesics.h"
#include "kdtree.h"
#include "procrustes.h"
#include "sampling.h"
#include "topology.h"

namespace bsc {

DeformationGraph deformation_graph(const Mesh& mesh, const FastMarching& geodesics, int count) {
  DeformationGraph g;
  const auto fps = farthest_point_sampling(geodesics, std::min(count, mesh.num_vertices()), -1);
  g.nodes = fps.samples;
  const int N = static_cast<int>(g.nodes.size()), n = mesh.num_vertices();
  g.neighbors.assign(N, {});
  const auto E = unique_edges(mesh.F);
  for (int e = 0; e < E.rows(); ++e) {
    const int a = fps.nearest[E(e, 0)], b = fps.nearest[E(e, 1)];
    if (a == b || a < 0 || b < 0) continue;
    g.neighbors[a].push_back(b);
    g.neighbors[b].push_back(a);
  }
  for (auto& list : g.neighbors) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }
  // Blend radius: twice the sampling radius, so a vertex feels its cell and the next ones.
  const double spacing = fps.radius.empty() ? 1.0 : std::max(fps.radius.back(), 1e-12);
  const double reach2 = 4.0 * spacing * spacing;
  g.vertex_nodes = Eigen::Matrix<int, Eigen::Dynamic, 4>::Constant(n, 4, -1);
  g.vertex_weights = Eigen::Matrix<double, Eigen::Dynamic, 4>::Zero(n, 4);
  for (int i = 0; i < n; ++i) {
    const int own = fps.nearest[i];
    if (own < 0) continue;
    std::vector<std::pair<double, int>> cand;
    auto consider = [&](int k) {
      const double d2 = (mesh.V.row(i) - mesh.V.row(g.nodes[k])).squaredNorm();
      const double w = std::max(0.0, 1.0 - d2 / reach2);
      if (w > 0 || k == own) cand.emplace_back(-(w * w), k);
    };
    consider(own);
    for (int k : g.neighbors[own]) consider(k);
    std::sort(cand.begin(), cand.end());
    double total = 0;
    for (size_t s = 0; s < cand.size() && s < 4; ++s) total += -cand[s].first;
    for (size_t s = 0; s < cand.size() && s < 4; ++s) {
      g.vertex_nodes(i, s) = cand[s].second;
      g.vertex_weights(i, s) = total > 0 ? -cand[s].first / total : (s == 0 ? 1.0 : 0.0);
    }
  }
  return g;
}

namespace {

// Weighted point pairs of one node, fitted by Procrustes in the node's frame. Only the
// sums are kept: sum w a b^T - sw ca cb^T is the centred cross-covariance.
struct NodeFit {
  Eigen::Vector3d sa = Eigen::Vector3d::Zero(), sb = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sab = Eigen::Matrix3d::Zero();
  double sw = 0;
  int count = 0;
  void add(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double w) {
    if (!(w > 0)) return;
    sa += w * a;
    sb += w * b;
    sab += w * a * b.transpose();
    sw += w;
    ++count;
  }
  // x -> R (x - g) + g + t as R and t; false when there is nothing to fit.
  bool solve(Eigen::Matrix3d& R, Eigen::Vector3d& t) const {
    if (count < 3 || sw <= 0) return false;
    const Eigen::Vector3d ca = sa / sw, cb = sb / sw;
    const Eigen::Matrix3d H = sab - sw * ca * cb.transpose();
    R = rotation_from_covariance(H);
    t = cb - R * ca;  // in the node frame: a -> R a + t
    return true;
  }
};

}  // namespace

double RegistrationResult::alignment_cost() const {
  if (residual.empty()) return 0.0;
  // An unpaired vertex counts as one at the largest accepted distance (~0.08 sqrt(area)).
  return residual.back() * paired.back() + 0.08 * (1.0 - paired.back());
}

RegistrationTarget::RegistrationTarget(const Mesh& mesh)
    : RegistrationTarget(mesh.V, vertex_normals(mesh.V, mesh.F)) {
  adjacency = vertex_adjacency(mesh.num_vertices(), mesh.F);
}

RegistrationTarget::RegistrationTarget(const Vertices& points_,
                                       const Eigen::Matrix<double, Eigen::Dynamic, 3>& normals_)
    : points(points_), normals(normals_), tree(points_) {
  if (normals.rows() != points.rows())
    throw std::invalid_argument("register_nonrigid: one normal per target point");
}

RegistrationResult register_nonrigid(const Mesh& source, const DeformationGraph& graph,
                                     const Mesh& target, const Vertices& prior,
                                     const Eigen::VectorXd& prior_trust, double sqrt_area,
                                     const RegistrationOptions& options,
                                     const CancelToken* cancel) {
  return register_nonrigid(source, graph, RegistrationTarget(target), prior, prior_trust, sqrt_area,
                           options, cancel);
}

RegistrationResult register_nonrigid(const Mesh& source, const DeformationGraph& graph,
                                     const Vertices& target_points,
                                     const Eigen::Matrix<double, Eigen::Dynamic, 3>& target_normals,
                                     const Vertices& prior, const Eigen::VectorXd& prior_trust,
                                     double sqrt_area, const RegistrationOptions& options,
                                     const CancelToken* cancel) {
  return register_nonrigid(source, graph, RegistrationTarget(target_points, target_normals), prior,
                           prior_trust, sqrt_area, options, cancel);
}

RegistrationResult register_nonrigid(const Mesh& source, const DeformationGraph& graph,
                                     const RegistrationTarget& target, const Vertices& prior,
                                     const Eigen::VectorXd& prior_trust, double sqrt_area,
                                     const RegistrationOptions& options,
                                     const CancelToken* cancel) {
  const Vertices& target_points = target.points;
  const auto& target_normals = target.normals;
  const KdTree& target_tree = target.tree;
  const int n = source.num_vertices(), N = static_cast<int>(graph.nodes.size());
  const auto source_normals = vertex_normals(source.V, source.F);
  // The nodes move rigidly, so they cannot follow a change of scale: a source of another
  // size (units) is brought to the target's (same area, about its centroid) first. Poses
  // of one person differ in area by a few percent (clothes, estimated point-set areas):
  // those are left alone.
  Vertices V0 = source.V;
  const double source_sqrt_area = std::sqrt(surface_area(source.V, source.F));
  if (source_sqrt_area > 0 && std::abs(std::log(sqrt_area / source_sqrt_area)) > std::log(1.2)) {
    const Eigen::RowVector3d centroid = source.V.colwise().mean();
    V0 = ((source.V.rowwise() - centroid) * (sqrt_area / source_sqrt_area)).rowwise() + centroid;
  }
  std::vector<Eigen::Matrix3d> R(N, Eigen::Matrix3d::Identity());
  std::vector<Eigen::Vector3d> t(N, Eigen::Vector3d::Zero());  // node k moves g_k to g_k + t_k
  std::vector<Eigen::Vector3d> g(N);
  for (int k = 0; k < N; ++k) g[k] = V0.row(graph.nodes[k]).transpose();

  // Vertices that take part in the pairs and fits (every stride-th); all are deformed at the end.
  std::vector<int> active;
  for (int i = 0; i < n; i += std::max(1, options.stride)) active.push_back(i);

  RegistrationResult result;
  Vertices x(n, 3);
  Eigen::Matrix<double, Eigen::Dynamic, 3> normals(n, 3);
  auto deform_vertex = [&](int i) {
    {
      Eigen::Vector3d p = Eigen::Vector3d::Zero(), nrm = Eigen::Vector3d::Zero();
      const Eigen::Vector3d v = V0.row(i).transpose();
      for (int s = 0; s < 4; ++s) {
        const int k = graph.vertex_nodes(i, s);
        if (k < 0) continue;
        const double w = graph.vertex_weights(i, s);
        p += w * (R[k] * (v - g[k]) + g[k] + t[k]);
        nrm += w * (R[k] * source_normals.row(i).transpose());
      }
      x.row(i) = p.transpose();
      const double len = nrm.norm();
      normals.row(i) = len > 0 ? Eigen::RowVector3d(nrm.transpose() / len) : source_normals.row(i);
    }
  };
  auto deform = [&](bool all) {
    if (all) {
      for (int i = 0; i < n; ++i) deform_vertex(i);
    } else {
      for (int i : active) deform_vertex(i);
    }
  };
  // One fit of every node to weighted targets per vertex, tied to its neighbours.
  auto fit = [&](const std::vector<std::pair<const Vertices*, const Eigen::VectorXd*>>& sets) {
    std::vector<NodeFit> fits(N);
    for (int i : active) {
      // A vertex's targets enter every node's sums as their weighted mean with their
      // summed weight (the sums are linear in the target): one pair per node, not one per set.
      double w = 0;
      Eigen::Vector3d b = Eigen::Vector3d::Zero();
      for (const auto& [points, weights] : sets) {
        const double ws = (*weights)[i];
        if (!(ws > 0)) continue;
        w += ws;
        b += ws * points->row(i).transpose();
      }
      if (!(w > 0)) continue;
      b /= w;
      const Eigen::Vector3d v = V0.row(i).transpose();
      for (int s = 0; s < 4; ++s) {
        const int k = graph.vertex_nodes(i, s);
        if (k < 0) continue;
        fits[k].add(v - g[k], b - g[k], graph.vertex_weights(i, s) * w);
      }
    }
    std::vector<Eigen::Matrix3d> R2 = R;
    std::vector<Eigen::Vector3d> t2 = t;
    for (int k = 0; k < N; ++k) {
      // Each neighbour l predicts where g_l goes under node k's motion: g_l + t_l.
      const double share = graph.neighbors[k].empty()
                               ? 0.0
                               : options.smoothness * fits[k].sw / graph.neighbors[k].size();
      for (int l : graph.neighbors[k]) fits[k].add(g[l] - g[k], g[l] + t[l] - g[k], share);
      Eigen::Matrix3d Rk;
      Eigen::Vector3d tk;
      if (!fits[k].solve(Rk, tk)) continue;
      R2[k] = Rk;
      t2[k] = tk;  // a -> Rk a + tk in the node frame, so g_k moves by tk
    }
    R = std::move(R2);
    t = std::move(t2);
  };

  // Start from the initial map's images.
  for (int pass = 0; pass < 3; ++pass)
    fit({{&prior, &prior_trust}});  // passes let the neighbour ties settle

  const double max_d = options.max_pair_distance * sqrt_area;
  Vertices closest(n, 3);
  Eigen::VectorXd closest_weight(n), prior_weight(n);
  Vertices reverse_points(n, 3);
  Eigen::VectorXd reverse_weight = Eigen::VectorXd::Zero(n);
  // The reverse pairs' target points: every stride-th, as for the source's active vertices.
  const int stride = std::max(1, options.stride);
  const Eigen::Index reverse_count = (target_points.rows() + stride - 1) / stride;
  // With every vertex active, a target point's nearest source vertex is found by walking
  // the source's edges from the last step's, as the forward pairs walk the target's: a
  // k-d tree of the moved source per step cost more than the rest of the step.
  const bool reverse_walk =
      options.reverse_weight > 0 && options.walk_closest_points && stride == 1;
  const VertexAdjacency source_adjacency =
      reverse_walk ? vertex_adjacency(n, source.F) : VertexAdjacency{};
  std::vector<int> reverse_nearest(reverse_count, -1);
  std::vector<int> idx;
  std::vector<double> d2;
  const VertexAdjacency& adjacency = target.adjacency;
  const bool walk = options.walk_closest_points &&
                    adjacency.offsets.size() == static_cast<size_t>(target_points.rows()) + 1;
  // Per vertex: the target vertex it was paired with in the last step (-1: none).
  std::vector<int> paired_vertex(n, -1);
  for (int it = 0; it < options.iterations; ++it) {
    if (cancel) cancel->throw_if_cancelled();
    deform(false);
    double residual = 0;
    int paired = 0;
    for (int i : active) {
      const Eigen::Vector3d xi = x.row(i).transpose();
      const int start = walk ? paired_vertex[i] : -1;
      if (start >= 0 && target_normals.row(start).dot(normals.row(i)) >= options.min_normal_dot) {
        // The vertex moved a little since the last step: descend from its last target
        // vertex along the target's edges, through vertices whose normals still agree.
        const auto [j, best] =
            descend_to_nearest(target_points, target_normals, adjacency, start, xi,
                               normals.row(i).transpose(), options.min_normal_dot);
        idx.assign(1, j);
        d2.assign(1, best);
      } else {
        // The nearest point nearly always has a compatible normal: look further (4
        // nearest) only when it does not.
        target_tree.nearest(xi.data(), 1, idx, d2);
        if (!idx.empty() && std::sqrt(d2[0]) <= max_d &&
            target_normals.row(idx[0]).dot(normals.row(i)) < options.min_normal_dot)
          target_tree.nearest(xi.data(), 4, idx, d2);
      }
      paired_vertex[i] = -1;
      closest_weight[i] = 0;
      for (size_t c = 0; c < idx.size(); ++c) {
        const int j = idx[c];
        const Eigen::Vector3d nj = target_normals.row(j).transpose();
        if (nj.dot(normals.row(i).transpose()) < options.min_normal_dot) continue;
        // Point-to-plane: x projected on the target's tangent plane at j.
        const Eigen::Vector3d yj = target_points.row(j).transpose();
        const Eigen::Vector3d y = xi - nj * nj.dot(xi - yj);
        const double d = (y - xi).norm();
        if (std::sqrt(d2[c]) > max_d) break;
        closest.row(i) = y.transpose();
        closest_weight[i] = 1.0;
        paired_vertex[i] = j;
        residual += d;
        ++paired;
        break;
      }
    }
    result.residual.push_back(paired ? residual / paired / sqrt_area : 0.0);
    result.paired.push_back(static_cast<double>(paired) / std::max<size_t>(1, active.size()));
    const double pw =
        options.prior_weight * std::pow(0.5, it / std::max(options.prior_half_life, 1e-9));
    prior_weight = pw * prior_trust;
    if (options.reverse_weight > 0) {
      // The tree over the moved active vertices, built when a target point has no walk start.
      std::optional<KdTree> source_tree;
      auto tree_nearest = [&](const Eigen::Vector3d& y) {
        if (!source_tree) {
          Eigen::MatrixXd active_points(active.size(), 3);
          for (size_t a = 0; a < active.size(); ++a) active_points.row(a) = x.row(active[a]);
          source_tree.emplace(active_points);
        }
        const int a = source_tree->nearest(y.data());
        return a < 0 ? -1 : active[a];
      };
      reverse_points.setZero();
      reverse_weight.setZero();
      for (Eigen::Index r = 0; r < reverse_count; ++r) {
        const Eigen::Index j = r * stride;
        const Eigen::Vector3d yj = target_points.row(j).transpose();
        const Eigen::Vector3d nj = target_normals.row(j).transpose();
        // The nearest moved vertex whatever its normal (then checked), as the tree gives it.
        int i = reverse_walk ? reverse_nearest[r] : -1;
        i = i >= 0 ? descend_to_nearest(x, normals, source_adjacency, i, yj, nj, -2.0).first
                   : tree_nearest(yj);
        reverse_nearest[r] = i;
        if (i < 0) continue;
        if ((yj - x.row(i).transpose()).norm() > max_d) continue;
        if (nj.dot(normals.row(i)) < options.min_normal_dot) continue;
        reverse_points.row(i) += yj.transpose();
        reverse_weight[i] += 1;
      }
      for (int i : active)
        if (reverse_weight[i] > 0) {
          reverse_points.row(i) /= reverse_weight[i];
          reverse_weight[i] *= options.reverse_weight;
        }
      fit({{&closest, &closest_weight},
           {&prior, &prior_weight},
           {&reverse_points, &reverse_weight}});
    } else {
      fit({{&closest, &closest_weight}, {&prior, &prior_weight}});
    }
  }
  deform(true);
  result.deformed = x;
  return result;
}

}  // namespace bsc

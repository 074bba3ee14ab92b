#include "rig_refine.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <memory>

#include "kdtree.h"
#include "procrustes.h"
#include "topology.h"

namespace bsc {
namespace {

// Skinned position of every vertex for one frame.
Vertices skin(const Vertices& V, const Skeleton& skeleton, const SkinWeights& w,
              const std::vector<RigidTransform>& g) {
  std::vector<Eigen::Matrix3d> R(g.size());
  for (size_t j = 0; j < g.size(); ++j) R[j] = g[j].rotation.toRotationMatrix();
  Vertices out(V.rows(), 3);
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    Eigen::Vector3d x = Eigen::Vector3d::Zero();
    for (int k = 0; k < kMaxInfluences; ++k) {
      const double wk = w.weights(i, k);
      if (wk == 0) continue;
      const int j = w.joints(i, k);
      x += wk * (R[j] * (V.row(i).transpose() - skeleton.joints[j].position) + g[j].translation);
    }
    out.row(i) = x.transpose();
  }
  return out;
}

double rmse(const std::vector<Vertices>& a, const std::vector<RigFitFrame>& frames) {
  double sum = 0;
  long count = 0;
  for (size_t t = 0; t < frames.size(); ++t) {
    sum += (a[t] - frames[t].targets).squaredNorm();
    count += a[t].rows();
  }
  return count ? std::sqrt(sum / count) : 0.0;
}

// Non-negative least squares min |A x - b|^2, x >= 0 (Lawson-Hanson active set); A is
// small (rows x c with c <= ~8).
Eigen::VectorXd nnls(const Eigen::MatrixXd& A, const Eigen::VectorXd& b) {
  const int c = static_cast<int>(A.cols());
  Eigen::VectorXd x = Eigen::VectorXd::Zero(c);
  std::vector<char> passive(c, 0);
  const Eigen::MatrixXd AtA = A.transpose() * A;
  const Eigen::VectorXd Atb = A.transpose() * b;
  for (int outer = 0; outer < 3 * c; ++outer) {
    const Eigen::VectorXd grad = Atb - AtA * x;
    int best = -1;
    double best_value = 1e-12;
    for (int k = 0; k < c; ++k)
      if (!passive[k] && grad[k] > best_value) best = k, best_value = grad[k];
    if (best < 0) break;
    passive[best] = 1;
    for (int inner = 0; inner < 3 * c; ++inner) {
      std::vector<int> P;
      for (int k = 0; k < c; ++k)
        if (passive[k]) P.push_back(k);
      Eigen::MatrixXd sub(P.size(), P.size());
      Eigen::VectorXd rhs(P.size());
      for (size_t r = 0; r < P.size(); ++r) {
        rhs[r] = Atb[P[r]];
        for (size_t s = 0; s < P.size(); ++s) sub(r, s) = AtA(P[r], P[s]);
      }
      const Eigen::VectorXd z_sub = sub.ldlt().solve(rhs);
      if (z_sub.minCoeff() > 0) {
        x.setZero();
        for (size_t r = 0; r < P.size(); ++r) x[P[r]] = z_sub[r];
        break;
      }
      // Step towards z until a passive variable hits zero, then drop it.
      double alpha = 1;
      for (size_t r = 0; r < P.size(); ++r)
        if (z_sub[r] <= 0) alpha = std::min(alpha, x[P[r]] / std::max(x[P[r]] - z_sub[r], 1e-300));
      for (size_t r = 0; r < P.size(); ++r) x[P[r]] += alpha * (z_sub[r] - x[P[r]]);
      for (int k = 0; k < c; ++k)
        if (passive[k] && x[k] <= 1e-14) passive[k] = 0, x[k] = 0;
    }
  }
  return x;
}

// Transforms of one frame, bone by bone, each fitted to what the other bones leave
// unexplained (SSDR); an articulated bone turns about where its parent carries its joint,
// fitted to its own vertices only.
void fit_bones_one_by_one(const Vertices& V, const Skeleton& skeleton, const SkinWeights& weights,
                          const Vertices& targets, RigFitFrame& frame,
                          const std::vector<int>& order,
                          const std::vector<std::vector<int>>& children,
                          const RigRefineOptions& options) {
  const int n = static_cast<int>(V.rows());
  auto& g = frame.global;
  Vertices current = skin(V, skeleton, weights, g);
  for (int j : order) {
    // Vertices influenced by j, their weight and residual target for bone j alone.
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    Eigen::Vector3d ca = Eigen::Vector3d::Zero(), cb = Eigen::Vector3d::Zero();
    double total = 0;
    struct Term {
      int i;
      double w;
      Eigen::Vector3d a, b;
    };
    std::vector<Term> terms;
    const Eigen::Matrix3d Rj = g[j].rotation.toRotationMatrix();
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < kMaxInfluences; ++k) {
        if (weights.joints(i, k) != j || weights.weights(i, k) <= 0) continue;
        const double w = weights.weights(i, k);
        const Eigen::Vector3d a = V.row(i).transpose() - skeleton.joints[j].position;
        const Eigen::Vector3d own = w * (Rj * a + g[j].translation);
        // Target for w * G_j(a): the frame target minus the other bones' share.
        const Eigen::Vector3d rest = current.row(i).transpose() - own;
        const Eigen::Vector3d b = (targets.row(i).transpose() - rest) / w;
        terms.push_back({i, w * w, a, b});
        ca += w * w * a;
        cb += w * w * b;
        total += w * w;
      }
    }
    const int parent = skeleton.joints[j].parent;
    RigidTransform updated = g[j];
    if (options.rigid_bones && parent >= 0) {
      // The joint stays where its parent's bone carries it (bone lengths constant);
      // only the rotation about it is fitted.
      const Eigen::Vector3d q =
          g[parent].rotation * (skeleton.joints[j].position - skeleton.joints[parent].position) +
          g[parent].translation;
      // The bone should also point at its children's transferred positions: they keep
      // the articulated joints following the (well-centred) transfer.
      const double pivot = options.joint_pivot_weight * std::max(total, 1.0);
      for (int c : children[j])
        H += pivot * (skeleton.joints[c].position - skeleton.joints[j].position) *
             (frame.joints.row(c).transpose() - q).transpose();
      if ((terms.size() >= 3 && total > 0) || !children[j].empty()) {
        for (const auto& term : terms) H += term.w * term.a * (term.b - q).transpose();
        updated.rotation = Eigen::Quaterniond(rotation_from_covariance(H)).normalized();
      } else {
        updated.rotation = g[parent].rotation;
      }
      updated.translation = q;
    } else {
      if (terms.size() < 3 || total <= 0) continue;
      // The joint's own position as one more weighted correspondence.
      const double pivot = options.joint_pivot_weight * total;
      const Eigen::Vector3d pa = Eigen::Vector3d::Zero(), pb = frame.joints.row(j).transpose();
      ca = (ca + pivot * pa) / (total + pivot);
      cb = (cb + pivot * pb) / (total + pivot);
      for (const auto& term : terms) H += term.w * (term.a - ca) * (term.b - cb).transpose();
      H += pivot * (pa - ca) * (pb - cb).transpose();
      const Eigen::Matrix3d R = rotation_from_covariance(H);
      updated.rotation = Eigen::Quaterniond(R).normalized();
      updated.translation = cb - R * ca;
    }
    const Eigen::Matrix3d R = updated.rotation.toRotationMatrix();
    // Keep `current` in step with the new transform of j.
    for (const auto& term : terms) {
      const double w = std::sqrt(term.w);
      current.row(term.i) +=
          (w * (R * term.a + updated.translation - (Rj * term.a + g[j].translation))).transpose();
    }
    g[j] = updated;
  }
}

// Transforms of one articulated frame by block-coordinate descent: in topological order,
// each joint's whole subtree turns rigidly about the joint (the root: moves rigidly), by
// the rotation that best fits every vertex the subtree drives, its own share and its
// descendants' alike. Fitting a bone to its own vertices alone ignores that turning it
// moves its children, so that fit is not a descent of the skinning error.
void fit_articulated_frame(const Vertices& V, const Skeleton& skeleton, const SkinWeights& weights,
                           const Vertices& targets, RigFitFrame& frame,
                           const std::vector<std::vector<int>>& subtree_vertices,
                           const std::vector<std::vector<char>>& in_subtree,
                           const std::vector<int>& order, const Eigen::VectorXd& tie) {
  const int n = static_cast<int>(V.rows()), J = skeleton.size();
  auto& g = frame.global;
  std::vector<Eigen::Matrix3d> R(J);
  for (int j = 0; j < J; ++j) R[j] = g[j].rotation.toRotationMatrix();
  Vertices current = skin(V, skeleton, weights, g);
  // Per vertex: the part of its skinned position its subtree drives, and that share.
  Vertices driven(n, 3);
  Eigen::VectorXd share(n);
  for (int j : order) {
    const auto& sub = in_subtree[j];
    const int parent = skeleton.joints[j].parent;
    for (int i : subtree_vertices[j]) {
      Eigen::Vector3d x = Eigen::Vector3d::Zero();
      double sigma = 0;
      for (int k = 0; k < kMaxInfluences; ++k) {
        const double w = weights.weights(i, k);
        const int b = weights.joints(i, k);
        if (w <= 0 || !sub[b]) continue;
        x += w * (R[b] * (V.row(i).transpose() - skeleton.joints[b].position) + g[b].translation);
        sigma += w;
      }
      driven.row(i) = x.transpose();
      share[i] = sigma;
    }
    const Eigen::Vector3d from = g[j].translation;
    // Minimise sum |dR (u_i) + share_i (to) - (target_i - rest_i)|^2 over the rotation dR
    // (and, for the root, the new joint position `to`), with u_i = driven_i - share_i from.
    Eigen::Vector3d to = from;
    if (parent >= 0)
      to = R[parent] * (skeleton.joints[j].position - skeleton.joints[parent].position) +
           g[parent].translation;
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    int count = 0;
    if (parent >= 0) {
      for (int i : subtree_vertices[j]) {
        if (share[i] <= 0) continue;
        const Eigen::Vector3d u = driven.row(i).transpose() - share[i] * from;
        const Eigen::Vector3d rest = current.row(i).transpose() - driven.row(i).transpose();
        const Eigen::Vector3d v = targets.row(i).transpose() - rest - share[i] * to;
        H += u * v.transpose();
        ++count;
      }
      for (int c = 0; c < J; ++c)
        if (sub[c] && c != j)
          H += tie[c] * (g[c].translation - from) *
               (frame.joints.row(c).transpose() - to).transpose();
    } else {
      // The root: a rigid motion of the whole skeleton, fitted to its vertices (share_i = 1
      // where the weights sum to one) and to every joint's transferred position.
      const int rows = static_cast<int>(subtree_vertices[j].size()) + J;
      Eigen::Matrix<double, Eigen::Dynamic, 3> A(rows, 3), B(rows, 3);
      Eigen::VectorXd w(rows);
      int r = 0;
      for (int i : subtree_vertices[j]) {
        if (share[i] <= 0) continue;
        const Eigen::Vector3d rest = current.row(i).transpose() - driven.row(i).transpose();
        A.row(r) = driven.row(i) / share[i];
        B.row(r) = (targets.row(i).transpose() - rest).transpose() / share[i];
        w[r++] = share[i] * share[i];
      }
      for (int c = 0; c < J; ++c) {
        A.row(r) = g[c].translation.transpose();
        B.row(r) = frame.joints.row(c);
        w[r++] = tie[c];
      }
      Eigen::Vector3d cu, cv;
      const Eigen::Matrix3d dR =
          best_rotation_about_centroids(A.topRows(r), B.topRows(r), w.head(r), &cu, &cv);
      const Eigen::Vector3d d = cv - dR * cu;
      for (int b = 0; b < J; ++b) {
        if (!sub[b]) continue;
        R[b] = dR * R[b];
        g[b].rotation = Eigen::Quaterniond(R[b]).normalized();
        g[b].translation = dR * g[b].translation + d;
      }
      for (int i : subtree_vertices[j])
        if (share[i] > 0)
          current.row(i) +=
              (dR * driven.row(i).transpose() + share[i] * d - driven.row(i).transpose())
                  .transpose();
      continue;
    }
    bool has_descendants = false;
    for (int c = 0; c < J; ++c) has_descendants = has_descendants || (sub[c] && c != j);
    Eigen::Matrix3d dR;
    if (count >= 3 || has_descendants)
      dR = rotation_from_covariance(H);
    else
      dR = R[parent] * R[j].transpose();  // too few vertices: turn with the parent
    for (int b = 0; b < J; ++b) {
      if (!sub[b]) continue;
      R[b] = dR * R[b];
      g[b].rotation = Eigen::Quaterniond(R[b]).normalized();
      g[b].translation = dR * (g[b].translation - from) + to;
    }
    for (int i : subtree_vertices[j])
      if (share[i] > 0)
        current.row(i) += (dR * (driven.row(i).transpose() - share[i] * from) + share[i] * to -
                           driven.row(i).transpose())
                              .transpose();
  }
}

}  // namespace

std::vector<double> refine_rig(const Vertices& V, const Skeleton& skeleton, SkinWeights& weights,
                               std::vector<RigFitFrame>& frames, const RigRefineOptions& options,
                               const CancelToken* cancel) {
  const int n = static_cast<int>(V.rows()), J = skeleton.size(),
            T = static_cast<int>(frames.size());
  std::vector<double> history;
  std::vector<Vertices> skinned(T);
  parallel_for(T, options.threads,
               [&](int t) { skinned[t] = skin(V, skeleton, weights, frames[t].global); });
  history.push_back(rmse(skinned, frames));
  const SkinWeights initial = weights;
  const auto order = skeleton.topological_order();
  const auto children = skeleton.children();
  // in_subtree[j][k]: joint k is j or one of its descendants.
  std::vector<std::vector<char>> in_subtree(J, std::vector<char>(J, 0));
  for (int k = 0; k < J; ++k)
    for (int a = k; a >= 0; a = skeleton.joints[a].parent) in_subtree[a][k] = 1;
  // Surfaces: closest-point search structures, and the targets the fit uses (the map's
  // targets blended with closest surface points, recomputed every iteration).
  const double diagonal = bounding_box(V).diagonal();
  std::vector<std::unique_ptr<KdTree>> trees(T);
  std::vector<Eigen::Matrix<double, Eigen::Dynamic, 3>> surface_normals(T);
  // Per frame and vertex: the surface vertex nearest to the map target, whose normal the
  // skinned vertex's closest point must agree with (the targets do not change: found once).
  std::vector<std::vector<int>> reference(T);
  // With the walk: per frame, the surface's edges, and per vertex the surface vertex its
  // last closest point was taken from (where the next search starts).
  std::vector<VertexAdjacency> adjacency(T);
  std::vector<std::vector<int>> last_closest(T);
  // Without a surface share the surfaces are not read at all.
  const bool use_surfaces = options.surface_weight > 0;
  parallel_for(T, options.threads, [&](int t) {
    if (!frames[t].surface || !use_surfaces) return;
    trees[t] = std::make_unique<KdTree>(frames[t].surface->V);
    surface_normals[t] = vertex_normals(frames[t].surface->V, frames[t].surface->F);
    reference[t].resize(frames[t].targets.rows());
    for (Eigen::Index i = 0; i < frames[t].targets.rows(); ++i) {
      const Eigen::Vector3d prior = frames[t].targets.row(i).transpose();
      reference[t][i] = trees[t]->nearest(prior.data());
    }
    if (options.walk_closest_points) {
      adjacency[t] = vertex_adjacency(frames[t].surface->num_vertices(), frames[t].surface->F);
      last_closest[t] = reference[t];
    }
  });
  std::vector<Vertices> fit_targets(T);
  auto update_targets = [&](int t) {
    fit_targets[t] = frames[t].targets;
    if (!frames[t].surface || !use_surfaces) return;
    const Vertices x = skinned[t];
    const auto& S = *frames[t].surface;
    std::vector<int> idx;
    std::vector<double> d2;
    const double max_d = options.surface_max_distance * diagonal;
    // The skinned normal of a vertex: the target normal it should agree with is the
    // map target's surface normal direction, approximated by the nearest one's.
    for (Eigen::Index i = 0; i < x.rows(); ++i) {
      const Eigen::Vector3d xi = x.row(i).transpose();
      const Eigen::Vector3d prior = frames[t].targets.row(i).transpose();
      // Reference normal: the surface normal at the map target (nearest surface vertex to it).
      const Eigen::Vector3d nref = surface_normals[t].row(reference[t][i]).transpose();
      if (options.walk_closest_points) {
        // The skinned vertex is near where it was (or near its map target, at first):
        // descend from there along the surface's edges, through vertices whose normals
        // agree with the reference, to the nearest such vertex.
        const auto [j, best] =
            descend_to_nearest(S.V, surface_normals[t], adjacency[t], last_closest[t][i], xi, nref,
                               options.surface_min_normal_dot);
        last_closest[t][i] = j;
        idx.assign(1, j);
        d2.assign(1, best);
      } else {
        trees[t]->nearest(xi.data(), 4, idx, d2);
      }
      for (size_t c = 0; c < idx.size(); ++c) {
        if (std::sqrt(d2[c]) > max_d) break;
        const Eigen::Vector3d nj = surface_normals[t].row(idx[c]).transpose();
        if (nj.dot(nref) < options.surface_min_normal_dot) continue;
        const Eigen::Vector3d yj = S.V.row(idx[c]).transpose();
        const Eigen::Vector3d on_plane = xi - nj * nj.dot(xi - yj);
        fit_targets[t].row(i) =
            (options.surface_weight * on_plane + (1 - options.surface_weight) * prior).transpose();
        break;
      }
    }
  };

  for (int iteration = 0; iteration < options.iterations; ++iteration) {
    if (cancel) cancel->throw_if_cancelled();
    // Transforms: bone by bone, fit to what the other bones leave unexplained (SSDR).
    // Per joint: the vertices its subtree drives (some influence in it), and its tie to its
    // transferred position, for this iteration's weights. One tie weight per joint for
    // every step, so that each step lowers one objective: the pivot weight times the vertex
    // weight of the bone that carries the joint (its parent's; the root's own).
    std::vector<std::vector<int>> subtree_vertices(J);
    Eigen::VectorXd tie(J);
    if (options.rigid_bones && options.subtree_rotations) {
      Eigen::VectorXd bone_total = Eigen::VectorXd::Zero(J);
      for (int i = 0; i < n; ++i)
        for (int k = 0; k < kMaxInfluences; ++k)
          if (weights.weights(i, k) > 0)
            bone_total[weights.joints(i, k)] += weights.weights(i, k) * weights.weights(i, k);
      for (int c = 0; c < J; ++c) {
        const int carrier = skeleton.joints[c].parent >= 0 ? skeleton.joints[c].parent : c;
        tie[c] = options.joint_pivot_weight * std::max(bone_total[carrier], 1.0);
      }
      for (int i = 0; i < n; ++i) {
        std::vector<char> seen(J, 0);
        for (int k = 0; k < kMaxInfluences; ++k) {
          if (weights.weights(i, k) <= 0) continue;
          for (int a = weights.joints(i, k); a >= 0; a = skeleton.joints[a].parent) {
            if (seen[a]) break;
            seen[a] = 1;
            subtree_vertices[a].push_back(i);
          }
        }
      }
    }
    parallel_for(T, options.threads, [&](int t) {
      update_targets(t);
      fit_bones_one_by_one(V, skeleton, weights, fit_targets[t], frames[t], order, children,
                           options);
      if (options.rigid_bones && options.subtree_rotations)
        fit_articulated_frame(V, skeleton, weights, fit_targets[t], frames[t], subtree_vertices,
                              in_subtree, order, tie);
    });
    if (cancel) cancel->throw_if_cancelled();

    if (options.refine_weights) {
      // Weights: per vertex, non-negative least squares over its candidate bones, with a
      // sum-to-one row and a pull towards the initial weights.
      std::vector<std::vector<Eigen::Matrix3d>> R(T, std::vector<Eigen::Matrix3d>(J));
      for (int t = 0; t < T; ++t)
        for (int j = 0; j < J; ++j) R[t][j] = frames[t].global[j].rotation.toRotationMatrix();
      // Frames the current rig fits far worse than the typical one (a wrong map) count
      // less, so that they do not bend every vertex's weights towards their error.
      std::vector<double> frame_weight(T, 1.0);
      if (options.outlier_frame_ratio > 0 && T >= 3) {
        std::vector<double> residual(T);
        parallel_for(T, options.threads, [&](int t) {
          const Vertices x = skin(V, skeleton, weights, frames[t].global);
          residual[t] =
              std::sqrt((x - fit_targets[t]).squaredNorm() / std::max<Eigen::Index>(1, x.rows()));
        });
        std::vector<double> sorted = residual;
        std::nth_element(sorted.begin(), sorted.begin() + T / 2, sorted.end());
        const double limit = options.outlier_frame_ratio * sorted[T / 2];
        for (int t = 0; t < T; ++t)
          if (residual[t] > limit && limit > 0) frame_weight[t] = std::pow(limit / residual[t], 2);
      }
      parallel_for(n, options.threads, [&](int i) {
        std::vector<int> cand;
        for (int k = 0; k < kMaxInfluences; ++k)
          if (initial.weights(i, k) > 0) cand.push_back(initial.joints(i, k));
        // Neighbours in the hierarchy of the main influence.
        const int main = initial.joints(i, 0);
        if (skeleton.joints[main].parent >= 0) cand.push_back(skeleton.joints[main].parent);
        for (int c : children[main]) cand.push_back(c);
        std::sort(cand.begin(), cand.end());
        cand.erase(std::unique(cand.begin(), cand.end()), cand.end());
        if (static_cast<int>(cand.size()) > options.candidates) cand.resize(options.candidates);
        const int c = static_cast<int>(cand.size());
        if (c <= 1) return;
        const double prior = options.weight_prior;
        const double sum_weight = 10.0 * std::sqrt(static_cast<double>(T));
        Eigen::MatrixXd A(3 * T + c + 1, c);
        Eigen::VectorXd b(3 * T + c + 1);
        for (int t = 0; t < T; ++t)
          for (int m = 0; m < c; ++m) {
            const int j = cand[m];
            A.block<3, 1>(3 * t, m) =
                std::sqrt(frame_weight[t]) *
                (R[t][j] * (V.row(i).transpose() - skeleton.joints[j].position) +
                 frames[t].global[j].translation);
          }
        for (int t = 0; t < T; ++t)
          b.segment<3>(3 * t) = std::sqrt(frame_weight[t]) * fit_targets[t].row(i).transpose();
        // Prior rows: scale so that `prior` is relative to one frame's typical magnitude.
        const double scale =
            prior * A.topRows(3 * T).norm() / std::sqrt(static_cast<double>(T * c));
        A.block(3 * T, 0, c, c) = scale * Eigen::MatrixXd::Identity(c, c);
        for (int m = 0; m < c; ++m) {
          double w0 = 0;
          for (int k = 0; k < kMaxInfluences; ++k)
            if (initial.joints(i, k) == cand[m]) w0 += initial.weights(i, k);
          b[3 * T + m] = scale * w0;
        }
        A.row(3 * T + c).setConstant(sum_weight * scale);
        b[3 * T + c] = sum_weight * scale;
        Eigen::VectorXd x = nnls(A, b);
        // Keep the largest kMaxInfluences, normalise.
        std::vector<int> idx(c);
        for (int m = 0; m < c; ++m) idx[m] = m;
        std::sort(idx.begin(), idx.end(), [&](int p, int q) { return x[p] > x[q]; });
        double total = 0;
        for (int k = 0; k < std::min(c, kMaxInfluences); ++k) total += x[idx[k]];
        if (!(total > 0)) return;
        weights.joints.row(i).setZero();
        weights.weights.row(i).setZero();
        for (int k = 0; k < std::min(c, kMaxInfluences); ++k) {
          weights.joints(i, k) = cand[idx[k]];
          weights.weights(i, k) = x[idx[k]] / total;
        }
      });
    }
    parallel_for(T, options.threads,
                 [&](int t) { skinned[t] = skin(V, skeleton, weights, frames[t].global); });
    history.push_back(rmse(skinned, frames));
  }
  return history;
}

}  // namespace bsc

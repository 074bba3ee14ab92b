#include "rig_refine.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "median.h"
#include "nnls.h"
#include "procrustes.h"
#include "skinning.h"
#include "surface_targets.h"

namespace bsc {
namespace {

// The (vertex, influence slot) pairs through which each bone drives the skin, vertices in
// ascending order: every frame's bone fits share them (the weights are fixed meanwhile)
// instead of each bone scanning every vertex's influences.
std::vector<std::vector<std::pair<int, int>>> influences_by_bone(const SkinWeights& weights,
                                                                 int num_joints) {
  std::vector<std::vector<std::pair<int, int>>> out(num_joints);
  for (int i = 0; i < weights.num_vertices(); ++i)
    for (int k = 0; k < kMaxInfluences; ++k)
      if (weights.weights(i, k) > 0) out[weights.joints(i, k)].emplace_back(i, k);
  return out;
}

// Transforms of one frame, bone by bone, each fitted to what the other bones leave
// unexplained (SSDR); an articulated bone turns about where its parent carries its joint,
// fitted to its own vertices only.
void fit_bones_one_by_one(const Vertices& V, const Skeleton& skeleton, const SkinWeights& weights,
                          const std::vector<std::vector<std::pair<int, int>>>& influences,
                          const Vertices& targets, RigFitFrame& frame,
                          const std::vector<int>& order,
                          const std::vector<std::vector<int>>& children,
                          const RigRefineOptions& options) {
  auto& g = frame.global;
  Vertices current = skin_vertices(V, skeleton, weights, g);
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
    for (const auto& [i, k] : influences[j]) {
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
  Vertices current = skin_vertices(V, skeleton, weights, g);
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

double rmse_to_targets(const std::vector<Vertices>& a, const std::vector<RigFitFrame>& frames) {
  double sum = 0;
  long count = 0;
  for (size_t t = 0; t < frames.size(); ++t) {
    sum += (a[t] - frames[t].targets).squaredNorm();
    count += a[t].rows();
  }
  return count ? std::sqrt(sum / count) : 0.0;
}

Eigen::VectorXd fit_vertex_weights(const Vertices& V, int i, const Skeleton& skeleton,
                                   const std::vector<int>& candidates,
                                   const std::vector<RigFitFrame>& frames,
                                   const std::vector<std::vector<Eigen::Matrix3d>>& rotations,
                                   const std::vector<Vertices>& fit_targets,
                                   const std::vector<double>& frame_weight,
                                   const SkinWeights& prior_weights, double prior, double length) {
  const int T = static_cast<int>(frames.size()), c = static_cast<int>(candidates.size());
  const double sum_weight = 10.0 * std::sqrt(static_cast<double>(T));
  Eigen::MatrixXd A(3 * T + c + 1, c);
  Eigen::VectorXd b(3 * T + c + 1);
  for (int t = 0; t < T; ++t) {
    const double row_scale = frame_weight.empty() ? 1.0 : std::sqrt(frame_weight[t]);
    const Eigen::Vector3d target = fit_targets[t].row(i).transpose();
    for (int m = 0; m < c; ++m) {
      const int j = candidates[m];
      A.block<3, 1>(3 * t, m) =
          row_scale * (rotations[t][j] * (V.row(i).transpose() - skeleton.joints[j].position) +
                       frames[t].global[j].translation - target);
    }
    b.segment<3>(3 * t).setZero();
  }
  // Prior rows: `prior` relative to one frame's data term, whose entries are offsets of the
  // size of the body (`length`). Both the offsets (from the target, not from the origin)
  // and the scale leave the fit alone when the capture is moved: with positions and their
  // norm, CesiumMan moved 3 m from the origin (given skeleton) had skinning RMSE 0.56
  // against 0.42 %, as the data term then also pulled the weights' sum to one.
  const double scale = prior * length;
  A.block(3 * T, 0, c, c) = scale * Eigen::MatrixXd::Identity(c, c);
  for (int m = 0; m < c; ++m) {
    double w0 = 0;
    for (int k = 0; k < kMaxInfluences; ++k)
      if (prior_weights.joints(i, k) == candidates[m]) w0 += prior_weights.weights(i, k);
    b[3 * T + m] = scale * w0;
  }
  A.row(3 * T + c).setConstant(sum_weight * scale);
  b[3 * T + c] = sum_weight * scale;
  return nnls(A, b);
}

SurfaceTargets surface_targets_of(const std::vector<RigFitFrame>& frames, double diagonal,
                                  const SurfaceTargetOptions& options, int threads) {
  std::vector<const Mesh*> surfaces;
  std::vector<const Vertices*> map_targets;
  for (const auto& frame : frames)
    surfaces.push_back(frame.surface), map_targets.push_back(&frame.targets);
  return SurfaceTargets(std::move(surfaces), std::move(map_targets), diagonal, options, threads);
}

SurfaceTargetOptions surface_target_options(const RigRefineOptions& options) {
  SurfaceTargetOptions out;
  out.surface_weight = options.surface_weight;
  out.max_distance = options.surface_max_distance;
  out.min_normal_dot = options.surface_min_normal_dot;
  out.walk = options.walk_closest_points;
  return out;
}

std::vector<double> refine_rig(const Vertices& V, const Skeleton& skeleton, SkinWeights& weights,
                               std::vector<RigFitFrame>& frames, const RigRefineOptions& options,
                               const CancelToken* cancel) {
  const int n = static_cast<int>(V.rows()), J = skeleton.size(),
            T = static_cast<int>(frames.size());
  std::vector<double> history;
  std::vector<Vertices> skinned(T);
  parallel_for(T, options.threads,
               [&](int t) { skinned[t] = skin_vertices(V, skeleton, weights, frames[t].global); });
  history.push_back(rmse_to_targets(skinned, frames));
  const SkinWeights initial = weights;
  const double body_length = rms_radius(V);
  const auto order = skeleton.topological_order();
  const auto children = skeleton.children();
  // in_subtree[j][k]: joint k is j or one of its descendants.
  std::vector<std::vector<char>> in_subtree(J, std::vector<char>(J, 0));
  for (int k = 0; k < J; ++k)
    for (int a = k; a >= 0; a = skeleton.joints[a].parent) in_subtree[a][k] = 1;
  // Surfaces: the targets the fit uses are the map's targets blended with closest surface
  // points, recomputed every iteration.
  SurfaceTargets surface_targets = surface_targets_of(
      frames, principal_box_diagonal(V), surface_target_options(options), options.threads);
  std::vector<Vertices> fit_targets(T);
  auto update_targets = [&](int t) { fit_targets[t] = surface_targets.targets(t, skinned[t]); };

  for (int iteration = 0; iteration < options.iterations; ++iteration) {
    if (cancel) cancel->throw_if_cancelled();
    // Transforms: bone by bone, fit to what the other bones leave unexplained (SSDR).
    const auto influences = influences_by_bone(weights, J);
    // Per joint: the vertices its subtree drives (some influence in it), and its tie to its
    // transferred position, for this iteration's weights. One tie weight per joint for
    // every step, so that each step lowers one objective: the pivot weight times the vertex
    // weight of the bone that carries the joint (its parent's; the root's own).
    std::vector<std::vector<int>> subtree_vertices(J);
    Eigen::VectorXd tie(J);
    if (options.rigid_bones && options.subtree_rotations) {
      Eigen::VectorXd bone_total = Eigen::VectorXd::Zero(J);
      for (int j = 0; j < J; ++j)
        for (const auto& [i, k] : influences[j])
          bone_total[j] += weights.weights(i, k) * weights.weights(i, k);
      for (int c = 0; c < J; ++c) {
        const int carrier = skeleton.joints[c].parent >= 0 ? skeleton.joints[c].parent : c;
        tie[c] = options.subtree_pivot_weight * std::max(bone_total[carrier], 1.0);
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
      fit_bones_one_by_one(V, skeleton, weights, influences, fit_targets[t], frames[t], order,
                           children, options);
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
          const Vertices x = skin_vertices(V, skeleton, weights, frames[t].global);
          residual[t] =
              std::sqrt((x - fit_targets[t]).squaredNorm() / std::max<Eigen::Index>(1, x.rows()));
        });
        const double limit = options.outlier_frame_ratio * median_of(residual);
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
        if (cand.size() <= 1) return;
        const Eigen::VectorXd x =
            fit_vertex_weights(V, i, skeleton, cand, frames, R, fit_targets, frame_weight, initial,
                               options.weight_prior, body_length);
        set_largest_influences(weights, i, cand, x);
      });
    }
    parallel_for(T, options.threads, [&](int t) {
      skinned[t] = skin_vertices(V, skeleton, weights, frames[t].global);
    });
    history.push_back(rmse_to_targets(skinned, frames));
  }
  return history;
}

}  // namespace bsc

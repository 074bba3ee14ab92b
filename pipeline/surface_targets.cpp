#include "surface_targets.h"

#include <cmath>

#include "parallel.h"

namespace bsc {

struct SurfaceTargets::Frame {
  std::unique_ptr<KdTree> tree;
  Eigen::Matrix<double, Eigen::Dynamic, 3> normals;
  // Per vertex: the surface vertex nearest to the map target, whose normal the skinned
  // vertex's closest point must agree with (the map targets do not change: found once).
  std::vector<int> reference;
  // With the walk: the surface's edges, and per vertex the surface vertex its last closest
  // point was taken from (where the next search starts).
  VertexAdjacency adjacency;
  std::vector<int> last_closest;
};

SurfaceTargets::SurfaceTargets(std::vector<const Mesh*> surfaces,
                               std::vector<const Vertices*> map_targets, double diagonal,
                               const SurfaceTargetOptions& options, int threads)
    : surfaces_(std::move(surfaces)),
      map_targets_(std::move(map_targets)),
      max_distance_(options.max_distance * diagonal),
      options_(options),
      frames_(surfaces_.size()) {
  parallel_for(static_cast<int>(surfaces_.size()), threads, [&](int t) {
    if (!surfaces_[t] || options_.surface_weight <= 0) return;
    auto frame = std::make_unique<Frame>();
    const Vertices& targets = *map_targets_[t];
    frame->tree = std::make_unique<KdTree>(surfaces_[t]->V);
    frame->normals = vertex_normals(surfaces_[t]->V, surfaces_[t]->F);
    frame->reference.resize(targets.rows());
    for (Eigen::Index i = 0; i < targets.rows(); ++i) {
      const Eigen::Vector3d prior = targets.row(i).transpose();
      frame->reference[i] = frame->tree->nearest(prior.data());
    }
    if (options_.walk) {
      frame->adjacency = vertex_adjacency(surfaces_[t]->num_vertices(), surfaces_[t]->F);
      frame->last_closest = frame->reference;
    }
    frames_[t] = std::move(frame);
  });
}

SurfaceTargets::SurfaceTargets(SurfaceTargets&&) noexcept = default;
SurfaceTargets::~SurfaceTargets() = default;

Vertices SurfaceTargets::targets(int t, const Vertices& x) {
  Vertices out = *map_targets_[t];
  Frame* frame = frames_[t].get();
  if (!frame) return out;
  const Mesh& S = *surfaces_[t];
  std::vector<int> idx;
  std::vector<double> d2;
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    const Eigen::Vector3d xi = x.row(i).transpose();
    const Eigen::Vector3d prior = out.row(i).transpose();
    const Eigen::Vector3d nref = frame->normals.row(frame->reference[i]).transpose();
    if (options_.walk) {
      // The skinned vertex is near where it was (or near its map target, at first):
      // descend from there along the surface's edges, through vertices whose normals
      // agree with the reference, to the nearest such vertex.
      const auto [j, best] =
          descend_to_nearest(S.V, frame->normals, frame->adjacency, frame->last_closest[i], xi,
                             nref, options_.min_normal_dot);
      frame->last_closest[i] = j;
      idx.assign(1, j);
      d2.assign(1, best);
    } else {
      frame->tree->nearest(xi.data(), 4, idx, d2);
    }
    for (size_t c = 0; c < idx.size(); ++c) {
      if (std::sqrt(d2[c]) > max_distance_) break;
      const Eigen::Vector3d nj = frame->normals.row(idx[c]).transpose();
      if (nj.dot(nref) < options_.min_normal_dot) continue;
      const Eigen::Vector3d yj = S.V.row(idx[c]).transpose();
      const Eigen::Vector3d on_plane = xi - nj * nj.dot(xi - yj);
      out.row(i) =
          (options_.surface_weight * on_plane + (1 - options_.surface_weight) * prior).transpose();
      break;
    }
  }
  return out;
}

}  // namespace bsc

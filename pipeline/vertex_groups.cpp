#include "vertex_groups.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "median.h"
#include "parallel.h"
#include "polyline.h"
#include "triangle_bvh.h"

namespace bsc {

VertexGroups groups_from_bone_coordinates(const Skeleton& skeleton, const Vertices& V,
                                          const std::vector<BoneCoordinate>& coordinates,
                                          const VertexGroupOptions& options) {
  const int n = static_cast<int>(V.rows());
  const int joints = skeleton.size();
  VertexGroups g;
  g.vertex_joint.assign(n, 0);
  g.joint_groups.assign(joints, {});
  g.joint_radius.assign(joints, 0.0);
  if (joints == 0) return g;
  // For every joint, the vertices on its bones with their distance along the bone from it.
  std::vector<std::vector<std::pair<double, int>>> near(joints);
  for (int v = 0; v < n; ++v) {
    const BoneCoordinate& c = coordinates[v];
    if (c.joint < 0 || skeleton.joints[c.joint].parent < 0) continue;
    const int parent = skeleton.joints[c.joint].parent;
    const double length = (skeleton.joints[c.joint].position - skeleton.joints[parent].position).norm();
    g.vertex_joint[v] = c.t < 0.5 ? parent : c.joint;
    // Along the bone's line, so that a vertex past an end is as far as it is past it.
    near[parent].push_back({std::abs(c.t_line) * length, v});
    near[c.joint].push_back({std::abs(1.0 - c.t_line) * length, v});
  }
  // Local radius at a joint: median distance to their bone of its partition's vertices.
  std::vector<std::vector<double>> distances(joints);
  for (int v = 0; v < n; ++v) distances[g.vertex_joint[v]].push_back(coordinates[v].distance);
  for (int j = 0; j < joints; ++j) {
    if (distances[j].empty()) continue;
    g.joint_radius[j] = median_of(std::move(distances[j]));
  }
  std::vector<int> degree(joints, 0);
  for (int j = 0; j < joints; ++j)
    if (skeleton.joints[j].parent >= 0) ++degree[j], ++degree[skeleton.joints[j].parent];
  for (int j = 0; j < joints; ++j) {
    if (degree[j] <= 1 && options.end_caps) {  // an end: its whole cap (a hand, a foot, the head)
      for (int v = 0; v < n; ++v)
        if (g.vertex_joint[v] == j) g.joint_groups[j].push_back(v);
      continue;
    }
    auto& cand = near[j];
    if (cand.empty()) continue;
    std::sort(cand.begin(), cand.end());
    // Within core_width radii along every bone at j, at least min_core_vertices.
    const double width = options.core_width * g.joint_radius[j];
    size_t count = std::upper_bound(cand.begin(), cand.end(), std::make_pair(width, n)) - cand.begin();
    count = std::min(cand.size(), std::max<size_t>(count, options.min_core_vertices));
    for (size_t k = 0; k < count; ++k) g.joint_groups[j].push_back(cand[k].second);
    std::sort(g.joint_groups[j].begin(), g.joint_groups[j].end());
  }
  return g;
}

std::vector<BoneCoordinate> nearest_visible_bones(const Mesh& mesh, const Skeleton& skeleton, int threads) {
  const int n = mesh.num_vertices();
  std::vector<BoneCoordinate> coords(n);
  std::vector<int> bones;
  for (int j = 0; j < skeleton.size(); ++j)
    if (skeleton.joints[j].parent >= 0) bones.push_back(j);
  if (bones.empty()) return coords;
  const TriangleBvh bvh(mesh.V, mesh.F);
  const auto normals = vertex_normals(mesh.V, mesh.F);
  // Each path starts a little inside, a tenth of the vertex's mean edge length along the
  // inward normal, and no triangle is exempt: a path that leaves through the vertex's own
  // neighbourhood (towards a bone outside, e.g. a hand resting on a thigh) is blocked.
  std::vector<double> edge_sum(n, 0.0), edge_count(n, 0.0);
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.F(f, k), b = mesh.F(f, (k + 1) % 3);
      const double l = (mesh.V.row(a) - mesh.V.row(b)).norm();
      edge_sum[a] += l, edge_count[a] += 1;
      edge_sum[b] += l, edge_count[b] += 1;
    }
  parallel_for(n, threads, [&](int v) {
    const Eigen::Vector3d p = mesh.V.row(v).transpose();
    struct Candidate {
      double distance, t, t_line;
      int joint;
    };
    std::vector<Candidate> candidates;
    candidates.reserve(bones.size());
    for (int j : bones) {
      const Eigen::Vector3d a = skeleton.joints[skeleton.joints[j].parent].position, b = skeleton.joints[j].position;
      double t = 0;
      const double d = point_segment_distance(p, a, b, &t);
      const double len2 = (b - a).squaredNorm();
      candidates.push_back({d, t, len2 > 0 ? (p - a).dot(b - a) / len2 : t, j});
    }
    std::sort(candidates.begin(), candidates.end(),
              [](const Candidate& a, const Candidate& b) { return a.distance < b.distance; });
    const double nudge = edge_count[v] > 0 ? 0.1 * edge_sum[v] / edge_count[v] : 0.0;
    const Eigen::Vector3d start = p - nudge * normals.row(v).transpose();
    const Candidate* chosen = &candidates.front();
    for (const Candidate& c : candidates) {
      const Eigen::Vector3d a = skeleton.joints[skeleton.joints[c.joint].parent].position;
      const Eigen::Vector3d b = skeleton.joints[c.joint].position;
      const Eigen::Vector3d q = a + c.t * (b - a);
      if (!bvh.segment_hits(start, q)) {
        chosen = &c;
        break;
      }
    }
    coords[v] = {chosen->joint, chosen->t, chosen->t_line, chosen->distance};
  });
  return coords;
}

Vertices core_centroids(const Skeleton& skeleton, const Vertices& V, const VertexGroups& groups) {
  Vertices C = skeleton.positions();
  for (int j = 0; j < skeleton.size(); ++j) {
    const auto& core = groups.joint_groups[j];
    if (core.empty()) continue;
    Eigen::RowVector3d sum = Eigen::RowVector3d::Zero();
    for (int v : core) sum += V.row(v);
    C.row(j) = sum / static_cast<double>(core.size());
  }
  return C;
}

}  // namespace bsc

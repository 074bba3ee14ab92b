#include "human_layout.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace bsc {
namespace {

// Parent pointers of the tree rooted at `root` (-1 at the root and at dead nodes).
std::vector<int> tree_parents(const SkeletonGraph& g, int root) {
  std::vector<int> parent(g.adjacency.size(), -1);
  std::vector<char> seen(g.adjacency.size(), 0);
  std::vector<int> stack = {root};
  seen[root] = 1;
  while (!stack.empty()) {
    const int n = stack.back();
    stack.pop_back();
    for (int k : g.adjacency[n])
      if (!seen[k]) {
        seen[k] = 1;
        parent[k] = n;
        stack.push_back(k);
      }
  }
  return parent;
}

// The median of three nodes of a tree: the one node on all three pairwise paths.
int tree_median(const SkeletonGraph& g, int a, int b, int c) {
  const auto pab = tree_path(g, a, b);
  const auto da = tree_distances(g, a), db = tree_distances(g, b), dc = tree_distances(g, c);
  int best = pab.front();
  double best_sum = std::numeric_limits<double>::infinity();
  for (int n : pab) {
    const double s = da[n] + db[n] + dc[n];
    if (s < best_sum) best_sum = s, best = n;
  }
  return best;
}

Eigen::Vector3d pos(const SkeletonGraph& g, int n) { return g.position.row(n).transpose(); }

Eigen::Vector3d flatten(const Eigen::Vector3d& v, const Eigen::Vector3d& up) { return v - v.dot(up) * up; }

// The point at fraction f of the path's length.
Eigen::Vector3d along(const SkeletonGraph& g, const std::vector<int>& path, double f) {
  Polyline line;
  for (int n : path) line.points.push_back(pos(g, n));
  line.update();
  return line.at(f * line.length());
}

}  // namespace

std::vector<double> tree_distances(const SkeletonGraph& g, int source) {
  std::vector<double> d(g.adjacency.size(), std::numeric_limits<double>::infinity());
  std::vector<int> stack = {source};
  d[source] = 0;
  while (!stack.empty()) {
    const int n = stack.back();
    stack.pop_back();
    for (int k : g.adjacency[n])
      if (!std::isfinite(d[k])) {
        d[k] = d[n] + (g.position.row(n) - g.position.row(k)).norm();
        stack.push_back(k);
      }
  }
  return d;
}

std::vector<int> tree_path(const SkeletonGraph& g, int a, int b) {
  const auto parent = tree_parents(g, b);
  std::vector<int> path;
  for (int n = a; n != -1; n = parent[n]) path.push_back(n);
  if (path.back() != b) return {};
  return path;
}

HumanLayout find_human_layout(SkeletonGraph& g, const Vertices& original) {
  HumanLayout h;
  std::vector<int> ends;
  for (int k : g.keys)
    if (g.degree(k) == 1) ends.push_back(k);
  if (ends.size() != 5) {
    h.problem = ends.size() < 5 ? "only " + std::to_string(ends.size()) + " limb extremities found (a person has 5)"
                                : std::to_string(ends.size()) + " extremities found (a person has 5)";
    return h;
  }
  std::vector<std::vector<double>> dist;
  for (int e : ends) dist.push_back(tree_distances(g, e));

  // Head: smallest summed tree distance to the other ends.
  int head_i = 0;
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 5; ++i) {
    double s = 0;
    for (int j = 0; j < 5; ++j) s += dist[i][ends[j]];
    if (s < best) best = s, head_i = i;
  }
  h.head = ends[head_i];
  // For every other end: how far from the head its path joins another end's path to the
  // head (its attachment). Legs attach at the pelvis, arms higher up at the chest.
  std::vector<int> others;
  for (int i = 0; i < 5; ++i)
    if (i != head_i) others.push_back(i);
  std::vector<double> attach(4, 0.0), limb(4, 0.0);
  for (int a = 0; a < 4; ++a) {
    // The attachment is the closest-to-the-end median with the head and any other end.
    double far = std::numeric_limits<double>::infinity();
    for (int b = 0; b < 4; ++b) {
      if (b == a) continue;
      const int m = tree_median(g, ends[others[a]], ends[others[b]], h.head);
      far = std::min(far, dist[others[a]][m]);
    }
    limb[a] = far;                                      // end to its attachment
    attach[a] = dist[head_i][ends[others[a]]] - far;    // head to the attachment
  }
  std::vector<int> order = {0, 1, 2, 3};
  std::sort(order.begin(), order.end(), [&](int a, int b) { return attach[a] > attach[b]; });
  double reach = 0;
  for (int a = 0; a < 4; ++a) reach = std::max(reach, dist[head_i][ends[others[a]]]);
  if (attach[order[1]] - attach[order[2]] <= 0.05 * reach) {
    // Arms and legs leave the trunk at about the same place: legs are the longer limbs.
    std::sort(order.begin(), order.end(), [&](int a, int b) { return limb[a] > limb[b]; });
    h.notes.push_back("arms and legs leave the trunk at the same place; legs told apart by length");
  }
  const int feet[2] = {ends[others[order[0]]], ends[others[order[1]]]};
  const int hands[2] = {ends[others[order[2]]], ends[others[order[3]]]};

  // Centre the trunk junctions (see the header): pelvis first, then the chest.
  auto centre = [&](int a, int b) {
    const auto p = tree_path(g, a, b);
    double length = 0;
    for (size_t k = 0; k + 1 < p.size(); ++k) length += (g.position.row(p[k]) - g.position.row(p[k + 1])).norm();
    const int middle = g.node_on_path(p, 0.5 * length);
    g.move_branches_to(tree_path(g, a, b), middle);
    g.decompose();
    return middle;
  };
  h.chest = centre(hands[0], hands[1]);
  for (int k = 0; k < 2; ++k) h.arm_attach[k] = tree_median(g, hands[k], h.pelvis, h.head);
  if (h.arm_attach[0] != h.chest || h.arm_attach[1] != h.chest || h.pelvis == h.chest ||
      tree_median(g, feet[0], feet[1], h.head) != h.pelvis) {
    h.problem = "the trunk does not have the layout of a person (legs meeting at the pelvis, arms at the chest)";
    return h;
  }

  // Body frame.
  h.up = (pos(g, h.head) - pos(g, h.pelvis)).normalized();
  if (!h.up.allFinite()) {
    h.problem = "the head and the pelvis coincide";
    return h;
  }
  // Forward from the feet: the last fifth of each leg (ankle to toes) points forward.
  Eigen::Vector3d toes = Eigen::Vector3d::Zero();
  double toe_length = 0;
  for (int k = 0; k < 2; ++k) {
    const auto leg = tree_path(g, h.pelvis, feet[k]);
    const Eigen::Vector3d d = flatten(pos(g, feet[k]) - along(g, leg, 0.8), h.up);
    toes += d;
    toe_length += d.norm();
  }
  const double feet_agreement = toe_length > 0 ? toes.norm() / toe_length : 0.0;
  // Forward from the face: of the head's surface (above the middle of the neck path),
  // the point farthest from the neck-to-head axis is the nose (or the chin).
  Eigen::Vector3d face = Eigen::Vector3d::Zero();
  {
    const auto neck = tree_path(g, h.chest, h.head);
    Polyline line;
    for (int n : neck) line.points.push_back(pos(g, n));
    line.update();
    const Eigen::Vector3d base = line.at(0.5 * line.length()), top = pos(g, h.head);
    const Eigen::Vector3d axis = top - base;
    std::vector<char> in_head(g.adjacency.size(), 0);
    for (size_t k = 0; k < neck.size(); ++k)
      if (line.arclength[k] >= 0.5 * line.length()) in_head[neck[k]] = 1;
    double far = 0;
    for (Eigen::Index v = 0; v < original.rows(); ++v) {
      const int n = g.vertex_node[v];
      if (n < 0 || n >= static_cast<int>(in_head.size()) || !in_head[n]) continue;
      const Eigen::Vector3d p = original.row(v).transpose() - base;
      const double t = p.dot(axis) / axis.squaredNorm();
      if (t < 0 || t > 1) continue;
      const Eigen::Vector3d off = p - t * axis;
      if (off.norm() > far) far = off.norm(), face = off;
    }
    face = flatten(face, h.up);
  }
  Eigen::Vector3d forward;
  if (feet_agreement > 0.3 && toes.norm() > 0) {
    forward = toes.normalized();
    if (face.norm() > 0) {
      if (face.normalized().dot(forward) > 0) h.notes.push_back("front from the feet, confirmed by the face");
      else h.notes.push_back("front from the feet; the face points elsewhere (hair, hat or a turned head?)");
    } else {
      h.notes.push_back("front from the feet");
    }
  } else if (face.norm() > 0) {
    forward = face.normalized();
    h.notes.push_back("front from the face (the feet do not agree on a direction)");
  } else {
    h.problem = "no front direction (neither the feet nor the face give one)";
    return h;
  }
  h.forward = forward;
  h.left = h.up.cross(h.forward).normalized();

  // Sides: compare the two limbs near their roots (shoulders, hips) along `left`.
  auto side_of = [&](int attach_a, int end_a, int attach_b, int end_b) {
    const Eigen::Vector3d a = along(g, tree_path(g, attach_a, end_a), 0.25);
    const Eigen::Vector3d b = along(g, tree_path(g, attach_b, end_b), 0.25);
    return (a - b).dot(h.left) >= 0;  // true: a is the left one
  };
  const int arm_attach_in[2] = {h.arm_attach[0], h.arm_attach[1]};
  if (side_of(arm_attach_in[0], hands[0], arm_attach_in[1], hands[1])) {
    h.hand[0] = hands[0], h.hand[1] = hands[1];
    h.arm_attach[0] = arm_attach_in[0], h.arm_attach[1] = arm_attach_in[1];
  } else {
    h.hand[0] = hands[1], h.hand[1] = hands[0];
    h.arm_attach[0] = arm_attach_in[1], h.arm_attach[1] = arm_attach_in[0];
  }
  if (side_of(h.pelvis, feet[0], h.pelvis, feet[1])) h.foot[0] = feet[0], h.foot[1] = feet[1];
  else h.foot[0] = feet[1], h.foot[1] = feet[0];
  h.found = true;
  return h;
}

}  // namespace bsc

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
  // Each end's limb: the chain from the end to the first branch node (its attachment).
  std::vector<int> attach(5, -1);
  std::vector<double> limb(5, 0.0);
  for (int i = 0; i < 5; ++i)
    for (const auto& ch : g.chains)
      if (ch.a == ends[i] || ch.b == ends[i]) {
        attach[i] = ch.a == ends[i] ? ch.b : ch.a;
        limb[i] = ch.line.length();
      }
  // Legs: the two ends on one branch node with the longest limbs together (the legs
  // share the pelvis; the head and arms share the chest, and legs outreach arms).
  int leg_a = -1, leg_b = -1;
  double best_pair = -1;
  for (int i = 0; i < 5; ++i)
    for (int j = i + 1; j < 5; ++j)
      if (attach[i] == attach[j] && limb[i] + limb[j] > best_pair) best_pair = limb[i] + limb[j], leg_a = i, leg_b = j;
  if (leg_a < 0) {  // no two ends share a node: take the two longest limbs
    std::vector<int> by_length = {0, 1, 2, 3, 4};
    std::sort(by_length.begin(), by_length.end(), [&](int a, int b) { return limb[a] > limb[b]; });
    leg_a = by_length[0], leg_b = by_length[1];
    h.notes.emplace_back("the legs do not meet at one node; took the two longest limbs");
  }
  const int feet[2] = {ends[leg_a], ends[leg_b]};
  std::vector<int> rest;
  for (int i = 0; i < 5; ++i)
    if (i != leg_a && i != leg_b) rest.push_back(i);
  const int pelvis0 = tree_median(g, feet[0], feet[1], ends[rest[0]]);
  // Head among the other three: the arms are a symmetric pair (equal limbs), the head
  // continues the trunk's direction (pelvis -> where the end attaches).
  int head_i = rest[0];
  double best_score = std::numeric_limits<double>::infinity();
  for (int x = 0; x < 3; ++x) {
    const int a = rest[(x + 1) % 3], b = rest[(x + 2) % 3];
    const double asym = std::abs(limb[a] - limb[b]) / std::max({limb[a], limb[b], 1e-12});
    const Eigen::Vector3d trunk = pos(g, attach[rest[x]]) - pos(g, pelvis0);
    const Eigen::Vector3d out = pos(g, ends[rest[x]]) - pos(g, attach[rest[x]]);
    const double align = trunk.norm() > 0 && out.norm() > 0 ? trunk.normalized().dot(out.normalized()) : 0.0;
    const double score = asym - 0.5 * align;
    if (score < best_score) best_score = score, head_i = rest[x];
  }
  h.head = ends[head_i];
  int hands[2], found = 0;
  for (int i : rest)
    if (i != head_i) hands[found++] = ends[i];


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
  h.pelvis = centre(feet[0], feet[1]);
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
  // Forward from the legs. The foot sticks out forward from the shin's axis (the heel
  // hardly backward): the centroid of the surface owned by the leg's last quarter lies
  // in front of the line through the shin (the leg path between 55% and 75%). A bent knee
  // sticks out forward from the hip-to-ankle chord (a hinge that bends one way only). A
  // straight leg gives no knee vector, so the sum weighs whatever the pose shows.
  // (The path's end node itself is no guide: it sits at the centre of the foot it owns.)
  Eigen::Vector3d legs_forward = Eigen::Vector3d::Zero();
  double cue_length = 0;
  for (int k = 0; k < 2; ++k) {
    const auto leg = tree_path(g, h.pelvis, feet[k]);
    Polyline line;
    for (int n : leg) line.points.push_back(pos(g, n));
    line.update();
    const double L = line.length();
    std::vector<char> distal(g.adjacency.size(), 0);
    for (size_t q = 0; q < leg.size(); ++q)
      if (line.arclength[q] >= 0.75 * L) distal[leg[q]] = 1;
    Eigen::Vector3d foot = Eigen::Vector3d::Zero();
    int count = 0;
    for (Eigen::Index v = 0; v < original.rows(); ++v) {
      const int n = g.vertex_node[v];
      if (n >= 0 && n < static_cast<int>(distal.size()) && distal[n]) foot += original.row(v).transpose(), ++count;
    }
    const Eigen::Vector3d s0 = line.at(0.55 * L), s1 = line.at(0.75 * L);
    Eigen::Vector3d toes = Eigen::Vector3d::Zero();
    if (count > 0 && (s1 - s0).norm() > 0) {
      foot /= count;
      const Eigen::Vector3d axis = (s1 - s0).normalized();
      toes = flatten(foot - s0 - (foot - s0).dot(axis) * axis, h.up);
    }
    const Eigen::Vector3d a = line.at(0.15 * L), b = line.at(0.75 * L);
    Eigen::Vector3d knee = Eigen::Vector3d::Zero();
    for (double f = 0.25; f < 0.66; f += 0.02) {
      const Eigen::Vector3d p = line.at(f * L);
      double t = 0;
      point_segment_distance(p, a, b, &t);
      const Eigen::Vector3d off = p - (a + t * (b - a));
      if (off.norm() > knee.norm()) knee = off;
    }
    knee = flatten(knee, h.up);
    legs_forward += toes + knee;
    cue_length += toes.norm() + knee.norm();
  }
  const double feet_agreement = cue_length > 0 ? legs_forward.norm() / cue_length : 0.0;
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
  if (feet_agreement > 0.3 && legs_forward.norm() > 0) {
    forward = legs_forward.normalized();
    if (face.norm() > 0) {
      if (face.normalized().dot(forward) > 0) h.notes.push_back("front from the feet and knees, confirmed by the face");
      else h.notes.push_back("front from the feet and knees; the face points elsewhere (hair, hat or a turned head?)");
    } else {
      h.notes.push_back("front from the feet and knees");
    }
  } else if (face.norm() > 0) {
    forward = face.normalized();
    h.notes.push_back("front from the face (feet and knees do not agree on a direction)");
  } else {
    h.problem = "no front direction (neither the legs nor the face give one)";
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

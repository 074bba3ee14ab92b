#include "joint_skeleton.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <numeric>
#include <utility>

#include "median.h"
#include "polyline.h"
#include "winding_number.h"

namespace bsc {
namespace {

// A joint placed on the cleaned graph: at a key node, or at arclength s on a chain.
struct Placed {
  std::string name;
  int key = -1;
  int chain = -1;
  double s = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

// A path of graph nodes with its polyline and radii, and where each of its edges lies on
// the chains, so that a place along the path becomes a (chain, arclength) pair.
struct GraphPath {
  std::vector<int> nodes;
  Polyline line;
  std::vector<double> radius;
  double median_radius() const { return median_of(radius); }
};

class Builder {
 public:
  Builder(const Mesh& mesh, const SkeletonGraph& g, const JointSkeletonOptions& o)
      : mesh_(mesh), g_(g), options_(o) {
    for (size_t c = 0; c < g.chains.size(); ++c) {
      const auto& nodes = g.chains[c].nodes;
      for (size_t k = 0; k + 1 < nodes.size(); ++k)
        edge_chain_[std::minmax(nodes[k], nodes[k + 1])] = static_cast<int>(c);
    }
    covered_.assign(g.chains.size(), 0);
    diagonal_ = principal_box_diagonal(mesh.V);
  }

  GraphPath path(int a, int b) const {
    GraphPath p;
    p.nodes = tree_path(g_, a, b);
    for (int n : p.nodes) {
      p.line.points.push_back(g_.position.row(n).transpose());
      p.radius.push_back(g_.radius[n]);
    }
    p.line.update();
    // The curve skeleton zigzags inside baggy clothes, which inflates arclength unevenly
    // (a limb's path comes out 10-20% longer than the limb). Measure along a smoothed
    // copy: a moving average over one local radius each way, twice; ends fixed.
    const double window = p.median_radius();
    for (int pass = 0; pass < 2 && window > 0; ++pass) {
      std::vector<Eigen::Vector3d> smooth = p.line.points;
      const auto& a = p.line.arclength;
      for (size_t k = 1; k + 1 < smooth.size(); ++k) {
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        int count = 0;
        for (size_t i = 0; i < smooth.size(); ++i)
          if (std::abs(a[i] - a[k]) <= window) sum += p.line.points[i], ++count;
        smooth[k] = sum / count;
      }
      p.line.points = smooth;
      p.line.update();
    }
    return p;
  }

  double tolerance(double radius) const {
    return std::max(options_.bend_tolerance * radius, options_.min_tolerance * diagonal_);
  }

  // Arclength S along a path -> a joint on a chain (or at a key node when it lands there).
  Placed on_graph(const GraphPath& p, double S, const std::string& name) {
    Placed j;
    j.name = name;
    const auto& a = p.line.arclength;
    const int segments = static_cast<int>(p.nodes.size()) - 1;
    if (segments < 1) {
      j.key = p.nodes.front();
      j.position = g_.position.row(j.key).transpose();
      return j;
    }
    int i = static_cast<int>(std::upper_bound(a.begin(), a.end(), S) - a.begin()) - 1;
    i = std::clamp(i, 0, segments - 1);
    const double span = a[i + 1] - a[i];
    const double u = span > 0 ? std::clamp((S - a[i]) / span, 0.0, 1.0) : 0.0;
    const int c = edge_chain_.at(std::minmax(p.nodes[i], p.nodes[i + 1]));
    const auto& chain = g_.chains[c];
    const int ka = g_.index_in_chain(c, p.nodes[i]), kb = g_.index_in_chain(c, p.nodes[i + 1]);
    j.chain = c;
    j.s = chain.line.arclength[ka] + u * (chain.line.arclength[kb] - chain.line.arclength[ka]);
    j.position = chain.line.at(j.s);
    return j;
  }

  void cover(const GraphPath& p) {
    for (size_t k = 0; k + 1 < p.nodes.size(); ++k) covered_[edge_chain_.at(std::minmax(p.nodes[k], p.nodes[k + 1]))] = 1;
  }

  // The strongest bend of the path within arclengths [lo, hi] (bend measured at scale h)
  // if it exceeds the tolerance (then *bent is set), else `fallback`; everything clamped
  // to the path. Chords reach no nearer the path's start than `chord_floor`.
  double pick(const GraphPath& p, double lo, double hi, double fallback, double h,
              double chord_floor = 0.0, bool* bent = nullptr) const {
    const double L = p.line.length();
    lo = std::clamp(lo, 0.0, L);
    hi = std::clamp(hi, lo, L);
    const double tol = tolerance(p.median_radius());
    // The path's first segment joins the trunk junction, which may have been moved to the
    // trunk's centre (human_layout.h): its corner is no joint, so chords stop short of it.
    const double floor =
        std::max(chord_floor, p.line.arclength.size() > 1 ? p.line.arclength[1] : 0.0);
    double best = tol, best_s = std::clamp(fallback, lo, hi);
    for (size_t k = 0; k < p.line.points.size(); ++k) {
      const double s = p.line.arclength[k];
      if (s < lo || s > hi || s <= floor) continue;
      const double scale = std::max(h, 1.5 * p.radius[k]);
      const double b = point_segment_distance(p.line.at(s), p.line.at(std::max(s - scale, floor)),
                                              p.line.at(std::min(s + scale, L)));
      if (b > best) best = b, best_s = s;
    }
    if (bent) *bent = best > tol;
    return best_s;
  }

  // Typical joint places come from a person's segment lengths (Drillis & Contini 1966,
  // in units of stature: half shoulder width 0.13, upper arm 0.186, forearm 0.146, hand
  // 0.108, thigh 0.245, shank 0.246); where the limb bends near such a place, the joint
  // goes to the bend instead. Two anchors behave differently over poses (measured on the
  // crane sequence): an arm's path from the chest centre to the hand's end node keeps its
  // length (0.66-0.77 m), so arm joints are fractions of it; a leg's path from the pelvis
  // does not (0.89-1.14 m: the leg junction wanders between crotch and belly), but the
  // path from the head's end node to a foot's end node does (1.94-2.06 m, +-2%). So leg
  // joints are measured from the foot's end by fractions of that length H, which is about
  // 1.1 statures (it includes the foot and the path's wiggles).

  // Shoulder, elbow, wrist: fractions of the arm path (0.13 : 0.186 : 0.146 plus ~0.06
  // for the wrist to the hand's end node).
  void place_arm(const GraphPath& p, const std::string& side) {
    const double L = p.line.length();
    const double h = 0.1 * L;
    bool shoulder_bent = false;
    double s0 = pick(p, 0.1 * L, 0.35 * L, 0.25 * L, h, 0.0, &shoulder_bent);
    // Where no bend marks the shoulder, the path's first node does when it lies in the
    // shoulder's window: the curve skeleton's arm leaves the spine there (the first segment
    // only runs from the trunk's centre to it). CesiumMan, whose shoulders sit close to the
    // spine: shoulders 5.1 / 4.4 cm from the true ones against 9.9 / 11.3 cm at 0.25 L
    // (elbows 7.2 / 2.1 against 10.5 / 11.4 cm), skinning RMSE 0.775 -> 0.699 %; crane:
    // shoulders 1.3-1.6 cm further out, 1.1225 -> 1.1189 %.
    if (!shoulder_bent && p.line.arclength.size() > 2) {
      const double branch = p.line.arclength[1];
      if (branch >= 0.1 * L && branch <= 0.35 * L) s0 = branch;
    }
    double s2 = pick(p, 0.8 * L, 0.96 * L, 0.885 * L, h);
    // The elbow's window follows the outer two: 59% of the way, +-20%.
    double s1 = pick(p, s0 + 0.39 * (s2 - s0), s0 + 0.79 * (s2 - s0), s0 + 0.59 * (s2 - s0), h);
    const double gap = 0.03 * L;
    s0 = std::clamp(s0, gap, L - 3 * gap);
    s1 = std::clamp(s1, s0 + gap, L - 2 * gap);
    s2 = std::clamp(s2, s1 + gap, L - gap);
    placed_.push_back(on_graph(p, s0, "shoulder" + side));
    placed_.push_back(on_graph(p, s1, "elbow" + side));
    placed_.push_back(on_graph(p, s2, "wrist" + side));
    cover(p);
  }

  // Ankle and knee back from the foot's end node (ankle to the foot's end ~0.08 H, shank
  // 0.224 H); the hip a thigh length (0.223 H) up the path from the knee. The leg path
  // starts at the curve skeleton's leg junction, which often sits low (baggy trousers
  // split at mid-thigh): when the path is shorter than a thigh, the hip continues from the
  // junction along the body's up axis. Near the midline the hip moves sideways by half
  // the hip-joint spacing (0.05 stature = 0.045 H). Returns the hip position.
  Eigen::Vector3d place_leg(const GraphPath& p, const std::string& side, double H,
                            const Eigen::Vector3d& sideways, const Eigen::Vector3d& up) {
    const double L = p.line.length();
    const double h = 0.1 * H;  // the scale a bend is measured at: above the zigzags of baggy trousers
    const double gap = 0.03 * L;
    double ankle = pick(p, L - 0.15 * H, L - 0.03 * H, L - 0.08 * H, h);
    // The knee's chords stop 0.03 H above its window: where the leg path starts above the
    // hips (CesiumMan), a chord reaching up to the hip's corner made the corner's bend the
    // knee's (its knee 15 cm up the thigh, skinning RMSE 0.957 % against 0.775 %). Reaching
    // 0.06 H above still does so. On 17 other crane poses, against the knees the crane's
    // rig puts there: stopping at the window itself moved two knees off them; 0.03 H moves
    // one, onto them (frame 155), frame 0 is unchanged.
    double knee =
        pick(p, ankle - 0.30 * H, ankle - 0.16 * H, ankle - 0.224 * H, h, ankle - 0.33 * H);
    ankle = std::clamp(ankle, 2 * gap, L - gap);
    knee = std::clamp(knee, gap, ankle - gap);
    const double at = knee - 0.223 * H;
    const Eigen::Vector3d junction = p.line.points.front();
    Eigen::Vector3d hip = at >= 0 ? p.line.at(at) : Eigen::Vector3d(junction - at * up);
    const double off_midline = (hip - junction).norm() / (0.09 * H);
    hip += 0.045 * H * std::max(0.0, 1.0 - off_midline) * sideways;
    // On the graph the hip sits between the junction and the knee.
    Placed j = on_graph(p, std::clamp(at, gap, knee - gap), "hip" + side);
    if (hip.allFinite()) j.position = hip;
    placed_.push_back(j);
    placed_.push_back(on_graph(p, knee, "knee" + side));
    placed_.push_back(on_graph(p, ankle, "ankle" + side));
    cover(p);
    return j.position;
  }

  void place_human(const HumanLayout& h) {
    const char* side[2] = {"_l", "_r"};
    key_names_[h.pelvis] = "pelvis";
    key_names_[h.chest] = "chest";
    key_names_[h.head] = "head";
    for (int k = 0; k < 2; ++k) {
      key_names_[h.hand[k]] = std::string("hand") + side[k];
      key_names_[h.foot[k]] = std::string("foot") + side[k];
    }
    const double H = (path(h.head, h.foot[0]).line.length() + path(h.head, h.foot[1]).line.length()) / 2;
    Eigen::Vector3d hips = Eigen::Vector3d::Zero();
    for (int k = 0; k < 2; ++k) {
      place_arm(path(h.arm_attach[k], h.hand[k]), side[k]);
      hips += 0.5 * place_leg(path(h.pelvis, h.foot[k]), side[k], H, k == 0 ? h.left : Eigen::Vector3d(-h.left), h.up);
    }
    // The pelvis between the hips.
    key_position_[h.pelvis] = hips;
    // Spine: two joints at thirds between the pelvis (where it now is, between the hips,
    // projected onto the spine path) and the chest, unless a junction sits close by; every
    // joint strictly between pelvis and chest is named spine_1, spine_2... from the pelvis.
    const GraphPath spine = path(h.pelvis, h.chest);
    cover(spine);
    const double L = spine.line.length();
    const double start = std::min(spine.line.project(hips, 0, static_cast<int>(spine.line.points.size()) - 1), 0.5 * L);
    std::vector<std::pair<double, int>> on_spine;  // (arclength, key node or -1 - placed index)
    for (size_t k = 1; k + 1 < spine.nodes.size(); ++k)
      if (g_.is_key(spine.nodes[k])) on_spine.push_back({spine.line.arclength[k], spine.nodes[k]});
    for (double f : {1.0 / 3.0, 2.0 / 3.0}) {
      const double s = start + f * (L - start);
      bool near_key = false;
      for (const auto& [sk, key] : on_spine) near_key |= std::abs(sk - s) < 0.15 * (L - start);
      if (near_key || L <= 0) continue;
      placed_.push_back(on_graph(spine, s, ""));
      on_spine.push_back({s, -1 - static_cast<int>(placed_.size() - 1)});
    }
    std::sort(on_spine.begin(), on_spine.end());
    for (size_t k = 0; k < on_spine.size(); ++k) {
      const std::string name = "spine_" + std::to_string(k + 1);
      const int id = on_spine[k].second;
      if (id >= 0) key_names_[id] = name;
      else placed_[-1 - id].name = name;
    }
    const GraphPath neck = path(h.chest, h.head);
    cover(neck);
    placed_.push_back(on_graph(neck, place_neck(neck), "neck"));
  }

  // The neck on the path from the chest to the head's end: its narrowest node (outside the
  // path's last 35 %, the head) when that is clearly narrower than the head (< 0.6 of the
  // head's median node radius), else the strongest bend in 25-65 % of the way, else 45 %.
  // CesiumMan's neck is a narrow node below a large head (radius 0.05 against 0.14 m): the
  // neck 5.5 cm from the true one against 17.7 cm inside the head, skinning RMSE 0.699 ->
  // 0.659 %. No narrow node on the crane's paths (head 0.085 m, the node below it 0.19 m):
  // its necks stay where they were, in frame 0 and 17 other poses.
  double place_neck(const GraphPath& neck) const {
    const double N = neck.line.length();
    if (neck.radius.empty()) return pick(neck, 0.25 * N, 0.65 * N, 0.45 * N, 0.1 * N);
    std::vector<double> head_radii{neck.radius.back()};
    int narrowest = -1;
    for (size_t k = 1; k + 1 < neck.nodes.size(); ++k) {
      const double s = neck.line.arclength[k];
      if (s > 0.65 * N)
        head_radii.push_back(neck.radius[k]);
      else if (s >= 0.15 * N && (narrowest < 0 || neck.radius[k] < neck.radius[narrowest]))
        narrowest = static_cast<int>(k);
    }
    if (narrowest >= 0 && neck.radius[narrowest] < 0.6 * median_of(std::move(head_radii)))
      return neck.line.arclength[narrowest];
    return pick(neck, 0.25 * N, 0.65 * N, 0.45 * N, 0.1 * N);
  }

  // Douglas-Peucker on every chain no template covered.
  void place_generic() {
    for (size_t c = 0; c < g_.chains.size(); ++c) {
      if (covered_[c]) continue;
      const auto& chain = g_.chains[c];
      const auto kept = douglas_peucker(chain.line.points, tolerance(median_of(chain.radius)));
      for (size_t k = 1; k + 1 < kept.size(); ++k) {
        Placed j;
        j.chain = static_cast<int>(c);
        j.s = chain.line.arclength[kept[k]];
        j.position = chain.line.points[kept[k]];
        placed_.push_back(j);
      }
    }
  }

  JointSkeletonResult finish(const HumanLayout& layout, bool human) {
    JointSkeletonResult result;
    // All joints: key nodes first, then the placed ones.
    std::vector<Placed> joints;
    std::map<int, int> key_joint;
    for (int k : g_.keys) {
      Placed j;
      j.key = k;
      j.position = g_.position.row(k).transpose();
      if (auto it = key_position_.find(k); it != key_position_.end()) j.position = it->second;
      if (auto it = key_names_.find(k); it != key_names_.end()) j.name = it->second;
      key_joint[k] = static_cast<int>(joints.size());
      joints.push_back(j);
    }
    for (const auto& p : placed_) {
      if (p.key >= 0) {  // landed on a key node: name it if unnamed
        auto& j = joints[key_joint.at(p.key)];
        if (j.name.empty()) j.name = p.name;
        continue;
      }
      joints.push_back(p);
    }
    const int n = static_cast<int>(joints.size());
    // Joints along each chain, in arclength order (its keys at both ends).
    std::vector<std::vector<std::pair<double, int>>> on_chain(g_.chains.size());
    for (size_t c = 0; c < g_.chains.size(); ++c) {
      on_chain[c].push_back({0.0, key_joint.at(g_.chains[c].a)});
      on_chain[c].push_back({g_.chains[c].line.length(), key_joint.at(g_.chains[c].b)});
    }
    for (int j = 0; j < n; ++j)
      if (joints[j].chain >= 0) on_chain[joints[j].chain].push_back({joints[j].s, j});
    std::vector<std::vector<int>> adjacency(n);
    for (auto& list : on_chain) {
      std::stable_sort(list.begin(), list.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
      for (size_t k = 0; k + 1 < list.size(); ++k) {
        adjacency[list[k].second].push_back(list[k + 1].second);
        adjacency[list[k + 1].second].push_back(list[k].second);
      }
    }
    // Root: the pelvis, or the joint with the smallest largest distance to an end
    // (a branch joint when there is one).
    int root = 0;
    if (human) {
      root = key_joint.at(layout.pelvis);
    } else {
      auto lengths_from = [&](int s) {
        std::vector<double> d(n, std::numeric_limits<double>::infinity());
        std::vector<int> stack = {s};
        d[s] = 0;
        while (!stack.empty()) {
          const int a = stack.back();
          stack.pop_back();
          for (int b : adjacency[a])
            if (!std::isfinite(d[b])) {
              d[b] = d[a] + (joints[a].position - joints[b].position).norm();
              stack.push_back(b);
            }
        }
        return d;
      };
      bool any_branch = false;
      for (int j = 0; j < n; ++j) any_branch |= adjacency[j].size() >= 3;
      double best = std::numeric_limits<double>::infinity();
      for (int j = 0; j < n; ++j) {
        if (any_branch && adjacency[j].size() < 3) continue;
        const auto d = lengths_from(j);
        double worst = 0;
        for (int e = 0; e < n; ++e)
          if (adjacency[e].size() <= 1) worst = std::max(worst, d[e]);
        if (worst < best - 1e-12) best = worst, root = j;
      }
    }
    // Depth-first preorder from the root: parents before children, limbs contiguous.
    // Children in the order of a person's canonical joint list, else as found.
    static const std::vector<std::string> canonical = {
        "pelvis", "spine_1", "spine_2", "spine_3", "spine_4", "chest", "neck", "head",
        "shoulder_l", "elbow_l", "wrist_l", "hand_l", "shoulder_r", "elbow_r", "wrist_r", "hand_r",
        "hip_l", "knee_l", "ankle_l", "foot_l", "hip_r", "knee_r", "ankle_r", "foot_r"};
    auto rank = [&](int j) {
      const auto it = std::find(canonical.begin(), canonical.end(), joints[j].name);
      return it == canonical.end() ? static_cast<int>(canonical.size()) : static_cast<int>(it - canonical.begin());
    };
    std::vector<int> parent(n, -1), order;
    std::vector<char> seen(n, 0);
    std::vector<int> stack = {root};
    seen[root] = 1;
    while (!stack.empty()) {
      const int a = stack.back();
      stack.pop_back();
      order.push_back(a);
      std::vector<int> kids;
      for (int b : adjacency[a])
        if (!seen[b]) {
          seen[b] = 1;
          parent[b] = a;
          kids.push_back(b);
        }
      std::stable_sort(kids.begin(), kids.end(), [&](int x, int y) { return rank(x) > rank(y); });
      for (int b : kids) stack.push_back(b);  // reversed: the best rank is popped first
    }
    std::vector<int> index(n, -1);
    for (int k = 0; k < static_cast<int>(order.size()); ++k) index[order[k]] = k;
    Skeleton& s = result.skeleton;
    for (int k = 0; k < static_cast<int>(order.size()); ++k) {
      const Placed& p = joints[order[k]];
      Joint j;
      j.name = p.name.empty() ? "joint_" + std::to_string(k) : p.name;
      j.parent = parent[order[k]] < 0 ? -1 : index[parent[order[k]]];
      j.position = p.position;
      s.joints.push_back(j);
    }

    // Bone coordinates: each vertex to its nearest bone seen through the inside. (The
    // curve skeleton's ownership is not used here: inside a wide trunk it is lopsided.)
    // These groups (end caps included) only place the joints; the ones handed on are
    // found again below, around the joints where they end up.
    const VertexGroups placing =
        groups_from_bone_coordinates(s, mesh_.V, nearest_visible_bones(mesh_, s), options_.groups);

    // Every joint to the centre of the limb at it (its core's centroid) when that centre
    // is inside; a joint still outside is pulled in along its bones.
    const Vertices current = s.positions();
    const Vertices centres = core_centroids(s, mesh_.V, placing);
    Vertices both(2 * s.size(), 3);
    both << current, centres;
    const Eigen::VectorXd w = winding_numbers(mesh_.V, mesh_.F, both);
    std::vector<int> outside;
    for (int j = 0; j < s.size(); ++j) {
      const bool centre_in = is_inside(w[s.size() + j]), joint_in = is_inside(w[j]);
      if (options_.recentre_joints && centre_in) s.joints[j].position = centres.row(j).transpose();
      if (!centre_in && !joint_in) outside.push_back(j);
    }
    std::string still_outside;
    for (int j : outside) {
      // Candidates: points along the bones to the neighbours, nearest first.
      std::vector<int> neighbours;
      if (s.joints[j].parent >= 0) neighbours.push_back(s.joints[j].parent);
      for (int k = 0; k < s.size(); ++k)
        if (s.joints[k].parent == j) neighbours.push_back(k);
      Vertices candidates(5 * neighbours.size(), 3);
      for (size_t k = 0; k < neighbours.size(); ++k)
        for (int step = 0; step < 5; ++step) {
          const double t = 0.1 * (step + 1);
          candidates.row(5 * k + step) =
              ((1 - t) * s.joints[j].position + t * s.joints[neighbours[k]].position).transpose();
        }
      const Eigen::VectorXd wc = winding_numbers(mesh_.V, mesh_.F, candidates);
      int found = -1;
      for (int step = 0; step < 5 && found < 0; ++step)
        for (size_t k = 0; k < neighbours.size() && found < 0; ++k)
          if (is_inside(wc[5 * k + step])) found = static_cast<int>(5 * k + step);
      if (found >= 0) s.joints[j].position = candidates.row(found).transpose();
      else still_outside += (still_outside.empty() ? "" : ", ") + s.joints[j].name;
    }
    if (!still_outside.empty()) result.notes.push_back("joint(s) outside the surface: " + still_outside);
    // The groups the transfer carries, from the joints where they now are (the first ones
    // belonged to the joints before they moved to their centres), and a ring core at an end
    // joint too, as a given skeleton gets (a cap's centroid is the extremity's, not the
    // joint's; the caps still place the end joints above). Skinning RMSE: CesiumMan extracted
    // 0.659 -> 0.607 % (groups again) -> 0.578 % (and rings), crane 1.1189 -> 1.1178 ->
    // 1.1159 %.
    VertexGroupOptions carried = options_.groups;
    carried.end_caps = false;
    result.groups =
        groups_from_bone_coordinates(s, mesh_.V, nearest_visible_bones(mesh_, s), carried);
    const auto degree = joint_degrees(s);
    for (int d : degree) {
      result.ends += d == 1;
      result.branches += d >= 3;
    }
    return result;
  }

 private:
  const Mesh& mesh_;
  const SkeletonGraph& g_;
  JointSkeletonOptions options_;
  std::map<std::pair<int, int>, int> edge_chain_;
  std::vector<char> covered_;
  std::vector<Placed> placed_;
  std::map<int, std::string> key_names_;
  std::map<int, Eigen::Vector3d> key_position_;
  double diagonal_ = 1;

};

}  // namespace

std::vector<int> joint_degrees(const Skeleton& skeleton) {
  std::vector<int> d(skeleton.size(), 0);
  for (const auto& j : skeleton.joints)
    if (j.parent >= 0) {
      ++d[j.parent];
    }
  for (int j = 0; j < skeleton.size(); ++j)
    if (skeleton.joints[j].parent >= 0) ++d[j];
  return d;
}

JointSkeletonResult build_joint_skeleton(const Mesh& mesh, const CurveSkeleton& curve,
                                         const JointSkeletonOptions& options) {
  std::vector<std::string> notes;
  SkeletonGraph graph = build_skeleton_graph(curve, mesh.V, options.graph, notes);
  HumanLayout layout;
  if (options.recognise_human) {
    layout = find_human_layout(graph, mesh.V);
    if (!layout.found) notes.push_back("not recognised as a person: " + layout.problem);
    for (const auto& n : layout.notes) notes.push_back(n);
  }
  Builder builder(mesh, graph, options);
  const bool human = options.recognise_human && layout.found;
  if (human) builder.place_human(layout);
  builder.place_generic();
  JointSkeletonResult result = builder.finish(layout, human);
  result.human = human;
  for (const auto& n : result.notes) notes.push_back(n);
  result.notes = std::move(notes);
  result.graph = std::move(graph);
  result.layout = std::move(layout);
  return result;
}

}  // namespace bsc

#include "skeleton_graph.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <queue>
#include <set>

namespace bsc {
namespace {

void remove_from(std::vector<int>& list, int value) {
  list.erase(std::remove(list.begin(), list.end(), value), list.end());
}

// Local thickness: RMS distance of each node's owned vertices, smoothed over neighbours so
// that nodes owning few vertices get a sensible value.
std::vector<double> node_radii(const CurveSkeleton& curve, const Vertices& original,
                               const std::vector<std::vector<int>>& adjacency) {
  const int m = curve.num_nodes();
  std::vector<double> sum(m, 0.0), count(m, 0.0);
  for (size_t v = 0; v < curve.vertex_node.size(); ++v) {
    const int n = curve.vertex_node[v];
    if (n < 0) continue;
    sum[n] += (original.row(v) - curve.nodes.row(n)).squaredNorm();
    count[n] += 1;
  }
  std::vector<double> r(m, 0.0);
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<double> s2 = sum, c2 = count;
    for (int n = 0; n < m; ++n)
      for (int k : adjacency[n]) {
        s2[n] += sum[k];
        c2[n] += count[k];
      }
    sum = s2;
    count = c2;
  }
  for (int n = 0; n < m; ++n) r[n] = count[n] > 0 ? std::sqrt(sum[n] / count[n]) : 0.0;
  return r;
}

}  // namespace

void SkeletonGraph::decompose() {
  keys.clear();
  chains.clear();
  const int m = static_cast<int>(adjacency.size());
  for (int n = 0; n < m; ++n)
    if (alive[n] && is_key(n)) keys.push_back(n);
  // Each chain is met from both of its keys; remember the (key, first neighbour) pairs
  // already walked from the other side.
  std::set<std::pair<int, int>> walked;
  for (int a : keys) {
    for (int next : adjacency[a]) {
      if (walked.count({a, next})) continue;
      SkeletonChain c;
      c.a = a;
      c.nodes = {a};
      int prev = a, cur = next;
      while (!is_key(cur)) {
        c.nodes.push_back(cur);
        const int nxt = adjacency[cur][0] == prev ? adjacency[cur][1] : adjacency[cur][0];
        prev = cur;
        cur = nxt;
      }
      c.nodes.push_back(cur);
      c.b = cur;
      walked.insert({cur, prev});
      for (int n : c.nodes) c.line.points.push_back(position.row(n).transpose());
      for (int n : c.nodes) c.radius.push_back(radius[n]);
      c.line.update();
      chains.push_back(std::move(c));
    }
  }
}

int SkeletonGraph::index_in_chain(int c, int node) const {
  const auto& nodes = chains[c].nodes;
  const auto it = std::find(nodes.begin(), nodes.end(), node);
  return it == nodes.end() ? -1 : static_cast<int>(it - nodes.begin());
}

int SkeletonGraph::node_on_path(const std::vector<int>& path, double s) {
  Polyline line;
  for (int n : path) line.points.push_back(position.row(n).transpose());
  line.update();
  const auto& a = line.arclength;
  const double hair = 1e-6 * std::max(line.length(), 1e-12);
  for (size_t k = 0; k < path.size(); ++k)
    if (std::abs(a[k] - s) <= hair) return path[k];
  size_t k = static_cast<size_t>(std::upper_bound(a.begin(), a.end(), s) - a.begin());
  if (k == 0) return path.front();
  if (k >= path.size()) return path.back();
  const int u = path[k - 1], w = path[k];
  const double t = (s - a[k - 1]) / (a[k] - a[k - 1]);
  const int n = static_cast<int>(adjacency.size());
  position.conservativeResize(n + 1, 3);
  position.row(n) = (1 - t) * position.row(u) + t * position.row(w);
  radius.push_back((1 - t) * radius[u] + t * radius[w]);
  alive.push_back(1);
  adjacency.push_back({u, w});
  std::replace(adjacency[u].begin(), adjacency[u].end(), w, n);
  std::replace(adjacency[w].begin(), adjacency[w].end(), u, n);
  return n;
}

void SkeletonGraph::move_branches_to(const std::vector<int>& path, int target) {
  std::set<int> on_path(path.begin(), path.end());
  for (int n : path) {
    if (n == target) continue;
    std::vector<int> off;
    for (int k : adjacency[n])
      if (!on_path.count(k)) off.push_back(k);
    for (int k : off) {
      remove_from(adjacency[n], k);
      std::replace(adjacency[k].begin(), adjacency[k].end(), n, target);
      adjacency[target].push_back(k);
    }
  }
}

SkeletonGraph build_skeleton_graph(const CurveSkeleton& curve, const Vertices& original,
                                   const SkeletonGraphOptions& options, std::vector<std::string>& notes) {
  SkeletonGraph g;
  const int m = curve.num_nodes();
  g.position = curve.nodes;
  g.adjacency = curve.adjacency();
  g.alive.assign(m, 1);
  g.vertex_node = curve.vertex_node;
  g.radius = node_radii(curve, original, g.adjacency);
  std::vector<int> redirect(m);
  std::iota(redirect.begin(), redirect.end(), 0);
  auto owner = [&](int n) {
    while (redirect[n] != n) n = redirect[n];
    return n;
  };

  // 1. Cycles: keep a BFS spanning tree from the thickest node (inside the torso for a
  // person), so the broken edges are the ones farthest from the body's centre.
  {
    std::vector<std::vector<int>> tree(m);
    std::vector<char> seen(m, 0);
    std::vector<int> order(m);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return g.radius[a] > g.radius[b]; });
    int removed = 0, kept = 0;
    for (int start : order) {
      if (seen[start]) continue;
      std::queue<int> q;
      q.push(start);
      seen[start] = 1;
      while (!q.empty()) {
        const int n = q.front();
        q.pop();
        for (int k : g.adjacency[n]) {
          if (seen[k]) continue;
          seen[k] = 1;
          tree[n].push_back(k);
          tree[k].push_back(n);
          ++kept;
          q.push(k);
        }
      }
    }
    int total = 0;
    for (const auto& a : g.adjacency) total += static_cast<int>(a.size());
    removed = total / 2 - kept;
    g.adjacency = std::move(tree);
    g.cycles_broken = removed;
    if (removed > 0)
      notes.push_back("the curve skeleton has " + std::to_string(removed) +
                      " loop(s) (the surface has handles or touching parts); broken to make a tree");
    // Disconnected pieces (should not happen for a connected mesh): join each to the
    // nearest node of the largest piece.
    std::vector<int> comp(m, -1);
    int comps = 0;
    for (int s = 0; s < m; ++s) {
      if (comp[s] >= 0) continue;
      std::vector<int> stack = {s};
      comp[s] = comps;
      while (!stack.empty()) {
        const int n = stack.back();
        stack.pop_back();
        for (int k : g.adjacency[n])
          if (comp[k] < 0) {
            comp[k] = comps;
            stack.push_back(k);
          }
      }
      ++comps;
    }
    if (comps > 1) {
      std::vector<int> size(comps, 0);
      for (int n = 0; n < m; ++n) ++size[comp[n]];
      const int main = static_cast<int>(std::max_element(size.begin(), size.end()) - size.begin());
      for (int c = 0; c < comps; ++c) {
        if (c == main) continue;
        double best = std::numeric_limits<double>::infinity();
        int ba = -1, bb = -1;
        for (int a = 0; a < m; ++a) {
          if (comp[a] != c) continue;
          for (int b = 0; b < m; ++b)
            if (comp[b] == main) {
              const double d = (g.position.row(a) - g.position.row(b)).squaredNorm();
              if (d < best) best = d, ba = a, bb = b;
            }
        }
        g.adjacency[ba].push_back(bb);
        g.adjacency[bb].push_back(ba);
      }
      notes.push_back("the curve skeleton came in " + std::to_string(comps) + " pieces; joined at their closest nodes");
    }
  }

  auto kill_node = [&](int n, int into) {
    g.alive[n] = 0;
    redirect[n] = into;
    for (int k : g.adjacency[n]) remove_from(g.adjacency[k], n);
    g.adjacency[n].clear();
  };

  // 2. Prune short end branches, the shortest (relative to the junction's thickness)
  // first; each removal can turn its junction into a chain node and so lengthen the
  // remaining branch, hence one at a time.
  for (;;) {
    g.decompose();
    int worst = -1;
    double worst_ratio = options.prune_ratio;
    for (size_t c = 0; c < g.chains.size(); ++c) {
      const auto& ch = g.chains[c];
      const bool a_end = g.degree(ch.a) == 1, b_end = g.degree(ch.b) == 1;
      if (a_end == b_end) continue;  // not an end branch (or the whole skeleton)
      const int junction = a_end ? ch.b : ch.a;
      if (g.degree(junction) < 3) continue;
      const double r = g.radius[junction];
      if (!(r > 0)) continue;
      const double ratio = ch.line.length() / r;
      if (ratio < worst_ratio) {
        worst_ratio = ratio;
        worst = static_cast<int>(c);
      }
    }
    if (worst < 0) break;
    const auto ch = g.chains[worst];
    const int junction = g.degree(ch.a) == 1 ? ch.b : ch.a;
    for (int n : ch.nodes)
      if (n != junction) kill_node(n, junction);
    ++g.branches_pruned;
  }

  // 3. Merge branch nodes joined by a short chain into one node at the chain's middle.
  for (;;) {
    g.decompose();
    int best = -1;
    double best_ratio = options.merge_ratio;
    for (size_t c = 0; c < g.chains.size(); ++c) {
      const auto& ch = g.chains[c];
      if (ch.a == ch.b || g.degree(ch.a) < 3 || g.degree(ch.b) < 3) continue;
      if (g.degree(ch.a) + g.degree(ch.b) - 2 > options.max_merged_degree) continue;
      const double r = std::max(g.radius[ch.a], g.radius[ch.b]);
      if (!(r > 0)) continue;
      const double ratio = ch.line.length() / r;
      if (ratio < best_ratio) {
        best_ratio = ratio;
        best = static_cast<int>(c);
      }
    }
    if (best < 0) break;
    const auto ch = g.chains[best];
    const int keep = ch.a;
    const Eigen::Vector3d middle = ch.line.at(0.5 * ch.line.length());
    double r = 0;
    for (int n : ch.nodes) r = std::max(r, g.radius[n]);
    std::vector<int> outside;  // neighbours of the merged nodes not on the chain
    for (int n : ch.nodes)
      for (int k : g.adjacency[n])
        if (std::find(ch.nodes.begin(), ch.nodes.end(), k) == ch.nodes.end()) outside.push_back(k);
    for (int n : ch.nodes)
      if (n != keep) kill_node(n, keep);
    for (int k : g.adjacency[keep]) remove_from(g.adjacency[k], keep);
    g.adjacency[keep].clear();
    for (int k : outside) {
      if (std::find(g.adjacency[keep].begin(), g.adjacency[keep].end(), k) != g.adjacency[keep].end()) continue;
      g.adjacency[keep].push_back(k);
      g.adjacency[k].push_back(keep);
    }
    g.position.row(keep) = middle.transpose();
    g.radius[keep] = r;
    ++g.junctions_merged;
  }
  if (g.branches_pruned > 0)
    notes.push_back("pruned " + std::to_string(g.branches_pruned) + " short end branch(es) of the curve skeleton");
  if (g.junctions_merged > 0)
    notes.push_back("merged " + std::to_string(g.junctions_merged) + " pair(s) of nearby branch nodes");

  for (auto& n : g.vertex_node)
    if (n >= 0) n = owner(n);
  g.decompose();
  return g;
}

}  // namespace bsc

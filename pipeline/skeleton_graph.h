#pragma once
// The curve skeleton as a graph of chains: key nodes (ends, degree 1, and branch nodes,
// degree >= 3) joined by chains of degree-2 nodes. Built from a CurveSkeleton with the
// clean-up a joint skeleton needs: cycles broken into a tree, spurious short end branches
// pruned, nearby branch nodes merged. Every original vertex keeps an owner in the graph.
#include <string>
#include <vector>

#include "curve_skeleton.h"
#include "polyline.h"

namespace bsc {

struct SkeletonGraphOptions {
  // An end branch shorter than prune_ratio * (local radius at its branch node) is spurious
  // (a bump of cloth, a corner of a wide part) and is removed, shortest first.
  double prune_ratio = 1.5;
  // Two branch nodes joined by a chain shorter than merge_ratio * (the larger of their
  // local radii) are one junction split by the surgery (the torso often gives two).
  double merge_ratio = 2.0;
  // Merging never makes a node with more branches than this: surgery splits a 4-way
  // junction into two 3-way ones, while a 5-way one is more likely two real junctions
  // (a person's pelvis and chest, close together when the trunk is short or bent).
  int max_merged_degree = 4;
};

struct SkeletonChain {
  int a = -1, b = -1;       // key nodes at the two ends (a at arclength 0)
  std::vector<int> nodes;   // graph nodes along the chain, a first and b last
  Polyline line;            // their positions
  std::vector<double> radius;  // local radius at each point
};

struct SkeletonGraph {
  Vertices position;                      // per graph node (curve node ids; merged ones reused)
  std::vector<double> radius;             // local thickness per graph node
  std::vector<char> alive;
  std::vector<std::vector<int>> adjacency;
  std::vector<int> vertex_node;           // original vertex -> live graph node owning it
  // The chain decomposition of the live graph (filled by decompose()).
  std::vector<int> keys;                  // live nodes with degree != 2
  std::vector<SkeletonChain> chains;
  int cycles_broken = 0;
  int branches_pruned = 0;
  int junctions_merged = 0;

  int degree(int node) const { return static_cast<int>(adjacency[node].size()); }
  bool is_key(int node) const { return degree(node) != 2; }
  void decompose();
  // Index of `node` in chain c's node list.
  int index_in_chain(int c, int node) const;
  // A node at arclength s along the node path `path` (a tree path): an existing node when
  // one is within a hair of it, else a new node splitting the edge there.
  int node_on_path(const std::vector<int>& path, double s);
  // Re-attaches every branch hanging off `path` (neighbours of path nodes that are not on
  // the path) to `target`, a node of the path. Call decompose() afterwards.
  void move_branches_to(const std::vector<int>& path, int target);
};

// Builds the cleaned graph: notes describe what was changed (cycles, pruned, merged).
SkeletonGraph build_skeleton_graph(const CurveSkeleton& curve, const Vertices& original,
                                   const SkeletonGraphOptions& options, std::vector<std::string>& notes);

}  // namespace bsc

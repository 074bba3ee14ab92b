#pragma once
// Minimum-cost assignment of sources to targets over sparse candidate arcs, by successive
// shortest augmenting paths (Dijkstra on reduced costs, node potentials) from a greedy
// start. It solves the same problem as assignment.cpp's min-cost flow (each source to one
// candidate target or to an overflow of fixed cost, each target up to its capacity) to
// the same optimum, but only the sources the greedy start leaves over search, and each
// search stays near where it starts: on the final map's flows between aligned surfaces
// most sources keep their nearest target. LEMON's network simplex re-solves the whole
// graph, and its time grows with the candidate count that the map's quality asks for.
#include <cstdint>
#include <utility>
#include <vector>

namespace bsc {

struct SparseAssignmentResult {
  std::vector<int> target;  // per source: its target, or -1 when it took the overflow
  int64_t total_cost = 0;   // candidate costs plus overflow costs
};

// candidates[i]: (target, cost) pairs of source i, costs >= 0, each target at most once.
// capacity[j]: sources target j may take. overflow_cost: what leaving a source unassigned
// costs (the flow's source-to-sink arc).
SparseAssignmentResult sparse_min_cost_assignment(
    const std::vector<std::vector<std::pair<int, int64_t>>>& candidates,
    const std::vector<int>& capacity, int64_t overflow_cost);

}  // namespace bsc

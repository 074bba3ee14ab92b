#pragma once
// Minimum-cost flow on a plain arc list, solved with LEMON. Kept behind this small
// interface because LEMON 1.3 does not compile as C++20: this file's implementation is
// its own C++17 target (bsc_flow).
#include <cstdint>
#include <vector>

namespace bsc {

struct FlowArc {
  int from = 0;
  int to = 0;
  int capacity = 1;
  int64_t cost = 0;
};

enum class FlowAlgorithm { NetworkSimplex, CostScaling };

struct FlowResult {
  bool feasible = false;
  std::vector<int> flow;  // per arc
  int64_t total_cost = 0;
};

// supply[v] > 0: v sends that much; < 0: v takes that much; supplies must sum to zero.
FlowResult solve_min_cost_flow(int num_nodes, const std::vector<int>& supply, const std::vector<FlowArc>& arcs,
                               FlowAlgorithm algorithm = FlowAlgorithm::NetworkSimplex);

}  // namespace bsc

#include "min_cost_flow.h"

#include <lemon/cost_scaling.h>
#include <lemon/network_simplex.h>
#include <lemon/static_graph.h>

#include <algorithm>
#include <numeric>
#include <utility>

namespace bsc {

FlowResult solve_min_cost_flow(int num_nodes, const std::vector<int>& supply, const std::vector<FlowArc>& arcs,
                               FlowAlgorithm algorithm) {
  // StaticDigraph wants arcs sorted by source node; remember each arc's input position.
  std::vector<int> order(arcs.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return arcs[a].from < arcs[b].from; });
  std::vector<std::pair<int, int>> pairs;
  pairs.reserve(arcs.size());
  for (int i : order) pairs.emplace_back(arcs[i].from, arcs[i].to);

  lemon::StaticDigraph graph;
  graph.build(num_nodes, pairs.begin(), pairs.end());
  lemon::StaticDigraph::ArcMap<int> capacity(graph);
  lemon::StaticDigraph::ArcMap<int64_t> cost(graph);
  lemon::StaticDigraph::NodeMap<int> node_supply(graph);
  for (size_t k = 0; k < order.size(); ++k) {
    const auto arc = graph.arc(static_cast<int>(k));
    capacity[arc] = arcs[order[k]].capacity;
    cost[arc] = arcs[order[k]].cost;
  }
  for (int v = 0; v < num_nodes; ++v) node_supply[graph.node(v)] = supply[v];

  FlowResult result;
  result.flow.assign(arcs.size(), 0);
  lemon::StaticDigraph::ArcMap<int> flow(graph);
  if (algorithm == FlowAlgorithm::NetworkSimplex) {
    lemon::NetworkSimplex<lemon::StaticDigraph, int, int64_t> solver(graph);
    solver.upperMap(capacity).costMap(cost).supplyMap(node_supply);
    // Candidate-list pivots: on the final map's flows (aligned surfaces, few candidates
    // per vertex) a third faster than LEMON's default block search (crane frames 50/51:
    // 21-24 against 31-39 ms), and as fast on the embedding's flows (BM_Assignment).
    result.feasible = solver.run(decltype(solver)::CANDIDATE_LIST) == decltype(solver)::OPTIMAL;
    if (result.feasible) {
      solver.flowMap(flow);
      result.total_cost = solver.totalCost();
    }
  } else {
    lemon::CostScaling<lemon::StaticDigraph, int, int64_t> solver(graph);
    solver.upperMap(capacity).costMap(cost).supplyMap(node_supply);
    result.feasible = solver.run() == decltype(solver)::OPTIMAL;
    if (result.feasible) {
      solver.flowMap(flow);
      result.total_cost = solver.totalCost();
    }
  }
  if (result.feasible)
    for (size_t k = 0; k < order.size(); ++k) result.flow[order[k]] = flow[graph.arc(static_cast<int>(k))];
  return result;
}

}  // namespace bsc

#include "sparse_assignment.h"

#include <algorithm>
#include <limits>
#include <queue>
#include <stdexcept>

namespace bsc {
namespace {

constexpr int64_t kInfinity = std::numeric_limits<int64_t>::max() / 4;
constexpr int kFree = -1;      // not yet assigned: a search starts from it
constexpr int kOverflow = -2;  // assigned to the overflow

// The residual network of the flow (sources -> targets -> sink, sources -> sink at the
// overflow cost) is kept implicitly: a source's forward arcs are its candidates but its
// own target; a target's backward arcs lead to the sources it holds; a target with spare
// capacity and every source not yet in the overflow reach the sink. Potentials keep every
// residual arc's reduced cost non-negative, so each search is a Dijkstra.
class Solver {
 public:
  Solver(const std::vector<std::vector<std::pair<int, int64_t>>>& candidates,
         const std::vector<int>& capacity, int64_t overflow_cost)
      : candidates_(candidates),
        capacity_(capacity),
        overflow_cost_(overflow_cost),
        ns_(static_cast<int>(candidates.size())),
        nt_(static_cast<int>(capacity.size())) {
    match_.assign(ns_, kFree);
    match_cost_.assign(ns_, 0);
    potential_source_.assign(ns_, 0);
    potential_target_.assign(nt_, 0);
    load_.assign(nt_, 0);
    slot_begin_.assign(nt_ + 1, 0);
    for (int j = 0; j < nt_; ++j) {
      if (capacity_[j] < 0)
        throw std::invalid_argument("sparse_min_cost_assignment: negative capacity");
      slot_begin_[j + 1] = slot_begin_[j] + std::min(capacity_[j], ns_);
    }
    slot_source_.assign(slot_begin_[nt_], -1);
    distance_source_.assign(ns_, kInfinity);
    distance_target_.assign(nt_, kInfinity);
    predecessor_.assign(nt_, -1);
    predecessor_cost_.assign(nt_, 0);
  }

  SparseAssignmentResult solve() {
    // Greedy start: every source to its cheapest candidate while it has room. With the
    // source's potential at minus that cost (targets and sink at 0) every residual arc's
    // reduced cost is non-negative, so the searches may start from here.
    std::vector<int> left;
    for (int i = 0; i < ns_; ++i) {
      int best = -1;
      int64_t best_cost = kInfinity;
      for (const auto& [j, c] : candidates_[i]) {
        if (j < 0 || j >= nt_ || c < 0)
          throw std::invalid_argument("sparse_min_cost_assignment: bad candidate arc");
        if (c < best_cost) best = j, best_cost = c;
      }
      potential_source_[i] = best >= 0 ? -std::min(best_cost, overflow_cost_) : 0;
      if (best >= 0 && best_cost <= overflow_cost_ && load_[best] < capacity_[best])
        assign(i, best, best_cost);
      else
        left.push_back(i);
    }
    for (int i : left) augment_from(i);
    SparseAssignmentResult result;
    result.target.resize(ns_);
    for (int i = 0; i < ns_; ++i) {
      result.target[i] = match_[i] >= 0 ? match_[i] : -1;
      result.total_cost += match_[i] >= 0 ? match_cost_[i] : overflow_cost_;
    }
    return result;
  }

 private:
  void assign(int i, int j, int64_t cost) {
    slot_source_[slot_begin_[j] + load_[j]++] = i;
    match_[i] = j;
    match_cost_[i] = cost;
  }
  void unassign(int i) {
    const int j = match_[i];
    const int begin = slot_begin_[j], end = begin + load_[j];
    for (int k = begin; k < end; ++k)
      if (slot_source_[k] == i) {
        slot_source_[k] = slot_source_[end - 1];
        break;
      }
    --load_[j];
    match_[i] = kFree;
  }

  // One shortest path from free source `start` to the sink, then the augmentation along it.
  void augment_from(int start) {
    using Entry = std::pair<int64_t, int>;  // distance, node (sources 0.., targets ns_..)
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap;
    settled_.clear();
    touched_sources_.clear();
    touched_targets_.clear();
    distance_source_[start] = 0;
    touched_sources_.push_back(start);
    heap.emplace(0, start);
    int64_t sink_distance = kInfinity;
    int sink_via = -1;  // a target with room (>= 0), or -2 - source taking the overflow
    while (!heap.empty()) {
      const auto [d, node] = heap.top();
      if (d >= sink_distance) break;
      heap.pop();
      if (node < ns_) {
        const int i = node;
        if (d > distance_source_[i]) continue;
        settled_.push_back(node);
        // Sources on a search are the free start or held by a target: none is in the overflow.
        const int64_t via_overflow = d + overflow_cost_ + potential_source_[i];
        if (via_overflow < sink_distance) sink_distance = via_overflow, sink_via = -2 - i;
        for (const auto& [j, c] : candidates_[i]) {
          if (j == match_[i]) continue;
          const int64_t nd = d + c + potential_source_[i] - potential_target_[j];
          if (nd < distance_target_[j]) {
            if (distance_target_[j] == kInfinity) touched_targets_.push_back(j);
            distance_target_[j] = nd;
            predecessor_[j] = i;
            predecessor_cost_[j] = c;
            heap.emplace(nd, ns_ + j);
          }
        }
      } else {
        const int j = node - ns_;
        if (d > distance_target_[j]) continue;
        settled_.push_back(node);
        if (load_[j] < capacity_[j]) {
          const int64_t via_room = d + potential_target_[j];
          if (via_room < sink_distance) sink_distance = via_room, sink_via = j;
        }
        for (int k = slot_begin_[j]; k < slot_begin_[j] + load_[j]; ++k) {
          const int i = slot_source_[k];
          const int64_t nd = d + potential_target_[j] - potential_source_[i] - match_cost_[i];
          if (nd < distance_source_[i]) {
            if (distance_source_[i] == kInfinity) touched_sources_.push_back(i);
            distance_source_[i] = nd;
            heap.emplace(nd, i);
          }
        }
      }
    }
    // Potentials: settled nodes move by their distance less the sink's (the others by
    // nothing, which is the same up to a constant), so every arc stays non-negative and
    // the path's arcs, reversed, reduce to zero.
    for (int node : settled_) {
      if (node < ns_)
        potential_source_[node] += distance_source_[node] - sink_distance;
      else
        potential_target_[node - ns_] += distance_target_[node - ns_] - sink_distance;
    }
    // Augment: walk back from the sink, moving each source on the path to the target
    // after it.
    int target = sink_via;
    if (sink_via < 0) {
      const int i = -2 - sink_via;
      target = match_[i];  // kFree (negative) when i is the start: nothing moves after it
      if (target >= 0) unassign(i);
      match_[i] = kOverflow;
      match_cost_[i] = 0;
    }
    while (target >= 0) {
      const int i = predecessor_[target];
      const int previous = match_[i];
      if (previous >= 0) unassign(i);
      assign(i, target, predecessor_cost_[target]);
      if (i == start) break;
      target = previous;
    }
    for (int i : touched_sources_) distance_source_[i] = kInfinity;
    for (int j : touched_targets_) distance_target_[j] = kInfinity;
  }

  const std::vector<std::vector<std::pair<int, int64_t>>>& candidates_;
  const std::vector<int>& capacity_;
  const int64_t overflow_cost_;
  const int ns_, nt_;
  std::vector<int> match_;
  std::vector<int64_t> match_cost_;
  std::vector<int64_t> potential_source_, potential_target_;  // the sink's stays 0
  std::vector<int> load_, slot_begin_, slot_source_;
  std::vector<int64_t> distance_source_, distance_target_;
  std::vector<int> predecessor_;  // per target: the source whose arc reached it
  std::vector<int64_t> predecessor_cost_;
  std::vector<int> settled_, touched_sources_, touched_targets_;
};

}  // namespace

SparseAssignmentResult sparse_min_cost_assignment(
    const std::vector<std::vector<std::pair<int, int64_t>>>& candidates,
    const std::vector<int>& capacity, int64_t overflow_cost) {
  if (overflow_cost < 0)
    throw std::invalid_argument("sparse_min_cost_assignment: negative overflow cost");
  return Solver(candidates, capacity, overflow_cost).solve();
}

}  // namespace bsc

#include "temporal_consistency.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "median.h"

namespace bsc {

double placement_jump(const FrameResult& a, const FrameResult& b) {
  const Mesh& surface = b.surface_or_mesh();  // a point set's ring mesh
  if (surface.num_faces() == 0) return 0.0;
  return placement_distance(a.aligned, b.aligned) / std::sqrt(surface_area(surface.V, surface.F));
}

namespace {

// A frame with a placement of the source (a map and its aligned positions).
bool finished(const std::shared_ptr<const FrameResult>& f) {
  return f && f->ok() && f->aligned.rows() > 0;
}

double alignment_cost(const FrameResult& r) {
  auto it = r.quality.find("alignment_cost");
  return it == r.quality.end() ? 0.0 : it->second;
}

}  // namespace

std::vector<int> recover_failed_frames(const SourceResult& source,
                                       std::vector<std::shared_ptr<const FrameResult>>& frames,
                                       const JobOptions& options, const CancelToken& cancel,
                                       const TemporalOptions& temporal) {
  const int n = static_cast<int>(frames.size());
  const auto cost = alignment_cost;
  std::vector<char> failed(n, 0);
  std::vector<double> costs;
  for (int k = 0; k < n; ++k) {
    failed[k] = frames[k] && !frames[k]->ok() && frames[k]->mesh->num_vertices() > 0;
    if (finished(frames[k])) costs.push_back(cost(*frames[k]));
  }
  if (costs.empty()) return {};
  // The sequence's typical alignment: a frame's own neighbour may align unusually well.
  const double accept =
      temporal.recovery_cost_ratio * median_of(std::move(costs)) + temporal.cost_margin;
  auto try_from = [&](int k, int neighbour) {
    cancel.throw_if_cancelled();
    auto tracked = track_frame(source, *frames[neighbour], *frames[k], options, cancel);
    if (std::getenv("BSC_DEBUG_TEMPORAL"))
      std::fprintf(stderr, "recover %d from %d: %s cost %.5f (accepted up to %.5f)\n", k, neighbour,
                   tracked->ok() ? "ok" : tracked->error.c_str(), cost(*tracked), accept);
    if (!tracked->ok() || cost(*tracked) > accept) return;
    if (!frames[k]->ok() || cost(*tracked) < cost(*frames[k])) frames[k] = tracked;
  };
  // Forward from the previous frame, then backward from the next one (a failure at the
  // start, or a better start than the previous frame gave); a recovered frame serves the
  // next one.
  for (int k = 1; k < n; ++k)
    if (failed[k] && finished(frames[k - 1])) try_from(k, k - 1);
  for (int k = n - 2; k >= 0; --k)
    if (failed[k] && finished(frames[k + 1])) try_from(k, k + 1);
  std::vector<int> recovered;
  for (int k = 0; k < n; ++k)
    if (failed[k] && frames[k]->ok()) recovered.push_back(k);
  return recovered;
}

std::vector<int> repair_temporal_consistency(
    const SourceResult& source, std::vector<std::shared_ptr<const FrameResult>>& frames,
    const JobOptions& options, const CancelToken& cancel, const TemporalOptions& temporal) {
  std::vector<int> redone;
  // The usable frames, in sequence order, and the jumps between consecutive ones.
  std::vector<int> usable;
  for (size_t k = 0; k < frames.size(); ++k)
    if (finished(frames[k])) usable.push_back(static_cast<int>(k));
  if (static_cast<int>(usable.size()) < temporal.min_reference_run) return redone;
  auto jump_between = [&](int a, int b) { return placement_jump(*frames[a], *frames[b]); };

  // The longest run without jumps is the reference.
  int best_begin = 0, best_length = 1, begin = 0;
  for (size_t k = 1; k <= usable.size(); ++k) {
    const bool breaks =
        k == usable.size() || jump_between(usable[k - 1], usable[k]) > temporal.jump;
    if (!breaks) continue;
    if (static_cast<int>(k) - begin > best_length)
      best_length = static_cast<int>(k) - begin, best_begin = begin;
    begin = static_cast<int>(k);
  }
  if (best_length < temporal.min_reference_run) return redone;  // no temporal coherence to lean on

  const auto cost = alignment_cost;
  // Frames that align clearly worse than the better of their two neighbours (a partly
  // wrong map: one limb swapped jumps less but aligns worse).
  std::vector<char> poor(usable.size(), 0);
  for (size_t k = 0; k < usable.size(); ++k) {
    double best = std::numeric_limits<double>::infinity();
    if (k > 0) best = std::min(best, cost(*frames[usable[k - 1]]));
    if (k + 1 < usable.size()) best = std::min(best, cost(*frames[usable[k + 1]]));
    poor[k] = cost(*frames[usable[k]]) > temporal.cost_ratio * best + temporal.cost_margin;
  }
  // Walk outwards from the middle of the reference run; each frame is checked against
  // its already settled neighbour and redone by tracking when it jumps away from it or
  // aligns poorly.
  auto settle = [&](int k, int neighbour_k) {
    cancel.throw_if_cancelled();
    const int f = usable[k], g = usable[neighbour_k];
    const double jump = jump_between(f, g);
    const bool unsure = frames[f]->mesh->is_point_set() &&
                        frames[f]->symmetry_confidence < temporal.recheck_below_confidence;
    if (jump <= temporal.jump && !poor[k] && !unsure) return;
    // Kept when it aligns better, or about as well while staying with its neighbour.
    auto replaces = [&](const std::shared_ptr<const FrameResult>& redo, const char* how) {
      if (!redo->ok()) return false;
      const double redo_jump = placement_jump(*redo, *frames[g]);
      if (std::getenv("BSC_DEBUG_TEMPORAL"))
        std::fprintf(stderr,
                     "frame %d vs %d: jump %.4f cost %.5f (neighbour %.5f) -> %s jump %.4f cost "
                     "%.5f\n",
                     f, g, jump, cost(*frames[f]), cost(*frames[g]), how, redo_jump, cost(*redo));
      const bool aligns_better = cost(*redo) < cost(*frames[f]);
      const bool closer = redo_jump < jump && cost(*redo) <= 1.25 * cost(*frames[f]) + 1e-4;
      if (!aligns_better && !closer) return false;
      frames[f] = redo;
      redone.push_back(f);
      return true;
    };
    if (replaces(track_frame(source, *frames[g], *frames[f], options, cancel), "tracked")) return;
    // A jump that tracking cannot undo (a pose too far from the neighbour's to register
    // from, e.g. every other frame of a walk) after a near tie: the frame may have taken the
    // other labelling of a nearly symmetric pose, which the surface alone does not tell
    // apart on a coarse mesh. Found again on its own, with the hypothesis nearest the
    // neighbour's placement.
    if (jump > temporal.jump && frames[f]->symmetry_confidence < temporal.refind_below_confidence)
      replaces(refind_frame_near(source, *frames[g], *frames[f], options, cancel), "refound");
  };
  const int seed = best_begin + best_length / 2;
  for (int k = seed - 1; k >= 0; --k) settle(k, k + 1);
  for (int k = seed + 1; k < static_cast<int>(usable.size()); ++k) settle(k, k - 1);
  return redone;
}

}  // namespace bsc

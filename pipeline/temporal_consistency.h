#pragma once
// Temporal consistency of an ordered sequence (issue: left/right and placement checked
// against the neighbouring frame). Consecutive frames of a capture differ little, so
// the source should sit on frame t+1 close to where it sat on frame t. A frame that jumps
// away from a coherent run of neighbours (a mirrored or turned-around map) is redone by
// tracking from its good neighbour, and kept only if that is better. A shuffled sequence
// has no coherent run and is left as it is: each frame then stands on its own.
#include <memory>
#include <vector>

#include "job.h"

namespace bsc {

struct TemporalOptions {
  // A jump: the upper-quartile distance between a source vertex's placements on two
  // consecutive frames, over sqrt(area), above this.
  double jump = 0.12;
  // A run of consecutive frames without jumps is a reference when at least this long.
  int min_reference_run = 3;
  // A frame whose alignment cost exceeds ratio x the better of its two neighbours' +
  // margin is also redone (a partly wrong map jumps less but aligns worse).
  double cost_ratio = 1.5;
  double cost_margin = 0.002;
  // A failed frame found by tracking is kept when it aligns within this ratio of the
  // sequence's median alignment cost (+ cost_margin).
  double recovery_cost_ratio = 2.0;
  // A point-set frame whose left/right trial was a near tie (confidence below this) is
  // also tried from its settled neighbour: a consistently wrong placement (a run of such
  // frames) neither jumps nor aligns clearly worse than its neighbours. Measured on the
  // crane's 175 frames as half their points: joints 1.9 -> 1.5 % of the height from the
  // mesh run's; on the meshes themselves a tracked frame is less exact than one found on
  // its own (CV max 4.8 -> 6.5 %), so mesh frames are not rechecked.
  double recheck_below_confidence = 0.15;
  // A frame that jumps, tracking from its neighbour does not bring back, and whose
  // left/right trials ended in a near tie (confidence below this) is found again on its own
  // with the hypothesis nearest its neighbour's placement (refind_frame_near). The bundled
  // walk subdivided, every other frame, as 2,400-vertex copies: frame 10 at 0.001 took the
  // other labelling of its mid-stride pose (23 % skinning RMSE; the sequence 6.85 -> 1.19 %).
  // The crane's frames decide at 0.139 or more, so none is found twice (with --keyframes 4,
  // 22 keyframes jump and would be, each to the same result).
  double refind_below_confidence = 0.1;
};

// Upper-quartile displacement of the source's placement between two frames, / sqrt(area of b).
double placement_jump(const FrameResult& a, const FrameResult& b);

// Frames whose correspondence failed (e.g. no consistent base-point matching on a sparse
// point set) but whose geometry loaded are tried again by tracking from the nearest
// finished frame before or after them (a recovered frame serves the next one; the better
// of the two starts is kept); kept when it aligns about as well as the sequence's frames
// usually do (recovery_cost_ratio x their median alignment cost + cost_margin). A frame
// that does not is left as it was (skipped).
// Returns the indices recovered.
std::vector<int> recover_failed_frames(const SourceResult& source,
                                       std::vector<std::shared_ptr<const FrameResult>>& frames,
                                       const JobOptions& options, const CancelToken& cancel,
                                       const TemporalOptions& temporal = {});

// Repairs `frames` (in sequence order) in place; returns the indices of the frames redone.
std::vector<int> repair_temporal_consistency(const SourceResult& source,
                                             std::vector<std::shared_ptr<const FrameResult>>& frames,
                                             const JobOptions& options, const CancelToken& cancel,
                                             const TemporalOptions& temporal = {});

}  // namespace bsc

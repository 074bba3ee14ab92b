#pragma once
// Wall-clock timing of stages: the timings_ms that results and reports carry.
#include <chrono>

namespace bsc {

using StageClock = std::chrono::steady_clock;

// Milliseconds from `since` to now.
inline double ms_since(StageClock::time_point since) {
  return std::chrono::duration<double, std::milli>(StageClock::now() - since).count();
}

}  // namespace bsc

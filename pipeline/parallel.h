#pragma once
// Small threading helpers: a cancel flag and a parallel loop over indices.
#include <atomic>
#include <functional>

#include "errors.h"

namespace bsc {

// Shared flag a caller sets to ask long work to stop; stages poll it between steps.
class CancelToken {
 public:
  void cancel() { flag_.store(true, std::memory_order_relaxed); }
  void reset() { flag_.store(false, std::memory_order_relaxed); }
  bool cancelled() const { return flag_.load(std::memory_order_relaxed); }
  void throw_if_cancelled() const {
    if (cancelled()) throw Cancelled();
  }

 private:
  std::atomic<bool> flag_{false};
};

// Stops long work when a caller asked (a null token never does).
inline void throw_if_cancelled(const CancelToken* cancel) {
  if (cancel) cancel->throw_if_cancelled();
}

// Number of worker threads to use for `requested` (0 = every core).
int resolve_thread_count(int requested);

// Calls body(i) for i in [0, count) on `threads` threads (work-stealing by index).
// The first exception thrown by any body stops the loop and is rethrown here.
void parallel_for(int count, int threads, const std::function<void(int)>& body);

}  // namespace bsc

#pragma once
// The median the pipeline's tolerances and thresholds are set from.
#include <algorithm>
#include <vector>

namespace bsc {

// The middle value (the upper one of an even count), 0 for none. The copy is partly
// reordered: pass the values with std::move when they are not needed again.
inline double median_of(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

}  // namespace bsc

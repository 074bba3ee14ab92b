#include "base_points.h"

#include <algorithm>
#include <numeric>

#include "geodesics.h"
#include "median.h"

namespace bsc {

std::vector<int> local_maxima(const FastMarching& geodesics, const Eigen::VectorXd& summary, double radius,
                              int max_points, double min_prominence) {
  const int n = static_cast<int>(summary.size());
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return summary[a] > summary[b]; });
  const double median = median_of(std::vector<double>(summary.data(), summary.data() + n));
  const double top = n ? summary[order[0]] : 0.0;
  const double floor = median + min_prominence * (top - median);

  std::vector<char> suppressed(n, 0);
  std::vector<int> picked;
  for (int v : order) {
    if (static_cast<int>(picked.size()) >= max_points || summary[v] < floor) break;
    if (suppressed[v]) continue;
    picked.push_back(v);
    const Eigen::VectorXd d = geodesics.distance({v}, radius);
    for (int u = 0; u < n; ++u)
      if (d[u] < radius) suppressed[u] = 1;
  }
  return picked;
}

}  // namespace bsc

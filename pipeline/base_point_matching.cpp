#include "base_point_matching.h"

#include <algorithm>
#include <functional>
#include <cmath>
#include <limits>
#include <set>

#include "median.h"

namespace bsc {
namespace {

struct Partial {
  std::vector<int> target_of;  // per assigned source point: target index or -1
  double descriptor = 0;
  double distortion_sum = 0;
  int distortion_terms = 0;
  int unmatched = 0;
  double score(const BasePointMatchOptions& o) const {
    const double d = distortion_terms ? distortion_sum : 0.0;
    return o.descriptor_weight * descriptor + o.distortion_weight * d + o.unmatched_cost * unmatched;
  }
};

}  // namespace

std::vector<BasePointMatch> match_base_points(const BasePointSet& source, const BasePointSet& target,
                                             const BasePointMatchOptions& options) {
  const int ms = static_cast<int>(source.vertices.size()), mt = static_cast<int>(target.vertices.size());
  std::vector<BasePointMatch> out;
  if (ms == 0 || mt == 0) return out;

  Eigen::MatrixXd desc(ms, mt);
  std::vector<double> all;
  for (int i = 0; i < ms; ++i)
    for (int j = 0; j < mt; ++j) {
      desc(i, j) = (source.descriptors.row(i) - target.descriptors.row(j)).norm();
      all.push_back(desc(i, j));
    }
  const double median = std::max(median_of(std::move(all)), 1e-12);
  desc /= median;

  // Beam search over source points, most distinctive first would be better, but the
  // beam is wide enough that the plain order does not matter for ~10 points.
  std::vector<Partial> beam(1);
  for (int i = 0; i < ms; ++i) {
    std::vector<Partial> next;
    next.reserve(beam.size() * (mt + 1));
    for (const Partial& p : beam) {
      std::vector<char> used(mt, 0);
      for (int t : p.target_of)
        if (t >= 0) used[t] = 1;
      // Leave i unmatched.
      Partial skip = p;
      skip.target_of.push_back(-1);
      ++skip.unmatched;
      next.push_back(std::move(skip));
      for (int j = 0; j < mt; ++j) {
        if (used[j]) continue;
        Partial q = p;
        q.target_of.push_back(j);
        q.descriptor += desc(i, j);
        for (int k = 0; k < i; ++k) {
          const int tk = p.target_of[k];
          if (tk < 0) continue;
          q.distortion_sum += std::abs(source.geodesics(i, k) - target.geodesics(j, tk));
          ++q.distortion_terms;
        }
        next.push_back(std::move(q));
      }
    }
    std::sort(next.begin(), next.end(),
              [&](const Partial& a, const Partial& b) { return a.score(options) < b.score(options); });
    if (static_cast<int>(next.size()) > options.beam_width) next.resize(options.beam_width);
    beam = std::move(next);
  }

  std::set<std::vector<int>> seen;
  for (const Partial& p : beam) {
    const int matched = ms - p.unmatched;
    if (matched < std::min(options.min_matches, std::min(ms, mt))) continue;
    if (!seen.insert(p.target_of).second) continue;
    BasePointMatch m;
    for (int i = 0; i < ms; ++i)
      if (p.target_of[i] >= 0) m.pairs.emplace_back(i, p.target_of[i]);
    m.score = p.score(options);
    m.distortion = p.distortion_terms ? p.distortion_sum / p.distortion_terms : 0.0;
    out.push_back(std::move(m));
    if (static_cast<int>(out.size()) >= options.hypotheses) break;
  }
  return out;
}

std::vector<int> base_point_symmetry(const BasePointSet& points, double max_distortion, double unmatched_cost) {
  const int m = static_cast<int>(points.vertices.size());
  std::vector<int> partner(m, -2), best;
  double best_score = std::numeric_limits<double>::infinity();
  double best_distortion = 0;
  // Enumerate involutions: each point fixed, left out, or swapped with a later one.
  auto evaluate = [&] {
    int swaps = 0, left_out = 0;
    double sum = 0;
    int terms = 0;
    for (int a = 0; a < m; ++a) {
      if (partner[a] < 0) {
        ++left_out;
        continue;
      }
      if (partner[a] != a) ++swaps;
      for (int b = a + 1; b < m; ++b) {
        if (partner[b] < 0) continue;
        sum += std::abs(points.geodesics(a, b) - points.geodesics(partner[a], partner[b]));
        ++terms;
      }
    }
    if (swaps == 0 || terms < 3) return;
    const double distortion = sum / terms;
    const double score = distortion + unmatched_cost * left_out;
    if (score < best_score) {
      best_score = score;
      best_distortion = distortion;
      best = partner;
    }
  };
  std::function<void(int)> recurse = [&](int i) {
    while (i < m && partner[i] != -2) ++i;
    if (i == m) {
      evaluate();
      return;
    }
    partner[i] = i;
    recurse(i + 1);
    partner[i] = -1;
    recurse(i + 1);
    for (int j = i + 1; j < m; ++j) {
      if (partner[j] != -2) continue;
      partner[i] = j;
      partner[j] = i;
      recurse(i + 1);
      partner[j] = -2;
    }
    partner[i] = -2;
  };
  if (m <= 10) recurse(0);
  if (best.empty() || best_distortion > max_distortion) return {};
  return best;
}

}  // namespace bsc

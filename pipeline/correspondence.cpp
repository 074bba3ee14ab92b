#include "correspondence.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>

#include "geodesics.h"
#include "gradient.h"
#include "kdtree.h"
#include "operators.h"
#include "sihks.h"
#include "spectrum.h"

namespace bsc {
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

void check(const CancelToken* cancel) {
  if (cancel) cancel->throw_if_cancelled();
}

// The scalar whose local maxima are base points: the scale-invariant signature's
// magnitude, which is largest where heat stays longest relative to the shape's own
// time scale: at protrusions.
Eigen::VectorXd base_point_summary(const Eigen::MatrixXd& sihks) { return sihks.col(0); }

// Farthest-point samples, starting from `seeds` (kept first).
std::vector<int> farthest_points(const FastMarching& fmm, int n, const std::vector<int>& seeds, int count) {
  std::vector<int> picked = seeds;
  Eigen::VectorXd distance = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::infinity());
  if (picked.empty()) picked.push_back(0);
  fmm.lower_distance(picked, distance);
  while (static_cast<int>(picked.size()) < count) {
    Eigen::Index far = 0;
    distance.maxCoeff(&far);
    if (!(distance[far] > 0)) break;
    picked.push_back(static_cast<int>(far));
    fmm.lower_distance({static_cast<int>(far)}, distance);
  }
  return picked;
}

// Signed gradient angles of distance-field pairs: the orientation-aware coordinates.
Eigen::MatrixXd orientation_features(const Mesh& mesh, const Eigen::MatrixXd& distances,
                                     const std::vector<std::pair<int, int>>& pairs) {
  Eigen::MatrixXd out(mesh.V.rows(), pairs.size());
  for (size_t p = 0; p < pairs.size(); ++p)
    out.col(p) = signed_gradient_angle(mesh.V, mesh.F, distances.col(pairs[p].first), distances.col(pairs[p].second));
  return out;
}

std::vector<std::pair<int, int>> feature_pairs(int k, int max_pairs) {
  std::vector<std::pair<int, int>> pairs;
  for (int a = 0; a < k; ++a)
    for (int b = a + 1; b < k; ++b) pairs.emplace_back(a, b);
  if (static_cast<int>(pairs.size()) > max_pairs) pairs.resize(max_pairs);
  return pairs;
}

Eigen::MatrixXd columns(const Eigen::MatrixXd& M, const std::vector<int>& cols) {
  Eigen::MatrixXd out(M.rows(), cols.size());
  for (size_t c = 0; c < cols.size(); ++c) out.col(c) = M.col(cols[c]);
  return out;
}

Eigen::MatrixXd concat(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double weight_b) {
  Eigen::MatrixXd out(a.rows(), a.cols() + b.cols());
  out << a, weight_b * b;
  return out;
}

// Deterministic spread of sample rows for quick tests of a hypothesis.
std::vector<int> sample_rows(int n, int count) {
  std::vector<int> rows;
  const int step = std::max(1, n / std::max(1, count));
  for (int i = 0; i < n; i += step) rows.push_back(i);
  return rows;
}

struct HypothesisTest {
  double residual = 0;      // mean distance-embedding mismatch of the nearest-neighbour map
  double orientation = 0;   // correlation of signed features through that map, in [-1, 1]
};

HypothesisTest test_hypothesis(const Eigen::MatrixXd& Ds, const Eigen::MatrixXd& Dt, const Eigen::MatrixXd& Os,
                               const Eigen::MatrixXd& Ot, const std::vector<int>& rows) {
  const KdTree tree(Dt);
  HypothesisTest t;
  double agree = 0, magnitude = 0;
  Eigen::VectorXd q(Ds.cols());
  for (int i : rows) {
    q = Ds.row(i).transpose();
    const int j = tree.nearest(q.data());
    t.residual += (Ds.row(i) - Dt.row(j)).norm();
    for (Eigen::Index p = 0; p < Os.cols(); ++p) {
      agree += Os(i, p) * Ot(j, p);
      magnitude += std::abs(Os(i, p) * Ot(j, p));
    }
  }
  t.residual /= std::max<size_t>(1, rows.size());
  t.orientation = magnitude > 0 ? agree / magnitude : 0.0;
  return t;
}

}  // namespace

ShapeFeatures shape_features(const Mesh& mesh, const CorrespondenceOptions& options, bool with_landmarks,
                             const CancelToken* cancel) {
  ShapeFeatures f;
  f.mesh = mesh;
  auto t = Clock::now();
  auto ops = std::make_shared<MeshOperators>(mesh_operators(mesh.V, mesh.F));
  f.operators = ops;
  f.sqrt_area = std::sqrt(ops->area);
  f.timings_ms["operators"] = ms_since(t);
  check(cancel);

  t = Clock::now();
  const Spectrum spectrum = laplace_spectrum(*ops, options.spectrum_size);
  f.timings_ms["spectrum"] = ms_since(t);
  check(cancel);
  t = Clock::now();
  f.sihks = scale_invariant_hks(spectrum);
  f.base_summary = base_point_summary(f.sihks);
  f.timings_ms["sihks"] = ms_since(t);

  t = Clock::now();
  f.fast_marching = std::make_shared<FastMarching>(mesh.V, mesh.F);
  f.heat = std::make_shared<HeatGeodesicSolver>(mesh.V, mesh.F, ops);
  f.timings_ms["geodesic setup"] = ms_since(t);
  check(cancel);

  t = Clock::now();
  const auto& bp = options.base_points;
  f.base.vertices = local_maxima(*f.fast_marching, f.base_summary, bp.radius * f.sqrt_area, bp.max_points,
                                 bp.min_prominence);
  const int m = static_cast<int>(f.base.vertices.size());
  f.base_distances = f.heat->distances(f.base.vertices) / f.sqrt_area;
  f.base.descriptors.resize(m, f.sihks.cols());
  f.base.geodesics.resize(m, m);
  for (int a = 0; a < m; ++a) {
    f.base.descriptors.row(a) = f.sihks.row(f.base.vertices[a]);
    for (int b = 0; b < m; ++b)
      f.base.geodesics(a, b) = 0.5 * (f.base_distances(f.base.vertices[a], b) + f.base_distances(f.base.vertices[b], a));
  }
  // The shape's own left/right symmetry on its base points: the best self-matching other
  // than the identity, accepted when it preserves the geodesics about as well.
  f.base_symmetry = base_point_symmetry(f.base, options.symmetry_max_distortion);
  f.timings_ms["base points"] = ms_since(t);
  check(cancel);

  if (with_landmarks) {
    t = Clock::now();
    f.landmarks = farthest_points(*f.fast_marching, mesh.num_vertices(), f.base.vertices,
                                  std::max(options.landmarks, m));
    f.landmark_distances = f.heat->distances(f.landmarks) / f.sqrt_area;
    f.timings_ms["landmarks"] = ms_since(t);
  }
  return f;
}

CorrespondenceResult correspond(const ShapeFeatures& source, const ShapeFeatures& target,
                                const CorrespondenceOptions& options, const CancelToken* cancel) {
  CorrespondenceResult result;
  auto t = Clock::now();
  auto hypotheses = match_base_points(source.base, target.base, options.matching);
  if (hypotheses.empty()) throw std::runtime_error("no consistent base-point matching");
  if (static_cast<int>(hypotheses.size()) > options.hypotheses) hypotheses.resize(options.hypotheses);
  // Intrinsic scores cannot tell left from right: add each hypothesis composed with the
  // source's own left/right symmetry, so the orientation test below sees both.
  if (!source.base_symmetry.empty()) {
    const size_t count = hypotheses.size();
    for (size_t h = 0; h < count; ++h) {
      BasePointMatch mirrored = hypotheses[h];
      mirrored.pairs.clear();
      for (const auto& [a, b] : hypotheses[h].pairs)
        if (source.base_symmetry[a] >= 0) mirrored.pairs.emplace_back(source.base_symmetry[a], b);
      std::sort(mirrored.pairs.begin(), mirrored.pairs.end());
      if (static_cast<int>(mirrored.pairs.size()) < options.matching.min_matches) continue;
      bool known = false;
      for (const auto& other : hypotheses) known = known || other.pairs == mirrored.pairs;
      if (!known) hypotheses.push_back(std::move(mirrored));
    }
  }
  result.timings_ms["match base points"] = ms_since(t);

  // Test each intrinsic hypothesis for orientation through its own quick map.
  t = Clock::now();
  const auto rows = sample_rows(source.mesh.num_vertices(), 1500);
  struct Candidate {
    std::vector<int> s_cols, t_cols;
    std::vector<std::pair<int, int>> pairs;
    HypothesisTest test;
  };
  std::vector<Candidate> candidates;
  for (const auto& h : hypotheses) {
    Candidate c;
    for (const auto& [a, b] : h.pairs) {
      c.s_cols.push_back(a);
      c.t_cols.push_back(b);
    }
    c.pairs = feature_pairs(static_cast<int>(c.s_cols.size()), options.orientation_pairs);
    const Eigen::MatrixXd Ds = columns(source.base_distances, c.s_cols);
    const Eigen::MatrixXd Dt = columns(target.base_distances, c.t_cols);
    const Eigen::MatrixXd Os = orientation_features(source.mesh, Ds, c.pairs);
    const Eigen::MatrixXd Ot = orientation_features(target.mesh, Dt, c.pairs);
    c.test = test_hypothesis(Ds, Dt, Os, Ot, rows);
    candidates.push_back(std::move(c));
    check(cancel);
  }
  // The first (intrinsically best) hypothesis whose map clearly keeps orientation; if
  // none does, the one that keeps it most.
  int chosen = -1;
  for (size_t i = 0; i < candidates.size() && chosen < 0; ++i)
    if (candidates[i].test.orientation >= options.min_orientation) chosen = static_cast<int>(i);
  if (chosen < 0) {
    chosen = 0;
    for (size_t i = 1; i < candidates.size(); ++i)
      if (candidates[i].test.orientation > candidates[chosen].test.orientation) chosen = static_cast<int>(i);
  }
  const Candidate& c = candidates[chosen];
  result.mirrored_intrinsic_best = chosen != 0;
  result.orientation_score = c.test.orientation;
  double rival = -1;
  for (size_t i = 0; i < candidates.size(); ++i)
    if (static_cast<int>(i) != chosen) rival = std::max(rival, candidates[i].test.orientation);
  result.confidence = std::clamp(0.5 * (c.test.orientation - std::min(rival, c.test.orientation)), 0.0, 1.0);
  for (size_t k = 0; k < c.s_cols.size(); ++k)
    result.base_pairs.emplace_back(source.base.vertices[c.s_cols[k]], target.base.vertices[c.t_cols[k]]);
  result.timings_ms["symmetry"] = ms_since(t);

  // First dense map: distances to the matched base points plus orientation features.
  t = Clock::now();
  const Eigen::MatrixXd Ds = columns(source.base_distances, c.s_cols);
  const Eigen::MatrixXd Dt = columns(target.base_distances, c.t_cols);
  const Eigen::MatrixXd Os = orientation_features(source.mesh, Ds, c.pairs);
  const Eigen::MatrixXd Ot = orientation_features(target.mesh, Dt, c.pairs);
  AssignmentStats stats;
  result.map = min_cost_assignment(concat(Ds, Os, options.orientation_weight),
                                   concat(Dt, Ot, options.orientation_weight), options.assignment, &stats);
  result.embedding_residual = stats.mean_cost;
  result.timings_ms["assignment"] = ms_since(t);
  check(cancel);

  // Refinement: more landmarks, carried to the target by the current map.
  if (options.refinement_rounds > 0 && !source.landmarks.empty()) {
    t = Clock::now();
    const KdTree target_points(target.mesh.V);
    const int L = static_cast<int>(source.landmarks.size());
    const double patch = options.landmark_patch;
    for (int round = 0; round < options.refinement_rounds; ++round) {
      std::vector<int> images(L);
      for (int l = 0; l < L; ++l) {
        Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
        int count = 0;
        for (Eigen::Index v = 0; v < source.landmark_distances.rows(); ++v) {
          if (source.landmark_distances(v, l) > patch) continue;
          centroid += target.mesh.V.row(result.map[v]).transpose();
          ++count;
        }
        if (count == 0) centroid = target.mesh.V.row(result.map[source.landmarks[l]]).transpose();
        else centroid /= count;
        images[l] = target_points.nearest(centroid.data());
      }
      const Eigen::MatrixXd Lt = target.heat->distances(images) / target.sqrt_area;
      check(cancel);
      result.map = min_cost_assignment(concat(source.landmark_distances, Os, options.orientation_weight),
                                       concat(Lt, Ot, options.orientation_weight), options.assignment, &stats);
      result.embedding_residual = stats.mean_cost;
      check(cancel);
    }
    result.timings_ms["refinement"] = ms_since(t);
  }
  return result;
}

}  // namespace bsc

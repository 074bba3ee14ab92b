#include "correspondence.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <numeric>
#include <optional>
#include <random>

#include "geodesics.h"
#include "gradient.h"
#include "kdtree.h"
#include "nonrigid_registration.h"
#include "operators.h"
#include "sampling.h"
#include "sihks.h"
#include "spectrum.h"
#include "stopwatch.h"

namespace bsc {
namespace {

// The scalar whose local maxima are base points: the scale-invariant signature's
// magnitude, which is largest where heat stays longest relative to the shape's own
// time scale: at protrusions.
Eigen::VectorXd base_point_summary(const Eigen::MatrixXd& sihks) { return sihks.col(0); }

// The signed gradient angles of a shape's base-point pairs, each computed once: a pair's
// angle does not depend on the hypothesis, and angle(b, a) = -angle(a, b) exactly.
class BasePairAngles {
 public:
  explicit BasePairAngles(const ShapeFeatures& f)
      : f_(f), m_(static_cast<int>(f.base_distances.cols())) {}
  // Vertex values of the angle from base point a's distance gradient to b's.
  Eigen::VectorXd angle(int a, int b) {
    if (a > b) return -angle(b, a);
    const int column = base_pair_column(a, b, m_);
    if (f_.base_pair_angles.cols() > column) return f_.base_pair_angles.col(column);
    auto& cached = cache_[column];
    if (cached.size() == 0)
      cached = signed_gradient_angle_of_gradients(f_.mesh.V, f_.mesh.F, gradient(a), gradient(b));
    return cached;
  }

 private:
  const Eigen::Matrix<double, Eigen::Dynamic, 3>& gradient(int a) {
    auto& g = gradients_[a];
    if (g.size() == 0) g = face_gradients(f_.mesh.V, f_.mesh.F, f_.base_distances.col(a));
    return g;
  }
  const ShapeFeatures& f_;
  int m_;
  std::map<int, Eigen::Matrix<double, Eigen::Dynamic, 3>> gradients_;
  std::map<int, Eigen::VectorXd> cache_;
};

// Signed gradient angles of distance-field pairs: the orientation-aware coordinates.
// Pairs index base points through `cols`.
Eigen::MatrixXd orientation_features(BasePairAngles& angles, const std::vector<int>& cols,
                                     const std::vector<std::pair<int, int>>& pairs, int rows) {
  Eigen::MatrixXd out(rows, pairs.size());
  for (size_t p = 0; p < pairs.size(); ++p)
    out.col(p) = angles.angle(cols[pairs[p].first], cols[pairs[p].second]);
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
  double residual = 0;     // mean distance-embedding mismatch of the nearest-neighbour map
  double orientation = 0;  // correlation of signed features through that map, in [-1, 1]
};

// Quick map of the sample rows by nearest neighbour in the distance embedding alone
// (intrinsic, so it follows the hypothesis's labelling, mirror or not), its residual per
// coordinate (comparable between hypotheses with different numbers of matched points)
// and the correlation of the orientation features through it: positive when the map
// keeps orientation, negative for a mirror.
HypothesisTest test_hypothesis(const Eigen::MatrixXd& Ds, const Eigen::MatrixXd& Dt,
                               const KdTree& tree, const Eigen::MatrixXd& Os,
                               const Eigen::MatrixXd& Ot, const std::vector<int>& rows) {
  HypothesisTest t;
  double agree = 0, magnitude = 0, squared = 0;
  Eigen::VectorXd q(Ds.cols());
  for (int i : rows) {
    q = Ds.row(i).transpose();
    const int j = tree.nearest(q.data());
    squared += (Ds.row(i) - Dt.row(j)).squaredNorm();
    for (Eigen::Index p = 0; p < Os.cols(); ++p) {
      agree += Os(i, p) * Ot(j, p);
      magnitude += std::abs(Os(i, p) * Ot(j, p));
    }
  }
  t.residual =
      std::sqrt(squared / std::max<size_t>(1, rows.size()) / std::max<Eigen::Index>(1, Ds.cols()));
  t.orientation = magnitude > 0 ? agree / magnitude : 0.0;
  return t;
}

// Each vertex's normal less the normal averaged over its neighbourhood (two rounds of
// averaging over the faces around it): where and which way the surface bends (a spine's
// groove, a hip's crease, a shoulder blade), which aligned surfaces share and a smooth
// stretch of body does not have.
Eigen::Matrix<double, Eigen::Dynamic, 3> normal_bends(
    const Faces& F, const Eigen::Matrix<double, Eigen::Dynamic, 3>& normals) {
  Eigen::Matrix<double, Eigen::Dynamic, 3> averaged = normals;
  for (int pass = 0; pass < 2; ++pass) {
    Eigen::Matrix<double, Eigen::Dynamic, 3> sum = averaged;
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      for (int a = 0; a < 3; ++a)
        sum.row(F(f, a)) += averaged.row(F(f, (a + 1) % 3)) + averaged.row(F(f, (a + 2) % 3));
    for (Eigen::Index i = 0; i < sum.rows(); ++i) {
      const double length = sum.row(i).norm();
      if (length > 0) averaged.row(i) = sum.row(i) / length;
    }
  }
  return normals - averaged;
}

// The target's side of the final map: positions (per sqrt(area)), normals and their bends,
// and a tree over them; the same for every flow of one pair.
struct AlignedTarget {
  Eigen::MatrixXd features;
  KdTree tree;
  AlignedTarget(const Mesh& target, double sqrt_area, const CorrespondenceOptions& options)
      : features(aligned_features(target.V, target.F, sqrt_area, options)), tree(features) {}
  static Eigen::MatrixXd aligned_features(const Vertices& V, const Faces& F, double sqrt_area,
                                          const CorrespondenceOptions& options) {
    const Eigen::Matrix<double, Eigen::Dynamic, 3> normals = vertex_normals(V, F);
    Eigen::MatrixXd E(V.rows(), options.bend_weight > 0 ? 9 : 6);
    E.leftCols(6) << (1.0 / sqrt_area) * V, options.normal_weight * normals;
    if (options.bend_weight > 0) E.rightCols(3) = options.bend_weight * normal_bends(F, normals);
    return E;
  }
};

// The final map read off aligned surfaces: a flow between the registered source and the
// target in positions (per sqrt(area)) and normals.
std::vector<int> map_aligned_surfaces(const Mesh& source, const Vertices& deformed,
                                      const AlignedTarget& target, double sqrt_area,
                                      const CorrespondenceOptions& options,
                                      AssignmentStats* stats) {
  const Eigen::MatrixXd Es =
      AlignedTarget::aligned_features(deformed, source.F, sqrt_area, options);
  // A target with fewer vertices takes several sources per vertex; the flow then needs
  // proportionally more candidates to share them out as well (crane as half its points,
  // single flow of 8 candidates: skinning RMSE 2.94 %, 2.81 % with the candidates doubled).
  AssignmentOptions assignment = options.final_assignment;
  const double sources_per_target = static_cast<double>(source.num_vertices()) /
                                    std::max<Eigen::Index>(1, target.features.rows());
  if (sources_per_target > 1)
    assignment.candidates = static_cast<int>(std::lround(
        assignment.candidates * std::min(sources_per_target, options.max_candidate_scale)));
  return min_cost_assignment(Es, target.features, assignment, stats, &target.tree);
}

// The final map off a registration, then the map rounds (CorrespondenceOptions::map_rounds):
// the source registered again towards the map's target vertices, and the map read off anew.
void final_map(const Mesh& source, const DeformationGraph& graph, const RegistrationTarget& target,
               const Mesh& target_mesh, double sqrt_area, RegistrationResult registered,
               RegistrationOptions registration, const CorrespondenceOptions& options,
               CorrespondenceResult& result, AssignmentStats* stats, const CancelToken* cancel) {
  const int n = source.num_vertices();
  const Eigen::VectorXd trust = Eigen::VectorXd::Ones(n);
  const AlignedTarget aligned_target(target_mesh, sqrt_area, options);
  registration.iterations = options.map_round_iterations;
  for (int round = 0;; ++round) {
    result.map = map_aligned_surfaces(source, registered.deformed, aligned_target, sqrt_area,
                                      options, stats);
    if (round == options.map_rounds) break;
    throw_if_cancelled(cancel);
    Vertices mapped(n, 3);
    for (int i = 0; i < n; ++i) mapped.row(i) = target_mesh.V.row(result.map[i]);
    registered =
        register_nonrigid(source, graph, target, mapped, trust, sqrt_area, registration, cancel);
  }
  result.registration_residual = registered.residual.empty() ? 0.0 : registered.residual.back();
  result.alignment_cost = registered.alignment_cost();
  result.aligned = std::move(registered.deformed);
}

}  // namespace

void find_base_points(ShapeFeatures& f, const CorrespondenceOptions& options) {
  const auto& bp = options.base_points;
  f.base_pair_angles = Eigen::MatrixXd();  // of the old base points
  f.base.vertices = local_maxima(*f.fast_marching, f.base_summary, bp.radius * f.sqrt_area,
                                 bp.max_points, bp.min_prominence);
  const int m = static_cast<int>(f.base.vertices.size());
  f.base_distances = f.heat->distances(f.base.vertices) / f.sqrt_area;
  f.base.descriptors.resize(m, f.sihks.cols());
  f.base.geodesics.resize(m, m);
  for (int a = 0; a < m; ++a) {
    f.base.descriptors.row(a) = f.sihks.row(f.base.vertices[a]);
    for (int b = 0; b < m; ++b)
      f.base.geodesics(a, b) =
          0.5 * (f.base_distances(f.base.vertices[a], b) + f.base_distances(f.base.vertices[b], a));
  }
  // The shape's own left/right symmetry on its base points: the best self-matching other
  // than the identity, accepted when it preserves the geodesics about as well.
  f.base_symmetry = base_point_symmetry(f.base, options.symmetry_max_distortion);
}

void compute_base_pair_angles(ShapeFeatures& f) {
  f.base_pair_angles = Eigen::MatrixXd();  // the angles below must not read the old table
  const int m = static_cast<int>(f.base_distances.cols());
  BasePairAngles angles(f);
  Eigen::MatrixXd table(f.mesh.num_vertices(), m * (m - 1) / 2);
  for (int a = 0; a < m; ++a)
    for (int b = a + 1; b < m; ++b) table.col(base_pair_column(a, b, m)) = angles.angle(a, b);
  f.base_pair_angles = std::move(table);
}

ShapeFeatures shape_features(const Mesh& mesh, const CorrespondenceOptions& options, bool as_source,
                             const CancelToken* cancel) {
  ShapeFeatures f;
  f.mesh = mesh;
  auto t = StageClock::now();
  auto ops = std::make_shared<MeshOperators>(mesh_operators(mesh.V, mesh.F));
  f.operators = ops;
  f.sqrt_area = std::sqrt(ops->area);
  f.timings_ms["operators"] = ms_since(t);
  throw_if_cancelled(cancel);

  t = StageClock::now();
  auto spectrum =
      std::make_shared<Spectrum>(laplace_spectrum(*ops, options.spectrum_size, options.spectrum));
  f.spectrum = spectrum;
  f.timings_ms["spectrum"] = ms_since(t);
  throw_if_cancelled(cancel);
  t = StageClock::now();
  f.sihks = scale_invariant_hks(*spectrum);
  f.base_summary = base_point_summary(f.sihks);
  f.timings_ms["sihks"] = ms_since(t);

  t = StageClock::now();
  f.fast_marching = std::make_shared<FastMarching>(mesh.V, mesh.F);
  f.heat = std::make_shared<HeatGeodesicSolver>(mesh.V, mesh.F, ops);
  f.timings_ms["geodesic setup"] = ms_since(t);
  throw_if_cancelled(cancel);

  t = StageClock::now();
  find_base_points(f, options);
  f.timings_ms["base points"] = ms_since(t);
  throw_if_cancelled(cancel);

  if (options.spectral_refinement) {
    t = StageClock::now();
    if (as_source) {
      f.samples = farthest_point_sampling(*f.fast_marching,
                                          std::min(options.source_samples, mesh.num_vertices()), -1)
                      .samples;
    } else {
      // Any spread set does for the target side: a fixed-seed shuffle of the vertices.
      std::vector<int> all(mesh.num_vertices());
      std::iota(all.begin(), all.end(), 0);
      std::mt19937 rng(12345);
      std::shuffle(all.begin(), all.end(), rng);
      all.resize(std::min<size_t>(all.size(), options.target_samples));
      f.samples = std::move(all);
    }
    f.timings_ms["samples"] = ms_since(t);
  }
  if (as_source) {
    t = StageClock::now();
    compute_base_pair_angles(f);
    f.timings_ms["base pair angles"] = ms_since(t);
  }
  if (as_source && options.register_surfaces) {
    t = StageClock::now();
    f.graph = std::make_shared<DeformationGraph>(
        deformation_graph(mesh, *f.fast_marching, options.registration.nodes));
    f.timings_ms["deformation graph"] = ms_since(t);
  }
  return f;
}

double placement_distance(const Vertices& a, const Vertices& b) {
  const Eigen::Index n = std::min(a.rows(), b.rows());
  if (n == 0) return 0.0;
  std::vector<double> d(n);
  for (Eigen::Index i = 0; i < n; ++i) d[i] = (a.row(i) - b.row(i)).norm();
  const Eigen::Index q = (3 * n) / 4;
  std::nth_element(d.begin(), d.begin() + q, d.end());
  return d[q];
}

CorrespondenceResult correspond(const ShapeFeatures& source, const ShapeFeatures& target,
                                const CorrespondenceOptions& options, const CancelToken* cancel,
                                const Vertices* near_placement) {
  // A placement of other vertices than the source's is no guide: ignored throughout.
  if (near_placement && near_placement->rows() != source.mesh.num_vertices())
    near_placement = nullptr;
  CorrespondenceResult result;
  auto t = StageClock::now();
  auto hypotheses = match_base_points(source.base, target.base, options.matching);
  if (hypotheses.empty()) throw std::runtime_error("no consistent base-point matching");
  if (static_cast<int>(hypotheses.size()) > options.hypotheses)
    hypotheses.resize(options.hypotheses);
  // Intrinsic scores cannot tell left from right, and not only as a whole: each pair of
  // symmetric base points (hands, feet) can swap on its own at almost no intrinsic cost.
  // Add every hypothesis with every combination of its symmetric pairs swapped, so the
  // orientation test below sees them all.
  if (!source.base_symmetry.empty()) {
    std::vector<std::pair<int, int>> swaps;  // symmetric pairs (a < partner)
    for (int a = 0; a < static_cast<int>(source.base_symmetry.size()); ++a)
      if (source.base_symmetry[a] > a) swaps.emplace_back(a, source.base_symmetry[a]);
    const size_t count = hypotheses.size();
    const int combinations = 1 << std::min<size_t>(swaps.size(), 4);
    for (size_t h = 0; h < count; ++h) {
      for (int mask = 1; mask < combinations; ++mask) {
        std::vector<int> relabel(source.base_symmetry.size());
        std::iota(relabel.begin(), relabel.end(), 0);
        for (size_t p = 0; p < swaps.size() && p < 4; ++p)
          if (mask & (1 << p)) std::swap(relabel[swaps[p].first], relabel[swaps[p].second]);
        BasePointMatch variant = hypotheses[h];
        for (auto& pair : variant.pairs) pair.first = relabel[pair.first];
        std::sort(variant.pairs.begin(), variant.pairs.end());
        bool known = false;
        for (const auto& other : hypotheses) known = known || other.pairs == variant.pairs;
        if (!known) hypotheses.push_back(std::move(variant));
      }
    }
  }
  // Pairs in target order: hypotheses that match the same target base points (a mirror, a
  // swapped pair of hands) then share the target's side of the embedding (its columns,
  // orientation features and trees), built once below.
  for (auto& h : hypotheses)
    std::sort(h.pairs.begin(), h.pairs.end(), [](const auto& a, const auto& b) {
      return std::pair{a.second, a.first} < std::pair{b.second, b.first};
    });
  result.timings_ms["match base points"] = ms_since(t);

  // Test each intrinsic hypothesis for orientation through its own quick map.
  t = StageClock::now();
  const auto rows = sample_rows(source.mesh.num_vertices(), 1500);
  BasePairAngles source_angles(source), target_angles(target);
  const int ns = source.mesh.num_vertices(), nt = target.mesh.num_vertices();
  // The target's side of a hypothesis's embedding, shared by the hypotheses with the same
  // target columns.
  struct TargetSide {
    std::vector<int> t_cols;
    Eigen::MatrixXd Dt, Ot;                // distances to the base points, orientation features
    std::optional<KdTree> distance_tree;   // over Dt (the hypothesis test)
    std::optional<KdTree> embedding_tree;  // over the full embedding (trial maps), on demand
  };
  std::vector<std::shared_ptr<TargetSide>> sides;
  struct Candidate {
    std::vector<int> s_cols, t_cols;
    std::vector<std::pair<int, int>> pairs;
    std::shared_ptr<TargetSide> side;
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
    for (const auto& side : sides)
      if (side->t_cols == c.t_cols) c.side = side;
    if (!c.side) {
      auto side = std::make_shared<TargetSide>();
      side->t_cols = c.t_cols;
      side->Dt = columns(target.base_distances, c.t_cols);
      side->Ot = orientation_features(target_angles, c.t_cols, c.pairs, nt);
      side->distance_tree.emplace(side->Dt);
      sides.push_back(side);
      c.side = side;
    }
    const Eigen::MatrixXd Ds = columns(source.base_distances, c.s_cols);
    const Eigen::MatrixXd Os = orientation_features(source_angles, c.s_cols, c.pairs, ns);
    c.test = test_hypothesis(Ds, c.side->Dt, *c.side->distance_tree, Os, c.side->Ot, rows);
    if (std::getenv("BSC_DEBUG_HYPOTHESES")) {
      std::fprintf(stderr, "hypothesis:");
      for (size_t k = 0; k < c.s_cols.size(); ++k)
        std::fprintf(stderr, " %d->%d", source.base.vertices[c.s_cols[k]],
                     target.base.vertices[c.t_cols[k]]);
      std::fprintf(stderr, "  orientation %.3f residual %.4f\n", c.test.orientation,
                   c.test.residual);
    }
    candidates.push_back(std::move(c));
    throw_if_cancelled(cancel);
  }
  // The shortlist: hypotheses that fit the distances about as well as the best one. The
  // full mirror always makes it (it fits exactly as well); the orientation correlation
  // of a quick map is too weak to reject it in articulated poses, so each shortlisted
  // hypothesis is tried for real: a short registration of the source onto the target
  // from its map. A rigidly moving graph cannot follow an orientation-reversing map, so
  // the mirror (and a limb swap) aligns clearly worse than the right labelling.
  std::vector<int> order(candidates.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return candidates[a].test.residual < candidates[b].test.residual;
  });
  std::vector<int> shortlist;
  for (int i : order)
    if (candidates[i].test.residual <=
            options.shortlist_residual_ratio * candidates[order[0]].test.residual &&
        static_cast<int>(shortlist.size()) < options.shortlist)
      shortlist.push_back(i);
  int chosen = shortlist[0];
  double chosen_cost = 0, rival_cost = 0;
  // A hypothesis's embedding of both shapes: distances to its base points plus orientation
  // features. The source's features are looked up again from its base-pair angle table
  // (cheap), so no hypothesis keeps them.
  auto source_embedding = [&](const Candidate& h) {
    return concat(columns(source.base_distances, h.s_cols),
                  orientation_features(source_angles, h.s_cols, h.pairs, ns),
                  options.orientation_weight);
  };
  auto target_embedding = [&](const Candidate& h) {
    return concat(h.side->Dt, h.side->Ot, options.orientation_weight);
  };
  // The chosen hypothesis's trial registration, which the full registration continues.
  std::optional<RegistrationResult> chosen_trial;
  // Every registration of this pair (trials and the final one) reads the same target.
  std::optional<RegistrationTarget> registration_target;
  if (source.graph && (shortlist.size() > 1 || options.register_surfaces))
    registration_target.emplace(target.mesh);
  // Against a point set (its ring mesh, point_set_features.h) the walk and the approximate
  // trial maps lose accuracy (crane, half the points: skinning RMSE 1.57x the mesh run's
  // against 1.48x): there the tree answers every query exactly.
  RegistrationOptions registration = options.registration;
  if (target.point_set) registration.walk_closest_points = false;
  if (source.graph && shortlist.size() > 1) {
    std::vector<double> cost(shortlist.size());
    std::vector<RegistrationResult> trials(shortlist.size());
    RegistrationOptions quick = registration;
    quick.iterations =
        target.point_set ? options.point_set_hypothesis_iterations : options.hypothesis_iterations;
    quick.stride =
        std::max(1, source.mesh.num_vertices() / std::max(1, options.hypothesis_vertices));
    // A trial fits only every stride-th vertex: only those need the quick map (a nearest
    // neighbour in the embedding, the costliest step of a trial).
    const int n = source.mesh.num_vertices(), stride = quick.stride;
    std::vector<int> active;
    for (int i = 0; i < n; i += stride) active.push_back(i);
    Eigen::VectorXd trust = Eigen::VectorXd::Zero(n);
    for (int i : active) trust[i] = 1;
    const double trial_epsilon = target.point_set ? 0.0 : options.trial_map_epsilon;
    const size_t K = shortlist.size();
    std::vector<Vertices> priors(K);
    for (size_t k = 0; k < K; ++k) {
      const Candidate& h = candidates[shortlist[k]];
      if (!h.side->embedding_tree) h.side->embedding_tree.emplace(target_embedding(h));
      const Eigen::MatrixXd Es = source_embedding(h);
      priors[k] = Vertices::Zero(n, 3);
      Eigen::VectorXd query(Es.cols());
      for (int i : active) {
        query = Es.row(i).transpose();
        priors[k].row(i) =
            target.mesh.V.row(h.side->embedding_tree->nearest(query.data(), trial_epsilon));
      }
    }
    auto trial = [&](size_t k, const RegistrationOptions& steps) {
      return register_nonrigid(source.mesh, *source.graph, *registration_target, priors[k], trust,
                               target.sqrt_area, steps, cancel);
    };
    // Screening (mesh targets): a few steps tell the clear losers already.
    std::vector<double> screen_cost(K, 0.0);
    std::vector<char> tried(K, 1);
    const bool screen = !target.point_set && !near_placement &&
                        options.hypothesis_screen_iterations > 0 &&
                        options.hypothesis_screen_iterations < quick.iterations;
    if (screen) {
      RegistrationOptions first = quick;
      first.iterations = options.hypothesis_screen_iterations;
      for (size_t k = 0; k < K; ++k) screen_cost[k] = trial(k, first).alignment_cost();
      const size_t lead =
          std::min_element(screen_cost.begin(), screen_cost.end()) - screen_cost.begin();
      for (size_t k = 0; k < K; ++k)
        tried[k] =
            k == lead || screen_cost[k] <= options.hypothesis_screen_ratio * screen_cost[lead];
    }
    const double none = std::numeric_limits<double>::infinity();
    for (size_t k = 0; k < K; ++k) {
      cost[k] = none;
      if (tried[k]) {
        trials[k] = trial(k, quick);
        cost[k] = trials[k].alignment_cost();
      }
      if (std::getenv("BSC_DEBUG_HYPOTHESES"))
        std::fprintf(stderr, "  shortlisted %d: screened %.5f alignment %.5f\n", shortlist[k],
                     screen_cost[k], cost[k]);
    }
    size_t best = std::min_element(cost.begin(), cost.end()) - cost.begin();
    if (near_placement) {
      const double limit = options.near_placement_cost_ratio * cost[best];
      double nearest = std::numeric_limits<double>::infinity();
      for (size_t k = 0; k < K; ++k) {
        if (!(cost[k] <= limit)) continue;
        const double d = placement_distance(trials[k].deformed, *near_placement);
        if (d < nearest) nearest = d, best = k;
      }
    }
    chosen = shortlist[best];
    chosen_trial = std::move(trials[best]);
    chosen_cost = cost[best];
    // The margin over the nearest rival, at the step count both ran: the whole trial when
    // a rival passed the screening, else the screening's.
    rival_cost = none;
    for (size_t k = 0; k < K; ++k)
      if (k != best) rival_cost = std::min(rival_cost, cost[k]);
    double margin_best = chosen_cost;
    if (!std::isfinite(rival_cost)) {  // every rival was screened out
      margin_best = screen_cost[best];
      for (size_t k = 0; k < K; ++k)
        if (k != best) rival_cost = std::min(rival_cost, screen_cost[k]);
    }
    result.confidence = rival_cost > 0 ? std::clamp(1.0 - margin_best / rival_cost, 0.0, 1.0) : 0.0;
  } else {
    // No registration to try them with: the orientation correlation decides.
    for (int i : shortlist)
      if (candidates[i].test.orientation > candidates[chosen].test.orientation) chosen = i;
    result.confidence = std::clamp(candidates[chosen].test.orientation, 0.0, 1.0);
  }
  const Candidate& c = candidates[chosen];
  result.mirrored_intrinsic_best = chosen != 0;
  result.orientation_score = c.test.orientation;
  result.hypotheses_tried = static_cast<int>(shortlist.size());
  for (size_t k = 0; k < c.s_cols.size(); ++k)
    result.base_pairs.emplace_back(source.base.vertices[c.s_cols[k]],
                                   target.base.vertices[c.t_cols[k]]);
  result.timings_ms["symmetry"] = ms_since(t);

  // First dense map: distances to the matched base points plus orientation features, as
  // a min-cost flow (the paper's map). When the registration follows, its prior need not
  // be bijective: the chosen hypothesis's nearest map does, and when that hypothesis was
  // tried, its trial's deformed source (already on the target, and smooth) is the prior.
  t = StageClock::now();
  const bool refine = options.register_surfaces && source.graph;
  const bool continue_trial =
      refine && chosen_trial && !options.flow_prior && !options.spectral_refinement;
  AssignmentStats stats;
  if (!continue_trial) {
    const Eigen::MatrixXd Es = source_embedding(c), Et = target_embedding(c);
    if (refine && !options.flow_prior) {
      result.map = nearest_assignment(Es, Et);
    } else {
      result.map = min_cost_assignment(Es, Et, options.assignment, &stats);
      result.embedding_residual = stats.mean_cost;
    }
  }
  result.timings_ms["assignment"] = ms_since(t);
  throw_if_cancelled(cancel);

  // Refinement: deform the source onto the target from this map, then read the final
  // map off the aligned surfaces (positions and normals), again as a min-cost flow.
  if (refine) {
    t = StageClock::now();
    const int n = source.mesh.num_vertices();
    Vertices prior(n, 3);
    Eigen::VectorXd trust = Eigen::VectorXd::Ones(n);
    if (continue_trial) {
      prior = chosen_trial->deformed;
    } else {
      for (int i = 0; i < n; ++i) prior.row(i) = target.mesh.V.row(result.map[i]);
    }
    if (options.spectral_refinement && !source.samples.empty() && !target.samples.empty()) {
      // ZoomOut on the samples; its map becomes the registration's prior (samples only).
      const auto zt = StageClock::now();
      Eigen::MatrixXd target_sample_points(target.samples.size(), 3);
      for (size_t j = 0; j < target.samples.size(); ++j)
        target_sample_points.row(j) = target.mesh.V.row(target.samples[j]);
      const KdTree sample_tree(target_sample_points);
      std::vector<int> sample_map(source.samples.size());
      for (size_t i = 0; i < source.samples.size(); ++i) {
        const Eigen::Vector3d p = target.mesh.V.row(result.map[source.samples[i]]).transpose();
        sample_map[i] = sample_tree.nearest(p.data());
      }
      sample_map = zoomout(*source.spectrum, *target.spectrum, source.samples, target.samples,
                           sample_map, options.zoomout);
      trust.setZero();
      for (size_t i = 0; i < source.samples.size(); ++i) {
        prior.row(source.samples[i]) = target.mesh.V.row(target.samples[sample_map[i]]);
        trust[source.samples[i]] = static_cast<double>(n) / source.samples.size();
      }
      result.timings_ms["zoomout"] = ms_since(zt);
      t = StageClock::now();
    }
    // Continuing a trial starts from a placement already on the target: fewer steps.
    RegistrationOptions full = registration;
    if (continue_trial) full.iterations = options.trial_continuation_iterations;
    auto reg = register_nonrigid(source.mesh, *source.graph, *registration_target, prior, trust,
                                 target.sqrt_area, full, cancel);
    result.timings_ms["registration"] = ms_since(t);
    t = StageClock::now();
    final_map(source.mesh, *source.graph, *registration_target, target.mesh, target.sqrt_area,
              std::move(reg), registration, options, result, &stats, cancel);
    result.timings_ms["final assignment"] = ms_since(t);
  } else {
    result.aligned.resize(source.mesh.num_vertices(), 3);
    for (int i = 0; i < source.mesh.num_vertices(); ++i)
      result.aligned.row(i) = target.mesh.V.row(result.map[i]);
  }
  return result;
}

CorrespondenceResult correspond_from_prior(const ShapeFeatures& source, const Mesh& target_mesh,
                                           const Vertices& prior,
                                           const CorrespondenceOptions& options,
                                           const CancelToken* cancel) {
  if (!source.graph)
    throw std::runtime_error("correspond_from_prior: the source has no deformation graph");
  CorrespondenceResult result;
  const double sqrt_area = std::sqrt(std::max(surface_area(target_mesh.V, target_mesh.F), 1e-300));
  auto t = StageClock::now();
  RegistrationOptions registration = options.registration;
  registration.iterations = options.tracking_iterations;
  registration.smoothness = options.prior_smoothness;
  const RegistrationTarget registration_target(target_mesh);
  auto reg =
      register_nonrigid(source.mesh, *source.graph, registration_target, prior,
                        Eigen::VectorXd::Ones(prior.rows()), sqrt_area, registration, cancel);
  result.timings_ms["registration"] = ms_since(t);
  t = StageClock::now();
  AssignmentStats stats;
  final_map(source.mesh, *source.graph, registration_target, target_mesh, sqrt_area, std::move(reg),
            registration, options, result, &stats, cancel);
  result.embedding_residual = stats.mean_cost;
  result.timings_ms["final assignment"] = ms_since(t);
  return result;
}

}  // namespace bsc

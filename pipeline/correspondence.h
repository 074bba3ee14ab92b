#pragma once
// BSC dense correspondence (paper section 3; method.md sections 3-4): SIHKS base points on
// both shapes, matched by descriptor and geodesic consistency; the left/right choice made
// by orientation; every vertex embedded by its geodesic distances to the matched base
// points (plus orientation-aware features); the map as a min-cost flow in that embedding;
// then refined with more landmarks carried over by the first map.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "assignment.h"
#include "base_point_matching.h"
#include "base_points.h"
#include "mesh.h"
#include "nonrigid_registration.h"
#include "parallel.h"
#include "spectrum.h"
#include "zoomout.h"

namespace bsc {

struct MeshOperators;
class FastMarching;
class HeatGeodesicSolver;

struct CorrespondenceOptions {
  // Eigenpairs for the SIHKS of base points. Base points are the body's extremities, which
  // the low frequencies carry; more eigenpairs add detail that moves with the pose. Measured
  // (crane 174 pairs / CesiumMan 23): 40: mean 0.0175 / 0.0154 with 1 failed frame (an arm
  // mix-up); 30: 0.0177 / 0.0073, 0 failed; 20: 0.0177 / 0.0073. 30 also takes 25 ms less.
  int spectrum_size = 30;
  // The same against point-set targets, on both sides (the source's features for point
  // sets are rebuilt with it): there the point-cloud spectrum is an estimate and 30 pairs
  // did worse on the crane as half its points (joints 1.69 % of the height from the mesh
  // run's, skinning RMSE 1.62x the mesh run's, against 1.55 % and 1.49x with 40).
  int point_set_spectrum_size = 40;
  // The SIHKS needs the eigenpairs far less exactly than the spectrum's default gives them:
  // at 1e-6 the crane's SIHKS moves by 5e-10 (relative) and the spectrum takes 20 % less.
  // One thread: the sequence's frames already run in parallel.
  SpectrumOptions spectrum = [] {
    SpectrumOptions o;
    o.tolerance = 1e-6;
    o.threads = 1;
    return o;
  }();
  BasePointOptions base_points;
  BasePointMatchOptions matching;
  // Weight of the orientation-aware features in the embedding, in units of sqrt(area):
  // they separate front from back of the torso and left from right, which distances to a
  // few extremities cannot.
  double orientation_weight = 0.08;
  int orientation_pairs = 10;  // base-point pairs whose signed gradient angle is used
  int hypotheses = 4;          // intrinsic matchings tested for orientation (plus their mirrors)
  // Hypotheses whose distance fit is within this ratio of the best are tried by a short
  // registration (`hypothesis_iterations` steps); at most `shortlist` of them.
  double shortlist_residual_ratio = 3.0;
  int shortlist = 4;
  int hypothesis_iterations = 15;
  // The same against a point-set target, whose registration converges more slowly: on half
  // the crane's points, 15-20 steps chose the mirror in a near tie that 25-30 resolve.
  int point_set_hypothesis_iterations = 30;
  // Against a mesh target, every shortlisted hypothesis first runs this many steps; only
  // those within `hypothesis_screen_ratio` of the best alignment so far then run the whole
  // trial (from the start, so the chosen trial is the one an unscreened run makes; 0 or a
  // count not below hypothesis_iterations: no screening). Measured on 34 crane frames (every
  // fifth): after 3, 5 and 8 steps the best hypothesis was already the one the 15 steps
  // choose in every frame, the nearest rival at least 1.19 / 1.12 / 1.12 times worse. But
  // on coarser, less regular meshes 5 steps can rank them the other way round: the bundled
  // walk subdivided and matched as 5,000-vertex copies (every other frame) screened the
  // right labelling out at 1.44x the mirror's cost in 2 of 12 frames (skinning RMSE 5.35 %,
  // 0.74 % with 1.5; 6,000-vertex copies 3.30 -> 1.02 %). On the crane 1.5 runs the whole
  // trial for 361 of 599 shortlisted hypotheses against 171, for the same decisions.
  int hypothesis_screen_iterations = 5;
  double hypothesis_screen_ratio = 1.5;
  // correspond's near_placement: hypotheses aligning within this ratio of the best are
  // candidates for the one nearest the neighbour's placement.
  double near_placement_cost_ratio = 1.25;
  // Start the registration from a min-cost-flow map of the embedding instead of the
  // chosen hypothesis's nearest map (measured on 11 crane frames: mean error 0.0183 vs
  // 0.0185 without it, for 0.2 s more per frame).
  bool flow_prior = false;
  // About this many source vertices (every n / hypothesis_vertices-th) take part in each
  // hypothesis registration: fewer make a 2k-vertex body's left/right call unreliable
  // (measured: 390 of 2338 vertices failed it, 585 did not; crane: 1667 of 10k as good as all).
  int hypothesis_vertices = 1600;
  // A trial's first map is an approximate nearest neighbour in the embedding (within
  // 1 + epsilon of the nearest distance): the trial only needs a rough start, and exact
  // queries in ~15 dimensions cost 8 % of a frame. Measured on the crane's 174 pairs:
  // mean error 0.0175 against 0.0174 exact, the same left/right decisions.
  double trial_map_epsilon = 1.0;
  // Largest mean geodesic distortion (per sqrt(area)) of a self-matching of the base
  // points still taken as the shape's left/right symmetry.
  double symmetry_max_distortion = 0.05;
  // Refinement beyond the paper: deform the source onto the target from the BSC map and
  // read the final map off the aligned surfaces.
  bool register_surfaces = true;
  RegistrationOptions registration;
  // Registration steps from a known placement: a neighbouring frame (correspond_from_prior),
  // and the chosen hypothesis's trial, continued on every vertex before the final map.
  int tracking_iterations = 10;
  int trial_continuation_iterations = 5;
  // The neighbour ties (RegistrationOptions::smoothness) of a registration from a known
  // placement (correspond_from_prior: a rig round, a neighbouring frame), its map rounds
  // included. The placement already carries the pose, so the ties need only keep the
  // nodes together, and strong ones hold back the local corrections the map rounds make.
  // `bsc rig` skinning RMSE with 0.3 (the registration's own) / 0.1 / 0.03 / 0.01: crane
  // 175 frames 1.209 / 1.137 / 1.122 / 1.119 %; CesiumMan, mean over 6 first-pass graphs
  // of 150-175 nodes: given skeleton 0.432 / 0.413 / 0.406 / 0.408 %, extracted 1.000 /
  // 0.979 / 0.977 / 0.981 %.
  double prior_smoothness = 0.03;
  // The final map is a min-cost flow off the aligned surfaces, which shares the target's
  // vertices out evenly and so undoes much of the registration's sliding. The source is
  // then registered again towards that map (`map_round_iterations` steps) and the map read
  // off anew, `map_rounds` times: each round carries the evenness into the smooth
  // placement. Measured on the crane's 174 pairs: mean error 0.0177 with one flow of 8
  // candidates and 10 continuation steps; 0.0144 with 5 steps, a flow of 3 candidates and
  // 2 rounds of 3 steps and 3 candidates, in about the same time (0.0130 with 3 rounds;
  // CesiumMan: 0.0073 -> 0.0063).
  int map_rounds = 2;
  int map_round_iterations = 3;
  // Spectral refinement (ZoomOut) of the BSC map on samples, before the registration.
  bool spectral_refinement = false;  // off: measured not to lower the error after registration
  int source_samples = 2000;         // farthest-point samples of the source
  int target_samples = 3000;         // spread samples of the target
  ZoomOutOptions zoomout;
  // Normals' share of the final embedding (x sqrt(area)). Normals tell how a region of the
  // aligned source is turned, which positions alone do not along a smooth surface (torso,
  // hips), so they hold the map from sliding there. bsc rig skinning RMSE with 0.02 (rig
  // rounds only) / 0.05 / 0.1 / 0.15 (0.4 rig rounds only): crane, 175 frames 1.236 /
  // 1.116 / 1.049 / 1.049 (1.177) %; CesiumMan with its given skeleton 0.336 / 0.303 /
  // 0.320 %, extracted 0.578 / 0.515 / 0.536 %; crane every 5th frame as half its points
  // (scripts/point-set-check.sh 5) 2.02 / 1.86 % at 0.05 / 0.1.
  double normal_weight = 0.1;
  // Share of the normals' bends (each vertex's normal less its neighbourhood's) in the final
  // embedding: they mark where the surface creases and which way, so a map slides less
  // along a smooth-looking torso. bsc rig skinning RMSE with 0 / 0.1 / 0.2 / 0.4 / 0.8:
  // crane, 175 frames 1.049 / 1.008 / 0.955 / 0.926 / 1.060 % (wall 56.6 / 59.4 / 65.1 /
  // 67.8 / 70.5 s: nine dimensions to search instead of six); CesiumMan with its given
  // skeleton 0.303 / - / 0.259 / 0.372 %, extracted 0.515 / - / 0.447 / 0.499 %. 0: none.
  double bend_weight = 0.2;
  AssignmentOptions assignment;  // the paper's map (min-cost flow on the embedding)
  // The final map's flow: between aligned surfaces each vertex's image is close by, so few
  // candidates do; they grow with the sources per target vertex, up to max_candidate_scale.
  AssignmentOptions final_assignment = [] {
    AssignmentOptions o;
    o.candidates = 3;
    // Crane, 175 frames: skinning RMSE 0.955 / 0.956 / 0.960 % with 0 / 2 / 5, wall 67.1 /
    // 58.8 / 59.3 s.
    o.candidate_epsilon = 2.0;
    return o;
  }();
  double max_candidate_scale = 4.0;
};

// What correspondence needs of one shape; built once per mesh (the source's is shared by
// every frame of a sequence).
struct ShapeFeatures {
  Mesh mesh;
  double sqrt_area = 1;
  std::shared_ptr<const MeshOperators> operators;
  std::shared_ptr<const FastMarching> fast_marching;
  std::shared_ptr<const HeatGeodesicSolver> heat;
  Eigen::MatrixXd sihks;           // n x d
  Eigen::VectorXd base_summary;    // the scalar whose maxima are the base points
  BasePointSet base;               // candidates, descriptors, pairwise geodesics / sqrt(area)
  Eigen::MatrixXd base_distances;  // n x m, distance to each base point / sqrt(area)
  std::vector<int>
      base_symmetry;  // base point -> its mirror partner (itself on the axis), -1: none
  // Signed gradient angle (per vertex) of the distance fields of every base-point pair
  // a < b, column base_pair_column(a, b, m): the orientation features of any hypothesis are
  // these columns, so a source (shared by every frame) keeps them. Empty: computed when needed.
  Eigen::MatrixXd base_pair_angles;
  std::shared_ptr<const DeformationGraph> graph;  // source only: for the registration
  std::shared_ptr<const Spectrum> spectrum;
  std::vector<int> samples;  // spread vertex samples (ZoomOut works on them)
  std::map<std::string, double> timings_ms;
  bool point_set = false;  // built from points alone (point_set_features.h)
};

// Base points of a shape whose SIHKS, summary, geodesics and sqrt_area are set: the
// summary's local maxima, their distances, descriptors, pairwise geodesics and the
// shape's own left/right symmetry on them (mesh and point-set features alike).
void find_base_points(ShapeFeatures& f, const CorrespondenceOptions& options);

// Column of the base-point pair (a, b), a < b < m, in ShapeFeatures::base_pair_angles.
inline int base_pair_column(int a, int b, int m) { return a * m - a * (a + 1) / 2 + (b - a - 1); }

// Fills f.base_pair_angles from f.mesh and f.base_distances (again after either changes).
void compute_base_pair_angles(ShapeFeatures& f);

// as_source: also build what only the source of a correspondence needs (the deformation graph).
ShapeFeatures shape_features(const Mesh& mesh, const CorrespondenceOptions& options, bool as_source,
                             const CancelToken* cancel = nullptr);

struct CorrespondenceResult {
  std::vector<int> map;  // source vertex -> target vertex
  // Where each source vertex lies on the target: the registered (deformed) source when
  // the refinement ran, else the mapped target vertices. Smoother than the map itself.
  Vertices aligned;
  std::vector<std::pair<int, int>>
      base_pairs;  // matched base points as (source vertex, target vertex)
  // Left/right decision: the hypothesis kept, how its orientation score compares with the
  // intrinsically best alternative.
  bool mirrored_intrinsic_best = false;  // the intrinsically best match was rejected as mirrored
  double orientation_score = 0;          // in [-1, 1]: +1 orientation kept everywhere
  double confidence = 0;                 // in [0, 1]: 1 - (chosen alignment cost / best rival's)
  int hypotheses_tried = 0;
  double embedding_residual = 0;
  double registration_residual = 0;  // mean closest-point distance after registration / sqrt(area)
  double alignment_cost = 0;         // RegistrationResult::alignment_cost of the final registration
  std::map<std::string, double> timings_ms;
};

// With `near_placement` (where the source sat on a neighbouring frame of an ordered
// sequence, one position per source vertex): every shortlisted hypothesis runs its whole
// trial, and of those aligning within `near_placement_cost_ratio` of the best, the one
// whose trial ends nearest that placement (placement_distance) is taken. The surface alone
// cannot tell a walker's legs apart in mid-stride on a coarse mesh; the neighbour can.
CorrespondenceResult correspond(const ShapeFeatures& source, const ShapeFeatures& target,
                                const CorrespondenceOptions& options,
                                const CancelToken* cancel = nullptr,
                                const Vertices* near_placement = nullptr);

// The upper quartile of the distances between two placements of the same vertices (the
// first min(rows) of each): a single limb swapped, a quarter of the body, must show.
double placement_distance(const Vertices& a, const Vertices& b);

// Correspondence from a known approximate placement of the source on the target (e.g.
// where the source sat on the previous frame of a sequence): registration from `prior`
// (one position per source vertex) and the final map, without base points. `target`
// needs only its mesh and sqrt_area. Requires the source's deformation graph.
CorrespondenceResult correspond_from_prior(const ShapeFeatures& source, const Mesh& target_mesh,
                                           const Vertices& prior,
                                           const CorrespondenceOptions& options,
                                           const CancelToken* cancel = nullptr);

}  // namespace bsc

#pragma once
// Geodesic distances on triangle meshes from one or many source vertices:
// - fast marching (Kimmel & Sethian 1998) with obtuse corners split by unfolding, so every
//   update runs through an acute (virtual) triangle;
// - the heat method (Crane, Weischedel & Wardetzky 2013) on a prefactored Laplacian, many
//   sources per call as multiple right-hand sides;
// - Dijkstra on the edge graph (an upper bound, exact along edges; cheap and robust).
// Distances of vertices unreachable from every source (another component) are infinity.
#include <limits>
#include <memory>
#include <vector>

#include "mesh.h"

namespace bsc {

struct MeshOperators;  // operators.h

enum class GeodesicMethod { FastMarching, Heat };

// Fast marching, precomputed once per mesh (unfolded virtual triangles, adjacency) and reused
// for any number of queries. Queries on one object may run concurrently.
class FastMarching {
 public:
  FastMarching(const Vertices& V, const Faces& F);
  ~FastMarching();
  FastMarching(FastMarching&&) noexcept;
  FastMarching& operator=(FastMarching&&) noexcept;

  int num_vertices() const;
  // Distance from every vertex to the nearest source. Stops early beyond `max_distance`
  // (vertices farther than that are left at infinity).
  Eigen::VectorXd distance(const std::vector<int>& sources,
                           double max_distance = std::numeric_limits<double>::infinity()) const;
  // Lowers `distance` (one entry per vertex) to the distance from `sources` wherever that is
  // smaller, visiting only the region where it shrinks: the incremental step of farthest-point
  // sampling. Returns the number of vertices lowered. With `nearest`, also sets nearest[v] =
  // label wherever the distance was lowered.
  int lower_distance(const std::vector<int>& sources, Eigen::VectorXd& distance,
                     std::vector<int>* nearest = nullptr, int label = -1) const;
  // Virtual triangles created by unfolding obtuse corners (for diagnostics and tests).
  int num_split_obtuse_corners() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct HeatGeodesicOptions {
  // Diffusion time t = time_scale * h^2, h the mean edge length (Crane et al.: t = h^2).
  // Larger values smooth the distance (and its errors near the source). The heat decays by
  // about e per sqrt(t) of distance, so it underflows double precision beyond ~700 sqrt(t)
  // (about 700 edge lengths at the default: a 1M-vertex human); raise time_scale for meshes
  // that fine.
  double time_scale = 1.0;
};

// The heat method, constructed once per mesh: the factorisations of M + tL (heat flow) and
// L + eps M (Poisson; shared with the spectrum through MeshOperators) are reused for every
// query. Solving for several sources in one call solves them as one multi-column system.
class HeatGeodesicSolver {
 public:
  // Builds the operators (operators.h defaults).
  HeatGeodesicSolver(const Vertices& V, const Faces& F, const HeatGeodesicOptions& options = {});
  // Reuses operators already built for this mesh (e.g. for the spectrum).
  HeatGeodesicSolver(const Vertices& V, const Faces& F,
                     std::shared_ptr<const MeshOperators> operators,
                     const HeatGeodesicOptions& options = {});
  ~HeatGeodesicSolver();
  HeatGeodesicSolver(HeatGeodesicSolver&&) noexcept;
  HeatGeodesicSolver& operator=(HeatGeodesicSolver&&) noexcept;

  int num_vertices() const;
  double time() const;
  const MeshOperators& operators() const;
  std::shared_ptr<const MeshOperators> shared_operators() const;

  // Distance from every vertex to the nearest of `sources` (one heat solve for the set).
  Eigen::VectorXd distance(const std::vector<int>& sources) const;
  // One column per source: column j is the distance from sources[j].
  Eigen::MatrixXd distances(const std::vector<int>& sources) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// One-shot fast marching from the sources (distance to the nearest).
Eigen::VectorXd fast_marching_distance(const Vertices& V, const Faces& F,
                                       const std::vector<int>& sources);
// One-shot heat method from the sources (distance to the nearest).
Eigen::VectorXd heat_distance(const Vertices& V, const Faces& F, const std::vector<int>& sources,
                              const HeatGeodesicOptions& options = {});
// Dijkstra on the edges (lengths in 3D): exact shortest paths along edges, an upper bound on
// the geodesic distance.
Eigen::VectorXd edge_graph_distance(const Vertices& V, const Faces& F,
                                    const std::vector<int>& sources);

// The caller picks the method.
Eigen::VectorXd geodesic_distance(const Vertices& V, const Faces& F,
                                  const std::vector<int>& sources,
                                  GeodesicMethod method = GeodesicMethod::FastMarching);

// Throws std::invalid_argument if any source is out of range (or there are none).
void check_sources(const std::vector<int>& sources, int num_vertices);

}  // namespace bsc

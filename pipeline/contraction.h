#pragma once
// Laplacian mesh contraction (Au et al. 2008, "Skeleton extraction by mesh contraction",
// section 3): iterated weighted least squares
//   [W_L L; W_H] V' = [0; W_H V],
// solved through the normal equations (W_L^2 L^T L + W_H^2) V' = W_H^2 V with a reused
// sparse Cholesky. Each step recomputes the (clamped, mollified) cotangent Laplacian at the
// current positions, multiplies W_L by s_L and sets W_H,i = W_H,0 sqrt(A_i^0 / A_i^t) from
// the one-ring areas, so contracted regions stop moving while the rest keeps shrinking.
// The result keeps the connectivity; its volume is close to zero.
#include <functional>
#include <string>
#include <vector>

#include "laplacian.h"
#include "mesh.h"
#include "parallel.h"

namespace bsc {

struct ContractionOptions {
  // Initial contraction weight W_L^0, dimensionless because L (cotangent weights) is.
  // Au et al. give W_L^0 = 1e-3 sqrt(A) for their models' units; that is neither scale nor
  // resolution invariant (L ~ h^2 Delta, so one step smooths over a length of about
  // sqrt(W_L) h for edge length h). We therefore set W_L^0 so that the first step smooths
  // over `initial_smoothing` * sqrt(total area), independent of units and resolution:
  //   W_L^0 = initial_smoothing^2 * total area / mean face area.
  // A positive `initial_contraction_weight` overrides it.
  double initial_smoothing = 0.02;
  double initial_contraction_weight = 0;
  double contraction_growth = 3.0;         // s_L: W_L grows by this factor every step
  double max_contraction_weight = 1e5;     // cap on W_L (numerical safety)
  double initial_attraction_weight = 1.0;  // W_H,i^0
  // Cap on W_H,i. Uncapped, the attraction pins limbs that have already contracted and
  // a wide region between them (the torso) then spans the pinned curves like a soap film:
  // a membrane whose area no longer shrinks. A small cap lets the growing W_L win.
  double max_attraction_weight = 10;
  int max_iterations = 20;
  // Stop when |volume| / |initial volume| falls below this.
  double volume_ratio_stop = 1e-6;
  // Stop when the surface area / initial area falls below this.
  double area_ratio_stop = 1e-4;
  // Stop after this many consecutive steps that did not shrink the area (stalled).
  int max_stalled_steps = 3;
  // Below this many vertices the solver is Eigen's simplicial LLT, above it CHOLMOD.
  int simplicial_below = 60000;
  // The operator each step: clamped weights keep it an M-matrix on the needle triangles
  // contraction creates; a stronger mollification keeps their cotangents bounded.
  LaplacianOptions laplacian = {.mollify = 1e-3, .clamp_negative_weights = true,
                                .max_cotangent = 1e4};
};

struct ContractionResult {
  Vertices V;                          // contracted positions (connectivity unchanged)
  int iterations = 0;
  double volume_ratio = 1;             // |volume| / |initial volume| at the end
  double area_ratio = 1;               // area / initial area at the end
  std::vector<double> area_history;    // area ratio after each step
  std::string stop_reason;             // which criterion ended the iteration
};

// Called after every step with (steps done, max steps).
using IterationCallback = std::function<void(int done, int total)>;

// Contracts a closed (or nearly closed) triangle mesh. Polls `cancel` between steps
// (throws Cancelled). Throws std::runtime_error if the linear system cannot be factored.
ContractionResult contract_mesh(const Mesh& mesh, const ContractionOptions& options = {},
                                const CancelToken* cancel = nullptr,
                                const IterationCallback& progress = {});

// Sum of the areas of the faces around each vertex.
Eigen::VectorXd one_ring_areas(const Vertices& V, const Faces& F);

}  // namespace bsc

#include "point_set_features.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "geodesics.h"
#include "point_cloud_operators.h"
#include "sihks.h"
#include "spectrum.h"
#include "stopwatch.h"

namespace bsc {

PointSetFeatures point_set_features(const Vertices& P, const CorrespondenceOptions& options,
                                    const PointCloudOptions& cloud_options,
                                    const CancelToken* cancel) {
  PointSetFeatures out;
  ShapeFeatures& f = out.shape;
  f.point_set = true;
  auto t = StageClock::now();
  auto cloud = std::make_shared<PointCloud>(point_cloud(P, cloud_options));
  auto rings = std::make_shared<OneRings>(one_rings(*cloud));
  out.cloud = cloud;
  out.rings = rings;
  f.timings_ms["normals and rings"] = ms_since(t);
  throw_if_cancelled(cancel);

  t = StageClock::now();
  auto ops = std::make_shared<MeshOperators>(point_cloud_operators(*cloud, *rings));
  f.operators = ops;
  f.sqrt_area = std::sqrt(ops->area);
  f.mesh.V = P;
  f.mesh.F = ring_mesh(ring_triangles(*rings), P);
  out.mesh_stats = ring_mesh_stats(cloud->num_points(), f.mesh.F);
  out.gradient =
      std::make_shared<Eigen::SparseMatrix<double>>(point_cloud_gradient_operator(*cloud, *rings));
  f.timings_ms["operators"] = ms_since(t);
  throw_if_cancelled(cancel);

  // From here on as shape_features does for a mesh.
  t = StageClock::now();
  auto spectrum = std::make_shared<Spectrum>(
      laplace_spectrum(*ops, options.point_set_spectrum_size, options.spectrum));
  f.spectrum = spectrum;
  f.timings_ms["spectrum"] = ms_since(t);
  throw_if_cancelled(cancel);
  t = StageClock::now();
  f.sihks = scale_invariant_hks(*spectrum);
  f.base_summary = f.sihks.col(0);
  f.timings_ms["sihks"] = ms_since(t);

  t = StageClock::now();
  // Fast marching on the whole soup: the ring mesh has holes and may fall apart in pieces,
  // across which the base points' suppression would not reach.
  f.fast_marching = std::make_shared<FastMarching>(P, ops->faces);
  f.heat = std::make_shared<HeatGeodesicSolver>(P, ops->faces, ops);
  f.timings_ms["geodesic setup"] = ms_since(t);
  throw_if_cancelled(cancel);

  t = StageClock::now();
  find_base_points(f, options);
  f.timings_ms["base points"] = ms_since(t);
  throw_if_cancelled(cancel);

  if (options.spectral_refinement) {
    std::vector<int> all(P.rows());
    std::iota(all.begin(), all.end(), 0);
    std::mt19937 rng(12345);
    std::shuffle(all.begin(), all.end(), rng);
    all.resize(std::min<size_t>(all.size(), options.target_samples));
    f.samples = std::move(all);
  }
  return out;
}

void use_point_cloud_distances(ShapeFeatures& source, const PointCloudOptions& cloud_options) {
  const Vertices& V = source.mesh.V;
  const PointCloud cloud = point_cloud(V, cloud_options);
  auto ops = std::make_shared<const MeshOperators>(point_cloud_operators(cloud, one_rings(cloud)));
  const HeatGeodesicSolver heat(V, ops->faces, ops);
  source.sqrt_area = std::sqrt(ops->area);
  const auto& b = source.base.vertices;
  source.base_distances = heat.distances(b) / source.sqrt_area;
  const int m = static_cast<int>(b.size());
  source.base.geodesics.resize(m, m);
  for (int x = 0; x < m; ++x)
    for (int y = 0; y < m; ++y)
      source.base.geodesics(x, y) =
          0.5 * (source.base_distances(b[x], y) + source.base_distances(b[y], x));
  compute_base_pair_angles(source);  // of the new distances
}

}  // namespace bsc

#include "point_set_target.h"

#include <string>

#include "errors.h"
#include "mesh_io.h"
#include "point_set_features.h"
#include "sihks.h"
#include "spectrum.h"

namespace bsc {

LoadedMesh load_target(const std::filesystem::path& path, LoadOptions options, bool as_points) {
  RawMesh raw = read_raw_mesh(path, options.max_vertices);
  if (as_points) raw.triangles.clear();
  const bool point_set = raw.triangles.empty();
  const int n = static_cast<int>(raw.points.size());
  if (point_set && n > 0 && n < kMinPointSetTargetPoints)
    throw InputError(path.string(), "has no faces and only " + std::to_string(n) +
                                        " vertices: a point-set target needs at least " +
                                        std::to_string(kMinPointSetTargetPoints));
  options.allow_point_set = true;
  return clean_mesh(raw, path.string(), options);
}

ShapeFeatures target_features(const Mesh& target, const CorrespondenceOptions& options,
                              const CancelToken* cancel) {
  if (!target.is_point_set()) return shape_features(target, options, false, cancel);
  return point_set_features(target.V, options, {}, cancel).shape;
}

Mesh point_set_surface(const Vertices& P) {
  const PointCloud cloud = point_cloud(P);
  Mesh surface;
  surface.V = P;
  surface.F = ring_mesh(ring_triangles(one_rings(cloud)), P);
  return surface;
}

ShapeFeatures source_features_for_point_sets(const ShapeFeatures& source,
                                             const CorrespondenceOptions& options) {
  ShapeFeatures f = source;
  if (f.operators && f.heat && f.fast_marching &&
      (!f.spectrum || f.spectrum->size() != options.point_set_spectrum_size)) {
    auto spectrum = std::make_shared<Spectrum>(
        laplace_spectrum(*f.operators, options.point_set_spectrum_size, options.spectrum));
    f.spectrum = spectrum;
    f.sihks = scale_invariant_hks(*spectrum);
    f.base_summary = f.sihks.col(0);
    find_base_points(f, options);
  }
  use_point_cloud_distances(f);  // and the base-pair angles from them
  return f;
}

}  // namespace bsc

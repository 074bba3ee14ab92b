#pragma once
// Targets that may be point sets (issue 10, paper section 4.2): loading a frame that has no
// faces (or whose faces are to be ignored), and the correspondence features of either kind
// of target. The source always stays a mesh: the rig is built on it.
#include <filesystem>

#include "correspondence.h"
#include "validation.h"

namespace bsc {

// Fewest points a point-set target may have: its spectrum needs more points than the
// eigenpairs the SIHKS uses, its one-rings at least 8 neighbours per point.
constexpr int kMinPointSetTargetPoints = 100;

// Loads a target: a mesh, or a point set (a file with vertices and no faces, or any mesh
// file with `as_points`: its faces are dropped and every vertex it lists becomes a point).
// Throws InputError naming the file as load_mesh does, and for a point set with fewer than
// kMinPointSetTargetPoints points.
LoadedMesh load_target(const std::filesystem::path& path, LoadOptions options,
                       bool as_points = false);

// What correspondence needs of a target: shape_features for a mesh; for a point set, the
// point-cloud features (point_set_features.h), whose mesh.F is the mesh reconstructed from
// the one-rings (the points' "surface": registration, the final assignment and closest-point
// fits use it). Throws std::invalid_argument for a point set with too few or degenerate
// points.
ShapeFeatures target_features(const Mesh& target, const CorrespondenceOptions& options,
                              const CancelToken* cancel = nullptr);

// A point set's surface: the points with the mesh reconstructed from their one-rings (the
// mesh.F of target_features, without the rest of the features).
Mesh point_set_surface(const Vertices& P);

// The source's features as seen by a point-set target: its distances to its base points
// recomputed by the point-cloud heat method on its vertices (use_point_cloud_distances), so
// both sides of the embedding share one discretisation of geodesics. Everything else is
// shared with `source`, except with options.point_set_spectrum_size eigenpairs where that
// differs from the source's: then its SIHKS and base points are found again from them.
ShapeFeatures source_features_for_point_sets(const ShapeFeatures& source,
                                             const CorrespondenceOptions& options);

}  // namespace bsc

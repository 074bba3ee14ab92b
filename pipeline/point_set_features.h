#pragma once
// Correspondence features of a point-set target (no faces): what shape_features
// (correspondence.h) builds for a mesh, built from the points alone.
//
// - operators: the point-cloud Laplacian and mass (point_cloud_operators.h), so the
//   spectrum, SIHKS, base points and the heat method run unchanged;
// - heat: the heat method on those operators (distances to the base points);
// - fast_marching: on the whole triangle soup of the rings (ops->faces), for the base
//   points' non-maximum suppression (the ring mesh has holes; distances must reach across);
// - mesh.F: the mesh reconstructed from the one-rings (one_rings.h: triangles all three
//   corners' fans agree on), read by the parts of correspond() that still use
//   target.mesh.F (face gradients for the orientation features, vertex normals for the
//   registration and the final assignment). Points it misses get no gradient and no normal
//   there; `cloud->normals` and `gradient` below are the face-free replacements (see
//   docs/point-set-targets.md).
#include <memory>

#include "correspondence.h"
#include "one_rings.h"
#include "point_cloud.h"
#include "point_cloud_gradient.h"

namespace bsc {

struct PointSetFeatures {
  ShapeFeatures shape;                      // mesh.V = the points, mesh.F = the ring mesh
  std::shared_ptr<const PointCloud> cloud;  // k nearest neighbours and oriented PCA normals
  std::shared_ptr<const OneRings> rings;
  std::shared_ptr<const Eigen::SparseMatrix<double>> gradient;  // point_cloud_gradient_operator
  RingMeshStats mesh_stats;
};

// The target side only (a point set has no deformation graph to be a source with).
// Throws std::invalid_argument for fewer than 4 points or non-finite coordinates.
PointSetFeatures point_set_features(const Vertices& P, const CorrespondenceOptions& options,
                                    const PointCloudOptions& cloud_options = {},
                                    const CancelToken* cancel = nullptr);

// Recomputes a mesh source's distances to its base points (base_distances, base.geodesics,
// sqrt_area) with the point-cloud operators and heat method on its vertices, so that a mesh
// source and a point-set target are embedded with one discretisation: the mesh and
// point-cloud heat methods are both within ~1 % of the exact geodesics, but their errors
// differ in pattern, and the embedding compares them directly. The base-pair angles
// (ShapeFeatures::base_pair_angles) are rebuilt from the new distances.
void use_point_cloud_distances(ShapeFeatures& source, const PointCloudOptions& cloud_options = {});

}  // namespace bsc

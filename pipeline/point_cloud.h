#pragma once
// Point-set targets (paper 4.2): neighbourhoods and normals from the points alone.
//
// Neighbourhood size. The paper's "k = 0.012, bounded to [8, 30]" is the convention of
// Cao et al. 2010 (point-cloud Laplacian contraction), whose rings the paper follows:
// k = round(0.012 * number of points), clamped to [8, 30]. So a 10k-point capture uses 30
// neighbours and only sets below 2500 points use fewer (8 below 700).
//
// Normals. PCA of each point's k nearest neighbours gives an unoriented normal (the
// direction of least variance). Orientation (Hoppe et al. 1992): propagate along a minimum
// spanning tree of the symmetrised kNN graph with edge cost 1 - |n_i . n_j| (so the walk
// crosses flat regions first and sharp creases last), flipping each normal to agree with its
// tree parent. Each connected piece of the graph starts from its point farthest from the
// piece's centroid, whose normal is made to point away from that centroid (an extreme
// point of a closed surface sees the outside along its normal). A tree attaches a few
// points through one bad edge (a crease, a fingertip): a local vote then flips each point
// whose neighbours near its tangent plane mostly disagree with it. Last, a global vote: if
// most normals point towards the centroid of the whole set, all are flipped. The centroid
// fallback (NormalOrientation::Centroid) orients each normal away from the centroid on its
// own: right on star-shaped shapes, wrong on a person's inner arms and legs.
#include <vector>

#include "mesh.h"

namespace bsc {

using Normals = Eigen::Matrix<double, Eigen::Dynamic, 3>;

enum class NormalOrientation { SpanningTree, Centroid };

struct PointCloudOptions {
  double size = 0.012;    // k = round(size * number of points) ...
  int min_neighbors = 8;  // ... clamped to [min_neighbors, max_neighbors]
  int max_neighbors = 30;
  NormalOrientation orientation = NormalOrientation::SpanningTree;
  // One-rings (one_rings.h) leave out neighbours seen from the centre more than this far
  // out of its tangent plane (degrees): on thin parts (fingers, a hand against a thigh) the
  // k nearest points include the far sheet, which projects right onto the near one. A
  // neighbour 45 degrees out of the plane at distance s lies on a circle of radius 0.7 s
  // through the centre: curvature the sampling cannot resolve anyway. The test uses no
  // normal orientation, so a misoriented normal costs nothing here.
  double ring_max_elevation = 45.0;
  // The operators drop ring triangles across touching parts: those with an edge between
  // points more than this many edges apart on the ring mesh (one_rings.h
  // without_shortcuts); 0 keeps them all.
  int shortcut_hops = 3;
};

// k for a set of n points (the point itself not counted).
int neighborhood_size(int num_points, const PointCloudOptions& options = {});

// The k nearest other points of every point, nearest first (k is clamped to n - 1).
struct NearestNeighbors {
  int k = 0;
  std::vector<int> index;  // n * k: neighbours of point i at [i k, (i + 1) k)
  int num_points() const { return k > 0 ? static_cast<int>(index.size()) / k : 0; }
  const int* of(int i) const { return index.data() + static_cast<size_t>(i) * k; }
};
NearestNeighbors nearest_neighbors(const Vertices& P, int k);

// Unit PCA normals, unoriented (sign arbitrary). A point whose neighbourhood is degenerate
// (all neighbours coincide) gets a zero normal.
Normals pca_normals(const Vertices& P, const NearestNeighbors& knn);

// Flips normals in place per `orientation` (see the header comment).
void orient_normals(const Vertices& P, const NearestNeighbors& knn, Normals& N,
                    NormalOrientation orientation = NormalOrientation::SpanningTree);

// Fraction of normals pointing away from the centroid of P: a quick check of orientation
// (close to 1 on convex shapes, ~0.7-0.9 on a person).
double outward_fraction(const Vertices& P, const Normals& N);

// An orthonormal basis (u, v) of the plane normal to the unit vector n with u x v = n:
// counter-clockwise in (u, v) coordinates is counter-clockwise about n.
void tangent_frame(const Eigen::Vector3d& n, Eigen::Vector3d& u, Eigen::Vector3d& v);

// What the later stages need of a point set: its neighbourhoods and oriented normals.
struct PointCloud {
  PointCloudOptions options;  // as built
  Vertices P;
  NearestNeighbors knn;
  Normals normals;
  int num_points() const { return static_cast<int>(P.rows()); }
};

// Throws std::invalid_argument for fewer than 4 points or non-finite coordinates.
PointCloud point_cloud(const Vertices& P, const PointCloudOptions& options = {});

}  // namespace bsc

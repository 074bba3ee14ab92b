#pragma once
// One-rings of a point set (paper 4.2, after Cao et al. 2010): each point's k nearest
// neighbours, projected on its tangent plane (the PCA plane, oriented by its normal), are
// Delaunay-triangulated in 2D; the point's one-ring is its Delaunay neighbours in
// counter-clockwise order about the outward normal. The ring is closed when the point is
// interior to its projected neighbourhood, open (a fan from one hull neighbour to the
// other) when it lies on the neighbourhood's hull: at a scan's boundary, or where the
// neighbourhood is one-sided.
//
// The rings' fans are local triangles, each "seen" by one, two or all three of its
// corners. Their union is a triangle soup that covers the surface about once: the stars of
// the three corners agree on a triangle wherever the local Delaunay triangulations agree,
// and where they do not (near-cocircular quads, curved or uneven regions) each alternative
// is seen by fewer corners. Weighting each triangle by the number of stars holding it / 3
// (Sharp & Crane 2020's point-cloud construction) gives every region total weight ~1.
#include <vector>

#include "mesh.h"
#include "point_cloud.h"

namespace bsc {

struct OneRings {
  std::vector<int> offsets;    // size n + 1
  std::vector<int> neighbors;  // ring of point i: [offsets[i], offsets[i + 1]), counter-clockwise
  std::vector<char> closed;    // per point: the ring goes all the way round
  int num_points() const { return static_cast<int>(closed.size()); }
  int size(int i) const { return offsets[i + 1] - offsets[i]; }
  const int* ring(int i) const { return neighbors.data() + offsets[i]; }
};

OneRings one_rings(const PointCloud& cloud);

// The ring of point i of `cloud` alone (what one_rings computes for every point).
std::vector<int> one_ring(const PointCloud& cloud, int i, bool* closed = nullptr);

// The rings' fan triangles, each once, oriented as most of the stars holding it see it
// (counter-clockwise about the normals), with how many corners' stars hold it (1-3) and how
// many of those agree with the orientation kept.
struct RingTriangles {
  Faces faces;
  std::vector<int> multiplicity;
  std::vector<int> agreeing;
  int num_faces() const { return static_cast<int>(faces.rows()); }
};
RingTriangles ring_triangles(const OneRings& rings);

// A triangle mesh on the points, consistently oriented where the normals are: first the
// ring triangles held by all three corners' fans with one orientation in all three; then,
// with `complete`, the remaining ones (held by more fans first, better shaped first) that
// use no directed edge already used (so each edge ends with at most two faces crossing it
// in opposite directions) and continue the fan at each of their corners (a corner is bare
// or shares an edge of the triangle with a kept face). That closes most holes left where
// neighbouring fans disagree (a near-cocircular quad split both ways: the first diagonal
// taken excludes the other) without stacking a second sheet. Not guaranteed manifold at
// vertices nor complete (see ring_mesh_stats).
Faces ring_mesh(const RingTriangles& triangles, const Vertices& P, bool complete = true);

// The soup without (most) shortcuts. Where two parts of a capture touch or interpenetrate
// (thighs, a hand on a hip) points of both lie in one tangent plane and the fans there mix
// the parts: a triangle across the contact is a shortcut for geodesics and heat flow. The
// ring mesh keeps one sheet per vertex, so on it such points stay far apart, while the
// benign alternatives of the soup (the other diagonal of a quad the fans split both ways)
// are 2 edges apart. So a triangle with an edge between points more than `max_hops` edges
// apart on `mesh` is dropped, except (a) at a point that would keep less than half its
// triangles (or fewer than 3): a weakly attached point holds heat long and stands out as a
// spurious SIHKS maximum, which misleads the base points more than a shortcut misleads the
// distances (measured on the crane; re-triangulating such points on their own sheet instead
// gave better geodesics but worse maps); (b) at points cut off from the main piece: every
// point must stay reachable.
RingTriangles without_shortcuts(const RingTriangles& soup, const Faces& mesh, int num_points,
                                int max_hops = 3);

struct RingMeshStats {
  int faces = 0;
  int covered_points = 0;        // points in at least one face
  int boundary_edges = 0;        // edges with one face
  int non_manifold_edges = 0;    // edges with more than two faces
  int misoriented_edges = 0;     // two faces crossing it the same way
  int components = 0;            // of the covered points
  int euler_characteristic = 0;  // V - E + F over covered points
};
RingMeshStats ring_mesh_stats(int num_points, const Faces& F);

}  // namespace bsc

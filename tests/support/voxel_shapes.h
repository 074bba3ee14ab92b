#pragma once
// Closed manifold test shapes built from voxels: the boundary of a set of unit cubes,
// triangulated, subdivided and smoothed into a rounded surface. Used for shapes with
// branches, which the primitive generators in test_support.h cannot make.
#include <array>
#include <vector>

#include "mesh.h"

namespace bsc::test {

// Filled voxels of an nx x ny x nz grid (index x + nx * (y + ny * z)).
struct VoxelGrid {
  int nx = 0, ny = 0, nz = 0;
  std::vector<char> filled;
  VoxelGrid(int x, int y, int z) : nx(x), ny(y), nz(z), filled(static_cast<size_t>(x) * y * z, 0) {}
  void fill(int x0, int y0, int z0, int x1, int y1, int z1);  // the box [x0, x1) x [y0, y1) x [z0, z1)
  bool at(int x, int y, int z) const;
};

// Outward-oriented boundary of the filled voxels (unit cubes), `subdivisions` rounds of
// midpoint subdivision each followed by Taubin smoothing, scaled by `voxel_size`. The
// voxel set must be well composed (no two voxels touching only along an edge or corner).
Mesh voxel_surface(const VoxelGrid& grid, int subdivisions, double voxel_size = 1.0);

// A "star": a cubic body of side 5 with `limbs` (2 to 6) limbs of section 3 x 3 and
// length `limb_length` voxels along +-x, +-z, +-y, in that order.
Mesh star(int limbs = 4, int limb_length = 8, int subdivisions = 1, double voxel_size = 0.1);

}  // namespace bsc::test

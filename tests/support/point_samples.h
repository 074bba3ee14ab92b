#pragma once
// Point sets sampled from known surfaces, for the point-cloud tests.
#include "mesh.h"

namespace bsc::test {

// n points uniformly at random on the sphere of the given radius (fixed seed).
Vertices random_sphere_points(int n, unsigned seed = 1, double radius = 1.0);
// The Fibonacci (golden-angle spiral) sphere: n nearly evenly spread points.
Vertices fibonacci_sphere_points(int n, double radius = 1.0);
// n points uniformly at random in the square [0, size]^2 of the z = 0 plane (fixed seed).
Vertices random_plane_points(int n, unsigned seed = 1, double size = 1.0);
// Rows of V in a random order, then the first `keep` of them; order[i] is the row of V
// that row i of the result came from.
Vertices shuffled_subset(const Vertices& V, int keep, unsigned seed, std::vector<int>& order);

}  // namespace bsc::test

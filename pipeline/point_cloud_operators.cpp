#include "point_cloud_operators.h"

#include <algorithm>
#include <stdexcept>
#include <vector>

#include "median.h"

namespace bsc {

MeshOperators point_cloud_operators(const PointCloud& cloud, const OneRings& rings,
                                    const OperatorOptions& options) {
  const int n = cloud.num_points();
  RingTriangles soup = ring_triangles(rings);
  if (cloud.options.shortcut_hops > 0)
    soup = without_shortcuts(soup, ring_mesh(soup, cloud.P), n, cloud.options.shortcut_hops);
  const EdgeLengths lengths = mollified_edge_lengths(cloud.P, soup.faces, options.laplacian);
  // Each triangle listed once per fan that holds it, then everything divided by 3: the
  // weighted sum with weights multiplicity / 3, by the mesh code itself.
  int total = 0;
  for (int m : soup.multiplicity) total += m;
  Faces F(total, 3);
  EdgeLengths l(total, 3);
  for (int f = 0, r = 0; f < soup.num_faces(); ++f)
    for (int c = 0; c < soup.multiplicity[f]; ++c, ++r) {
      F.row(r) = soup.faces.row(f);
      l.row(r) = lengths.row(f);
    }
  // Explicit (zero) diagonal entries for points in no triangle: mesh_operators adds eps M
  // to the diagonal in place.
  SparseMatrix L = cotangent_laplacian(n, F, l, options.laplacian) / 3.0 +
                   diagonal_matrix(Eigen::VectorXd::Zero(n));
  Eigen::VectorXd mass = lumped_mass(n, F, l, options.mass) / 3.0;
  std::vector<double> positive;
  for (int i = 0; i < n; ++i)
    if (mass[i] > 0) positive.push_back(mass[i]);
  if (positive.empty())
    throw std::invalid_argument("no point has a one-ring: the points do not span a surface");
  const double floor = 1e-3 * median_of(std::move(positive));
  for (int i = 0; i < n; ++i)
    if (!(mass[i] > 0)) mass[i] = floor;
  MeshOperators ops = mesh_operators(std::move(L), std::move(mass), options);
  ops.faces = soup.faces;
  ops.lengths = lengths;
  ops.face_weights.resize(soup.num_faces());
  for (int f = 0; f < soup.num_faces(); ++f) ops.face_weights[f] = soup.multiplicity[f] / 3.0;
  return ops;
}

MeshOperators point_cloud_operators(const Vertices& P, const PointCloudOptions& cloud_options,
                                    const OperatorOptions& options) {
  const PointCloud cloud = point_cloud(P, cloud_options);
  return point_cloud_operators(cloud, one_rings(cloud), options);
}

double negative_weight_fraction(const SparseMatrix& L) {
  long off = 0, positive = 0;
  for (int c = 0; c < L.outerSize(); ++c)
    for (SparseMatrix::InnerIterator it(L, c); it; ++it)
      if (it.row() != it.col() && it.value() != 0) {
        ++off;
        positive += it.value() > 0;
      }
  return off ? static_cast<double>(positive) / off : 0.0;
}

}  // namespace bsc

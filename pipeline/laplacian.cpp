#include "laplacian.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace bsc {

EdgeLengths mollified_edge_lengths(const Vertices& V, const Faces& F,
                                   const LaplacianOptions& options) {
  const Eigen::Index m = F.rows();
  EdgeLengths l(m, 3);
  double sum = 0;
  for (Eigen::Index f = 0; f < m; ++f)
    for (int k = 0; k < 3; ++k) {
      l(f, k) = (V.row(F(f, (k + 1) % 3)) - V.row(F(f, (k + 2) % 3))).norm();
      sum += l(f, k);
    }
  if (m == 0 || options.mollify <= 0) return l;
  const double eps = options.mollify * sum / (3.0 * m);
  // Smallest delta with l_i + l_j >= l_k + eps for every triangle, after adding delta to all.
  double delta = 0;
  for (Eigen::Index f = 0; f < m; ++f)
    for (int k = 0; k < 3; ++k) {
      const double slack = l(f, (k + 1) % 3) + l(f, (k + 2) % 3) - l(f, k);
      delta = std::max(delta, eps - slack);
    }
  if (delta > 0) l.array() += delta;
  return l;
}

double triangle_area(double a, double b, double c) {
  // Kahan's stable form: sort a >= b >= c.
  if (a < b) std::swap(a, b);
  if (a < c) std::swap(a, c);
  if (b < c) std::swap(b, c);
  const double p = (a + (b + c)) * (c - (a - b)) * (c + (a - b)) * (a + (b - c));
  return 0.25 * std::sqrt(std::max(p, 0.0));
}

Eigen::Matrix<double, Eigen::Dynamic, 3> corner_cotangents(const EdgeLengths& l,
                                                           const LaplacianOptions& options) {
  Eigen::Matrix<double, Eigen::Dynamic, 3> cot(l.rows(), 3);
  for (Eigen::Index f = 0; f < l.rows(); ++f) {
    const double area = triangle_area(l(f, 0), l(f, 1), l(f, 2));
    for (int k = 0; k < 3; ++k) {
      const double li = l(f, k), lj = l(f, (k + 1) % 3), lk = l(f, (k + 2) % 3);
      const double c = area > 0 ? (lj * lj + lk * lk - li * li) / (4.0 * area) : 0.0;
      cot(f, k) = std::clamp(c, -options.max_cotangent, options.max_cotangent);
    }
  }
  return cot;
}

Eigen::Matrix<double, Eigen::Dynamic, 3> corner_cotangents(const Vertices& V, const Faces& F,
                                                           const LaplacianOptions& options) {
  return corner_cotangents(mollified_edge_lengths(V, F, options), options);
}

SparseMatrix cotangent_laplacian(int num_vertices, const Faces& F, const EdgeLengths& lengths,
                                 const LaplacianOptions& options) {
  const auto cot = corner_cotangents(lengths, options);
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(F.rows() * 12);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int i = F(f, (k + 1) % 3), j = F(f, (k + 2) % 3);  // edge opposite corner k
      double w = 0.5 * cot(f, k);
      if (options.clamp_negative_weights) w = std::max(w, 0.0);
      triplets.emplace_back(i, j, -w);
      triplets.emplace_back(j, i, -w);
      triplets.emplace_back(i, i, w);
      triplets.emplace_back(j, j, w);
    }
  }
  SparseMatrix L(num_vertices, num_vertices);
  L.setFromTriplets(triplets.begin(), triplets.end());
  L.makeCompressed();
  return L;
}

SparseMatrix cotangent_laplacian(const Vertices& V, const Faces& F,
                                 const LaplacianOptions& options) {
  return cotangent_laplacian(static_cast<int>(V.rows()), F, mollified_edge_lengths(V, F, options),
                             options);
}

Eigen::VectorXd lumped_mass(int num_vertices, const Faces& F, const EdgeLengths& l, MassKind kind) {
  Eigen::VectorXd mass = Eigen::VectorXd::Zero(num_vertices);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const double area = triangle_area(l(f, 0), l(f, 1), l(f, 2));
    if (kind == MassKind::Barycentric || area <= 0) {
      for (int k = 0; k < 3; ++k) mass[F(f, k)] += area / 3.0;
      continue;
    }
    // Mixed Voronoi: an obtuse corner gets half the area, the others a quarter each.
    int obtuse = -1;
    for (int k = 0; k < 3; ++k) {
      const double li = l(f, k), lj = l(f, (k + 1) % 3), lk = l(f, (k + 2) % 3);
      if (lj * lj + lk * lk < li * li) obtuse = k;
    }
    if (obtuse >= 0) {
      for (int k = 0; k < 3; ++k) mass[F(f, k)] += (k == obtuse ? 0.5 : 0.25) * area;
      continue;
    }
    for (int k = 0; k < 3; ++k) {
      // Voronoi area at corner k: (|e_j|^2 cot_j + |e_k|^2 cot_k) / 8 over its two edges.
      const int j = (k + 1) % 3, m = (k + 2) % 3;
      const double cot_j =
          (l(f, k) * l(f, k) + l(f, m) * l(f, m) - l(f, j) * l(f, j)) / (4.0 * area);
      const double cot_m =
          (l(f, k) * l(f, k) + l(f, j) * l(f, j) - l(f, m) * l(f, m)) / (4.0 * area);
      // Edge opposite j touches corner k with length l(f, j); it is seen under angle j.
      mass[F(f, k)] += (l(f, j) * l(f, j) * cot_j + l(f, m) * l(f, m) * cot_m) / 8.0;
    }
  }
  return mass;
}

Eigen::VectorXd lumped_mass(const Vertices& V, const Faces& F, MassKind kind,
                            const LaplacianOptions& options) {
  return lumped_mass(static_cast<int>(V.rows()), F, mollified_edge_lengths(V, F, options), kind);
}

SparseMatrix diagonal_matrix(const Eigen::VectorXd& diagonal) {
  SparseMatrix D(diagonal.size(), diagonal.size());
  D.reserve(Eigen::VectorXi::Constant(diagonal.size(), 1));
  for (Eigen::Index i = 0; i < diagonal.size(); ++i) D.insert(i, i) = diagonal[i];
  D.makeCompressed();
  return D;
}

}  // namespace bsc

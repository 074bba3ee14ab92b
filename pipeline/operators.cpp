#include "operators.h"

#include <stdexcept>

#include "intrinsic_delaunay.h"

namespace bsc {
namespace {

void factorize_shifted(MeshOperators& ops, const OperatorOptions& options) {
  ops.area = ops.mass.sum();
  ops.shift = operator_shift(ops.area, options.relative_shift);
  ops.shifted = SparseCholesky(options.cholesky);
  // L stores every diagonal entry, so adding eps M keeps its pattern.
  SparseMatrix A = ops.L;
  for (Eigen::Index i = 0; i < A.rows(); ++i) A.coeffRef(i, i) += ops.shift * ops.mass[i];
  if (!ops.shifted.factorize(A))
    throw std::runtime_error(
        "mesh_operators: L + eps M is not positive definite (zero-area vertices?)");
}

}  // namespace

double operator_shift(double area, double relative_shift) {
  return area > 0 ? relative_shift / area : relative_shift;
}

MeshOperators mesh_operators(const Vertices& V, const Faces& F, const OperatorOptions& options) {
  const int n = static_cast<int>(V.rows());
  MeshOperators ops;
  EdgeLengths lengths = mollified_edge_lengths(V, F, options.laplacian);
  if (options.intrinsic_delaunay) {
    IntrinsicTriangulation t = intrinsic_delaunay(n, F, lengths);
    ops.faces = std::move(t.F);
    ops.lengths = std::move(t.lengths);
  } else {
    ops.faces = F;
    ops.lengths = std::move(lengths);
  }
  ops.L = cotangent_laplacian(n, ops.faces, ops.lengths, options.laplacian);
  ops.mass = lumped_mass(n, ops.faces, ops.lengths, options.mass);
  factorize_shifted(ops, options);
  return ops;
}

MeshOperators mesh_operators(SparseMatrix L, Eigen::VectorXd mass, const OperatorOptions& options) {
  if (L.rows() != L.cols() || L.rows() != mass.size())
    throw std::invalid_argument("mesh_operators: L and mass sizes differ");
  MeshOperators ops;
  ops.L = std::move(L);
  ops.mass = std::move(mass);
  factorize_shifted(ops, options);
  return ops;
}

}  // namespace bsc

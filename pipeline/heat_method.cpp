// The heat method (Crane, Weischedel & Wardetzky 2013): diffuse heat from the sources for
// a short time t, normalise its gradient into a unit field X pointing away from them,
// and recover the distance as the function whose gradient best matches X (a Poisson
// problem). Gradients and divergence use the same intrinsic (mollified) triangles as L,
// so the Poisson step's operator is exactly the L of the factorisation.
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "geodesics.h"
#include "operators.h"
#include "topology.h"

namespace bsc {

struct HeatGeodesicSolver::Impl {
  int n = 0;
  Faces F;
  std::vector<int> component;  // connected component of each vertex
  int num_components = 0;
  // Per face: area and the 2D gradients of the three hat functions in an intrinsic frame.
  Eigen::VectorXd area;
  Eigen::Matrix<double, Eigen::Dynamic, 6> gradient;  // (gx0, gy0, gx1, gy1, gx2, gy2)
  double time = 0;
  std::shared_ptr<const MeshOperators> ops;
  SparseCholesky heat;  // M + t L

  Impl(const Vertices& V, const Faces& faces, std::shared_ptr<const MeshOperators> operators,
       const HeatGeodesicOptions& options);
  // Distances for the source sets: column j of the result from the vertices in sets[j].
  Eigen::MatrixXd solve(const std::vector<std::vector<int>>& sets) const;
};

HeatGeodesicSolver::Impl::Impl(const Vertices& V, const Faces& faces,
                               std::shared_ptr<const MeshOperators> operators,
                               const HeatGeodesicOptions& options)
    : n(static_cast<int>(V.rows())), ops(std::move(operators)) {
  if (!ops || ops->mass.size() != n)
    throw std::invalid_argument("HeatGeodesicSolver: operators do not fit the mesh");
  if (!(options.time_scale > 0))
    throw std::invalid_argument("HeatGeodesicSolver: time_scale must be positive");
  // Gradients and divergence on the triangulation L was built on; operators assembled
  // elsewhere (no triangulation stored) are taken to be the mesh's own cotangent operators.
  EdgeLengths l;
  if (ops->faces.rows() > 0) {
    F = ops->faces;
    l = ops->lengths;
  } else {
    F = faces;
    l = mollified_edge_lengths(V, F);
  }
  num_components = connected_components(n, faces, component);
  const Eigen::Index m = F.rows();
  area.resize(m);
  gradient.resize(m, 6);
  double edge_sum = 0;
  for (Eigen::Index f = 0; f < m; ++f) {
    // Corner 0 at the origin, corner 1 on the x axis, corner 2 above it.
    const double l0 = l(f, 0), l1 = l(f, 1), l2 = l(f, 2);
    edge_sum += l0 + l1 + l2;
    const double x2 = l2 > 0 ? (l1 * l1 + l2 * l2 - l0 * l0) / (2 * l2) : 0;
    const double y2 = std::sqrt(std::max(0.0, l1 * l1 - x2 * x2));
    const Eigen::Vector2d p[3] = {{0, 0}, {l2, 0}, {x2, y2}};
    const double a = 0.5 * l2 * y2;
    area[f] = ops->faces.rows() > 0 && ops->face_weights.size() == m ? ops->face_weights[f] * a : a;
    for (int k = 0; k < 3; ++k) {
      // grad phi_k = rot90(p_{k+2} - p_{k+1}) / (2A): towards corner k, length 1 / height.
      const Eigen::Vector2d e = p[(k + 2) % 3] - p[(k + 1) % 3];
      const Eigen::Vector2d g =
          a > 0 ? Eigen::Vector2d(Eigen::Vector2d(-e.y(), e.x()) / (2 * a)) : Eigen::Vector2d(0, 0);
      gradient(f, 2 * k) = g.x();
      gradient(f, 2 * k + 1) = g.y();
    }
  }
  const double h = m > 0 ? edge_sum / (3.0 * m) : 0;
  time = options.time_scale * h * h;
  SparseMatrix A = time * ops->L;
  for (Eigen::Index i = 0; i < n; ++i) A.coeffRef(i, i) += ops->mass[i];
  if (!heat.factorize_like(ops->shifted, A))
    throw std::runtime_error("HeatGeodesicSolver: M + tL is not positive definite");
}

Eigen::MatrixXd HeatGeodesicSolver::Impl::solve(const std::vector<std::vector<int>>& sets) const {
  const int k = static_cast<int>(sets.size());
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(n, k);
  for (int j = 0; j < k; ++j)
    for (int s : sets[j]) B(s, j) = 1.0;
  Eigen::MatrixXd U(n, k);
  heat.solve(B.data(), U.data(), k);
  // Integrated divergence of X = -grad u / |grad u|: b_i = sum_f A_f X_f . grad phi_i, the
  // right-hand side of L phi = b (L the stiffness matrix, so grad phi ~ X).
  B.setZero();
  const Eigen::Index m = F.rows();
  for (Eigen::Index f = 0; f < m; ++f) {
    const int i0 = F(f, 0), i1 = F(f, 1), i2 = F(f, 2);
    const double g0x = gradient(f, 0), g0y = gradient(f, 1), g1x = gradient(f, 2),
                 g1y = gradient(f, 3), g2x = gradient(f, 4), g2y = gradient(f, 5);
    const double a = area[f];
    for (int j = 0; j < k; ++j) {
      const double* u = U.col(j).data();
      double gx = u[i0] * g0x + u[i1] * g1x + u[i2] * g2x;
      double gy = u[i0] * g0y + u[i1] * g1y + u[i2] * g2y;
      // Far from the source u is ~1e-190 on a large mesh (it decays by e per edge): scale
      // before squaring, which would underflow below 1e-154.
      const double largest = std::max(std::abs(gx), std::abs(gy));
      if (!(largest > 0)) continue;
      gx /= largest;
      gy /= largest;
      const double norm = std::sqrt(gx * gx + gy * gy);
      const double xx = -gx / norm * a, xy = -gy / norm * a;
      double* b = B.col(j).data();
      b[i0] += xx * g0x + xy * g0y;
      b[i1] += xx * g1x + xy * g1y;
      b[i2] += xx * g2x + xy * g2y;
    }
  }
  Eigen::MatrixXd D(n, k);
  ops->shifted.solve(B.data(), D.data(), k);
  // Distances are defined up to a constant per component: zero (on average) at the
  // sources; components without a source are unreachable.
  std::vector<double> offset(num_components);
  std::vector<int> count(num_components);
  const double inf = std::numeric_limits<double>::infinity();
  for (int j = 0; j < k; ++j) {
    std::fill(offset.begin(), offset.end(), 0.0);
    std::fill(count.begin(), count.end(), 0);
    for (int s : sets[j]) {
      offset[component[s]] += D(s, j);
      ++count[component[s]];
    }
    double* d = D.col(j).data();
    for (int i = 0; i < n; ++i) {
      const int c = component[i];
      d[i] = count[c] ? std::max(0.0, d[i] - offset[c] / count[c]) : inf;
    }
  }
  return D;
}

namespace {
std::shared_ptr<const MeshOperators> build_operators(const Vertices& V, const Faces& F) {
  return std::make_shared<const MeshOperators>(mesh_operators(V, F));
}
}  // namespace

HeatGeodesicSolver::HeatGeodesicSolver(const Vertices& V, const Faces& F,
                                       const HeatGeodesicOptions& options)
    : impl_(std::make_unique<Impl>(V, F, build_operators(V, F), options)) {}

HeatGeodesicSolver::HeatGeodesicSolver(const Vertices& V, const Faces& F,
                                       std::shared_ptr<const MeshOperators> operators,
                                       const HeatGeodesicOptions& options)
    : impl_(std::make_unique<Impl>(V, F, std::move(operators), options)) {}

HeatGeodesicSolver::~HeatGeodesicSolver() = default;
HeatGeodesicSolver::HeatGeodesicSolver(HeatGeodesicSolver&&) noexcept = default;
HeatGeodesicSolver& HeatGeodesicSolver::operator=(HeatGeodesicSolver&&) noexcept = default;

int HeatGeodesicSolver::num_vertices() const { return impl_->n; }
double HeatGeodesicSolver::time() const { return impl_->time; }
const MeshOperators& HeatGeodesicSolver::operators() const { return *impl_->ops; }
std::shared_ptr<const MeshOperators> HeatGeodesicSolver::shared_operators() const {
  return impl_->ops;
}

Eigen::VectorXd HeatGeodesicSolver::distance(const std::vector<int>& sources) const {
  check_sources(sources, impl_->n);
  return impl_->solve({sources}).col(0);
}

Eigen::MatrixXd HeatGeodesicSolver::distances(const std::vector<int>& sources) const {
  check_sources(sources, impl_->n);
  std::vector<std::vector<int>> sets;
  sets.reserve(sources.size());
  for (int s : sources) sets.push_back({s});
  return impl_->solve(sets);
}

Eigen::VectorXd heat_distance(const Vertices& V, const Faces& F, const std::vector<int>& sources,
                              const HeatGeodesicOptions& options) {
  return HeatGeodesicSolver(V, F, options).distance(sources);
}

}  // namespace bsc

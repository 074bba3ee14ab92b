#include "kdtree.h"

#include <nanoflann.hpp>

namespace bsc {
namespace {

// Row-major copy of the points, the layout nanoflann reads fastest. Dim > 0 fixes the
// dimension at compile time (nanoflann then unrolls its distance loops); -1: any.
template <int Dim>
struct PointSet {
  std::vector<double> data;
  size_t count = 0, dim = 0;
  size_t kdtree_get_point_count() const { return count; }
  double kdtree_get_pt(size_t i, size_t d) const {
    return data[i * (Dim > 0 ? static_cast<size_t>(Dim) : dim) + d];
  }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

template <int Dim>
using Tree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointSet<Dim>>,
                                        PointSet<Dim>, Dim, int>;

}  // namespace

struct KdTree::Impl {
  virtual ~Impl() = default;
  size_t count = 0, dim = 0;
  virtual void knn(const double* query, int k, int* indices, double* squared, size_t* found,
                   float epsilon) const = 0;
  virtual void radius(const double* query, double squared_radius,
                      std::vector<std::pair<int, double>>& found) const = 0;
};

namespace {

template <int Dim>
struct TreeImpl final : KdTree::Impl {
  PointSet<Dim> points;
  std::unique_ptr<Tree<Dim>> tree;
  explicit TreeImpl(const Eigen::MatrixXd& P) {
    count = points.count = static_cast<size_t>(P.rows());
    dim = points.dim = static_cast<size_t>(P.cols());
    points.data.resize(count * dim);
    for (size_t i = 0; i < count; ++i)
      for (size_t d = 0; d < dim; ++d) points.data[i * dim + d] = P(i, d);
    tree = std::make_unique<Tree<Dim>>(static_cast<int>(dim), points,
                                       nanoflann::KDTreeSingleIndexAdaptorParams(16));
    tree->buildIndex();
  }
  void knn(const double* query, int k, int* indices, double* squared, size_t* found,
           float epsilon) const override {
    nanoflann::KNNResultSet<double, int> result(k);
    result.init(indices, squared);
    tree->findNeighbors(result, query, nanoflann::SearchParams(32, epsilon));
    *found = result.size();
  }
  void radius(const double* query, double squared_radius,
              std::vector<std::pair<int, double>>& found) const override {
    tree->radiusSearch(query, squared_radius, found, nanoflann::SearchParams(32, 0, true));
  }
};

// Dimensions known at compile time make nanoflann's distance loops unrolled. Only the
// hot ones: positions (3) and the final map's positions plus normals (6) and their bends
// (9); the correspondence's embeddings (4-16) gained 0.3 % of its instructions, not worth
// a nanoflann instantiation each (their compile time, above all under the sanitizers).
std::unique_ptr<KdTree::Impl> make_tree(const Eigen::MatrixXd& points) {
  if (points.cols() == 3) return std::make_unique<TreeImpl<3>>(points);
  if (points.cols() == 6) return std::make_unique<TreeImpl<6>>(points);
  if (points.cols() == 9) return std::make_unique<TreeImpl<9>>(points);
  return std::make_unique<TreeImpl<-1>>(points);
}

}  // namespace

KdTree::KdTree(const Eigen::MatrixXd& points) : impl_(make_tree(points)) {}

KdTree::~KdTree() = default;
KdTree::KdTree(KdTree&&) noexcept = default;
KdTree& KdTree::operator=(KdTree&&) noexcept = default;

int KdTree::size() const { return static_cast<int>(impl_->count); }
int KdTree::dimension() const { return static_cast<int>(impl_->dim); }

void KdTree::nearest(const double* query, int k, std::vector<int>& indices,
                     std::vector<double>& squared, double epsilon) const {
  k = std::min(k, size());
  indices.resize(std::max(k, 0));
  squared.resize(std::max(k, 0));
  if (k <= 0) return;
  size_t found = 0;
  impl_->knn(query, k, indices.data(), squared.data(), &found, static_cast<float>(epsilon));
  indices.resize(found);
  squared.resize(found);
}

int KdTree::nearest(const double* query, double epsilon) const {
  if (size() == 0) return -1;
  int index = -1;
  double squared = 0;
  size_t found = 0;
  impl_->knn(query, 1, &index, &squared, &found, static_cast<float>(epsilon));
  return index;
}

void KdTree::within(const double* query, double radius, std::vector<int>& indices,
                    std::vector<double>& squared) const {
  std::vector<std::pair<int, double>> found;
  impl_->radius(query, radius * radius, found);
  indices.resize(found.size());
  squared.resize(found.size());
  for (size_t i = 0; i < found.size(); ++i) {
    indices[i] = found[i].first;
    squared[i] = found[i].second;
  }
}

}  // namespace bsc

#include "kdtree.h"

#include <nanoflann.hpp>

namespace bsc {
namespace {

// Row-major copy of the points, the layout nanoflann reads fastest.
struct PointSet {
  std::vector<double> data;
  size_t count = 0, dim = 0;
  size_t kdtree_get_point_count() const { return count; }
  double kdtree_get_pt(size_t i, size_t d) const { return data[i * dim + d]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointSet>,
                                                 PointSet, -1, int>;

}  // namespace

struct KdTree::Impl {
  PointSet points;
  std::unique_ptr<Tree> tree;
};

KdTree::KdTree(const Eigen::MatrixXd& points) : impl_(std::make_unique<Impl>()) {
  auto& p = impl_->points;
  p.count = static_cast<size_t>(points.rows());
  p.dim = static_cast<size_t>(points.cols());
  p.data.resize(p.count * p.dim);
  for (size_t i = 0; i < p.count; ++i)
    for (size_t d = 0; d < p.dim; ++d) p.data[i * p.dim + d] = points(i, d);
  impl_->tree = std::make_unique<Tree>(static_cast<int>(p.dim), p,
                                       nanoflann::KDTreeSingleIndexAdaptorParams(16));
  impl_->tree->buildIndex();
}

KdTree::~KdTree() = default;
KdTree::KdTree(KdTree&&) noexcept = default;
KdTree& KdTree::operator=(KdTree&&) noexcept = default;

int KdTree::size() const { return static_cast<int>(impl_->points.count); }
int KdTree::dimension() const { return static_cast<int>(impl_->points.dim); }

void KdTree::nearest(const double* query, int k, std::vector<int>& indices,
                     std::vector<double>& squared) const {
  k = std::min(k, size());
  indices.resize(k);
  squared.resize(k);
  if (k <= 0) return;
  nanoflann::KNNResultSet<double, int> result(k);
  result.init(indices.data(), squared.data());
  impl_->tree->findNeighbors(result, query, nanoflann::SearchParams());
  indices.resize(result.size());
  squared.resize(result.size());
}

int KdTree::nearest(const double* query, double epsilon) const {
  if (size() == 0) return -1;
  int index = -1;
  double squared = 0;
  nanoflann::KNNResultSet<double, int> result(1);
  result.init(&index, &squared);
  impl_->tree->findNeighbors(result, query,
                             nanoflann::SearchParams(32, static_cast<float>(epsilon)));
  return index;
}

void KdTree::within(const double* query, double radius, std::vector<int>& indices,
                    std::vector<double>& squared) const {
  std::vector<std::pair<int, double>> found;
  impl_->tree->radiusSearch(query, radius * radius, found, nanoflann::SearchParams(32, 0, true));
  indices.resize(found.size());
  squared.resize(found.size());
  for (size_t i = 0; i < found.size(); ++i) {
    indices[i] = found[i].first;
    squared[i] = found[i].second;
  }
}

}  // namespace bsc

#pragma once
// Nearest-neighbour queries on a set of points of any dimension (nanoflann k-d tree).
// The points are copied into the tree, so the caller's matrix may go away.
#include <Eigen/Core>
#include <memory>
#include <vector>

namespace bsc {

class KdTree {
 public:
  // points: n x d, one point per row.
  explicit KdTree(const Eigen::MatrixXd& points);
  ~KdTree();
  KdTree(KdTree&&) noexcept;
  KdTree& operator=(KdTree&&) noexcept;

  int size() const;
  int dimension() const;
  // The k nearest points to `query` (d values): indices and squared distances, nearest first.
  // With epsilon > 0, each found point within (1 + epsilon) times the distance of the true
  // one of its rank (approximate, much faster in many dimensions).
  void nearest(const double* query, int k, std::vector<int>& indices,
               std::vector<double>& squared_distances, double epsilon = 0) const;
  // The nearest point; with epsilon > 0 one within (1 + epsilon) times its distance
  // (approximate, much faster in many dimensions). -1 for an empty tree.
  int nearest(const double* query, double epsilon = 0) const;
  // Every point within `radius` of `query`, nearest first.
  void within(const double* query, double radius, std::vector<int>& indices,
              std::vector<double>& squared_distances) const;

  struct Impl;  // the nanoflann tree (kdtree.cpp), one per dimension class

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace bsc

#pragma once
// Nearest-neighbour search in joint space: a vantage-point tree (Yianilos 1993) over a
// JointMetric, with a small unindexed tail so points can be added one at a time.
#include <utility>
#include <vector>

#include "regrasp/connect/joint_metric.h"

namespace regrasp {

/// Exact k-nearest and nearest queries over a growing point set. The tree is rebuilt when
/// the unindexed tail exceeds ~2 sqrt(n) points, so a query costs about log n + sqrt n
/// distance evaluations instead of n, and insertion stays amortised cheap.
class NearestNeighbors {
public:
  explicit NearestNeighbors(JointMetric metric = {});

  /// Stores a copy of q under `id` (any int the caller uses to name it).
  void add(const VectorX& q, int id);
  void clear();
  int size() const { return static_cast<int>(points_.size()); }
  const JointMetric& metric() const { return metric_; }

  /// (distance, id) of the k nearest points, nearest first; fewer when size() < k.
  std::vector<std::pair<double, int>> kNearest(const VectorX& q, int k) const;
  /// Id of the nearest point, or -1 when empty. `distance` receives its distance.
  int nearest(const VectorX& q, double* distance = nullptr) const;
  /// Indexes every point now (otherwise done lazily when the tail grows).
  void rebuild();
  /// Distance evaluations made by queries so far (to compare with a linear scan).
  long long distanceEvaluations() const { return evaluations_; }

private:
  struct Node {
    int point = -1;        // vantage point (index into points_)
    double radius = 0.0;   // median distance: inside < radius <= outside
    int inside = -1, outside = -1;
    int bucketBegin = 0, bucketEnd = 0;  // leaf: points in order_[begin, end)
  };
  int build(int begin, int end);
  template <typename Visit>
  void search(const VectorX& q, double& tau, Visit&& visit) const;

  JointMetric metric_;
  std::vector<VectorX> points_;
  std::vector<int> ids_;
  std::vector<int> order_;   // permutation of indexed points, grouped by leaf
  std::vector<Node> nodes_;
  int root_ = -1;
  int indexed_ = 0;          // points_[0, indexed_) are in the tree
  mutable long long evaluations_ = 0;
};

}  // namespace regrasp

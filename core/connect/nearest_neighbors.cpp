#include "regrasp/connect/nearest_neighbors.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace regrasp {

namespace {
constexpr int kLeafSize = 8;

/// Max-heap of the k best (distance, id) so far.
struct KBest {
  int k;
  std::priority_queue<std::pair<double, int>> heap;
  double bound() const {
    return static_cast<int>(heap.size()) < k ? std::numeric_limits<double>::infinity() : heap.top().first;
  }
  void offer(double d, int id) {
    if (static_cast<int>(heap.size()) < k) {
      heap.emplace(d, id);
    } else if (d < heap.top().first) {
      heap.pop();
      heap.emplace(d, id);
    }
  }
};
}  // namespace

NearestNeighbors::NearestNeighbors(JointMetric metric) : metric_(std::move(metric)) {}

void NearestNeighbors::add(const VectorX& q, int id) {
  points_.push_back(q);
  ids_.push_back(id);
  const int tail = size() - indexed_;
  if (tail > std::max(16, static_cast<int>(2.0 * std::sqrt(static_cast<double>(size()))))) rebuild();
}

void NearestNeighbors::clear() {
  points_.clear();
  ids_.clear();
  order_.clear();
  nodes_.clear();
  root_ = -1;
  indexed_ = 0;
}

void NearestNeighbors::rebuild() {
  indexed_ = size();
  order_.resize(indexed_);
  for (int i = 0; i < indexed_; ++i) order_[i] = i;
  nodes_.clear();
  nodes_.reserve(indexed_ / 2 + 1);
  root_ = indexed_ > 0 ? build(0, indexed_) : -1;
}

// Builds the subtree over order_[begin, end). The vantage point is the range's first point
// (points arrive in random order from samplers, so this is as good as a random choice and
// keeps the tree deterministic).
int NearestNeighbors::build(int begin, int end) {
  const int id = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  if (end - begin <= kLeafSize) {
    nodes_[id].bucketBegin = begin;
    nodes_[id].bucketEnd = end;
    return id;
  }
  const int vantage = order_[begin];
  std::vector<std::pair<double, int>> byDistance;
  byDistance.reserve(end - begin - 1);
  for (int i = begin + 1; i < end; ++i)
    byDistance.emplace_back(metric_.distance(points_[vantage], points_[order_[i]]), order_[i]);
  const std::size_t mid = byDistance.size() / 2;
  std::nth_element(byDistance.begin(), byDistance.begin() + mid, byDistance.end());
  const double radius = byDistance[mid].first;
  // inside: d < radius; outside: d >= radius (the median itself goes outside).
  auto split = std::partition(byDistance.begin(), byDistance.end(),
                              [radius](const auto& p) { return p.first < radius; });
  const int insideCount = static_cast<int>(split - byDistance.begin());
  for (int i = 0; i < static_cast<int>(byDistance.size()); ++i) order_[begin + 1 + i] = byDistance[i].second;
  nodes_[id].point = vantage;
  nodes_[id].radius = radius;
  const int inBegin = begin + 1, inEnd = begin + 1 + insideCount;
  const int inside = insideCount > 0 ? build(inBegin, inEnd) : -1;
  const int outside = inEnd < end ? build(inEnd, end) : -1;
  nodes_[id].inside = inside;
  nodes_[id].outside = outside;
  return id;
}

template <typename Visit>
void NearestNeighbors::search(const VectorX& q, double& tau, Visit&& visit) const {
  // The unindexed tail, then the tree depth-first, nearer side first. Each stacked subtree
  // carries a lower bound of the distance from q to any of its points (triangle inequality
  // about the vantage point); it is skipped when that bound already exceeds the current k-th
  // best distance tau.
  for (int i = indexed_; i < size(); ++i) {
    ++evaluations_;
    visit(metric_.distance(q, points_[i]), i);
  }
  std::vector<std::pair<int, double>> stack;
  if (root_ >= 0) stack.emplace_back(root_, 0.0);
  while (!stack.empty()) {
    const auto [index, lowerBound] = stack.back();
    stack.pop_back();
    if (lowerBound > tau) continue;
    const Node& n = nodes_[index];
    if (n.point < 0) {
      for (int i = n.bucketBegin; i < n.bucketEnd; ++i) {
        ++evaluations_;
        visit(metric_.distance(q, points_[order_[i]]), order_[i]);
      }
      continue;
    }
    ++evaluations_;
    const double d = metric_.distance(q, points_[n.point]);
    visit(d, n.point);
    if (d < n.radius) {
      if (n.outside >= 0) stack.emplace_back(n.outside, std::max(lowerBound, n.radius - d));
      if (n.inside >= 0) stack.emplace_back(n.inside, lowerBound);
    } else {
      if (n.inside >= 0) stack.emplace_back(n.inside, std::max(lowerBound, d - n.radius));
      if (n.outside >= 0) stack.emplace_back(n.outside, lowerBound);
    }
  }
}

std::vector<std::pair<double, int>> NearestNeighbors::kNearest(const VectorX& q, int k) const {
  std::vector<std::pair<double, int>> out;
  if (k <= 0 || points_.empty()) return out;
  KBest best{k, {}};
  double tau = std::numeric_limits<double>::infinity();
  search(q, tau, [&](double d, int index) {
    best.offer(d, index);
    tau = best.bound();
  });
  out.reserve(best.heap.size());
  while (!best.heap.empty()) {
    out.emplace_back(best.heap.top().first, ids_[best.heap.top().second]);
    best.heap.pop();
  }
  std::reverse(out.begin(), out.end());
  return out;
}

int NearestNeighbors::nearest(const VectorX& q, double* distance) const {
  // kNearest(q, 1) without its heap and result vector: RRT-Connect asks this once per extension.
  int best = -1;
  double tau = std::numeric_limits<double>::infinity();
  search(q, tau, [&](double d, int index) {
    if (best < 0 || d < tau) {
      best = index;
      tau = d;
    }
  });
  if (best < 0) return -1;
  if (distance) *distance = tau;
  return ids_[best];
}

}  // namespace regrasp

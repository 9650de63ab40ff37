#pragma once
// A weighted joint-space metric with shortest-angle wrap on continuous joints.
#include <vector>

#include "regrasp/robot_model.h"

namespace regrasp {

/// d(a, b) = sqrt(sum_i (w_i * delta_i)^2), delta_i = b_i - a_i (wrapped into [-pi, pi] on
/// continuous variables). A true metric (a weighted product of per-variable metrics), so
/// metric trees may prune with the triangle inequality.
class JointMetric {
public:
  JointMetric() = default;
  /// Unit weights: RobotModel::distance.
  explicit JointMetric(const RobotModel& model);
  /// weights: dim model.dof(), each > 0 (e.g. MotionMetric lever arms, m per rad).
  JointMetric(const RobotModel& model, const VectorX& weights);

  double distance(const VectorX& a, const VectorX& b) const;
  int dimension() const { return static_cast<int>(weights_.size()); }
  const VectorX& weights() const { return weights_; }

private:
  VectorX weights_;
  std::vector<char> continuous_;
};

}  // namespace regrasp

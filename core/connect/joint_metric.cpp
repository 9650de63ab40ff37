#include "regrasp/connect/joint_metric.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace regrasp {

JointMetric::JointMetric(const RobotModel& model) : JointMetric(model, VectorX::Ones(model.dof())) {}

JointMetric::JointMetric(const RobotModel& model, const VectorX& weights) : weights_(weights) {
  if (weights.size() != model.dof())
    throw std::invalid_argument("JointMetric: " + std::to_string(weights.size()) +
                                " weights for a robot with " + std::to_string(model.dof()) + " variables");
  for (int i = 0; i < weights.size(); ++i)
    if (!(weights[i] > 0.0) || !std::isfinite(weights[i]))
      throw std::invalid_argument("JointMetric: weight of variable " + model.variables()[i].name +
                                  " must be positive and finite");
  continuous_.resize(model.dof());
  for (int i = 0; i < model.dof(); ++i) continuous_[i] = model.variables()[i].continuous ? 1 : 0;
}

double JointMetric::distance(const VectorX& a, const VectorX& b) const {
  // The nearest-neighbour searches' inner loop (7 % of a MobM run): raw pointers, and the wrap
  // as a min (2 pi - d is exact for d in (pi, 2 pi), so it is the same number as the branch).
  const double *pa = a.data(), *pb = b.data(), *w = weights_.data();
  const char* wraps = continuous_.data();
  double sum = 0.0;
  const int n = static_cast<int>(weights_.size());
  for (int i = 0; i < n; ++i) {
    double d = std::abs(pb[i] - pa[i]);
    if (wraps[i]) {
      if (d >= 2.0 * kPi) d = std::fmod(d, 2.0 * kPi);  // rare, and fmod costs as much as the rest
      d = std::min(d, 2.0 * kPi - d);
    }
    d *= w[i];
    sum += d * d;
  }
  return std::sqrt(sum);
}

}  // namespace regrasp

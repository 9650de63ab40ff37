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

namespace {

// The nearest-neighbour searches' inner loop (7 % of a MobM run): raw pointers, and the wrap as
// a min (2 pi - d is exact for d in (pi, 2 pi), so it is the same number as a branch). Stops
// once the partial sum exceeds `limit` (the terms are not negative, so the sum only grows).
template <bool kBounded>
double weightedNorm(const VectorX& a, const VectorX& b, const VectorX& weights, const std::vector<char>& continuous,
                    double limit) {
  const double *pa = a.data(), *pb = b.data(), *w = weights.data();
  const char* wraps = continuous.data();
  double sum = 0.0;
  const int n = static_cast<int>(weights.size());
  for (int i = 0; i < n; ++i) {
    double d = std::abs(pb[i] - pa[i]);
    if (wraps[i]) {
      if (d >= 2.0 * kPi) d = std::fmod(d, 2.0 * kPi);  // rare, and fmod costs as much as the rest
      d = std::min(d, 2.0 * kPi - d);
    }
    d *= w[i];
    sum += d * d;
    if (kBounded && sum > limit) break;
  }
  return std::sqrt(sum);
}

}  // namespace

double JointMetric::distance(const VectorX& a, const VectorX& b) const {
  return weightedNorm<false>(a, b, weights_, continuous_, 0.0);
}

double JointMetric::distanceWithin(const VectorX& a, const VectorX& b, double bound) const {
  // A partial sum above bound^2 (1 + 1e-9) has a square root above bound despite the roundings
  // of both squares (2^-53 each), so a stop there never hides a distance at most bound.
  return weightedNorm<true>(a, b, weights_, continuous_, bound * bound * (1.0 + 1e-9));
}

}  // namespace regrasp

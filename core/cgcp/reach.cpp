#include "regrasp/cgcp/reach.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "regrasp/cgcp/closed_chain.h"

namespace regrasp {

PassiveReach::PassiveReach(const Scene& scene, const Options& options) {
  const RobotModel& model = scene.robot;
  if (scene.passiveVariables.empty())
    throw std::invalid_argument("closed chain: the scene declares no passive variables to close the loop by IK");
  if (options.samples < 1 || options.radialCells < 1 || options.axialCells < 1)
    throw std::invalid_argument("PassiveReach: samples and cell counts must be positive");
  const std::vector<int> chain = model.chainVariables(scene.endEffector);
  // The first passive variable in root-to-tip order; everything from it on is randomised.
  std::size_t first = chain.size();
  for (std::size_t k = 0; k < chain.size() && first == chain.size(); ++k)
    for (int p : scene.passiveVariables)
      if (chain[k] == p) first = k;
  if (first == chain.size())
    throw std::invalid_argument("closed chain: no passive variable lies on the chain to the end-effector");
  joint_ = model.variables()[chain[first]].joint;
  const std::vector<int> moving(chain.begin() + static_cast<std::ptrdiff_t>(first), chain.end());

  KinematicsData data(model);
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  VectorX q = cgcpReferenceConfiguration(scene);
  std::vector<Eigen::Vector2d> points;
  points.reserve(static_cast<std::size_t>(options.samples));
  for (int s = 0; s < options.samples; ++s) {
    for (int v : moving) {
      const Variable& var = model.variables()[v];
      q[v] = var.lower + unit(rng) * (var.upper - var.lower);
    }
    forwardKinematics(model, scene.robotBase, q, data);
    const Vec3 tool = (data.linkPoses[scene.endEffector] * scene.tool).translation();
    const Eigen::Vector2d c = cylindrical(axis(model, data), tool);
    points.push_back(c);
    extent_ = std::max(extent_, c.norm());
  }
  extent_ = extent_ * 1.02 + 1e-6;
  nr_ = options.radialCells;
  nh_ = options.axialCells;
  dr_ = extent_ / nr_;
  dh_ = 2.0 * extent_ / nh_;
  std::vector<char> raw(static_cast<std::size_t>(nr_ * nh_), 0);
  for (const auto& c : points) raw[static_cast<std::size_t>(cellH(c.y()) * nr_ + cellRho(c.x()))] = 1;
  // Dilate by one cell: random samples leave holes near the boundary of the reachable set.
  cells_.assign(raw.size(), 0);
  for (int ih = 0; ih < nh_; ++ih)
    for (int ir = 0; ir < nr_; ++ir) {
      if (!raw[static_cast<std::size_t>(ih * nr_ + ir)]) continue;
      for (int dh = -1; dh <= 1; ++dh)
        for (int dr = -1; dr <= 1; ++dr) {
          const int h = ih + dh, r = ir + dr;
          if (h >= 0 && h < nh_ && r >= 0 && r < nr_) cells_[static_cast<std::size_t>(h * nr_ + r)] = 1;
        }
    }
}

PassiveReach::Axis PassiveReach::axis(const RobotModel& model, const KinematicsData& data) const {
  const Pose& frame = data.jointFrames[static_cast<std::size_t>(joint_)];
  Axis a;
  a.origin = frame.translation();
  a.direction = (frame.linear() * model.joints()[static_cast<std::size_t>(joint_)].axis).normalized();
  return a;
}

Eigen::Vector2d PassiveReach::cylindrical(const Axis& axis, const Vec3& point) {
  const Vec3 d = point - axis.origin;
  const double h = d.dot(axis.direction);
  return {(d - h * axis.direction).norm(), h};
}

int PassiveReach::cellRho(double rho) const {
  return std::clamp(static_cast<int>(std::floor(rho / dr_)), 0, nr_ - 1);
}

int PassiveReach::cellH(double h) const {
  return std::clamp(static_cast<int>(std::floor((h + extent_) / dh_)), 0, nh_ - 1);
}

bool PassiveReach::contains(double rho, double h) const {
  if (!(rho >= 0.0) || rho >= extent_ || std::abs(h) >= extent_) return false;
  return cells_[static_cast<std::size_t>(cellH(h) * nr_ + cellRho(rho))] != 0;
}

bool PassiveReach::sampleRadius(double h, std::mt19937_64& rng, double& rho) const {
  if (!(std::abs(h) < extent_)) return false;
  const int ih = cellH(h);
  double total = 0.0;
  for (int ir = 0; ir < nr_; ++ir)
    if (cells_[static_cast<std::size_t>(ih * nr_ + ir)]) total += (ir + 0.5);
  if (total <= 0.0) return false;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double pick = unit(rng) * total;
  int chosen = -1;
  for (int ir = 0; ir < nr_; ++ir) {
    if (!cells_[static_cast<std::size_t>(ih * nr_ + ir)]) continue;
    chosen = ir;  // the last reached cell absorbs rounding in `pick`
    pick -= (ir + 0.5);
    if (pick <= 0.0) break;
  }
  // Uniform in area inside the annulus [r0, r1): rho = sqrt(r0^2 + u (r1^2 - r0^2)).
  const double r0 = chosen * dr_, r1 = (chosen + 1) * dr_;
  rho = std::sqrt(r0 * r0 + unit(rng) * (r1 * r1 - r0 * r0));
  return true;
}

double PassiveReach::filledFraction() const {
  if (cells_.empty()) return 0.0;
  return static_cast<double>(std::count(cells_.begin(), cells_.end(), 1)) / static_cast<double>(cells_.size());
}

}  // namespace regrasp

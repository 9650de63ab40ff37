#include "regrasp/analytic_ik.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace regrasp {

namespace {

constexpr double kExact = 1e-9;  // URDF origins of this type are exact up to rounding

/// An origin written as the Denavit-Hartenberg step Tx(a) Rx(alpha) Tz(d).
struct DhStep {
  double a = 0, alpha = 0, d = 0;
};

std::optional<DhStep> dhStep(const Pose& origin) {
  const Mat3& r = origin.linear();
  if ((r.col(0) - Vec3::UnitX()).norm() > kExact) return std::nullopt;
  DhStep s;
  s.alpha = std::atan2(r(2, 1), r(1, 1));
  const Vec3& t = origin.translation();
  s.a = t.x();
  s.d = -std::sin(s.alpha) * t.y() + std::cos(s.alpha) * t.z();
  if (std::abs(t.y() + s.d * std::sin(s.alpha)) > kExact || std::abs(t.z() - s.d * std::cos(s.alpha)) > kExact)
    return std::nullopt;
  return s;
}

bool near(double x, double y) { return std::abs(x - y) <= kExact; }

double angleGap(double a, double b) { return std::abs(wrapAngle(a - b)); }

}  // namespace

std::optional<UrArmIk> UrArmIk::detect(const RobotModel& model, int link) {
  if (link < 0 || link >= static_cast<int>(model.links().size())) return std::nullopt;
  // The joints from the root down to the link.
  std::vector<int> path;
  for (int l = link; model.links()[l].parentJoint >= 0; l = model.joints()[model.links()[l].parentJoint].parentLink)
    path.push_back(model.links()[l].parentJoint);
  std::reverse(path.begin(), path.end());
  std::vector<int> moving;
  for (int j : path)
    if (model.joints()[j].type != JointType::Fixed) moving.push_back(j);
  if (moving.size() < 6) return std::nullopt;
  UrArmIk ik;
  ik.fixedBase_ = moving.size() == 6;
  moving.erase(moving.begin(), moving.end() - 6);  // the arm: the last six
  ik.firstJoint_ = moving[0];
  std::array<DhStep, 6> steps;
  for (int i = 0; i < 6; ++i) {
    const Joint& j = model.joints()[moving[i]];
    if ((j.type != JointType::Revolute && j.type != JointType::Continuous) || j.mimicJoint >= 0 ||
        j.variableCount != 1 || (j.axis - Vec3::UnitZ()).norm() > kExact)
      return std::nullopt;
    // The arm's links follow one another: no fixed joint between two of its joints.
    if (i > 0 && j.parentLink != model.joints()[moving[i - 1]].childLink) return std::nullopt;
    ik.variables_[i] = j.firstVariable;
    if (i == 0) continue;  // the first origin is the arm's base frame, whatever it is
    const auto s = dhStep(j.origin);
    if (!s) return std::nullopt;
    steps[i] = *s;
  }
  // Twists 90°, 0, 0, 90°, -90° and no offsets along x but the upper arm's and forearm's.
  const double h = kPi / 2;
  if (!near(steps[1].alpha, h) || !near(steps[1].a, 0) || !near(steps[2].alpha, 0) || !near(steps[3].alpha, 0) ||
      !near(steps[4].alpha, h) || !near(steps[4].a, 0) || !near(steps[5].alpha, -h) || !near(steps[5].a, 0))
    return std::nullopt;
  ik.a2_ = steps[2].a;
  ik.a3_ = steps[3].a;
  // Offsets along the three parallel axes add up: they commute with those joints' turns.
  ik.d4_ = steps[1].d + steps[2].d + steps[3].d;
  ik.d5_ = steps[4].d;
  ik.d6_ = steps[5].d;
  if (near(ik.a2_, 0) || near(ik.a3_, 0) || near(ik.d6_, 0)) return std::nullopt;
  if (ik.fixedBase_) {
    for (int j : path) {
      if (j == moving[0]) break;
      ik.rootToFrame0_ = ik.rootToFrame0_ * model.joints()[j].origin;
    }
    ik.rootToFrame0_ = ik.rootToFrame0_ * model.joints()[moving[0]].origin;
  }
  for (auto it = std::find(path.begin(), path.end(), moving[5]) + 1; it != path.end(); ++it)
    ik.linkInFrame6_ = ik.linkInFrame6_ * model.joints()[*it].origin;
  return ik;
}

namespace {

// The sixth link's pose in frame 0 (Denavit-Hartenberg, d1 = 0: the first origin is in frame 0).
Pose sixthInFrame0(const Pose& frame0, const Pose& linkInFrame6, const Pose& tip, const Pose& target) {
  return frame0.inverse() * target * (linkInFrame6 * tip).inverse();
}

}  // namespace

int UrArmIk::solve(const Pose& frame0, const Pose& tip, const Pose& target, double sixthIfSingular,
                   std::array<Solution, 8>& out) const {
  return enumerate(sixthInFrame0(frame0, linkInFrame6_, tip, target), nullptr, sixthIfSingular, 8, out.data(),
                   nullptr);
}

int UrArmIk::enumerate(const Pose& t06, const Solution* prefer, double sixthIfSingular, int limit, Solution* out,
                       double* others) const {
  // Each joint's two candidates, the one nearer `prefer` first; `gap` keeps, along the first
  // branch, the least distance from prefer of a candidate passed over.
  double gap = std::numeric_limits<double>::infinity();
  auto order = [&](double a, double b, int joint) -> std::array<double, 2> {
    if (!prefer) return {a, b};
    const double ga = angleGap(a, (*prefer)[joint]), gb = angleGap(b, (*prefer)[joint]);
    gap = std::min(gap, std::max(ga, gb));
    return ga <= gb ? std::array<double, 2>{a, b} : std::array<double, 2>{b, a};
  };
  const Vec3 p = t06.translation();
  const Mat3& r = t06.linear();
  // The wrist's second centre (frame 5's origin) lies d4 off the plane of joints 2-4, whose
  // normal is joint 2's axis (sin q1, -cos q1, 0): two shoulder solutions.
  const Vec3 p5 = p - d6_ * r.col(2);
  const double radius = std::hypot(p5.x(), p5.y());
  if (radius < std::abs(d4_) + kExact) return 0;
  const double phi = std::atan2(p5.y(), p5.x());
  const double lean = std::asin(d4_ / radius);
  int n = 0;
  for (const double q1 : order(phi + lean, phi + kPi - lean, 0)) {
    const double s1 = std::sin(q1), c1 = std::cos(q1);
    // The tool's own offset along joint 2's axis is d4 + d6 cos q5: two wrist solutions.
    const double c5 = (p.x() * s1 - p.y() * c1 - d4_) / d6_;
    if (std::abs(c5) > 1.0 + kExact) continue;
    const double clamped5 = std::clamp(c5, -1.0, 1.0);
    const double acos5 = std::acos(clamped5), sin5 = std::sqrt(1.0 - clamped5 * clamped5);
    // Joint 2's axis seen from the tool: (cos q6 sin q5, -sin q6 sin q5, cos q5).
    const Vec3 axis2 = r.transpose() * Vec3(s1, -c1, 0.0);
    for (const double q5 : order(acos5, -acos5, 4)) {
      const double s5 = q5 >= 0.0 ? sin5 : -sin5;
      double q6 = sixthIfSingular, c6 = std::cos(q6), s6 = std::sin(q6);
      if (sin5 > kExact) {
        const double x6 = axis2.x() / s5, y6 = -axis2.y() / s5, norm6 = std::hypot(x6, y6);
        q6 = std::atan2(y6, x6);
        c6 = x6 / norm6;
        s6 = y6 / norm6;
      }
      // Joints 2-4 are a planar arm of links a2, a3 in frame 1 (Rz(q1) Rx(90°)), which must
      // bring frame 4 to the origin p + R (d5 sin q6, d5 cos q6, -d6) with the turn q2+q3+q4
      // that gives frame 4 its x axis R (cos q6 cos q5, -sin q6 cos q5, -sin q5).
      const Vec3 o4 = p + r * Vec3(d5_ * s6, d5_ * c6, -d6_);
      const Vec3 x4 = r * Vec3(c6 * clamped5, -s6 * clamped5, -s5);
      const double x = c1 * o4.x() + s1 * o4.y(), y = o4.z();
      const double q234 = std::atan2(x4.z(), c1 * x4.x() + s1 * x4.y());
      const double c3 = (x * x + y * y - a2_ * a2_ - a3_ * a3_) / (2.0 * a2_ * a3_);
      if (std::abs(c3) > 1.0 + kExact) continue;
      const double clamped3 = std::clamp(c3, -1.0, 1.0);
      const double acos3 = std::acos(clamped3), sin3 = std::sqrt(1.0 - clamped3 * clamped3);
      const double toward = std::atan2(y, x);
      for (const double q3 : order(acos3, -acos3, 2)) {
        const double q2 = toward - std::atan2(a3_ * (q3 >= 0.0 ? sin3 : -sin3), a2_ + a3_ * clamped3);
        out[n++] = {q1, q2, q3, q234 - q2 - q3, q5, q6};
        if (n == limit) {
          if (others) *others = gap * gap;
          return n;
        }
      }
    }
  }
  return n;
}

double UrArmIk::placeNear(const RobotModel& model, const VectorX& q, Solution& v) const {
  double d2 = 0.0;
  for (int i = 0; i < 6; ++i) {
    const Variable& var = model.variables()[static_cast<std::size_t>(variables_[i])];
    const double now = q[variables_[i]];
    double x = v[i] + 2.0 * kPi * std::round((now - v[i]) / (2.0 * kPi));
    if (!var.continuous && (x < var.lower - kExact || x > var.upper + kExact)) {
      x += x < now ? 2.0 * kPi : -2.0 * kPi;
      if (x < var.lower - kExact || x > var.upper + kExact) return std::numeric_limits<double>::infinity();
    }
    v[i] = x;
    d2 += (x - now) * (x - now);
  }
  return d2;
}

bool UrArmIk::solveNearest(const RobotModel& model, const Pose& frame0, const Pose& tip, const Pose& target,
                           VectorX& q) const {
  Solution prefer;
  for (int i = 0; i < 6; ++i) prefer[i] = q[variables_[i]];
  const Pose t06 = sixthInFrame0(frame0, linkInFrame6_, tip, target);
  std::array<Solution, 8> all;
  // The branch nearest q joint by joint is the nearest solution when every other branch
  // differs from q by more in the joint where it parts from it (the usual case: a small motion).
  double others = 0.0;
  int n = enumerate(t06, &prefer, prefer[5], 1, all.data(), &others);
  double best = n == 1 ? placeNear(model, q, all[0]) : std::numeric_limits<double>::infinity();
  Solution chosen = all[0];
  if (!(best <= others)) {
    n = enumerate(t06, &prefer, prefer[5], 8, all.data(), nullptr);
    best = std::numeric_limits<double>::infinity();
    for (int s = 0; s < n; ++s) {
      const double d2 = placeNear(model, q, all[s]);
      if (d2 < best) {
        best = d2;
        chosen = all[s];
      }
    }
  }
  if (!std::isfinite(best)) return false;
  assign(model, chosen, q);
  return true;
}

void UrArmIk::assign(const RobotModel& model, const Solution& s, VectorX& q) const {
  for (int i = 0; i < 6; ++i) q[variables_[i]] = s[i];
  model.enforceBounds(q);  // continuous joints wrapped as everywhere else
}

}  // namespace regrasp

#include "regrasp/math.h"

namespace regrasp {

Pose poseFromXyzRpy(const Vec3& xyz, const Vec3& rpy) {
  Pose p = Pose::Identity();
  p.linear() = (Eigen::AngleAxisd(rpy.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vec3::UnitY()) *
                Eigen::AngleAxisd(rpy.x(), Vec3::UnitX()))
                   .toRotationMatrix();
  p.translation() = xyz;
  return p;
}

Vec3 rpyFromRotation(const Mat3& r) {
  // R = Rz(y) Ry(p) Rx(r); pitch from -r20, guarded at the gimbal-lock poles.
  double sp = -r(2, 0);
  sp = std::max(-1.0, std::min(1.0, sp));
  double pitch = std::asin(sp);
  double roll, yaw;
  if (std::abs(sp) < 1.0 - 1e-12) {
    roll = std::atan2(r(2, 1), r(2, 2));
    yaw = std::atan2(r(1, 0), r(0, 0));
  } else {
    roll = 0.0;
    yaw = std::atan2(-r(0, 1), r(1, 1));
  }
  return {roll, pitch, yaw};
}

double wrapAngle(double a) {
  if (a >= -kPi && a < kPi) return a;  // exact for values already in range
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a < 0) a += 2.0 * kPi;
  return a - kPi;
}

Eigen::Matrix<double, 6, 1> poseError(const Pose& from, const Pose& to) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = to.translation() - from.translation();
  Eigen::AngleAxisd aa(to.linear() * from.linear().transpose());
  e.tail<3>() = aa.axis() * aa.angle();
  return e;
}

double poseDisplacement(const Pose& a, const Pose& b, double radius) {
  double t = (b.translation() - a.translation()).norm();
  Eigen::AngleAxisd aa(b.linear() * a.linear().transpose());
  return t + std::abs(aa.angle()) * radius;
}

}  // namespace regrasp

#pragma once
// Small geometric vocabulary shared by every module.
#include <Eigen/Geometry>
#include <cmath>

namespace regrasp {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Pose = Eigen::Isometry3d;
using VectorX = Eigen::VectorXd;

constexpr double kPi = 3.14159265358979323846;

/// True unless p's rotation is exactly the identity (as most URDF joint and geometry origins are).
inline bool turns(const Pose& p) { return p.linear() != Mat3::Identity(); }

/// out = a * b, the rotation product skipped when `bTurns` is false (b's rotation is the
/// identity, !turns(b)): the same pose, for a third of the arithmetic. Forward kinematics
/// runs it per joint and per body for every collision check, with the flag computed once, and
/// in place: a pose returned and then copied is written in scalars and read back in pairs,
/// which waits on store forwarding.
inline void composeInto(const Pose& a, const Pose& b, bool bTurns, Pose& out) {
  if (bTurns)
    out.linear().noalias() = a.linear() * b.linear();
  else
    out.linear() = a.linear();
  out.translation().noalias() = a.linear() * b.translation();
  out.translation() += a.translation();
  out.makeAffine();
}

/// Pose from a translation and roll-pitch-yaw angles (URDF convention: R = Rz(y) Ry(p) Rx(r)).
Pose poseFromXyzRpy(const Vec3& xyz, const Vec3& rpy);
/// Roll-pitch-yaw angles of a rotation (URDF convention).
Vec3 rpyFromRotation(const Mat3& r);
/// Angle wrapped into [-pi, pi).
double wrapAngle(double a);
/// 6-vector (translation, rotation vector) taking `from` to `to`, expressed in the world frame.
Eigen::Matrix<double, 6, 1> poseError(const Pose& from, const Pose& to);
/// Largest displacement of any point within `radius` of the frame origin when moving from a to b.
double poseDisplacement(const Pose& a, const Pose& b, double radius);

}  // namespace regrasp

#pragma once
// Continuous grasp and placement domains as chains of virtual joints (paper §4.2).
#include <string>
#include <vector>

#include "regrasp/math.h"

namespace regrasp {

/// A virtual joint: translation along, or rotation about, a fixed axis, within a range.
struct VirtualJoint {
  enum class Type { Translation, Rotation };
  std::string name;
  Type type = Type::Translation;
  Vec3 axis = Vec3::UnitX();
  double lower = 0.0, upper = 0.0;
};

/// base * J1(p1) * J2(p2) * ...: a transform parametrised by one value per virtual joint.
/// Zero joints = one fixed transform (a discrete grasp or placement).
class VirtualChain {
public:
  Pose base = Pose::Identity();
  std::vector<VirtualJoint> joints;

  int dimension() const { return static_cast<int>(joints.size()); }
  Pose transform(const VectorX& params) const;
  bool contains(const VectorX& params, double tolerance = 1e-9) const;
  VectorX lower() const;
  VectorX upper() const;
  VectorX clamp(const VectorX& params) const;
  /// Linear interpolation of parameters (ranges are intervals, never wrapped).
  VectorX interpolate(const VectorX& a, const VectorX& b, double t) const;
};

/// Grasp class Tg_i(q_grasp): pose of the end-effector (tool) frame in the object frame.
struct GraspDomain {
  std::string name;
  VirtualChain chain;
  double approach = 0.0;  // pre-grasp retreat along the tool's -z axis (m); 0 = none
  Pose eeInObject(const VectorX& params) const { return chain.transform(params); }
};

/// Placement class Tp_j(q_place): pose of the object frame in the world, resting on a support
/// face. The face is a rectangle (`surfaceSize`) centred on `surface` with +z its outward
/// normal; the chain maps face coordinates to the object frame.
struct PlacementDomain {
  std::string name;
  std::string support;   // obstacle carrying the face
  Pose surface = Pose::Identity();
  Eigen::Vector2d surfaceSize = Eigen::Vector2d::Zero();
  VirtualChain chain;
  double clearance = 1e-3;  // object lifted this far off the face, so contact is not collision
  Pose objectPose(const VectorX& params) const;
};

}  // namespace regrasp

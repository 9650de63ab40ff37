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

/// origin * J1(p1) * J2(p2) * ... * frame: a transform with one parameter per virtual joint.
/// The joints act in the reference frame (`origin`); `frame` places the end frame on the last
/// joint. Zero joints = one fixed transform (a discrete grasp or placement).
class VirtualChain {
public:
  Pose origin = Pose::Identity();
  Pose frame = Pose::Identity();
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
/// normal; the chain's joints move a contact frame on the face (typically x, y, and a rotation
/// about z) and its `frame` is the object frame relative to that contact frame (which object
/// face touches the support). Translation ranges along the face axes are clipped to the face.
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

#pragma once
// CG∩CP as a virtual closed chain (paper §4.2, §5.1): configurations, RLG-style sampling with
// IK closure of the passive joints (Cortés, Siméon & Laumond 2002), and the Type1 local planner.
#include <optional>
#include <random>
#include <vector>

#include "regrasp/analytic_ik.h"
#include "regrasp/collision.h"
#include "regrasp/motion.h"

namespace regrasp {

/// A configuration in CG∩CP: the robot grasps the object, which rests at a placement.
struct CgcpConfig {
  int grasp = -1;       // grasp domain index
  VectorX qGrasp;       // its parameters
  int placement = -1;   // placement domain index
  VectorX qPlace;       // its parameters
  VectorX q;            // robot configuration
};

/// Object world pose and tool target of a CG∩CP configuration: T_tool = Tp(qPlace) * Tg(qGrasp).
Pose cgcpObjectPose(const Scene& scene, const CgcpConfig& c);
Pose cgcpToolTarget(const Scene& scene, const CgcpConfig& c);
/// Closure residual |FK(q) * tool - Tp * Tg| (pose error norm, m / rad).
double cgcpResidual(const Scene& scene, const CgcpConfig& c, KinematicsData& data);
/// The object states on each side of a CG∩CP configuration.
ObjectState placedState(const Scene& scene, const CgcpConfig& c);
ObjectState graspedState(const Scene& scene, const CgcpConfig& c);

/// Robot configuration that variables outside the closed chain keep (e.g. finger joints): the
/// scene's start configuration, or the zero vector within bounds when the start has none.
VectorX cgcpReferenceConfiguration(const Scene& scene);
/// A planar base (x, y, yaw of one planar joint) as the only active joints that move the passive
/// sub-chain, whose first joint (the shoulder) turns about the plane's normal: the closed-chain
/// sampler places the shoulder directly, the Type1 planner interpolates it about the target.
struct PlanarBase {
  int joint = -1;                  // the planar joint (index in model.joints())
  int x = -1;                      // its x variable; y and yaw follow
  Pose plane = Pose::Identity();   // the plane frame (z = normal) with the base at zero
  Vec3 shoulder = Vec3::Zero();    // the shoulder axis origin in that frame, base at zero
  double axisSign = 1.0;           // +1 when the shoulder axis points along the plane's z
};
/// The scene's planar base, or nullopt (no active joint upstream of the shoulder, other active
/// joints, a tilted shoulder). `kin` is scratch space for the forward kinematics.
std::optional<PlanarBase> findPlanarBase(const Scene& scene, KinematicsData& kin);

/// The closed-form IK of the passive sub-chain when it is a UR-type arm (UrArmIk: the last six
/// joints to the end effector, whatever moves them) and `settings.analyticIk` asks for it.
std::optional<UrArmIk> passiveArmIk(const Scene& scene, const PlannerSettings& settings);
/// The arm's first frame in the world at q (its active joints' values; `kin` scratch space).
Pose passiveArmFrame0(const Scene& scene, const UrArmIk& ik, const VectorX& q, KinematicsData& kin);
/// Closes the passive sub-chain in closed form: q's passive variables become the solution nearest
/// them that puts the tool at `toolTarget`, its active ones held; false (q unchanged) when none
/// lies within the bounds. `kin` is scratch space (the arm's first frame when a base moves it).
bool closeNearest(const Scene& scene, const UrArmIk& ik, const Pose& toolTarget, VectorX& q, KinematicsData& kin);

/// Distance between two CG∩CP configurations: robot joint distance plus the Euclidean
/// distances of the grasp and placement parameters (only meaningful for the same (i, j)).
double cgcpDistance(const Scene& scene, const CgcpConfig& a, const CgcpConfig& b);

}  // namespace regrasp

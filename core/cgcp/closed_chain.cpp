#include "regrasp/cgcp/closed_chain.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace regrasp {

namespace {

void checkIndices(const Scene& scene, const CgcpConfig& c) {
  if (c.grasp < 0 || c.grasp >= static_cast<int>(scene.grasps.size()))
    throw std::invalid_argument("CG∩CP configuration: grasp index " + std::to_string(c.grasp) + " out of range");
  if (c.placement < 0 || c.placement >= static_cast<int>(scene.placements.size()))
    throw std::invalid_argument("CG∩CP configuration: placement index " + std::to_string(c.placement) +
                                " out of range");
  if (c.qGrasp.size() != scene.grasps[c.grasp].chain.dimension() ||
      c.qPlace.size() != scene.placements[c.placement].chain.dimension())
    throw std::invalid_argument("CG∩CP configuration: parameter vector of the wrong size");
}

}  // namespace

Pose cgcpObjectPose(const Scene& scene, const CgcpConfig& c) {
  checkIndices(scene, c);
  return scene.placements[c.placement].objectPose(c.qPlace);
}

Pose cgcpToolTarget(const Scene& scene, const CgcpConfig& c) {
  return cgcpObjectPose(scene, c) * scene.grasps[c.grasp].eeInObject(c.qGrasp);
}

double cgcpResidual(const Scene& scene, const CgcpConfig& c, KinematicsData& data) {
  const Pose target = cgcpToolTarget(scene, c);
  forwardKinematics(scene.robot, scene.robotBase, c.q, data);
  return poseError(data.linkPoses[scene.endEffector] * scene.tool, target).norm();
}

ObjectState placedState(const Scene& scene, const CgcpConfig& c) {
  return ObjectState::placed(cgcpObjectPose(scene, c));
}

ObjectState graspedState(const Scene& scene, const CgcpConfig& c) {
  checkIndices(scene, c);
  return ObjectState::grasped(scene.grasps[c.grasp].eeInObject(c.qGrasp).inverse());
}

VectorX cgcpReferenceConfiguration(const Scene& scene) {
  if (scene.start.robot.size() == scene.robot.dof()) return scene.start.robot;
  VectorX q = VectorX::Zero(scene.robot.dof());
  scene.robot.enforceBounds(q);
  return q;
}

std::optional<PlanarBase> findPlanarBase(const Scene& scene, KinematicsData& kin) {
  const RobotModel& model = scene.robot;
  const std::vector<int> chain = model.chainVariables(scene.endEffector);
  const auto isPassive = [&](int v) {
    return std::find(scene.passiveVariables.begin(), scene.passiveVariables.end(), v) != scene.passiveVariables.end();
  };
  const auto first = std::find_if(chain.begin(), chain.end(), isPassive);  // root-to-tip order
  if (first == chain.end()) return std::nullopt;
  const int shoulder = model.variables()[static_cast<std::size_t>(*first)].joint;
  const int shoulderParent = model.joints()[static_cast<std::size_t>(shoulder)].parentLink;
  std::vector<int> upstream;  // active variables on the chain that move the shoulder
  for (int v : scene.activeVariables)
    if (std::find(chain.begin(), chain.end(), v) != chain.end() && model.linkMovesWith(shoulderParent, v))
      upstream.push_back(v);
  if (upstream.size() != 3) return std::nullopt;
  const int j = model.variables()[static_cast<std::size_t>(upstream.front())].joint;
  const Joint& joint = model.joints()[static_cast<std::size_t>(j)];
  if (joint.type != JointType::Planar) return std::nullopt;
  for (int k = 0; k < 3; ++k)
    if (std::find(upstream.begin(), upstream.end(), joint.firstVariable + k) == upstream.end()) return std::nullopt;
  VectorX q = cgcpReferenceConfiguration(scene);
  for (int k = 0; k < 3; ++k) q[joint.firstVariable + k] = 0.0;
  forwardKinematics(model, scene.robotBase, q, kin);
  PlanarBase base;
  base.joint = j;
  base.x = joint.firstVariable;
  base.plane = kin.jointFrames[static_cast<std::size_t>(j)];
  base.plane.linear() = base.plane.linear() * joint.planeFrame;
  const Pose& frame = kin.jointFrames[static_cast<std::size_t>(shoulder)];
  const Vec3 axis = (frame.linear() * model.joints()[static_cast<std::size_t>(shoulder)].axis).normalized();
  const double along = axis.dot(base.plane.linear().col(2));
  if (std::abs(along) < 1.0 - 1e-9) return std::nullopt;  // tilted shoulder
  base.shoulder = base.plane.inverse() * frame.translation();
  base.axisSign = along > 0 ? 1.0 : -1.0;
  return base;
}

std::optional<UrArmIk> passiveArmIk(const Scene& scene, const PlannerSettings& settings) {
  if (!settings.analyticIk) return std::nullopt;
  auto ik = UrArmIk::detect(scene.robot, scene.endEffector);
  if (!ik || !std::equal(ik->variables().begin(), ik->variables().end(), scene.passiveVariables.begin(),
                         scene.passiveVariables.end()))
    return std::nullopt;
  return ik;
}

Pose passiveArmFrame0(const Scene& scene, const UrArmIk& ik, const VectorX& q, KinematicsData& kin) {
  if (ik.fixedBase()) return ik.frame0(scene.robotBase);
  forwardKinematics(scene.robot, scene.robotBase, q, kin);
  return ik.frame0(kin);
}

bool closeNearest(const Scene& scene, const UrArmIk& ik, const Pose& toolTarget, VectorX& q, KinematicsData& kin) {
  return ik.solveNearest(scene.robot, passiveArmFrame0(scene, ik, q, kin), scene.tool, toolTarget, q);
}

double cgcpDistance(const Scene& scene, const CgcpConfig& a, const CgcpConfig& b) {
  double d = scene.robot.distance(a.q, b.q);
  if (a.qGrasp.size() == b.qGrasp.size()) d += (a.qGrasp - b.qGrasp).norm();
  if (a.qPlace.size() == b.qPlace.size()) d += (a.qPlace - b.qPlace).norm();
  return d;
}

}  // namespace regrasp

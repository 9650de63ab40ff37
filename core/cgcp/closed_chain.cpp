#include "regrasp/cgcp/closed_chain.h"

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

double cgcpDistance(const Scene& scene, const CgcpConfig& a, const CgcpConfig& b) {
  double d = scene.robot.distance(a.q, b.q);
  if (a.qGrasp.size() == b.qGrasp.size()) d += (a.qGrasp - b.qGrasp).norm();
  if (a.qPlace.size() == b.qPlace.size()) d += (a.qPlace - b.qPlace).norm();
  return d;
}

}  // namespace regrasp

#include "regrasp/gui/robot_node.h"

#include "regrasp/gui/osg_shapes.h"

namespace regrasp::gui {

RobotNode::RobotNode(const Scene& scene, const std::vector<osg::ref_ptr<osg::Node>>& linkShapes)
    : scene_(scene), kin_(scene.robot), root_(new osg::Group) {
  root_->setName("robot");
  const auto& links = scene.robot.links();
  for (std::size_t i = 0; i < links.size(); ++i) {
    osg::ref_ptr<osg::MatrixTransform> xf = new osg::MatrixTransform;
    xf->setName(links[i].name);
    if (i < linkShapes.size() && linkShapes[i]) xf->addChild(linkShapes[i]);
    root_->addChild(xf);
    links_.push_back(xf);
  }
  setConfiguration(scene.start.robot.size() == scene.robot.dof()
                       ? scene.start.robot
                       : VectorX::Zero(scene.robot.dof()));
}

void RobotNode::setConfiguration(const VectorX& q) {
  if (q.size() != scene_.robot.dof()) return;
  q_ = q;
  forwardKinematics(scene_.robot, scene_.robotBase, q, kin_);
  for (std::size_t i = 0; i < links_.size() && i < kin_.linkPoses.size(); ++i)
    links_[i]->setMatrix(toOsg(kin_.linkPoses[i]));
}

Pose RobotNode::toolPose() const {
  if (scene_.endEffector < 0) return Pose::Identity();
  return kin_.linkPoses[static_cast<std::size_t>(scene_.endEffector)] * scene_.tool;
}

}  // namespace regrasp::gui

#pragma once
// A drawn copy of the robot, posed by forward kinematics.
#include <osg/Group>
#include <osg/MatrixTransform>
#include <vector>

#include "regrasp/kinematics.h"
#include "regrasp/scene.h"

namespace regrasp::gui {

/// One copy of the robot: a transform per link over that link's shape nodes. The shape nodes are
/// shared between copies (solid robot, ghosts), so a copy costs one transform per link.
class RobotNode {
public:
  /// `linkShapes[i]`: the drawn geometry of link i (may be null for links with none).
  RobotNode(const Scene& scene, const std::vector<osg::ref_ptr<osg::Node>>& linkShapes);
  osg::Group* root() const { return root_.get(); }
  /// Poses every link for configuration q (dim robot dof).
  void setConfiguration(const VectorX& q);
  const VectorX& configuration() const { return q_; }
  /// World pose of the tool frame at the current configuration.
  Pose toolPose() const;

private:
  const Scene& scene_;
  KinematicsData kin_;
  VectorX q_;
  osg::ref_ptr<osg::Group> root_;
  std::vector<osg::ref_ptr<osg::MatrixTransform>> links_;
};

}  // namespace regrasp::gui

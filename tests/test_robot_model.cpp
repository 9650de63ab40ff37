#include <gtest/gtest.h>

#include "regrasp/error.h"
#include "regrasp/kinematics.h"
#include "regrasp/robot_model.h"
#include "test_support.h"

using namespace regrasp;
using namespace regrasp::test;

namespace {

RobotLoadOptions sharedOptions(const std::string& root) {
  RobotLoadOptions o;
  o.resolver.packagePath.push_back("example-robot-data=" + root);
  return o;
}

const char* kTinyUrdf = R"(<?xml version="1.0"?>
<robot name="tiny">
  <link name="a"><collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
  <joint name="j1" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint>
  <link name="b"/>
  <joint name="j2" type="prismatic"><parent link="b"/><child link="c"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.5" effort="1" velocity="1"/></joint>
  <link name="c"/>
  <joint name="j3" type="prismatic"><parent link="b"/><child link="d"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="1" effort="1" velocity="1"/><mimic joint="j2" multiplier="-2" offset="0.1"/></joint>
  <link name="d"/>
</robot>)";

}  // namespace

TEST(RobotModel, BundledArmHasSixRevoluteVariables) {
  RobotLoadOptions o;
  RobotModel m = RobotModel::fromUrdfFile(sourcePath("resources/robots/regrasp_arm.urdf"), o);
  EXPECT_EQ(m.dof(), 6);
  EXPECT_GE(m.linkIndex("tcp"), 0);
  EXPECT_EQ(m.chainVariables(m.linkIndex("tcp")).size(), 6u);
  EXPECT_TRUE(m.adjacent(m.linkIndex("tool0"), m.linkIndex("left_finger")));  // through fixed joints
  EXPECT_FALSE(m.adjacent(m.linkIndex("base_link"), m.linkIndex("forearm_link")));
}

TEST(RobotModel, MobileArmHasPlanarBase) {
  RobotLoadOptions o;
  RobotModel m = RobotModel::fromUrdfFile(sourcePath("resources/robots/regrasp_mobile_arm.urdf"), o);
  ASSERT_EQ(m.dof(), 9);
  EXPECT_TRUE(m.variables()[2].continuous);  // base yaw
  KinematicsData d(m);
  VectorX q = VectorX::Zero(9);
  q << 1.0, 2.0, kPi / 2, 0, 0, 0, 0, 0, 0;
  forwardKinematics(m, Pose::Identity(), q, d);
  const Vec3 arm = d.linkPoses[m.linkIndex("arm_base_link")].translation();
  EXPECT_NEAR(arm.x(), 1.0, 1e-12);   // 0.12 m forward along the rotated base x = world y
  EXPECT_NEAR(arm.y(), 2.12, 1e-12);
  EXPECT_NEAR(arm.z(), 0.302, 1e-12);
}

TEST(RobotModel, MimicJointsAreFollowedNotPlanned) {
  RobotModel m = RobotModel::fromUrdfString(kTinyUrdf, "tiny.urdf", {});
  ASSERT_EQ(m.dof(), 2);  // j1, j2; j3 mimics j2
  KinematicsData d(m);
  VectorX q(2);
  q << 0.0, 0.2;
  forwardKinematics(m, Pose::Identity(), q, d);
  EXPECT_NEAR(d.linkPoses[m.linkIndex("d")].translation().x(), -2 * 0.2 + 0.1, 1e-12);
  EXPECT_TRUE(m.variables()[0].continuous);
  VectorX a(2), b(2);
  a << 3.0, 0;
  b << -3.0, 0;
  EXPECT_NEAR(m.distance(a, b), 2 * kPi - 6.0, 1e-12);  // shortest way round
}

TEST(RobotModel, PlanarBaseFromScene) {
  RobotModel m = RobotModel::fromUrdfString(kTinyUrdf, "tiny.urdf", {});
  m.addPlanarBase(-1, 1, -2, 2);
  ASSERT_EQ(m.dof(), 5);
  EXPECT_EQ(m.links()[0].name, "world");
  EXPECT_DOUBLE_EQ(m.variables()[1].lower, -2);
  EXPECT_EQ(m.variables()[3].name, "j1");
}

TEST(RobotModel, FloatingJointIsFlaggedAndHasNoLocalModel) {
  RobotModel fixed = RobotModel::fromUrdfString(kTinyUrdf, "tiny.urdf", {});
  EXPECT_FALSE(fixed.hasFloatingJoint());
  fixed.addPlanarBase(-1, 1, -2, 2);  // planar, not floating
  EXPECT_FALSE(fixed.hasFloatingJoint());
  const std::string urdf = R"(<robot name="f"><link name="a"/>
    <joint name="free" type="floating"><parent link="a"/><child link="b"/></joint><link name="b"/></robot>)";
  RobotModel m = RobotModel::fromUrdfString(urdf, "f.urdf", {});
  ASSERT_EQ(m.dof(), 6);
  EXPECT_TRUE(m.hasFloatingJoint());
  // Euler-angle rates make no straight line: linkAccelerations says so and sets nothing.
  KinematicsData d(m);
  const VectorX q = VectorX::Zero(6), dq = VectorX::Ones(6);
  forwardKinematics(m, Pose::Identity(), q, d);
  std::vector<Vec3> angular, linear, angularAcc, linearAcc;
  linkVelocities(m, d, dq, angular, linear);
  EXPECT_FALSE(linkAccelerations(m, d, dq, angular, angularAcc, linearAcc));
  EXPECT_TRUE(angularAcc.empty());
  EXPECT_TRUE(linearAcc.empty());
}

TEST(RobotModel, SyntaxErrorNamesTheLine) {
  try {
    RobotModel::fromUrdfString("<robot name='x'>\n<link name='a'>\n</robot>", "broken.urdf", {});
    FAIL() << "expected a LoadError";
  } catch (const LoadError& e) {
    EXPECT_EQ(e.file(), "broken.urdf");
    EXPECT_GT(e.line(), 0);
  }
}

TEST(RobotModel, MissingCollisionMeshIsAnError) {
  const std::string urdf = R"(<robot name="m"><link name="a"><collision><geometry><mesh filename="nowhere.stl"/></geometry></collision></link></robot>)";
  try {
    RobotModel::fromUrdfString(urdf, "m.urdf", {});
    FAIL();
  } catch (const LoadError& e) {
    EXPECT_NE(std::string(e.what()).find("collision mesh of link 'a'"), std::string::npos) << e.what();
  }
}

TEST(RobotModel, MissingVisualMeshIsAWarning) {
  const std::string urdf = R"(<robot name="m"><link name="a"><visual><geometry><mesh filename="nowhere.dae"/></geometry></visual></link></robot>)";
  RobotModel m = RobotModel::fromUrdfString(urdf, "m.urdf", {});
  ASSERT_EQ(m.warnings().size(), 1u);
  ASSERT_EQ(m.links()[0].visual.size(), 1u);
  EXPECT_TRUE(m.links()[0].visual[0].placeholder);
}

TEST(RobotModel, RealUr5LoadsWithCollisionMeshes) {
  REGRASP_REQUIRE_SHARED_ROBOTS();
  const std::string root = sharedRobots() + "/ur5";
  RobotModel m = RobotModel::fromUrdfFile(root + "/robots/ur_description/urdf/ur5_gripper.urdf", sharedOptions(root));
  EXPECT_EQ(m.dof(), 6);
  int meshes = 0;
  for (const auto& l : m.links())
    for (const auto& g : l.collision)
      if (g.shape.type == Shape::Type::Mesh) {
        ++meshes;
        EXPECT_GT(g.shape.mesh->triangles.size(), 10u);
      }
  EXPECT_EQ(meshes, 7);
  // Visual Collada meshes carry a unit scale: the shoulder visual is about 0.1 m, not 100.
  const auto& vis = m.links()[m.linkIndex("shoulder_link")].visual;
  ASSERT_FALSE(vis.empty());
  ASSERT_EQ(vis[0].shape.type, Shape::Type::Mesh);
  EXPECT_LT(vis[0].shape.mesh->bounds().sizes().maxCoeff(), 0.5);
  EXPECT_GT(vis[0].shape.mesh->bounds().sizes().maxCoeff(), 0.05);
}

TEST(RobotModel, RealPandaLoadsWithMissingVisualsAsWarnings) {
  REGRASP_REQUIRE_SHARED_ROBOTS();
  const std::string root = sharedRobots() + "/panda";
  RobotModel m = RobotModel::fromUrdfFile(root + "/robots/panda_description/urdf/panda.urdf", sharedOptions(root));
  EXPECT_EQ(m.dof(), 8);  // 7 arm joints + finger_joint1; finger_joint2 mimics it
  EXPECT_GE(m.warnings().size(), 1u);
  const int finger2 = m.jointIndex("panda_finger_joint2");
  ASSERT_GE(finger2, 0);
  EXPECT_EQ(m.joints()[finger2].mimicJoint, m.jointIndex("panda_finger_joint1"));
  for (const auto& l : m.links())
    for (const auto& g : l.collision) EXPECT_FALSE(g.placeholder);
}

#include <gtest/gtest.h>

#include "regrasp/collision.h"
#include "regrasp/motion.h"
#include "test_support.h"

using namespace regrasp;
using namespace regrasp::test;

namespace {
std::shared_ptr<const Scene> cage() { return loadScene(sourcePath("scenes/cage/scene.yaml")); }
}  // namespace

TEST(Collision, CageStartIsFreeAndCountsChecks) {
  auto scene = cage();
  CollisionWorld world(scene);
  CollisionContext ctx(world);
  const Pose bar = scene->placements[0].objectPose(scene->start.params);
  EXPECT_TRUE(ctx.valid(scene->start.robot, ObjectState::placed(bar)));
  EXPECT_EQ(ctx.counters.checks, 1u);
  EXPECT_TRUE(ctx.robotValid(scene->start.robot));
  EXPECT_EQ(ctx.counters.checks, 2u);
}

TEST(Collision, ArmFoldedIntoTheFloorCollides) {
  auto scene = cage();
  CollisionWorld world(scene);
  CollisionContext ctx(world);
  VectorX q(6);
  q << 0, 0.6, 0, 0, 0, 0;  // shoulder lift down past horizontal: the arm hits the floor
  EXPECT_FALSE(ctx.robotValid(q));
  EXPECT_NE(ctx.lastCollision().find("floor"), std::string::npos) << ctx.lastCollision();
}

TEST(Collision, SelfCollisionIsDetected) {
  auto scene = cage();
  CollisionWorld world(scene);
  CollisionContext ctx(world);
  VectorX q(6);
  q << 0, -1.5708, 3.0, 0, 0, 0;  // elbow folded back onto the upper arm
  EXPECT_FALSE(ctx.robotValid(q));
  EXPECT_NE(ctx.lastCollision().find("link"), std::string::npos);
}

TEST(Collision, ObjectStatesAreChecked) {
  auto scene = cage();
  CollisionWorld world(scene);
  CollisionContext ctx(world);
  // The bar placed inside the long wall collides with it.
  VectorX p(3);
  p << 0.0, -0.42, 0.0;
  EXPECT_FALSE(ctx.valid(scene->start.robot, ObjectState::placed(scene->placements[0].objectPose(p))));
  EXPECT_NE(ctx.lastCollision().find("long_wall"), std::string::npos);
  // Resting on the floor (lifted by the placement clearance) is not a collision.
  p << 0.0, 0.6, 0.0;
  EXPECT_TRUE(ctx.valid(scene->start.robot, ObjectState::placed(scene->placements[0].objectPose(p))));
  // Held in the gripper: the fingers may touch it, the rest of the arm may not.
  VectorX s(1);
  s << 0.0;
  const Pose inTool = scene->grasps[0].eeInObject(s).inverse();
  EXPECT_TRUE(ctx.valid(scene->start.robot, ObjectState::grasped(inTool)));
}

TEST(Motion, SegmentChecksAreFineEnough) {
  auto scene = cage();
  CollisionWorld world(scene);
  CollisionContext ctx(world);
  MotionMetric metric(*scene);
  VectorX a = scene->start.robot, b = a;
  b[0] += 1.0;
  // The bound covers the true displacement of the tool point.
  KinematicsData ka(scene->robot), kb(scene->robot);
  forwardKinematics(scene->robot, scene->robotBase, a, ka);
  forwardKinematics(scene->robot, scene->robotBase, b, kb);
  const double moved = (ka.linkPoses[scene->endEffector].translation() - kb.linkPoses[scene->endEffector].translation()).norm();
  EXPECT_GE(metric.displacementBound(a, b, false), moved);
  EXPECT_GE(metric.displacementBound(a, b, true), metric.displacementBound(a, b, false));
  const auto before = ctx.counters.checks;
  SegmentCheck check;
  check.step = 0.01;
  EXPECT_TRUE(segmentValid(ctx, metric, a, b, ObjectState::absent(), check));
  EXPECT_EQ(ctx.counters.checks - before, static_cast<std::uint64_t>(metric.steps(a, b, 0.01, false) - 1));
  // Swinging down into the floor is rejected.
  VectorX c = a;
  c[1] += 2.2;
  EXPECT_FALSE(segmentValid(ctx, metric, a, c, ObjectState::absent(), check));
}

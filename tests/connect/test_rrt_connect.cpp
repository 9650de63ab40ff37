// RRT-Connect on the planar door scene: narrow passage, statuses, determinism, stop.
#include <gtest/gtest.h>

#include "connect_fixtures.h"
#include "regrasp/connect/rrt_connect.h"
#include "regrasp/connect/validity.h"
#include "regrasp/motion.h"

namespace regrasp {
namespace {

using testing::PlanarDoor;
using testing::xy;

struct RrtDoor : PlanarDoor {
  RrtConnectResult solve(const VectorX& a, const VectorX& b, const ObjectState& object, std::uint64_t seed,
                         int iterations = 20000, const StopCondition& stop = StopCondition()) {
    RrtConnectRequest request;
    request.start = a;
    request.goal = b;
    request.maxIterations = iterations;
    request.range = 0.5;
    std::mt19937_64 rng(seed);
    MotionMetric metric(*scene);
    return rrtConnect(scene->robot, request, fullStateValidity(*ctx, object),
                      fullEdgeValidity(*ctx, metric, object, scene->planner.stepSize), rng, stop);
  }
};

TEST_F(RrtDoor, SolvesTheNarrowChannelBesideTheBox) {
  // The box in the door leaves a 0.35 m channel for the 0.2 m wide body: a narrow passage.
  const ObjectState box = boxAt(5.0, 4.85);
  ASSERT_FALSE(ctx->valid(xy(5.0, 5.0), box));
  ASSERT_TRUE(ctx->valid(xy(5.0, 5.33), box));
  MotionMetric metric(*scene);
  int solved = 0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const RrtConnectResult r = solve(xy(2, 5), xy(8, 5), box, seed);
    if (!r.solved()) continue;
    ++solved;
    std::string why;
    EXPECT_TRUE(pathValid(*ctx, metric, r.path, box, scene->planner.stepSize, &why)) << why;
    EXPECT_EQ(r.path.front(), xy(2, 5));
    EXPECT_EQ(r.path.back(), xy(8, 5));
    // It went through the channel: some waypoint lies beyond the wall's near face.
    bool crossed = false;
    for (const VectorX& q : r.path) crossed |= q[0] > 5.5;
    EXPECT_TRUE(crossed);
  }
  EXPECT_EQ(solved, 5);
}

TEST_F(RrtDoor, SameSeedSamePath) {
  const ObjectState box = boxAt(5.0, 4.85);
  const RrtConnectResult a = solve(xy(2, 5), xy(8, 5), box, 42);
  const RrtConnectResult b = solve(xy(2, 5), xy(8, 5), box, 42);
  ASSERT_TRUE(a.solved());
  ASSERT_EQ(a.path.size(), b.path.size());
  for (std::size_t i = 0; i < a.path.size(); ++i) EXPECT_EQ(a.path[i], b.path[i]);
  EXPECT_EQ(a.iterations, b.iterations);
}

TEST_F(RrtDoor, ReportsInvalidEnds) {
  const ObjectState none = ObjectState::absent();
  EXPECT_EQ(solve(xy(5, 2), xy(8, 5), none, 1).status, RrtConnectStatus::InvalidStart);  // inside the wall
  EXPECT_EQ(solve(xy(2, 5), xy(5, 8), none, 1).status, RrtConnectStatus::InvalidGoal);
  EXPECT_EQ(solve(xy(2, 5), xy(11, 5), none, 1).status, RrtConnectStatus::InvalidGoal);  // out of bounds
}

TEST_F(RrtDoor, GivesUpOnAClosedRoom) {
  const RrtConnectResult r = solve(xy(2, 5), xy(8.5, 8.5), ObjectState::absent(), 1, 300);
  EXPECT_EQ(r.status, RrtConnectStatus::IterationLimit);
  EXPECT_EQ(r.iterations, 300);
  EXPECT_TRUE(r.path.empty());
}

TEST_F(RrtDoor, ReportsATreeThatNeverLeftItsRoot) {
  // The start is valid but isolated: every configuration within range of it is forbidden, so no
  // extension from it is valid, while the goal's tree grows freely past x = 7.
  const VectorX start = xy(2, 5);
  auto free = [&](const VectorX& q) { return q == start || q[0] > 7.0; };
  auto edge = [&](const VectorX& a, const VectorX& b) {
    for (int i = 1; i < 20; ++i)
      if (!free(scene->robot.interpolate(a, b, i / 20.0))) return false;
    return true;
  };
  RrtConnectRequest request;
  request.start = start;
  request.goal = xy(8, 5);
  request.maxIterations = 200;
  request.range = 0.5;
  std::mt19937_64 rng(3);
  const RrtConnectResult trapped = rrtConnect(scene->robot, request, free, edge, rng, StopCondition());
  EXPECT_EQ(trapped.status, RrtConnectStatus::IterationLimit);
  EXPECT_EQ(trapped.startTreeNodes, 1);
  EXPECT_GT(trapped.goalTreeNodes, 1);
  EXPECT_EQ(trapped.treeNodes, trapped.startTreeNodes + trapped.goalTreeNodes);
  // A closed room: both trees grow, neither is reported as stuck at its root.
  const RrtConnectResult room = solve(xy(2, 5), xy(8.5, 8.5), ObjectState::absent(), 1, 300);
  EXPECT_GT(room.startTreeNodes, 1);
  EXPECT_GT(room.goalTreeNodes, 1);
}

TEST_F(RrtDoor, StopsWhenTerminated) {
  StopCondition stop;
  stop.terminate();
  EXPECT_EQ(solve(xy(2, 5), xy(8.5, 8.5), ObjectState::absent(), 1, 1000000, stop).status,
            RrtConnectStatus::Aborted);
  // A deadline that has passed: Timeout, not Aborted.
  EXPECT_EQ(solve(xy(2, 5), xy(8.5, 8.5), ObjectState::absent(), 1, 1000000, StopCondition::timeout(0.0)).status,
            RrtConnectStatus::Timeout);
}

TEST_F(RrtDoor, HandlesContinuousJointsByShortestAngle) {
  // A one-variable continuous "robot": a predicate forbidding [-pi/2, pi/2] forces the path
  // through +-pi, which only the wrapped interpolation can use.
  const char* urdf = R"(<?xml version="1.0"?>
<robot name="wheel"><link name="a"/><link name="b"/>
  <joint name="turn" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint>
</robot>)";
  const RobotModel wheel = RobotModel::fromUrdfString(urdf, "wheel.urdf", RobotLoadOptions{});
  auto free = [](const VectorX& q) { return std::abs(wrapAngle(q[0])) > kPi / 2; };
  auto edge = [&](const VectorX& a, const VectorX& b) {
    for (int i = 1; i < 50; ++i)
      if (!free(wheel.interpolate(a, b, i / 50.0))) return false;
    return true;
  };
  RrtConnectRequest request;
  request.start = VectorX::Constant(1, 2.0);
  request.goal = VectorX::Constant(1, -2.0);
  request.range = 0.3;
  std::mt19937_64 rng(5);
  const RrtConnectResult r = rrtConnect(wheel, request, free, edge, rng, StopCondition());
  ASSERT_TRUE(r.solved());
  for (std::size_t i = 1; i < r.path.size(); ++i) EXPECT_TRUE(edge(r.path[i - 1], r.path[i]));
}

}  // namespace
}  // namespace regrasp

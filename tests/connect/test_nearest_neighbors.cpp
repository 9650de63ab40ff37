// The vantage-point tree must return exactly what a linear scan returns, angles wrapped.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "regrasp/connect/nearest_neighbors.h"
#include "regrasp/connect/rrt_connect.h"

namespace regrasp {
namespace {

// Three variables: a continuous joint, a revolute joint and a prismatic joint.
RobotModel mixedRobot() {
  const char* urdf = R"(<?xml version="1.0"?>
<robot name="mixed">
  <link name="a"/><link name="b"/><link name="c"/><link name="d"/>
  <joint name="spin" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint>
  <joint name="bend" type="revolute"><parent link="b"/><child link="c"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="slide" type="prismatic"><parent link="c"/><child link="d"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.5" effort="1" velocity="1"/></joint>
</robot>)";
  return RobotModel::fromUrdfString(urdf, "mixed.urdf", RobotLoadOptions{});
}

TEST(JointMetric, WrapsContinuousJointsOnly) {
  const RobotModel robot = mixedRobot();
  ASSERT_EQ(robot.dof(), 3);
  ASSERT_TRUE(robot.variables()[0].continuous);
  const JointMetric metric(robot, Eigen::Vector3d(2.0, 1.0, 3.0));
  VectorX a(3), b(3);
  a << 3.0, 0.0, 0.0;
  b << -3.0, 0.0, 0.0;  // 0.283 rad apart across +-pi, not 6
  EXPECT_NEAR(metric.distance(a, b), 2.0 * (2 * kPi - 6.0), 1e-12);
  b << 3.0 + 4 * kPi + 0.5, 0.0, 0.0;  // two turns and a half radian: 0.5 apart
  EXPECT_NEAR(metric.distance(a, b), 2.0 * 0.5, 1e-12);
  b << 3.0 - 2 * kPi - 2.5, 0.0, 0.0;  // a turn and 2.5 rad the other way
  EXPECT_NEAR(metric.distance(a, b), 2.0 * 2.5, 1e-12);
  a << 0.0, 1.5, 0.1;
  b << 0.0, -1.5, 0.4;  // revolute: no wrap
  EXPECT_NEAR(metric.distance(a, b), std::hypot(3.0, 0.9), 1e-12);
  EXPECT_NEAR(JointMetric(robot).distance(a, b), robot.distance(a, b), 1e-12);
}

TEST(JointMetric, RejectsBadWeights) {
  const RobotModel robot = mixedRobot();
  EXPECT_THROW(JointMetric(robot, Eigen::Vector2d(1, 1)), std::invalid_argument);
  EXPECT_THROW(JointMetric(robot, Eigen::Vector3d(1, 0, 1)), std::invalid_argument);
}

TEST(NearestNeighbors, MatchesLinearScanWhileGrowing) {
  const RobotModel robot = mixedRobot();
  const JointMetric metric(robot, Eigen::Vector3d(1.0, 0.5, 4.0));
  NearestNeighbors nn(metric);
  std::mt19937_64 rng(7);
  std::vector<VectorX> points;
  for (int i = 0; i < 3000; ++i) {
    points.push_back(sampleUniform(robot, rng));
    nn.add(points.back(), 1000 + i);
    if (i % 97 != 0) continue;
    for (int t = 0; t < 5; ++t) {
      const VectorX q = sampleUniform(robot, rng);
      std::vector<std::pair<double, int>> brute;
      for (int j = 0; j <= i; ++j) brute.emplace_back(metric.distance(q, points[j]), 1000 + j);
      std::sort(brute.begin(), brute.end());
      const int k = 1 + t * 3;
      const auto got = nn.kNearest(q, k);
      ASSERT_EQ(static_cast<int>(got.size()), std::min(k, i + 1));
      for (std::size_t r = 0; r < got.size(); ++r) {
        EXPECT_DOUBLE_EQ(got[r].first, brute[r].first) << "rank " << r << " after " << i + 1 << " points";
        EXPECT_EQ(got[r].second, brute[r].second);
      }
      double d = -1.0;
      EXPECT_EQ(nn.nearest(q, &d), brute[0].second);
      EXPECT_DOUBLE_EQ(d, brute[0].first);
    }
  }
}

TEST(NearestNeighbors, PrunesOnceLarge) {
  // Not a linear scan: on 20,000 points a nearest query evaluates far fewer distances.
  const RobotModel robot = mixedRobot();
  NearestNeighbors nn{JointMetric(robot)};
  std::mt19937_64 rng(3);
  for (int i = 0; i < 20000; ++i) nn.add(sampleUniform(robot, rng), i);
  nn.rebuild();
  const long long before = nn.distanceEvaluations();
  for (int t = 0; t < 100; ++t) nn.nearest(sampleUniform(robot, rng));
  const double perQuery = double(nn.distanceEvaluations() - before) / 100.0;
  EXPECT_LT(perQuery, 20000 / 10.0);
}

TEST(NearestNeighbors, HandlesDuplicatesAndEmpty) {
  const RobotModel robot = mixedRobot();
  NearestNeighbors nn{JointMetric(robot)};
  EXPECT_EQ(nn.nearest(VectorX::Zero(3)), -1);
  EXPECT_TRUE(nn.kNearest(VectorX::Zero(3), 4).empty());
  for (int i = 0; i < 100; ++i) nn.add(VectorX::Zero(3), i);
  nn.rebuild();
  const auto k = nn.kNearest(VectorX::Zero(3), 10);
  ASSERT_EQ(k.size(), 10u);
  for (const auto& [d, id] : k) EXPECT_EQ(d, 0.0);
}

}  // namespace
}  // namespace regrasp

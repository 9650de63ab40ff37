#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "regrasp/analytic_ik.h"
#include "regrasp/kinematics.h"
#include "test_support.h"

using namespace regrasp;
using namespace regrasp::test;

namespace {

RobotModel arm() { return RobotModel::fromUrdfFile(sourcePath("resources/robots/regrasp_arm.urdf"), {}); }

// A base pose and a tool frame that are not the identity, so that both are shown to be honoured.
const Pose kBase = Pose(Eigen::Translation3d(0.3, -0.2, 0.1) * Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()));
const Pose kTip = Pose(Eigen::Translation3d(0.01, -0.02, 0.05) * Eigen::AngleAxisd(-0.4, Vec3(0, 1, 1).normalized()));

double angleGap(double a, double b) { return std::abs(std::remainder(a - b, 2.0 * kPi)); }

}  // namespace

TEST(UrArmIk, DetectsTheBundledArmsButNotOthers) {
  const RobotModel m = arm();
  const auto ik = UrArmIk::detect(m, m.linkIndex("tcp"));
  ASSERT_TRUE(ik);
  EXPECT_TRUE(ik->fixedBase());
  EXPECT_EQ(ik->variables(), (std::array<int, 6>{0, 1, 2, 3, 4, 5}));
  EXPECT_FALSE(UrArmIk::detect(m, m.linkIndex("wrist_2_link")));  // five joints
  // On the mobile arm the planar base comes first: the arm is its last six variables.
  const RobotModel mobile = RobotModel::fromUrdfFile(sourcePath("resources/robots/regrasp_mobile_arm.urdf"), {});
  const auto onBase = UrArmIk::detect(mobile, mobile.linkIndex("tcp"));
  ASSERT_TRUE(onBase);
  EXPECT_FALSE(onBase->fixedBase());
  EXPECT_EQ(onBase->variables(), (std::array<int, 6>{3, 4, 5, 6, 7, 8}));
  // Twist the elbow's axis: the middle axes are no longer parallel.
  std::string urdf = readFile(sourcePath("resources/robots/regrasp_arm.urdf"));
  const std::string elbow = "<origin xyz=\"-0.425 0 0\" rpy=\"0 0 0\"/>";
  ASSERT_NE(urdf.find(elbow), std::string::npos);
  urdf.replace(urdf.find(elbow), elbow.size(), "<origin xyz=\"-0.425 0 0\" rpy=\"0.2 0 0\"/>");
  const RobotModel bent = RobotModel::fromUrdfString(urdf, "bent.urdf", {});
  EXPECT_FALSE(UrArmIk::detect(bent, bent.linkIndex("tcp")));
}

TEST(UrArmIk, EverySolutionReachesThePoseAndOneIsTheConfigurationItCameFrom) {
  const RobotModel m = arm();
  const int tcp = m.linkIndex("tcp");
  const auto ik = UrArmIk::detect(m, tcp);
  ASSERT_TRUE(ik);
  KinematicsData d(m);
  std::mt19937_64 rng(31);
  int total = 0, eight = 0;
  double worst = 0.0;
  for (int trial = 0; trial < 500; ++trial) {
    const VectorX q = uniformConfig(m, rng);
    forwardKinematics(m, kBase, q, d);
    const Pose target = d.linkPoses[tcp] * kTip;
    std::array<UrArmIk::Solution, 8> out;
    const int n = ik->solve(ik->frame0(kBase), kTip, target, q[5], out);
    ASSERT_GE(n, 1) << "trial " << trial;
    total += n;
    eight += n == 8;
    double origin = 1e9;
    for (int s = 0; s < n; ++s) {
      VectorX x = q;
      for (int i = 0; i < 6; ++i) x[i] = out[s][i];
      forwardKinematics(m, kBase, x, d);
      worst = std::max(worst, poseError(d.linkPoses[tcp] * kTip, target).norm());
      double gap = 0.0;
      for (int i = 0; i < 6; ++i) gap = std::max(gap, angleGap(out[s][i], q[i]));
      origin = std::min(origin, gap);
    }
    EXPECT_LT(origin, 1e-7) << "trial " << trial << ": no solution is the configuration the pose came from";
  }
  std::printf("[ IK ] 500 random poses: %d solutions (%d poses with all eight), worst residual %.2e\n", total, eight,
              worst);
  EXPECT_LT(worst, 1e-9);
  EXPECT_GT(eight, 350);  // most poses have all eight (near the edge of the workspace, four of them fail)
}

TEST(UrArmIk, TheNearestSolutionContinuesALocalMotionAndRespectsTheBounds) {
  RobotModel m = arm();
  const int tcp = m.linkIndex("tcp");
  const auto ik = UrArmIk::detect(m, tcp);
  ASSERT_TRUE(ik);
  KinematicsData d(m);
  VectorX q(6);
  q << 0.3, -1.2, 1.4, -1.8, -1.5, 0.4;
  forwardKinematics(m, kBase, q, d);
  // The tool lifted 8 cm, as a connection planner's escape asks: a nearby configuration.
  const Pose lifted = Eigen::Translation3d(0.0, 0.0, 0.08) * (d.linkPoses[tcp] * kTip);
  VectorX x = q;
  ASSERT_TRUE(ik->solveNearest(m, ik->frame0(kBase), kTip, lifted, x));
  forwardKinematics(m, kBase, x, d);
  EXPECT_LT(poseError(d.linkPoses[tcp] * kTip, lifted).norm(), 1e-9);
  EXPECT_LT(m.distance(q, x), 0.3);
  // The same, continued by the numerical solver from q, lands on the same configuration.
  IkRequest r;
  r.link = tcp;
  r.tip = kTip;
  r.target = lifted;
  r.tolerance = 1e-12;
  VectorX y = q;
  ASSERT_TRUE(solveIkLocal(m, kBase, r, y, d));
  EXPECT_LT(m.distance(x, y), 1e-6);
  // With the elbow's range cut to exclude that branch, the nearest one left is another.
  m.setBounds(2, -kPi, 0.0);
  VectorX z = q;
  z[2] = -0.1;
  ASSERT_TRUE(ik->solveNearest(m, ik->frame0(kBase), kTip, lifted, z));
  EXPECT_TRUE(m.withinBounds(z));
  EXPECT_LT(z[2], 0.0);
  forwardKinematics(m, kBase, z, d);
  EXPECT_LT(poseError(d.linkPoses[tcp] * kTip, lifted).norm(), 1e-9);
}

TEST(UrArmIk, AnUnreachablePoseHasNoSolutionAndLeavesTheConfiguration) {
  const RobotModel m = arm();
  const int tcp = m.linkIndex("tcp");
  const auto ik = UrArmIk::detect(m, tcp);
  ASSERT_TRUE(ik);
  const Pose far = Pose(Eigen::Translation3d(2.0, 0.5, 0.3));
  std::array<UrArmIk::Solution, 8> out;
  EXPECT_EQ(ik->solve(ik->frame0(Pose::Identity()), Pose::Identity(), far, 0.0, out), 0);
  VectorX q(6);
  q << 0.3, -1.2, 1.4, -1.8, -1.5, 0.4;
  const VectorX before = q;
  EXPECT_FALSE(ik->solveNearest(m, ik->frame0(Pose::Identity()), Pose::Identity(), far, q));
  EXPECT_EQ(q, before);
}

TEST(UrArmIk, TheNearestSolutionIsTheNearestOfAllEight) {
  RobotModel m = arm();
  m.setBounds(1, -3.0, 0.2);  // task limits of the kind scenes set, so that some branches fall outside
  m.setBounds(3, -2.5, 2.5);
  const int tcp = m.linkIndex("tcp");
  const auto ik = UrArmIk::detect(m, tcp);
  ASSERT_TRUE(ik);
  KinematicsData d(m);
  std::mt19937_64 rng(32);
  std::normal_distribution<double> step(0.0, 1.0);
  int solvedNear = 0, solvedFar = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const VectorX q = uniformConfig(m, rng);
    // Half the targets a small motion away (escapes), half from anywhere (other branches win).
    VectorX from = q;
    if (trial % 2 == 0)
      for (int i = 0; i < 6; ++i) from[i] += 0.05 * step(rng);
    else
      from = uniformConfig(m, rng);
    m.enforceBounds(from);
    forwardKinematics(m, Pose::Identity(), from, d);
    const Pose target = d.linkPoses[tcp];
    // By brute force: every solution at its nearest admissible turn.
    std::array<UrArmIk::Solution, 8> all;
    const int n = ik->solve(ik->frame0(Pose::Identity()), Pose::Identity(), target, q[5], all);
    double best = std::numeric_limits<double>::infinity();
    for (int s = 0; s < n; ++s) {
      double d2 = 0.0;
      for (int i = 0; i < 6 && std::isfinite(d2); ++i) {
        const Variable& v = m.variables()[i];
        double x = all[s][i] + 2.0 * kPi * std::round((q[i] - all[s][i]) / (2.0 * kPi));
        if (!v.continuous && (x < v.lower - 1e-9 || x > v.upper + 1e-9)) x += x < q[i] ? 2.0 * kPi : -2.0 * kPi;
        if (!v.continuous && (x < v.lower - 1e-9 || x > v.upper + 1e-9)) d2 = std::numeric_limits<double>::infinity();
        else d2 += (x - q[i]) * (x - q[i]);
      }
      best = std::min(best, d2);
    }
    VectorX x = q;
    const bool ok = ik->solveNearest(m, ik->frame0(Pose::Identity()), Pose::Identity(), target, x);
    ASSERT_EQ(ok, std::isfinite(best)) << "trial " << trial;
    if (!ok) continue;
    (trial % 2 == 0 ? solvedNear : solvedFar)++;
    EXPECT_TRUE(m.withinBounds(x)) << "trial " << trial;
    EXPECT_NEAR(m.distance(q, x), std::sqrt(best), 1e-9) << "trial " << trial;
    forwardKinematics(m, Pose::Identity(), x, d);
    EXPECT_LT(poseError(d.linkPoses[tcp], target).norm(), 1e-9) << "trial " << trial;
  }
  EXPECT_GT(solvedNear, 190);
  EXPECT_GT(solvedFar, 150);
}

TEST(UrArmIk, OnAMobileBaseTheArmIsSolvedWithTheBaseWhereItIs) {
  const RobotModel m = RobotModel::fromUrdfFile(sourcePath("resources/robots/regrasp_mobile_arm.urdf"), {});
  const int tcp = m.linkIndex("tcp");
  const auto ik = UrArmIk::detect(m, tcp);
  ASSERT_TRUE(ik);
  KinematicsData d(m);
  std::mt19937_64 rng(33);
  for (int trial = 0; trial < 200; ++trial) {
    const VectorX q = uniformConfig(m, rng);
    forwardKinematics(m, kBase, q, d);
    const Pose target = d.linkPoses[tcp] * kTip;
    // Another base pose and arm: frame 0 comes from the kinematics at q's base.
    VectorX x = uniformConfig(m, rng);
    x.head<3>() = q.head<3>();
    forwardKinematics(m, kBase, x, d);
    std::array<UrArmIk::Solution, 8> out;
    const int n = ik->solve(ik->frame0(d), kTip, target, x[8], out);
    ASSERT_GE(n, 1) << "trial " << trial;
    for (int s = 0; s < n; ++s) {
      VectorX y = x;
      for (int i = 0; i < 6; ++i) y[3 + i] = out[s][i];
      forwardKinematics(m, kBase, y, d);
      EXPECT_LT(poseError(d.linkPoses[tcp] * kTip, target).norm(), 1e-9) << "trial " << trial;
    }
  }
}

#include <gtest/gtest.h>

#include <random>

#include "regrasp/domains.h"
#include "regrasp/math.h"
#include "regrasp/stop.h"

using namespace regrasp;

TEST(Math, RpyRoundTrip) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> a(-3.0, 3.0), p(-1.5, 1.5);
  for (int i = 0; i < 200; ++i) {
    Vec3 rpy(a(rng), p(rng), a(rng));
    Pose t = poseFromXyzRpy(Vec3(1, 2, 3), rpy);
    Pose back = poseFromXyzRpy(Vec3(1, 2, 3), rpyFromRotation(t.linear()));
    EXPECT_LT((t.matrix() - back.matrix()).norm(), 1e-9);
  }
}

TEST(Math, WrapAngle) {
  EXPECT_NEAR(wrapAngle(3 * kPi / 2), -kPi / 2, 1e-12);
  EXPECT_NEAR(wrapAngle(-3 * kPi / 2), kPi / 2, 1e-12);
  EXPECT_NEAR(wrapAngle(0.25), 0.25, 1e-15);
}

TEST(Math, ComposeIntoIsTheProductExactly) {
  // Its shortcut (b turns nothing) and its in-place product must give the very pose a * b
  // does: certificates and checks depend on every bit of forward kinematics.
  std::mt19937_64 rng(19);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  int shortcuts = 0;
  for (int i = 0; i < 400; ++i) {
    const Pose a = poseFromXyzRpy(Vec3(u(rng), u(rng), u(rng)), Vec3(u(rng), u(rng), u(rng)));
    const Vec3 rpy = i % 2 ? Vec3(u(rng), u(rng), u(rng)) : Vec3::Zero();
    const Pose b = poseFromXyzRpy(Vec3(u(rng), u(rng), u(rng)), rpy);
    shortcuts += !turns(b);
    Pose out = Pose::Identity();
    composeInto(a, b, turns(b), out);
    EXPECT_TRUE((out.matrix().array() == (a * b).matrix().array()).all()) << i;
  }
  EXPECT_EQ(shortcuts, 200);
}

TEST(Math, PoseErrorIsZeroOnlyAtTarget) {
  Pose a = poseFromXyzRpy(Vec3(0.1, 0.2, 0.3), Vec3(0.1, 0.2, 0.3));
  EXPECT_LT(poseError(a, a).norm(), 1e-12);
  Pose b = poseFromXyzRpy(Vec3(0.1, 0.2, 0.4), Vec3(0.1, 0.2, 0.3));
  EXPECT_NEAR(poseError(a, b).norm(), 0.1, 1e-12);
}

TEST(Domains, ChainComposesJointsThenFrame) {
  VirtualChain c;
  c.joints.push_back({"x", VirtualJoint::Type::Translation, Vec3::UnitX(), -1, 1});
  c.joints.push_back({"t", VirtualJoint::Type::Rotation, Vec3::UnitZ(), -kPi, kPi});
  c.frame.translation() = Vec3(0, 0, 0.5);
  VectorX p(2);
  p << 0.3, kPi / 2;
  Pose t = c.transform(p);
  EXPECT_LT((t.translation() - Vec3(0.3, 0, 0.5)).norm(), 1e-12);
  EXPECT_LT((t.linear() * Vec3::UnitX() - Vec3::UnitY()).norm(), 1e-12);
  EXPECT_TRUE(c.contains(p));
  p[0] = 1.5;
  EXPECT_FALSE(c.contains(p));
}

TEST(StopCondition, TerminateReachesCopies) {
  StopCondition a;
  StopCondition b = a.withTimeout(1e6);
  EXPECT_FALSE(b());
  a.terminate();
  EXPECT_TRUE(b());
  StopCondition expired = StopCondition::timeout(0.0);
  EXPECT_TRUE(expired());
  int calls = 0;
  StopCondition pred = StopCondition::predicate([&] { return ++calls >= 3; });
  EXPECT_FALSE(pred());
  EXPECT_FALSE(pred());
  EXPECT_TRUE(pred());
}

#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <vector>

#include "regrasp/kinematics.h"
#include "test_support.h"

using namespace regrasp;
using namespace regrasp::test;

namespace {

RobotModel arm() { return RobotModel::fromUrdfFile(sourcePath("resources/robots/regrasp_arm.urdf"), {}); }

// The arm and the mobile arm (planar base), for the tests of motion along a joint-space line.
std::vector<RobotModel> armAndMobileArm() {
  return {arm(), RobotModel::fromUrdfFile(sourcePath("resources/robots/regrasp_mobile_arm.urdf"), {})};
}

// A random joint-space direction, one normal draw per variable.
VectorX randomMotion(const RobotModel& m, std::mt19937_64& rng, std::normal_distribution<double>& n) {
  VectorX dq(m.dof());
  for (int v = 0; v < m.dof(); ++v) dq[v] = n(rng);
  return dq;
}

// The published UR5 forward kinematics: standard Denavit-Hartenberg parameters.
Pose ur5DhForward(const VectorX& q) {
  const double d[6] = {0.089159, 0, 0, 0.10915, 0.09465, 0.0823};
  const double a[6] = {0, -0.425, -0.39225, 0, 0, 0};
  const double alpha[6] = {kPi / 2, 0, 0, kPi / 2, -kPi / 2, 0};
  Pose t = Pose::Identity();
  for (int i = 0; i < 6; ++i) {
    Pose A = Pose::Identity();
    A.linear() = Eigen::AngleAxisd(q[i], Vec3::UnitZ()).toRotationMatrix();
    Pose B = Pose::Identity();
    B.translation() = Vec3(a[i], 0, d[i]);
    B.linear() = Eigen::AngleAxisd(alpha[i], Vec3::UnitX()).toRotationMatrix();
    t = t * A * B;
  }
  return t;
}

VectorX randomConfig(const RobotModel& m, std::mt19937_64& rng) {
  VectorX q(m.dof());
  for (int i = 0; i < m.dof(); ++i) {
    std::uniform_real_distribution<double> u(m.variables()[i].lower, m.variables()[i].upper);
    q[i] = u(rng);
  }
  return q;
}

}  // namespace

TEST(Kinematics, ForwardMatchesPublishedUr5) {
  RobotModel m = arm();
  KinematicsData d(m);
  const int tool0 = m.linkIndex("tool0");
  std::mt19937_64 rng(11);
  std::vector<VectorX> qs;
  qs.push_back(VectorX::Zero(6));
  VectorX home(6);
  home << 0, -kPi / 2, 0, -kPi / 2, 0, 0;
  qs.push_back(home);
  for (int i = 0; i < 20; ++i) qs.push_back(randomConfig(m, rng));
  for (const auto& q : qs) {
    forwardKinematics(m, Pose::Identity(), q, d);
    const Pose dh = ur5DhForward(q);
    EXPECT_LT((d.linkPoses[tool0].matrix() - dh.matrix()).cwiseAbs().maxCoeff(), 1e-9) << q.transpose();
  }
}

TEST(Kinematics, JacobianMatchesFiniteDifferences) {
  RobotModel m = arm();
  KinematicsData d(m), d2(m);
  const int tcp = m.linkIndex("tcp");
  std::mt19937_64 rng(12);
  for (int trial = 0; trial < 20; ++trial) {
    VectorX q = randomConfig(m, rng);
    forwardKinematics(m, Pose::Identity(), q, d);
    const auto J = linkJacobian(m, d, tcp);
    const double h = 1e-6;
    for (int v = 0; v < m.dof(); ++v) {
      VectorX qp = q, qm = q;
      qp[v] += h;
      qm[v] -= h;
      forwardKinematics(m, Pose::Identity(), qp, d2);
      const Pose tp = d2.linkPoses[tcp];
      forwardKinematics(m, Pose::Identity(), qm, d2);
      const Pose tm = d2.linkPoses[tcp];
      const Eigen::Matrix<double, 6, 1> fd = poseError(tm, tp) / (2 * h);
      const Eigen::Matrix<double, 6, 1> col = J.col(v);
      EXPECT_LT((fd - col).norm(), 1e-6) << "variable " << v;
    }
  }
}

TEST(Kinematics, LinkVelocitiesAreTheJacobiansTimesTheMotion) {
  // The arm and the mobile arm (planar base); a random motion dq at random states.
  for (const RobotModel& m : armAndMobileArm()) {
    KinematicsData d(m);
    std::mt19937_64 rng(14);
    std::normal_distribution<double> n(0.0, 1.0);
    std::vector<Vec3> angular, linear;
    for (int trial = 0; trial < 20; ++trial) {
      const VectorX q = randomConfig(m, rng);
      const VectorX dq = randomMotion(m, rng, n);
      forwardKinematics(m, Pose::Identity(), q, d);
      linkVelocities(m, d, dq, angular, linear);
      for (std::size_t l = 0; l < m.links().size(); ++l) {
        const Eigen::Matrix<double, 6, 1> twist = linkJacobian(m, d, static_cast<int>(l)) * dq;
        EXPECT_LT((twist.head<3>() - linear[l]).norm(), 1e-9) << m.links()[l].name;
        EXPECT_LT((twist.tail<3>() - angular[l]).norm(), 1e-9) << m.links()[l].name;
      }
    }
  }
}

TEST(Kinematics, LinkAccelerationsAreSecondDerivativesAlongTheLine) {
  // Along q + t dq, each link origin's second derivative and its angular velocity's derivative,
  // against central differences; and a point fixed to one link seen from another's frame (the
  // Coriolis terms included), whose gradient along an axis matches its acceleration there.
  for (const RobotModel& m : armAndMobileArm()) {
    KinematicsData d(m), dp(m), dm(m);
    std::mt19937_64 rng(15);
    std::normal_distribution<double> n(0.0, 1.0);
    std::vector<Vec3> angular, linear, angularAcc, linearAcc, wp, vp, wm, vm;
    const double h = 1e-4;
    double largest = 0.0;
    for (int trial = 0; trial < 20; ++trial) {
      const VectorX q = randomConfig(m, rng);
      const VectorX dq = randomMotion(m, rng, n);
      forwardKinematics(m, Pose::Identity(), q, d);
      linkVelocities(m, d, dq, angular, linear);
      ASSERT_TRUE(linkAccelerations(m, d, dq, angular, angularAcc, linearAcc));
      forwardKinematics(m, Pose::Identity(), q + h * dq, dp);
      forwardKinematics(m, Pose::Identity(), q - h * dq, dm);
      linkVelocities(m, dp, dq, wp, vp);
      linkVelocities(m, dm, dq, wm, vm);
      const int links = static_cast<int>(m.links().size());
      for (int l = 0; l < links; ++l) {
        const Vec3 fd = (dp.linkPoses[l].translation() - 2.0 * d.linkPoses[l].translation() + dm.linkPoses[l].translation()) / (h * h);
        EXPECT_LT((fd - linearAcc[l]).norm(), 1e-5 * (1.0 + fd.norm())) << m.links()[l].name;
        EXPECT_LT(((wp[l] - wm[l]) / (2.0 * h) - angularAcc[l]).norm(), 1e-6) << m.links()[l].name;
        largest = std::max(largest, linearAcc[l].norm());
      }
      const int moving = static_cast<int>(rng() % links), anchor = static_cast<int>(rng() % links);
      const RelativeAcceleration acc(d, angular, linear, angularAcc, linearAcc, moving, anchor);
      const Vec3 r(n(rng), n(rng), n(rng));
      auto seen = [&](const KinematicsData& k) {  // the point, in the anchor's frame
        const Vec3 local = d.linkPoses[moving].inverse() * (d.linkPoses[moving].translation() + r);
        return Vec3(k.linkPoses[anchor].inverse() * (k.linkPoses[moving] * local));
      };
      const Vec3 fd = d.linkPoses[anchor].linear() * (seen(dp) - 2.0 * seen(d) + seen(dm)) / (h * h);
      EXPECT_LT((fd - acc.at(r)).norm(), 1e-5 * (1.0 + fd.norm())) << m.links()[moving].name << " from " << m.links()[anchor].name;
      const Vec3 axis = Vec3(n(rng), n(rng), n(rng)).normalized();
      EXPECT_NEAR(axis.dot(acc.at(r) - acc.at(Vec3::Zero())), r.dot(acc.gradient(axis)), 1e-9 * (1.0 + fd.norm()));
      // Over a ball about o, the largest along the axis is reached where r follows the gradient.
      const Vec3 g = acc.gradient(axis);
      if (g.norm() > 1e-12) {
        EXPECT_NEAR(axis.dot(acc.at(0.7 * g.normalized())), acc.largestAlong(axis, 0.7), 1e-9 * (1.0 + fd.norm()));
      }
    }
    EXPECT_GT(largest, 0.1);  // not vacuous: the links do accelerate
  }
}

TEST(Kinematics, PlanarBaseJacobianMatchesFiniteDifferences) {
  RobotModel m = RobotModel::fromUrdfFile(sourcePath("resources/robots/regrasp_mobile_arm.urdf"), {});
  KinematicsData d(m), d2(m);
  const int tcp = m.linkIndex("tcp");
  std::mt19937_64 rng(13);
  for (int trial = 0; trial < 10; ++trial) {
    VectorX q = randomConfig(m, rng);
    forwardKinematics(m, Pose::Identity(), q, d);
    const auto J = linkJacobian(m, d, tcp);
    for (int v = 0; v < m.dof(); ++v) {
      VectorX qp = q, qm = q;
      qp[v] += 1e-6;
      qm[v] -= 1e-6;
      forwardKinematics(m, Pose::Identity(), qp, d2);
      const Pose tp = d2.linkPoses[tcp];
      forwardKinematics(m, Pose::Identity(), qm, d2);
      const Eigen::Matrix<double, 6, 1> fd = poseError(d2.linkPoses[tcp], tp) / 2e-6;
      const Eigen::Matrix<double, 6, 1> col = J.col(v);
      EXPECT_LT((fd - col).norm(), 1e-6) << "variable " << v;
    }
  }
}

TEST(Kinematics, InverseRoundTripFromRandomReachablePoses) {
  RobotModel m = arm();
  KinematicsData d(m);
  const int tcp = m.linkIndex("tcp");
  std::mt19937_64 rng(14);
  int solved = 0;
  double worst = 0;
  const int n = 1000;
  for (int i = 0; i < n; ++i) {
    const VectorX truth = randomConfig(m, rng);
    forwardKinematics(m, Pose::Identity(), truth, d);
    IkRequest r;
    r.link = tcp;
    r.target = d.linkPoses[tcp];
    r.tolerance = 1e-9;
    r.restarts = 60;  // stretched-arm poses (elbow near 0) are near-singular and need more
    const IkResult res = solveIk(m, Pose::Identity(), r, randomConfig(m, rng), d, rng);
    if (!res.ok()) continue;
    ++solved;
    forwardKinematics(m, Pose::Identity(), res.solutions[0], d);
    const double residual = poseError(d.linkPoses[tcp], r.target).norm();
    worst = std::max(worst, residual);
    EXPECT_TRUE(m.withinBounds(res.solutions[0]));
  }
  std::printf("[ IK ] %d / %d random reachable poses solved (%.1f %%), worst residual %.2e\n", solved, n,
              100.0 * solved / n, worst);
  EXPECT_GE(solved, 995);
  EXPECT_LT(worst, 1e-6);
}

TEST(Kinematics, InverseFindsSeveralBranches) {
  RobotModel m = arm();
  KinematicsData d(m);
  const int tcp = m.linkIndex("tcp");
  std::mt19937_64 rng(15);
  VectorX q(6);
  q << 0.3, -1.2, 1.4, -1.8, -1.5, 0.4;
  forwardKinematics(m, Pose::Identity(), q, d);
  IkRequest r;
  r.link = tcp;
  r.target = d.linkPoses[tcp];
  r.maxSolutions = 8;
  r.restarts = 200;
  const IkResult res = solveIk(m, Pose::Identity(), r, q, d, rng);
  EXPECT_GE(res.solutions.size(), 4u);  // a UR5 pose away from singularities has up to 8
  for (std::size_t i = 0; i < res.solutions.size(); ++i)
    for (std::size_t j = i + 1; j < res.solutions.size(); ++j)
      EXPECT_GT(m.distance(res.solutions[i], res.solutions[j]), r.distinctThreshold);
}

TEST(Kinematics, InverseOnASubsetKeepsTheOthersFixed) {
  RobotModel m = RobotModel::fromUrdfFile(sourcePath("resources/robots/regrasp_mobile_arm.urdf"), {});
  KinematicsData d(m);
  const int tcp = m.linkIndex("tcp");
  std::mt19937_64 rng(16);
  VectorX q(9);
  q << 0.5, -0.3, 0.7, 0.2, -1.0, 1.2, -1.5, -1.4, 0.3;
  forwardKinematics(m, Pose::Identity(), q, d);
  IkRequest r;
  r.link = tcp;
  r.target = d.linkPoses[tcp];
  r.variables = {3, 4, 5, 6, 7, 8};
  VectorX seed = q;
  for (int v : r.variables) seed[v] += 0.3;
  const IkResult res = solveIk(m, Pose::Identity(), r, seed, d, rng);
  ASSERT_TRUE(res.ok());
  EXPECT_EQ(res.solutions[0].head<3>(), q.head<3>());
}

TEST(Kinematics, ForwardMatchesAngleAxisOnAnyJointAxis) {
  // Axes along +-x, +-y, -z take forwardKinematics' two-column rotation; a skewed axis takes the
  // general one. Both must agree with the plain product of origins and AngleAxis rotations.
  const std::vector<Vec3> axes{Vec3(1, 0, 0), Vec3(0, -1, 0), Vec3(0, 0, -1), Vec3(0.6, 0, 0.8), Vec3(-1, 0, 0), Vec3(0, 1, 0)};
  std::string urdf = "<robot name='axes'><link name='l0'/>";
  for (std::size_t i = 0; i < axes.size(); ++i) {
    char joint[400];
    std::snprintf(joint, sizeof(joint),
                  "<link name='l%zu'/><joint name='j%zu' type='revolute'><parent link='l%zu'/><child link='l%zu'/>"
                  "<origin xyz='0.1 %g 0.2' rpy='0.3 -0.2 %g'/><axis xyz='%g %g %g'/>"
                  "<limit lower='-3' upper='3' effort='1' velocity='1'/></joint>",
                  i + 1, i, i, i + 1, 0.05 * double(i), 0.1 * double(i), axes[i].x(), axes[i].y(), axes[i].z());
    urdf += joint;
  }
  urdf += "</robot>";
  const RobotModel m = RobotModel::fromUrdfString(urdf, "axes.urdf", {});
  ASSERT_EQ(m.dof(), 6);
  KinematicsData d(m);
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 50; ++trial) {
    const VectorX q = randomConfig(m, rng);
    forwardKinematics(m, Pose::Identity(), q, d);
    Pose t = Pose::Identity();
    for (std::size_t i = 0; i < axes.size(); ++i) {
      const Joint& j = m.joints()[static_cast<std::size_t>(m.links()[i + 1].parentJoint)];
      Pose r = Pose::Identity();
      r.linear() = Eigen::AngleAxisd(q[j.firstVariable], j.axis).toRotationMatrix();
      t = t * j.origin * r;
      EXPECT_LT((d.linkPoses[i + 1].matrix() - t.matrix()).cwiseAbs().maxCoeff(), 1e-12) << "link " << i + 1;
    }
  }
}

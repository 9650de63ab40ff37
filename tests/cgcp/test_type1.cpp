// The Type1 local planner inside CG∩CP (paper §5.1): continuity, closure and collision-freeness
// of its paths (re-checked 10x finer), determinism, and the failures it must report.
#include <gtest/gtest.h>

#include <random>

#include "cgcp_test_scenes.h"
#include "regrasp/cgcp/sampler.h"
#include "regrasp/cgcp/type1.h"
#include "regrasp/collision.h"

namespace regrasp::test {
namespace {

class Type1OnRobot : public testing::TestWithParam<CgcpTestScene> {
protected:
  void SetUp() override {
    if (auto why = missingSharedRobot(GetParam()); !why.empty()) GTEST_SKIP() << why;
    scene = loadCgcpTestScene(GetParam());
    world = std::make_unique<CollisionWorld>(scene);
  }
  /// Pairs (a, b): a sampled, b on a's branch with parameters moved by up to `d` (m, rad).
  std::vector<std::pair<CgcpConfig, CgcpConfig>> nearbyPairs(std::size_t n, double d, std::uint64_t seed) {
    CollisionContext ctx(*world);
    ClosedChainSampler sampler(*world, scene->planner);
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<std::pair<CgcpConfig, CgcpConfig>> out;
    for (int draw = 0; draw < 5000 && out.size() < n; ++draw) {
      for (const CgcpConfig& a : sampler.sample(ctx, rng)) {
        VectorX qg = a.qGrasp, qp = a.qPlace;
        for (Eigen::Index k = 0; k < qg.size(); ++k) qg[k] += d * u(rng);
        for (Eigen::Index k = 0; k < qp.size(); ++k) qp[k] += d * u(rng);
        qg = scene->grasps[a.grasp].chain.clamp(qg);
        qp = scene->placements[a.placement].chain.clamp(qp);
        auto b = sampler.closeNear(a.grasp, qg, a.placement, qp, a.q, ctx);
        if (!b) continue;
        // Move the active joints as well, then close again from there.
        VectorX seed = b->q;
        for (int v : scene->activeVariables) seed[v] += 0.5 * d * u(rng);
        scene->robot.enforceBounds(seed);
        if (auto moved = sampler.closeNear(a.grasp, qg, a.placement, qp, seed, ctx)) b = moved;
        if (out.size() < n) out.emplace_back(a, *b);
      }
    }
    return out;
  }
  std::shared_ptr<const Scene> scene;
  std::unique_ptr<CollisionWorld> world;
};

TEST_P(Type1OnRobot, PathsAreContinuousClosedAndCollisionFreeAtTenfoldResolution) {
  const PlannerSettings& settings = scene->planner;
  CollisionContext ctx(*world);
  Type1LocalPlanner type1(*world, settings);
  const auto pairs = nearbyPairs(25, 0.1, 31);
  ASSERT_GE(pairs.size(), 20u);
  CollisionContext fresh(*world);
  KinematicsData kin(scene->robot);
  Type1LocalPlanner fine(*world, settings);  // only its interpolate() is used
  int connected = 0;
  for (const auto& [a, b] : pairs) {
    std::vector<CgcpConfig> path;
    if (!type1.connect(a, b, ctx, &path)) {
      EXPECT_TRUE(path.empty());
      continue;
    }
    ++connected;
    ASSERT_GE(path.size(), 2u);
    EXPECT_EQ(path.front().q, a.q);
    EXPECT_EQ(path.back().q, b.q);
    for (std::size_t k = 0; k + 1 < path.size(); ++k) {
      const CgcpConfig& s0 = path[k];
      const CgcpConfig& s1 = path[k + 1];
      EXPECT_EQ(s1.grasp, a.grasp);
      EXPECT_EQ(s1.placement, a.placement);
      EXPECT_LT(cgcpResidual(*scene, s1, kin), 1e-6);
      const VectorX dq = scene->robot.difference(s0.q, s1.q);
      EXPECT_LE(dq.cwiseAbs().maxCoeff(), settings.maxJointStep);
      EXPECT_LE(type1.metric().displacementBound(s0.q, s1.q, true), settings.stepSize * (1 + 1e-9));
      // Ten sub-steps between consecutive states, passive joints continued by IK: each is
      // collision-free and the sub-path ends on the next state (same branch, no jump).
      VectorX seed = s0.q;
      for (int sub = 1; sub <= 10; ++sub) {
        CgcpConfig mid;
        ASSERT_TRUE(fine.interpolate(s0, s1, sub / 10.0, seed, mid));
        EXPECT_TRUE(fresh.valid(mid.q, graspedState(*scene, mid))) << fresh.lastCollision();
        EXPECT_LE(scene->robot.difference(seed, mid.q).cwiseAbs().maxCoeff(), settings.maxJointStep);
        seed = mid.q;
      }
      EXPECT_LT(scene->robot.distance(seed, s1.q), 1e-4);
    }
  }
  RecordProperty("connected", connected);
  EXPECT_GE(connected, static_cast<int>(pairs.size()) / 2);
  EXPECT_EQ(type1.pathsTested(), pairs.size());
}

TEST_P(Type1OnRobot, SamePairSamePath) {
  CollisionContext ctx(*world);
  Type1LocalPlanner first(*world, scene->planner), second(*world, scene->planner);
  for (const auto& [a, b] : nearbyPairs(10, 0.2, 41)) {
    std::vector<CgcpConfig> p1, p2, p3;
    const bool c1 = first.connect(a, b, ctx, &p1);
    const bool c2 = first.connect(a, b, ctx, &p2);
    const bool c3 = second.connect(a, b, ctx, &p3);
    EXPECT_EQ(c1, c2);
    EXPECT_EQ(c1, c3);
    ASSERT_EQ(p1.size(), p2.size());
    ASSERT_EQ(p1.size(), p3.size());
    for (std::size_t k = 0; k < p1.size(); ++k) {
      EXPECT_EQ(p1[k].q, p2[k].q);
      EXPECT_EQ(p1[k].q, p3[k].q);
    }
  }
}

TEST_P(Type1OnRobot, TwoBranchesOfOneClosureDoNotConnect) {
  CollisionContext ctx(*world);
  PlannerSettings settings = scene->planner;
  settings.ikRestarts = 100;
  ClosedChainSampler sampler(*world, settings);
  Type1LocalPlanner type1(*world, settings);
  std::mt19937_64 rng(53);
  int tested = 0;
  for (int draw = 0; draw < 3000 && tested < 5; ++draw) {
    const auto branches = sampler.sample(ctx, rng);
    if (branches.size() < 2) continue;
    ++tested;
    EXPECT_FALSE(type1.connect(branches[0], branches[1], ctx));
    EXPECT_NE(type1.lastOutcome(), Type1Outcome::Collision);  // fails before any collision check
  }
  EXPECT_EQ(tested, 5);
}

INSTANTIATE_TEST_SUITE_P(Robots, Type1OnRobot, testing::ValuesIn(cgcpTestScenes()), sceneName);

class Type1OnArm : public testing::Test {
protected:
  std::shared_ptr<const Scene> scene = loadCgcpTestScene(cgcpTestScenes()[0]);
  CollisionWorld world{scene};
};

TEST_F(Type1OnArm, PushingTheBarThroughTheWallIsACollision) {
  CollisionContext ctx(world);
  ClosedChainSampler sampler(world, scene->planner);
  Type1LocalPlanner type1(world, scene->planner);
  // The bar lies across the x axis in front of the wall (x = 0.45), then behind it.
  const VectorX qGrasp = VectorX::Zero(1);
  const VectorX before = (VectorX(3) << 0.32, 0.0, kPi / 2).finished();
  const VectorX after = (VectorX(3) << 0.60, 0.0, kPi / 2).finished();
  std::mt19937_64 rng(3);
  const auto starts = sampler.close(0, qGrasp, 0, before, ctx, rng);
  ASSERT_FALSE(starts.empty());
  int checked = 0;
  for (const CgcpConfig& a : starts) {
    CgcpConfig b = a;
    b.qPlace = after;
    // b's robot configuration: a's branch continued without collision checks.
    std::vector<CgcpConfig> states;
    if (type1.trace(a, b, states) != Type1Outcome::EndMismatch) continue;
    b.q = states.back().q;
    ASSERT_EQ(type1.trace(a, b, states), Type1Outcome::Connected);
    ++checked;
    EXPECT_FALSE(type1.connect(a, b, ctx));
    EXPECT_EQ(type1.lastOutcome(), Type1Outcome::Collision);
    EXPECT_NE(ctx.lastCollision().find("wall"), std::string::npos) << ctx.lastCollision();
  }
  EXPECT_GE(checked, 1);
}

TEST_F(Type1OnArm, ConfigurationsOfDifferentPairsAreRejected) {
  const auto mobile = loadCgcpTestScene(cgcpTestScenes()[1]);  // two placement domains
  const CollisionWorld mw(mobile);
  CollisionContext ctx(mw);
  Type1LocalPlanner type1(mw, mobile->planner);
  CgcpConfig a, b;
  a.grasp = b.grasp = 0;
  a.placement = 0;
  b.placement = 1;
  a.qGrasp = b.qGrasp = VectorX::Zero(1);
  a.qPlace = b.qPlace = VectorX::Zero(3);
  a.q = b.q = cgcpReferenceConfiguration(*mobile);
  EXPECT_THROW(type1.connect(a, b, ctx), std::invalid_argument);
  std::vector<CgcpConfig> states;
  EXPECT_EQ(type1.trace(a, b, states), Type1Outcome::WrongPair);
}

// Regression (issue 3, MobM): the planar base was interpolated in a straight line in the
// world, so between two closures of one (i, j) the shoulder cut across (or left) the annulus
// from which the arm reaches the moving tool target and the IK continuation failed. The base
// now follows the target: the shoulder's distance from it stays between its two end values.
TEST(Type1OnMobileBase, TheShoulderKeepsItsDistanceFromTheMovingTarget) {
  const auto scene = loadCgcpTestScene(cgcpTestScenes()[1]);
  const CollisionWorld world(scene);
  CollisionContext ctx(world);
  ClosedChainSampler sampler(world, scene->planner);
  Type1LocalPlanner type1(world, scene->planner);
  KinematicsData kin(scene->robot);
  const RobotModel& model = scene->robot;
  const auto shoulderRho = [&](const CgcpConfig& c) {
    forwardKinematics(model, scene->robotBase, c.q, kin);
    const PassiveReach& reach = sampler.reach();
    return PassiveReach::cylindrical(reach.axis(model, kin), cgcpToolTarget(*scene, c).translation()).x();
  };
  const auto atBound = [&](const VectorX& q) {
    for (int v : scene->activeVariables) {
      const Variable& var = model.variables()[static_cast<std::size_t>(v)];
      if (!var.continuous && (q[v] <= var.lower + 1e-12 || q[v] >= var.upper - 1e-12)) return true;
    }
    return false;
  };
  std::mt19937_64 rng(61);
  std::vector<CgcpConfig> previous;  // the last closure of each pair seen, by pair index
  const int pairs = static_cast<int>(scene->grasps.size() * scene->placements.size());
  previous.resize(static_cast<std::size_t>(pairs));
  int tested = 0, states = 0;
  for (int draw = 0; draw < 4000 && tested < 40; ++draw) {
    for (const CgcpConfig& b : sampler.sample(ctx, rng)) {
      if (tested == 40) break;  // a draw can close several branches
      CgcpConfig& a = previous[static_cast<std::size_t>(b.grasp * scene->placements.size() + b.placement)];
      if (a.grasp < 0) {
        a = b;
        continue;
      }
      ++tested;
      const double ra = shoulderRho(a), rb = shoulderRho(b);
      for (int k = 0; k <= 10; ++k) {
        CgcpConfig c;
        type1.interpolate(a, b, k / 10.0, a.q, c);  // IK success does not matter: the base is set first
        if (k == 0 || k == 10) {
          const VectorX& end = k == 0 ? a.q : b.q;
          for (int v : scene->activeVariables) EXPECT_NEAR(model.difference(end, c.q)[v], 0.0, 1e-9) << "t = " << k / 10.0;
          continue;
        }
        if (atBound(c.q)) continue;  // clamped to the base's box
        ++states;
        const double rho = shoulderRho(c);
        EXPECT_GE(rho, std::min(ra, rb) - 1e-9) << "t = " << k / 10.0;
        EXPECT_LE(rho, std::max(ra, rb) + 1e-9) << "t = " << k / 10.0;
      }
      a = b;
    }
  }
  EXPECT_EQ(tested, 40);
  EXPECT_GE(states, 100);
}

TEST(Type1LocalPlanner, RejectsNonPositiveSteps) {
  const auto scene = loadCgcpTestScene(cgcpTestScenes()[0]);
  const CollisionWorld world(scene);
  PlannerSettings s = scene->planner;
  s.stepSize = 0.0;
  EXPECT_THROW(Type1LocalPlanner(world, s), std::invalid_argument);
}

}  // namespace
}  // namespace regrasp::test

// Closed-chain sampling in CG∩CP (paper §4.2, §5.3.1): closure, collision-freeness, the RLG-style
// draw of the active joints, IK branches and continuation.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "cgcp_test_scenes.h"
#include "regrasp/cgcp/sampler.h"
#include "regrasp/collision.h"

namespace regrasp::test {
namespace {

class SamplerOnRobot : public testing::TestWithParam<CgcpTestScene> {
protected:
  void SetUp() override {
    if (auto why = missingSharedRobot(GetParam()); !why.empty()) GTEST_SKIP() << why;
    scene = loadCgcpTestScene(GetParam());
    world = std::make_unique<CollisionWorld>(scene);
  }
  std::vector<CgcpConfig> draw(ClosedChainSampler& sampler, CollisionContext& ctx, std::mt19937_64& rng,
                               std::size_t wanted, int maxDraws) {
    std::vector<CgcpConfig> out;
    for (int d = 0; d < maxDraws && out.size() < wanted; ++d)
      for (auto& c : sampler.sample(ctx, rng)) out.push_back(std::move(c));
    return out;
  }
  std::shared_ptr<const Scene> scene;
  std::unique_ptr<CollisionWorld> world;
};

TEST_P(SamplerOnRobot, HundredConfigurationsAreClosedAndCollisionFree) {
  CollisionContext ctx(*world);
  ClosedChainSampler sampler(*world, scene->planner);
  EXPECT_EQ(sampler.activeSampling(), GetParam().strategy);
  EXPECT_EQ(static_cast<int>(scene->activeVariables.size()), GetParam().activeVariables);
  std::mt19937_64 rng(11);
  const std::vector<CgcpConfig> configs = draw(sampler, ctx, rng, 100, 3000);
  ASSERT_GE(configs.size(), 100u) << "draws " << sampler.counters().draws;

  // Re-check with buffers and a context the sampler never touched.
  CollisionContext fresh(*world);
  KinematicsData kin(scene->robot);
  const VectorX reference = cgcpReferenceConfiguration(*scene);
  const std::vector<int> chain = scene->robot.chainVariables(scene->endEffector);
  for (const CgcpConfig& c : configs) {
    EXPECT_LT(cgcpResidual(*scene, c, kin), 1e-6);
    EXPECT_TRUE(fresh.valid(c.q, graspedState(*scene, c))) << fresh.lastCollision();
    EXPECT_TRUE(scene->robot.withinBounds(c.q));
    EXPECT_TRUE(scene->grasps[c.grasp].chain.contains(c.qGrasp));
    EXPECT_TRUE(scene->placements[c.placement].chain.contains(c.qPlace));
    // The object is where the placement says, seen from the grasp too.
    const Pose viaRobot = kin.linkPoses[scene->endEffector] * scene->tool * graspedState(*scene, c).pose;
    EXPECT_LT(poseError(viaRobot, cgcpObjectPose(*scene, c)).norm(), 1e-6);
    for (int v = 0; v < scene->robot.dof(); ++v)
      if (std::find(chain.begin(), chain.end(), v) == chain.end()) {
        EXPECT_EQ(c.q[v], reference[v]);
      }
  }
}

TEST_P(SamplerOnRobot, SameSeedSameSamples) {
  CollisionContext ctx(*world);
  ClosedChainSampler a(*world, scene->planner), b(*world, scene->planner);
  std::mt19937_64 ra(5), rb(5);
  for (int d = 0; d < 15; ++d) {
    const auto sa = a.sample(ctx, ra);
    const auto sb = b.sample(ctx, rb);
    ASSERT_EQ(sa.size(), sb.size());
    for (std::size_t k = 0; k < sa.size(); ++k) {
      EXPECT_EQ(sa[k].q, sb[k].q);
      EXPECT_EQ(sa[k].qGrasp, sb[k].qGrasp);
      EXPECT_EQ(sa[k].qPlace, sb[k].qPlace);
    }
  }
}

TEST_P(SamplerOnRobot, ReachTableHoldsTheToolPositionsOfRandomConfigurations) {
  const PassiveReach reach(*scene);
  KinematicsData kin(scene->robot);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int inside = 0;
  const int n = 2000;
  VectorX q = cgcpReferenceConfiguration(*scene);
  for (int s = 0; s < n; ++s) {
    for (int v : scene->robot.chainVariables(scene->endEffector)) {
      const Variable& var = scene->robot.variables()[v];
      q[v] = var.lower + unit(rng) * (var.upper - var.lower);
    }
    forwardKinematics(scene->robot, scene->robotBase, q, kin);
    const Vec3 tool = (kin.linkPoses[scene->endEffector] * scene->tool).translation();
    const PassiveReach::Axis axis = reach.axis(scene->robot, kin);
    inside += reach.contains(axis, tool) ? 1 : 0;
    // A point beyond the arm's extent along the axis is never reachable.
    EXPECT_FALSE(reach.contains(axis, axis.origin + 1.5 * reach.extent() * axis.direction));
  }
  EXPECT_GE(inside, n * 995 / 1000);
  EXPECT_LT(reach.filledFraction(), 0.95);  // the table is a real restriction, not everything
}

TEST_P(SamplerOnRobot, CloseNearFromASampleStaysOnItsBranch) {
  CollisionContext ctx(*world);
  ClosedChainSampler sampler(*world, scene->planner);
  std::mt19937_64 rng(17);
  const std::vector<CgcpConfig> configs = draw(sampler, ctx, rng, 20, 2000);
  ASSERT_GE(configs.size(), 20u);
  KinematicsData kin(scene->robot);
  int continued = 0;
  for (const CgcpConfig& c : configs) {
    // The same parameters give back the seed itself.
    auto same = sampler.closeNear(c.grasp, c.qGrasp, c.placement, c.qPlace, c.q, ctx);
    ASSERT_TRUE(same.has_value());
    EXPECT_LT(scene->robot.distance(same->q, c.q), 1e-6);
    // Parameters moved by 5 mm / 0.01 rad: a nearby configuration on the same branch.
    VectorX qp = c.qPlace;
    for (Eigen::Index k = 0; k < qp.size(); ++k) qp[k] += (k == 2 ? 0.01 : 0.005);
    qp = scene->placements[c.placement].chain.clamp(qp);
    if (auto next = sampler.closeNear(c.grasp, c.qGrasp, c.placement, qp, c.q, ctx)) {
      ++continued;
      EXPECT_LT(cgcpResidual(*scene, *next, kin), 1e-6);
      EXPECT_LT(scene->robot.distance(next->q, c.q), 0.3);
      for (int v : scene->activeVariables) EXPECT_EQ(next->q[v], c.q[v]);
    }
  }
  EXPECT_GE(continued, 15);
}

INSTANTIATE_TEST_SUITE_P(Robots, SamplerOnRobot, testing::ValuesIn(cgcpTestScenes()), sceneName);

TEST(ClosedChainSampler, RlgBaseDrawsCloseTheLoopFarMoreOftenThanUniformBaseDraws) {
  const auto scene = loadCgcpTestScene(cgcpTestScenes()[1]);
  const CollisionWorld world(scene);
  ClosedChainSampler sampler(world, scene->planner);
  ASSERT_EQ(sampler.activeSampling(), ActiveSampling::PlanarBase);
  KinematicsData kin(scene->robot);
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int rlg = 0, uniform = 0;
  const int n = 150;
  for (int s = 0; s < n; ++s) {
    CgcpConfig c;
    c.grasp = 0;
    c.placement = s % 2;
    const auto& gc = scene->grasps[0].chain;
    const auto& pc = scene->placements[c.placement].chain;
    c.qGrasp = gc.lower() + (gc.upper() - gc.lower()).cwiseProduct(VectorX::Constant(gc.dimension(), unit(rng)));
    c.qPlace = pc.lower() + (pc.upper() - pc.lower()).cwiseProduct(VectorX::Constant(pc.dimension(), unit(rng)));
    const Pose target = cgcpToolTarget(*scene, c);
    IkRequest r;
    r.link = scene->endEffector;
    r.tip = scene->tool;
    r.target = target;
    r.variables = scene->passiveVariables;
    r.restarts = 8;
    VectorX q = cgcpReferenceConfiguration(*scene);
    if (sampler.sampleActive(target, q, rng) && solveIk(scene->robot, scene->robotBase, r, q, kin, rng).ok()) ++rlg;
    VectorX u = cgcpReferenceConfiguration(*scene);
    for (int v : scene->activeVariables) {
      const Variable& var = scene->robot.variables()[v];
      u[v] = var.lower + unit(rng) * (var.upper - var.lower);
    }
    if (solveIk(scene->robot, scene->robotBase, r, u, kin, rng).ok()) ++uniform;
  }
  RecordProperty("rlg_closed", rlg);
  RecordProperty("uniform_closed", uniform);
  EXPECT_GE(rlg, n / 2);
  EXPECT_GT(rlg, 3 * uniform);
}

TEST(ClosedChainSampler, RealUr5YieldsSeveralDistinctIkBranches) {
  const std::string dir = std::string(REGRASP_SHARED_ROBOTS) + "/ur5";
  if (!directoryExists(dir)) GTEST_SKIP() << "real robot models not found at " << dir;
  SceneLoadOptions options;
  options.loadVisualMeshes = false;
  options.packagePath.push_back("example-robot-data=" + dir);
  const auto scene = loadScene(TEST_DATA_DIR "/cgcp/ur5_bar.yaml", options);
  const CollisionWorld world(scene);
  CollisionContext ctx(world);
  PlannerSettings settings = scene->planner;
  settings.ikRestarts = 200;  // enough restarts to meet every branch
  ClosedChainSampler sampler(world, settings);
  std::mt19937_64 rng(2);
  // The bar on the floor in front of the arm, grasped at its middle.
  const VectorX qGrasp = VectorX::Zero(1);
  const VectorX qPlace = (VectorX(3) << 0.35, 0.25, 0.3).finished();
  const std::vector<CgcpConfig> branches = sampler.close(0, qGrasp, 0, qPlace, ctx, rng);
  RecordProperty("branches", static_cast<int>(branches.size()));
  // Joint limits of ±pi leave one representative of each of the 8 analytic UR5 branches; the
  // sampler returns each one that does not collide (elbow-down ones hit the floor here).
  EXPECT_EQ(sampler.counters().ikSolutions, 8u);
  EXPECT_EQ(branches.size() + sampler.counters().colliding, 8u);
  EXPECT_GE(branches.size(), 2u);
  for (std::size_t i = 0; i < branches.size(); ++i)
    for (std::size_t j = i + 1; j < branches.size(); ++j)
      EXPECT_GT(scene->robot.distance(branches[i].q, branches[j].q), 0.1);
}

// The closed form (UrArmIk) and Levenberg-Marquardt with many restarts find the same branches: on
// the bundled arm (fixed base) and the mobile arm (base drawn first, then held).
TEST(ClosedChainSampler, TheClosedFormFindsTheBranchesTheNumericalIkFinds) {
  for (const int which : {0, 1}) {
    const auto scene = loadCgcpTestScene(cgcpTestScenes()[static_cast<std::size_t>(which)]);
    const CollisionWorld world(scene);
    CollisionContext ctx(world);
    PlannerSettings closedForm = scene->planner, numerical = scene->planner;
    closedForm.analyticIk = true;
    numerical.analyticIk = false;
    closedForm.ikBranches = numerical.ikBranches = 8;
    closedForm.ikRestarts = numerical.ikRestarts = 300;  // enough to meet every branch
    ASSERT_TRUE(passiveArmIk(*scene, closedForm)) << scene->name;
    ASSERT_FALSE(passiveArmIk(*scene, numerical));
    KinematicsData kin(scene->robot);
    std::mt19937_64 draw(41);
    int compared = 0;
    for (int trial = 0; trial < 40; ++trial) {
      ClosedChainSampler a(world, closedForm), b(world, numerical);
      const std::uint64_t seed = draw();
      std::mt19937_64 ra(seed), rb(seed);  // the same parameter and base draws in both
      const std::vector<CgcpConfig> exact = a.sample(ctx, ra), found = b.sample(ctx, rb);
      for (const CgcpConfig& c : exact) EXPECT_LT(cgcpResidual(*scene, c, kin), 1e-9) << scene->name;
      for (const CgcpConfig& f : found) {
        ++compared;
        double nearest = 1e9;
        for (const CgcpConfig& e : exact)
          if (e.grasp == f.grasp && e.placement == f.placement && e.qGrasp == f.qGrasp && e.qPlace == f.qPlace)
            nearest = std::min(nearest, scene->robot.distance(e.q, f.q));
        EXPECT_LT(nearest, 1e-6) << scene->name << ", trial " << trial << ": a numerical branch the closed form missed";
      }
    }
    EXPECT_GT(compared, 20) << scene->name;
  }
}

TEST(ClosedChainSampler, RejectsMalformedRequests) {
  const auto scene = loadCgcpTestScene(cgcpTestScenes()[0]);
  const CollisionWorld world(scene);
  CollisionContext ctx(world);
  ClosedChainSampler sampler(world, scene->planner);
  std::mt19937_64 rng(1);
  EXPECT_THROW(sampler.sampleFor(1, 0, ctx, rng), std::invalid_argument);
  EXPECT_THROW(sampler.sampleFor(0, -1, ctx, rng), std::invalid_argument);
  EXPECT_THROW(sampler.close(0, VectorX::Zero(2), 0, VectorX::Zero(3), ctx, rng), std::invalid_argument);
  EXPECT_THROW(sampler.closeNear(0, VectorX::Zero(1), 0, VectorX::Zero(3), VectorX::Zero(2), ctx),
               std::invalid_argument);
}

}  // namespace
}  // namespace regrasp::test

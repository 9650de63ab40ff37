// Visibility-PRM in CG∩CP (paper §5.1; Siméon, Laumond & Nissoux 2000): the visibility rule,
// components, stopping, determinism.
#include <gtest/gtest.h>

#include <map>
#include <set>

#include "cgcp_test_scenes.h"
#include "regrasp/cgcp/visibility_prm.h"

namespace regrasp::test {
namespace {

class VisibilityPrmOnArm : public testing::Test {
protected:
  VisibilityPrmOnArm() {
    settings.ntry = 8;
    settings.seed = 4;
  }
  std::shared_ptr<const Scene> scene = loadCgcpTestScene(cgcpTestScenes()[0]);
  CollisionWorld world{scene};
  PlannerSettings settings = scene->planner;
};

TEST_F(VisibilityPrmOnArm, GuardsNeverSeeEachOtherAndConnectorsJoinWhatTheySee) {
  CgcpVisibilityPrm prm(world, settings);
  ASSERT_EQ(prm.run(StopCondition().withTimeout(120)), CgcpExploreStatus::Covered);
  const auto& nodes = prm.nodes();
  ASSERT_GE(prm.guardCount(), 2);
  // A fresh, deterministic local planner replays the visibility tests made at insertion time.
  CollisionContext ctx(world);
  Type1LocalPlanner type1(world, settings);
  for (std::size_t newer = 0; newer < nodes.size(); ++newer) {
    if (nodes[newer].kind != CgcpNode::Kind::Guard) continue;
    for (std::size_t older = 0; older < newer; ++older) {
      if (nodes[older].kind != CgcpNode::Kind::Guard) continue;
      const CgcpConfig& a = nodes[older].config;
      const CgcpConfig& b = nodes[newer].config;
      if (a.grasp != b.grasp || a.placement != b.placement) continue;
      EXPECT_FALSE(type1.connect(a, b, ctx)) << "guard " << newer << " is visible from guard " << older;
    }
  }
  std::map<int, std::vector<int>> edgesOf;
  for (const CgcpEdge& e : prm.edges()) {
    EXPECT_EQ(nodes[e.a].kind, CgcpNode::Kind::Guard);
    EXPECT_EQ(nodes[e.b].kind, CgcpNode::Kind::Connector);
    EXPECT_TRUE(type1.connect(nodes[e.a].config, nodes[e.b].config, ctx));
    EXPECT_EQ(prm.componentOf(e.a), prm.componentOf(e.b));
    edgesOf[e.b].push_back(e.a);
  }
  for (std::size_t n = 0; n < nodes.size(); ++n) {
    if (nodes[n].kind != CgcpNode::Kind::Connector) continue;
    EXPECT_GE(edgesOf[int(n)].size(), 2u);
  }
}

TEST_F(VisibilityPrmOnArm, ComponentsPartitionTheNodes) {
  CgcpVisibilityPrm prm(world, settings);
  prm.run(StopCondition().withTimeout(120));
  const auto comps = prm.components();
  ASSERT_FALSE(comps.empty());
  int nodes = 0, guards = 0;
  std::set<int> ids;
  for (std::size_t k = 0; k < comps.size(); ++k) {
    const CgcpComponent& c = comps[k];
    nodes += c.nodes;
    guards += c.guards;
    EXPECT_EQ(c.nodes, c.guards + c.connectors);
    EXPECT_EQ(c.connectors == 0, c.guards == 1);  // guards join only through connectors
    EXPECT_TRUE(ids.insert(c.id).second);
    EXPECT_EQ(prm.componentOf(c.id), c.id);
    ASSERT_EQ(c.pairs.size(), 1u);  // Type1 edges never leave one (grasp, placement) pair
    if (k > 0) {
      EXPECT_GE(comps[k - 1].nodes, c.nodes);
    }
  }
  EXPECT_EQ(nodes, static_cast<int>(prm.nodes().size()));
  EXPECT_EQ(guards, prm.guardCount());
  for (std::size_t n = 0; n < prm.nodes().size(); ++n) EXPECT_TRUE(ids.count(prm.componentOf(int(n))));
}

TEST_F(VisibilityPrmOnArm, StopsAfterNtryConsecutiveDiscards) {
  CgcpVisibilityPrm prm(world, settings);
  EXPECT_EQ(prm.run(StopCondition().withTimeout(120)), CgcpExploreStatus::Covered);
  // Every IK branch of the last draw is tested, so the streak may pass ntry within that draw.
  EXPECT_GE(prm.consecutiveDiscards(), settings.ntry);
  EXPECT_DOUBLE_EQ(prm.coverage(), 1.0 - 1.0 / prm.consecutiveDiscards());
  const CgcpExploreStats st = prm.stats();
  EXPECT_GE(st.candidates, static_cast<std::uint64_t>(prm.nodes().size() + settings.ntry));
  EXPECT_EQ(st.localPaths, prm.localPlanner().pathsTested());
  EXPECT_GT(st.collisionChecks, 0u);
}

TEST_F(VisibilityPrmOnArm, SameSeedSameRoadmapOtherSeedAnother) {
  CgcpVisibilityPrm a(world, settings), b(world, settings);
  a.run(StopCondition().withTimeout(120));
  b.run(StopCondition().withTimeout(120));
  ASSERT_EQ(a.nodes().size(), b.nodes().size());
  for (std::size_t n = 0; n < a.nodes().size(); ++n) {
    EXPECT_EQ(a.nodes()[n].config.q, b.nodes()[n].config.q);
    EXPECT_EQ(a.nodes()[n].config.qPlace, b.nodes()[n].config.qPlace);
    EXPECT_EQ(a.nodes()[n].kind, b.nodes()[n].kind);
  }
  ASSERT_EQ(a.edges().size(), b.edges().size());
  for (std::size_t e = 0; e < a.edges().size(); ++e) {
    EXPECT_EQ(a.edges()[e].a, b.edges()[e].a);
    EXPECT_EQ(a.edges()[e].b, b.edges()[e].b);
  }
  EXPECT_EQ(a.stats().localPaths, b.stats().localPaths);
  EXPECT_EQ(a.stats().collisionChecks, b.stats().collisionChecks);

  PlannerSettings other = settings;
  other.seed = settings.seed + 1;
  CgcpVisibilityPrm c(world, other);
  c.run(StopCondition().withTimeout(120));
  ASSERT_FALSE(c.nodes().empty());
  EXPECT_NE(c.nodes()[0].config.qPlace, a.nodes()[0].config.qPlace);
}

TEST_F(VisibilityPrmOnArm, ExpandStepsOneDrawAtATime) {
  CgcpVisibilityPrm prm(world, settings);
  std::size_t nodes = 0;
  for (int step = 0; step < 10; ++step) {
    const CgcpExpansion e = prm.expand();
    EXPECT_EQ(e.candidates, e.guards + e.connectors + e.discarded);
    EXPECT_EQ(e.added.size(), static_cast<std::size_t>(e.guards + e.connectors));
    nodes += e.added.size();
    EXPECT_EQ(prm.nodes().size(), nodes);
  }
  EXPECT_EQ(prm.stats().draws, 10u);
  EXPECT_GT(nodes, 0u);
  EXPECT_EQ(prm.nodes()[0].kind, CgcpNode::Kind::Guard);  // the first candidate sees nothing
}

TEST_F(VisibilityPrmOnArm, StopConditionEndsTheRun) {
  CgcpVisibilityPrm prm(world, settings);
  StopCondition stop;
  stop.terminate();
  EXPECT_EQ(prm.run(stop), CgcpExploreStatus::Stopped);
  EXPECT_EQ(prm.stats().draws, 0u);
  int draws = 0;
  const auto three = StopCondition::predicate([&] { return draws++ >= 3; });
  EXPECT_EQ(prm.run(three), CgcpExploreStatus::Stopped);
  EXPECT_EQ(prm.stats().draws, 3u);
}

TEST(CgcpVisibilityPrm, UnreachableDomainsExhaustTheSampler) {
  // The bar's placements lie beyond the arm's reach: no draw ever closes the chain.
  const auto scene = loadScene(TEST_DATA_DIR "/cgcp/arm_out_of_reach.yaml");
  const CollisionWorld world(scene);
  CgcpVisibilityPrm prm(world, scene->planner);
  EXPECT_EQ(prm.run(StopCondition().withTimeout(120)), CgcpExploreStatus::Exhausted);
  EXPECT_TRUE(prm.nodes().empty());
  EXPECT_EQ(prm.sampler().counters().accepted, 0u);
  EXPECT_EQ(prm.sampler().counters().unreachable, prm.stats().draws);  // no IK was even tried
}

}  // namespace
}  // namespace regrasp::test

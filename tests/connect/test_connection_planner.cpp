// The labelled-roadmap connection planner (paper §5.2, Figure 8) on the planar door scene and
// on the bundled Cage scene.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>

#include "connect_fixtures.h"
#include "regrasp/connect/connection_planner.h"
#include "regrasp/connect/query_sampler.h"
#include "regrasp/connect/validity.h"
#include "regrasp/kinematics.h"

namespace regrasp {
namespace {

using testing::PlanarDoor;
using testing::xy;

struct PlannerDoor : PlanarDoor {
  void SetUp() override {
    PlanarDoor::SetUp();
    planner = std::make_unique<ConnectionPlanner>(*world, scene->planner, 11);
    planner->buildStaticRoadmap(*ctx, StopCondition());
  }
  static ConnectionQuery query(const VectorX& a, const VectorX& b, const ObjectState& object, int rrtIterations = 0) {
    ConnectionQuery q;
    q.from = a;
    q.to = b;
    q.object = object;
    q.rrtIterations = rrtIterations;
    return q;
  }
  ConnectionResult plan(const VectorX& a, const VectorX& b, const ObjectState& object, double budget = 30.0,
                        int iterations = 5000) {
    ConnectionQuery q = query(a, b, object, iterations);
    q.budgetSeconds = budget;
    return planner->plan(q, *ctx, StopCondition());
  }
  /// The query's result and the RRT-Connect calls it made.
  std::pair<ConnectionResult, std::uint64_t> planCounted(const ConnectionQuery& q) {
    const std::uint64_t before = planner->stats().rrtCalls;
    ConnectionResult r = planner->plan(q, *ctx, StopCondition());
    return {std::move(r), planner->stats().rrtCalls - before};
  }
  /// Through the door closed by the box in its middle, which leaves two gaps exactly as wide as
  /// the disc: nothing passes, and every crossing is a repair that fails. The query's limits as
  /// `option` sets them; the result and the RRT-Connect calls.
  std::pair<ConnectionResult, std::uint64_t> throughClosedDoor(const std::function<void(ConnectionQuery&)>& option) {
    ConnectionQuery q = query(xy(2, 5), xy(8, 5), boxAt(5.0, 5.0), 300);
    option(q);
    return planCounted(q);
  }
  /// The box in the door leaves a channel that only a repair finds: solved with the query's
  /// limits as `option` sets them.
  void expectChannelRepaired(const std::function<void(ConnectionQuery&)>& option) {
    ConnectionQuery q = query(xy(2, 5), xy(8, 5), boxAt(5.0, 4.85));
    option(q);
    const ConnectionResult r = planner->plan(q, *ctx, StopCondition());
    ASSERT_EQ(r.status, ConnectionStatus::Solved);
    EXPECT_GE(r.repairs, 1);
    EXPECT_TRUE(valid(r, q.object));
  }
  ::testing::AssertionResult valid(const ConnectionResult& r, const ObjectState& object) {
    std::string why;
    if (pathValid(*ctx, planner->motionMetric(), r.path, object, kValidationResolution * scene->planner.stepSize, &why))
      return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << why;
  }
  std::unique_ptr<ConnectionPlanner> planner;
};

TEST_F(PlannerDoor, StaticRoadmapIsValidForTheRobotAlone) {
  const StaticRoadmap& rm = planner->roadmap();
  ASSERT_EQ(rm.nodeCount(), scene->planner.staticRoadmapNodes);
  EXPECT_GT(rm.edgeCount(), rm.nodeCount());
  EXPECT_EQ(planner->roadmapInfo().nodes, rm.nodeCount());
  EXPECT_FALSE(planner->roadmapInfo().fromCache);
  SegmentCheck check;
  check.step = scene->planner.stepSize;
  check.scope = CheckScope::RobotOnly;
  check.checkEnds = true;
  for (int e = 0; e < rm.edgeCount(); ++e)
    ASSERT_TRUE(segmentValid(*ctx, planner->motionMetric(), rm.node(rm.edge(e).a), rm.node(rm.edge(e).b),
                             ObjectState::absent(), check))
        << "edge " << e;
  // The closed room's nodes cannot be linked to the rest.
  int inRoom = -1, outside = -1;
  for (int i = 0; i < rm.nodeCount(); ++i) {
    const VectorX& q = rm.node(i);
    const bool room = q[0] > 7.5 && q[0] < 9.5 && q[1] > 7.5 && q[1] < 9.5;
    (room ? inRoom : outside) = i;
  }
  ASSERT_GE(inRoom, 0);
  ASSERT_GE(outside, 0);
  EXPECT_NE(rm.component(inRoom), rm.component(outside));
}

TEST_F(PlannerDoor, SweptBoxesHoldEveryCheckedState) {
  // The culling of resting-object checks is sound only if each edge's boxes contain the link
  // boxes at every state a validator visits.
  const StaticRoadmap& rm = planner->roadmap();
  ASSERT_EQ(rm.bodies(), static_cast<int>(world->linkBodies.size()));
  KinematicsData kin(scene->robot);
  std::vector<Eigen::AlignedBox3d> boxes;
  for (int e = 0; e < rm.edgeCount(); e += 7) {
    const VectorX &a = rm.node(rm.edge(e).a), &b = rm.node(rm.edge(e).b);
    const int n = planner->motionMetric().steps(a, b, scene->planner.stepSize, false);
    for (int i = 0; i <= n; ++i) {
      forwardKinematics(scene->robot, scene->robotBase, scene->robot.interpolate(a, b, double(i) / n), kin);
      boxes.clear();
      linkBodyBoxes(*world, kin, boxes);
      for (int k = 0; k < rm.bodies(); ++k) ASSERT_TRUE(rm.edgeSweep(e)[k].contains(boxes[k])) << "edge " << e << " state " << i;
    }
  }
}

TEST_F(PlannerDoor, RestingObjectFarAwayIsLabelledWithoutChecks) {
  // Through the door with the box in the far corner: roadmap edges are settled by their swept
  // boxes; only the query's own links to the roadmap need collision checks.
  const ObjectState box = boxAt(0.5, 9.5);
  const ConnectionResult r = plan(xy(2, 2), xy(8, 2), box);
  ASSERT_TRUE(r.solved());
  EXPECT_TRUE(valid(r, box));
  EXPECT_GT(r.path.size(), 3u);  // the wall is in the way: it went through the roadmap
  EXPECT_GT(r.edgesCulled, 0);
}

TEST_F(PlannerDoor, FreeQueryNeedsNoRepair) {
  const ObjectState box = boxAt(1.0, 1.0);  // out of the way
  const ConnectionResult r = plan(xy(2, 5), xy(8, 4), box);
  ASSERT_EQ(r.status, ConnectionStatus::Solved);
  EXPECT_EQ(r.repairs, 0);
  EXPECT_FALSE(r.fallback);
  EXPECT_EQ(r.path.front(), xy(2, 5));
  EXPECT_EQ(r.path.back(), xy(8, 4));
  EXPECT_TRUE(valid(r, box));
  EXPECT_EQ(planner->stats().dynamicUpdates, 0u);
}

TEST_F(PlannerDoor, RepairsTheStretchTheBoxBlocks) {
  // The box fills the door but for a channel no roadmap edge fits in: the labelled roadmap
  // path must cross the door on a blocked edge, which RRT-Connect repairs locally.
  const ObjectState box = boxAt(5.0, 4.85);
  const ConnectionResult r = plan(xy(2, 5), xy(8, 5), box);
  ASSERT_EQ(r.status, ConnectionStatus::Solved);
  EXPECT_GE(r.repairs, 1);
  EXPECT_GE(r.blockedEdges, 1);
  EXPECT_FALSE(r.fallback);
  EXPECT_TRUE(valid(r, box));
  EXPECT_EQ(planner->stats().dynamicUpdates, 1u);
  EXPECT_GE(planner->stats().rrtCalls, 1u);
  // Labelling is lazy: far fewer edges checked than the roadmap has.
  EXPECT_LT(r.edgesLabelled, planner->roadmap().edgeCount() / 2);
}

TEST_F(PlannerDoor, TransferCarriesTheBoxThroughTheDoor) {
  const ObjectState held = boxHeld();
  ASSERT_TRUE(ctx->valid(xy(2, 5), held)) << ctx->lastCollision();
  const ConnectionResult r = plan(xy(2, 5), xy(8, 4), held);
  ASSERT_EQ(r.status, ConnectionStatus::Solved);
  EXPECT_TRUE(valid(r, held));
  for (const VectorX& q : r.path) EXPECT_TRUE(ctx->valid(q, held));
}

TEST_F(PlannerDoor, ImpossibleQueryFailsClearly) {
  // The goal is inside the closed room: no roadmap path, the RRT-Connect fallback runs out of
  // iterations.
  const ConnectionResult r = plan(xy(2, 5), xy(8.5, 8.5), ObjectState::absent(), 60.0, 500);
  EXPECT_EQ(r.status, ConnectionStatus::NoPath);
  EXPECT_TRUE(r.fallback);
  EXPECT_TRUE(r.path.empty());
  // With unbounded iterations the budget ends it.
  const ConnectionResult t = plan(xy(2, 5), xy(8.5, 8.5), ObjectState::absent(), 0.2, 100000000);
  EXPECT_EQ(t.status, ConnectionStatus::Timeout);
}

TEST_F(PlannerDoor, GivesUpOnATrappedStart) {
  // The disc starts in the corner of the wall and the edge of the map (y = 0), under the box,
  // whose bottom face is half a millimetre above the disc: the only free ways out run west
  // along that edge, within a milliradian of it, so RRT-Connect's tree at the start never grows,
  // and each route the search tries next needs one more repair from it.
  const ObjectState box = boxAt(4.15, 0.4005);
  const VectorX slot = xy(4.39, 0.0002);
  ASSERT_TRUE(ctx->valid(slot, box)) << ctx->lastCollision();
  auto fromSlot = [&](int trappedEndRepairs) {
    ConnectionQuery q = query(slot, xy(8, 2), box, 300);
    q.trappedEndRepairs = trappedEndRepairs;
    return planCounted(q);
  };
  const auto [limited, limitedCalls] = fromSlot(2);
  EXPECT_EQ(limited.status, ConnectionStatus::NoPath);
  EXPECT_TRUE(limited.fromTrapped);
  EXPECT_FALSE(limited.toTrapped);
  EXPECT_FALSE(limited.fallback);
  EXPECT_EQ(limitedCalls, 2u);
  // Without the limit the query routes round each unrepaired stretch until the roadmap has no
  // path left, then hands the whole query to RRT-Connect, trapped at the start as well.
  const auto [unlimited, unlimitedCalls] = fromSlot(0);
  EXPECT_EQ(unlimited.status, ConnectionStatus::NoPath);
  EXPECT_TRUE(unlimited.fallback);
  EXPECT_GT(unlimitedCalls, limitedCalls);
  EXPECT_GT(unlimited.checks, limited.checks);
  // A query whose ends are free is not cut short.
  expectChannelRepaired([](ConnectionQuery& q) { q.trappedEndRepairs = 1; });
}

TEST_F(PlannerDoor, DoesNotRepairAgainNextToAStretchItFailedToRepair) {
  // Each route the search finds crosses the closed door on blocked edges; once RRT-Connect has
  // failed to repair one crossing, the crossings whose ends lie near that one's are presumed to
  // fail alike.
  const auto [every, everyCalls] = throughClosedDoor([](ConnectionQuery& q) { q.failedStretchRadius = 0.0; });
  const auto [skipping, skippingCalls] = throughClosedDoor([](ConnectionQuery& q) { q.failedStretchRadius = 1.0; });
  EXPECT_EQ(every.status, ConnectionStatus::NoPath);
  EXPECT_EQ(skipping.status, ConnectionStatus::NoPath);
  EXPECT_GE(everyCalls, 3u);
  EXPECT_LT(skippingCalls, everyCalls);
  EXPECT_LT(skipping.checks, every.checks);
  // Where a repair succeeds nothing is skipped.
  expectChannelRepaired([](ConnectionQuery& q) { q.failedStretchRadius = 1.0; });
}

TEST_F(PlannerDoor, GivesUpAfterItsFailedRepairs) {
  const auto [once, onceCalls] = throughClosedDoor([](ConnectionQuery& q) { q.failedRepairs = 1; });
  EXPECT_EQ(once.status, ConnectionStatus::NoPath);
  EXPECT_FALSE(once.fallback);
  EXPECT_EQ(onceCalls, 1u);
  const auto [unlimited, unlimitedCalls] = throughClosedDoor([](ConnectionQuery& q) { q.failedRepairs = 0; });
  EXPECT_EQ(unlimited.status, ConnectionStatus::NoPath);
  EXPECT_GE(unlimitedCalls, 3u);
  EXPECT_GT(unlimited.checks, once.checks);
  // A repair that succeeds is not a failure.
  expectChannelRepaired([](ConnectionQuery& q) { q.failedRepairs = 1; });
}

TEST_F(PlannerDoor, RejectsInvalidEnds) {
  const ObjectState box = boxAt(3.0, 3.0);
  EXPECT_EQ(plan(xy(3, 3), xy(8, 5), box).status, ConnectionStatus::InvalidStart);   // inside the box
  EXPECT_EQ(plan(xy(2, 5), xy(5, 2), box).status, ConnectionStatus::InvalidGoal);    // inside the wall
  EXPECT_THROW(plan(VectorX::Zero(3), xy(8, 5), box), std::invalid_argument);
}

TEST_F(PlannerDoor, ExternalStopAborts) {
  ConnectionQuery q;
  q.from = xy(2, 5);
  q.to = xy(8.5, 8.5);
  q.rrtIterations = 100000000;
  StopCondition stop;
  stop.terminate();
  EXPECT_EQ(planner->plan(q, *ctx, stop).status, ConnectionStatus::Aborted);
}

TEST_F(PlannerDoor, SameSeedSamePaths) {
  ConnectionPlanner other(*world, scene->planner, 11);
  other.buildStaticRoadmap(*ctx, StopCondition());
  const ObjectState box = boxAt(5.0, 4.85);
  ConnectionQuery q;
  q.from = xy(2, 5);
  q.to = xy(8, 5);
  q.object = box;
  const ConnectionResult a = planner->plan(q, *ctx, StopCondition());
  const ConnectionResult b = other.plan(q, *ctx, StopCondition());
  ASSERT_TRUE(a.solved());
  ASSERT_EQ(a.path.size(), b.path.size());
  for (std::size_t i = 0; i < a.path.size(); ++i) EXPECT_EQ(a.path[i], b.path[i]);
}

TEST_F(PlannerDoor, ShortcutKeepsPathsValidAndNoLonger) {
  const ObjectState box = boxAt(5.0, 4.85);
  const ConnectionResult r = plan(xy(2, 5), xy(8, 5), box);
  ASSERT_TRUE(r.solved());
  std::mt19937_64 rng(3);
  const auto sv = fullStateValidity(*ctx, box);
  const auto ev = fullEdgeValidity(*ctx, planner->motionMetric(), box, scene->planner.stepSize);
  const std::vector<VectorX> s = shortcutPath(scene->robot, r.path, sv, ev, rng, StopCondition());
  EXPECT_LE(pathLength(scene->robot, s), pathLength(scene->robot, r.path) + 1e-12);
  EXPECT_EQ(s.front(), r.path.front());
  EXPECT_EQ(s.back(), r.path.back());
  std::string why;
  EXPECT_TRUE(pathValid(*ctx, planner->motionMetric(), s, box, scene->planner.stepSize, &why)) << why;
}

TEST_F(PlannerDoor, ShortcutStraightensAFreeDetour) {
  std::vector<VectorX> detour{xy(1, 1), xy(1, 4), xy(4, 4), xy(4, 1)};
  std::mt19937_64 rng(1);
  const auto sv = fullStateValidity(*ctx, ObjectState::absent());
  const auto ev = fullEdgeValidity(*ctx, planner->motionMetric(), ObjectState::absent(), 0.02);
  ShortcutOptions options;
  options.attempts = 200;
  const auto s = shortcutPath(scene->robot, detour, sv, ev, rng, StopCondition(), options);
  EXPECT_LT(pathLength(scene->robot, s), 0.5 * pathLength(scene->robot, detour));
}

TEST_F(PlannerDoor, CacheRoundTripAndKey) {
  const std::string file =
      (std::filesystem::temp_directory_path() / ("regrasp-roadmap-test-" + std::to_string(::getpid()) + ".bin")).string();
  std::filesystem::remove(file);
  ConnectionPlanner a(*world, scene->planner, 11);
  a.setCacheFile(file);
  a.buildStaticRoadmap(*ctx, StopCondition());
  EXPECT_FALSE(a.roadmapInfo().fromCache);
  ASSERT_TRUE(std::filesystem::exists(file)) << a.roadmapInfo().cacheError;
  ConnectionPlanner b(*world, scene->planner, 11);
  b.setCacheFile(file);
  b.buildStaticRoadmap(*ctx, StopCondition());
  EXPECT_TRUE(b.roadmapInfo().fromCache);
  EXPECT_EQ(b.roadmapInfo().checks, 0u);
  ASSERT_EQ(a.roadmap().nodeCount(), b.roadmap().nodeCount());
  ASSERT_EQ(a.roadmap().edgeCount(), b.roadmap().edgeCount());
  for (int i = 0; i < a.roadmap().nodeCount(); ++i) EXPECT_EQ(a.roadmap().node(i), b.roadmap().node(i));
  for (int e = 0; e < a.roadmap().edgeCount(); ++e) {
    EXPECT_EQ(a.roadmap().edge(e).a, b.roadmap().edge(e).a);
    EXPECT_EQ(a.roadmap().edge(e).b, b.roadmap().edge(e).b);
    EXPECT_EQ(a.roadmap().edge(e).transit, b.roadmap().edge(e).transit);
    EXPECT_EQ(a.roadmap().edge(e).carry, b.roadmap().edge(e).carry);
    for (int k = 0; k < a.roadmap().bodies(); ++k) EXPECT_TRUE(a.roadmap().edgeSweep(e)[k].isApprox(b.roadmap().edgeSweep(e)[k], 0.0));
  }
  // A different parameter or seed is a different key: the stale file is not used.
  PlannerSettings changed = scene->planner;
  changed.staticRoadmapNeighbors += 1;
  ConnectionPlanner c(*world, changed, 11);
  c.setCacheFile(file);
  c.buildStaticRoadmap(*ctx, StopCondition());
  EXPECT_FALSE(c.roadmapInfo().fromCache);
  ConnectionPlanner d(*world, scene->planner, 12);
  const JointMetric m = a.roadmap().metric();
  StaticRoadmapOptions o;
  o.nodes = scene->planner.staticRoadmapNodes;
  o.neighbours = scene->planner.staticRoadmapNeighbors;
  o.step = scene->planner.stepSize;
  EXPECT_NE(staticRoadmapKey(*scene, o, m, 11), staticRoadmapKey(*scene, o, m, 12));
  std::filesystem::remove(file);
}

TEST_F(PlannerDoor, ComponentConnectionJoinsTheSidesOfTheDoorOnly) {
  // Too few nodes and neighbours for the k-nearest rule to link the two sides through the door;
  // RRT-Connect between components does, through the door, and cannot enter the closed room.
  StaticRoadmapOptions o;
  o.nodes = 40;
  o.neighbours = 2;
  o.step = scene->planner.stepSize;
  const JointMetric& metric = planner->roadmap().metric();
  auto largest = [](const StaticRoadmap& rm) {
    std::map<int, int> size;
    for (int i = 0; i < rm.nodeCount(); ++i) ++size[rm.component(i)];
    int best = -1;
    for (const auto& [c, n] : size)
      if (best < 0 || n > size[best]) best = c;
    return best;
  };
  std::mt19937_64 rng0(5);
  const StaticRoadmap plain = buildStaticRoadmap(*ctx, planner->motionMetric(), metric, o, rng0, StopCondition());
  ASSERT_GE(plain.componentCount(), 4) << "the test needs a roadmap split by the k-nearest rule";
  o.connectIterations = 5000;
  std::mt19937_64 rng(5);
  const StaticRoadmap rm = buildStaticRoadmap(*ctx, planner->motionMetric(), metric, o, rng, StopCondition());
  EXPECT_GT(rm.nodeCount(), plain.nodeCount());  // the RRT paths' states
  EXPECT_LT(rm.componentCount(), plain.componentCount());
  // Every component of two nodes or more outside the room is the largest one now.
  std::map<int, int> size;
  for (int i = 0; i < rm.nodeCount(); ++i) ++size[rm.component(i)];
  const int main = largest(rm);
  for (int i = 0; i < rm.nodeCount(); ++i) {
    const VectorX& q = rm.node(i);
    const bool room = q[0] > 7.5 && q[0] < 9.5 && q[1] > 7.5 && q[1] < 9.5;
    if (room) {
      EXPECT_NE(rm.component(i), main) << "node " << i << " in the closed room";
    } else if (size[rm.component(i)] >= 2) {
      EXPECT_EQ(rm.component(i), main) << "node " << i;
    }
  }
  bool west = false, east = false;  // the main component spans the wall
  for (int i = 0; i < rm.nodeCount(); ++i) {
    if (rm.component(i) != main) continue;
    west = west || rm.node(i)[0] < 4.5;
    east = east || rm.node(i)[0] > 5.5;
  }
  EXPECT_TRUE(west && east);
  SegmentCheck check;
  check.step = scene->planner.stepSize;
  check.scope = CheckScope::RobotOnly;
  check.checkEnds = true;
  for (int e = plain.edgeCount(); e < rm.edgeCount(); ++e)
    ASSERT_TRUE(segmentValid(*ctx, planner->motionMetric(), rm.node(rm.edge(e).a), rm.node(rm.edge(e).b),
                             ObjectState::absent(), check))
        << "edge " << e;
}

TEST_F(PlannerDoor, LazyRoadmapSettlesEachEdgeAsTheEagerBuildChecksIt) {
  // Same nodes (same draws); a lazy edge settles valid exactly when the eager build kept it, with
  // the same swept boxes, and the lazy build checks the nodes alone.
  StaticRoadmapOptions o;
  o.nodes = scene->planner.staticRoadmapNodes;
  o.neighbours = scene->planner.staticRoadmapNeighbors;
  o.step = scene->planner.stepSize;
  const JointMetric& metric = planner->roadmap().metric();
  std::mt19937_64 rngEager(9), rngLazy(9);
  std::uint64_t checks0 = ctx->counters.checks;
  const StaticRoadmap eager = buildStaticRoadmap(*ctx, planner->motionMetric(), metric, o, rngEager, StopCondition());
  const std::uint64_t eagerChecks = ctx->counters.checks - checks0;
  o.lazy = true;
  checks0 = ctx->counters.checks;
  StaticRoadmap lazy = buildStaticRoadmap(*ctx, planner->motionMetric(), metric, o, rngLazy, StopCondition());
  const std::uint64_t lazyChecks = ctx->counters.checks - checks0;
  ASSERT_EQ(lazy.nodeCount(), eager.nodeCount());
  for (int i = 0; i < eager.nodeCount(); ++i) ASSERT_EQ(lazy.node(i), eager.node(i));
  EXPECT_LT(lazyChecks, eagerChecks / 4);
  EXPECT_GE(lazyChecks, static_cast<std::uint64_t>(lazy.nodeCount()));  // one check per node at least
  int invalid = 0;
  for (int e = 0; e < lazy.edgeCount(); ++e) {
    const StaticRoadmap::Edge edge = lazy.edge(e);
    ASSERT_EQ(edge.transit, StaticRoadmap::Label::Unknown) << "edge " << e;
    const int kept = eager.findEdge(edge.a, edge.b);
    const bool valid = settleTransit(lazy, e, *ctx, planner->motionMetric(), o.step);
    ASSERT_EQ(valid, kept >= 0) << "edge " << edge.a << "-" << edge.b;
    EXPECT_EQ(lazy.edge(e).transit, valid ? StaticRoadmap::Label::Valid : StaticRoadmap::Label::Invalid);
    if (!valid) {
      ++invalid;
      continue;
    }
    for (int k = 0; k < lazy.bodies(); ++k)
      ASSERT_TRUE(lazy.edgeSweep(e)[k].isApprox(eager.edgeSweep(kept)[k], 0.0)) << "edge " << e << " body " << k;
  }
  EXPECT_EQ(lazy.edgeCount() - invalid, eager.edgeCount());
  EXPECT_GT(invalid, 0) << "the walls refute no edge: the test shows nothing";
  // Settled once: asking again checks nothing.
  checks0 = ctx->counters.checks;
  for (int e = 0; e < lazy.edgeCount(); ++e) settleTransit(lazy, e, *ctx, planner->motionMetric(), o.step);
  EXPECT_EQ(ctx->counters.checks, checks0);
}

TEST_F(PlannerDoor, LazyRoadmapQueriesCheckTheEdgesTheyUse) {
  PlannerSettings settings = scene->planner;
  settings.staticRoadmapLazy = true;
  ConnectionPlanner lazy(*world, settings, 11);
  lazy.buildStaticRoadmap(*ctx, StopCondition());
  EXPECT_LT(lazy.roadmapInfo().checks, planner->roadmapInfo().checks / 4);
  // Through the door, the box out of the way; then the robot alone, and a box in the door
  // (repaired): each answer valid, and the roadmap edges checked far fewer than it has.
  const std::vector<std::pair<VectorX, VectorX>> ends{{xy(2, 5), xy(8, 4)}, {xy(2, 2), xy(8, 2)}, {xy(2, 5), xy(8, 5)}};
  const std::vector<ObjectState> objects{boxAt(1.0, 1.0), ObjectState::absent(), boxAt(5.0, 4.85)};
  for (std::size_t i = 0; i < ends.size(); ++i) {
    ConnectionQuery q;
    q.from = ends[i].first;
    q.to = ends[i].second;
    q.object = objects[i];
    q.budgetSeconds = 30.0;
    q.rrtIterations = 5000;
    const ConnectionResult r = lazy.plan(q, *ctx, StopCondition());
    ASSERT_TRUE(r.solved()) << "query " << i;
    std::string why;
    EXPECT_TRUE(pathValid(*ctx, lazy.motionMetric(), r.path, q.object, kValidationResolution * settings.stepSize, &why))
        << "query " << i << ": " << why;
    EXPECT_GT(r.path.size(), 2u) << "query " << i << " did not go through the roadmap";
  }
  const ConnectionStats& cs = lazy.stats();
  EXPECT_GT(cs.lazyEdges, 0u);
  EXPECT_GT(cs.lazyEdgeChecks, 0u);
  int unknown = 0;
  for (int e = 0; e < lazy.roadmap().edgeCount(); ++e) unknown += lazy.roadmap().edge(e).transit == StaticRoadmap::Label::Unknown;
  EXPECT_EQ(static_cast<std::uint64_t>(lazy.roadmap().edgeCount() - unknown), cs.lazyEdges);
  EXPECT_LT(cs.lazyEdges, static_cast<std::uint64_t>(lazy.roadmap().edgeCount() / 4));
}

TEST(CacheFile, CorruptOrForeignFilesAreIgnored) {
  const auto scene = loadScene(testing::connectData("planar_door.yaml"));
  const JointMetric metric(scene->robot);
  const std::string file =
      (std::filesystem::temp_directory_path() / ("regrasp-roadmap-bad-" + std::to_string(::getpid()) + ".bin")).string();
  {
    std::FILE* f = std::fopen(file.c_str(), "wb");
    std::fputs("not a roadmap", f);
    std::fclose(f);
  }
  EXPECT_FALSE(StaticRoadmap::load(file, 1, metric, 0).has_value());
  StaticRoadmap rm(metric);
  rm.addNode(xy(1, 1));
  rm.addNode(xy(2, 2));
  rm.addEdge(0, 1, {}, StaticRoadmap::Label::Unknown);
  rm.save(file, 77);
  EXPECT_FALSE(StaticRoadmap::load(file, 78, metric, 0).has_value());
  auto back = StaticRoadmap::load(file, 77, metric, 0);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->edgeCount(), 1);
  EXPECT_EQ(back->edge(0).transit, StaticRoadmap::Label::Unknown);  // a lazy roadmap's edge stays unchecked
  EXPECT_EQ(back->componentCount(), 1);
  std::filesystem::remove(file);
}

// ---- Cage: real transit and transfer queries between CG∩CP configurations ----

struct Cage : ::testing::Test {
  void SetUp() override {
    const std::string path = testing::cageScene();
    if (path.empty()) GTEST_SKIP() << "scenes/cage/scene.yaml is not in the tree yet";
    scene = loadScene(path);
    world = std::make_unique<CollisionWorld>(scene);
    ctx = std::make_unique<CollisionContext>(*world);
    planner = std::make_unique<ConnectionPlanner>(*world, scene->planner, 5);
    planner->buildStaticRoadmap(*ctx, StopCondition());
  }
  void solveBatch(DrawnQuery::Kind kind) {
    ConnectionQuerySampler sampler(*world, scene->planner, kind == DrawnQuery::Kind::Transit ? 21 : 22);
    int drawn = 0, solved = 0;
    for (int i = 0; i < 6; ++i) {
      auto d = kind == DrawnQuery::Kind::Transit ? sampler.transit(*ctx) : sampler.transfer(*ctx);
      if (!d) continue;
      ++drawn;
      d->query.budgetSeconds = 60.0;
      const ConnectionResult r = planner->plan(d->query, *ctx, StopCondition());
      if (!r.solved()) continue;
      ++solved;
      std::string why;
      EXPECT_TRUE(pathValid(*ctx, planner->motionMetric(), r.path, d->query.object, kValidationResolution * scene->planner.stepSize, &why))
          << why;
      EXPECT_EQ(r.path.front(), d->query.from);
      EXPECT_EQ(r.path.back(), d->query.to);
    }
    ASSERT_GE(drawn, 4) << "could not draw CG∩CP query ends";
    EXPECT_EQ(solved, drawn);
  }
  std::shared_ptr<const Scene> scene;
  std::unique_ptr<CollisionWorld> world;
  std::unique_ptr<CollisionContext> ctx;
  std::unique_ptr<ConnectionPlanner> planner;
};

TEST_F(Cage, TransitQueriesSucceedAndValidate) { solveBatch(DrawnQuery::Kind::Transit); }

TEST_F(Cage, AQueryIsAnsweredAsOnAFreshPlanner) {
  // Each query resets only the labels the one before wrote (most touch a handful of the
  // roadmap's edges): answered in the opposite order by a second planner, transit queries (which
  // leave nothing in the roadmap, unlike a transfer's carry labels) give the same paths for the
  // same checks, the ones labelled on the roadmap too. Without escapes, so that the roadmap is
  // searched. An eager roadmap: a lazy one keeps the robot labels transit queries settle.
  PlannerSettings eager = scene->planner;
  eager.staticRoadmapLazy = false;
  ConnectionPlanner first(*world, eager, 5), other(*world, eager, 5);
  first.buildStaticRoadmap(*ctx, StopCondition());
  other.buildStaticRoadmap(*ctx, StopCondition());
  ConnectionQuerySampler sampler(*world, scene->planner, 31);
  std::vector<ConnectionQuery> queries;
  for (int i = 0; i < 80 && queries.size() < 24; ++i) {
    if (auto d = sampler.transit(*ctx)) {
      d->query.escapeDistance = 0.0;
      queries.push_back(d->query);
    }
  }
  ASSERT_GE(queries.size(), 16u);
  std::vector<ConnectionResult> forward, backward(queries.size());
  for (const ConnectionQuery& q : queries) forward.push_back(first.plan(q, *ctx, StopCondition()));
  for (std::size_t i = queries.size(); i-- > 0;) backward[i] = other.plan(queries[i], *ctx, StopCondition());
  int compared = 0, onRoadmap = 0;
  for (std::size_t i = 0; i < queries.size(); ++i) {
    const ConnectionResult &a = forward[i], &b = backward[i];
    ASSERT_TRUE(a.solved() && b.solved()) << "query " << i;
    for (const ConnectionResult* r : {&a, &b}) {
      std::string why;
      EXPECT_TRUE(pathValid(*ctx, planner->motionMetric(), r->path, queries[i].object,
                            kValidationResolution * scene->planner.stepSize, &why))
          << "query " << i << ": " << why;
    }
    if (a.repairs > 0 || b.repairs > 0 || a.fallback || b.fallback) continue;  // RRT draws differ by order
    ++compared;
    onRoadmap += a.searches > 0;
    EXPECT_EQ(a.path, b.path) << "query " << i;
    EXPECT_EQ(a.checks, b.checks) << "query " << i;
    EXPECT_EQ(a.edgesLabelled, b.edgesLabelled) << "query " << i;
  }
  EXPECT_GE(compared, 6);
  EXPECT_GE(onRoadmap, 2) << "queries answered through the roadmap, of " << compared;
}
TEST_F(Cage, TransferQueriesSucceedAndValidate) { solveBatch(DrawnQuery::Kind::Transfer); }

// MobM's robot reaches the far side of the dividing wall only through the tunnel under the X, and
// only with its arm stowed (robot.stow): half the static roadmap's nodes hold that posture, and a
// query tucks the arm where each end stands.
TEST(StowedTravel, TheArmTucksInPlaceAndTheStowedLayerCrossesTheTunnel) {
  const std::string path = std::string(REGRASP_SOURCE_DIR) + "/scenes/mobm/scene.yaml";
  auto scene = loadScene(path);
  ASSERT_FALSE(scene->stow.empty()) << path << " names no robot.stow";
  CollisionWorld world(scene);
  CollisionContext ctx(world);
  ConnectionPlanner planner(world, scene->planner, 3);
  planner.buildStaticRoadmap(ctx, StopCondition());
  const auto stowed = [&](VectorX q) {
    for (const auto& [v, x] : scene->stow) q[v] = x;
    return q;
  };
  const StaticRoadmap& roadmap = planner.roadmap();
  for (int i = 1; i < roadmap.nodeCount() && i < 300; i += 2)  // the sampled nodes; joining adds others
    EXPECT_EQ(roadmap.node(i), stowed(roadmap.node(i))) << "node " << i;
  EXPECT_NE(roadmap.node(0), stowed(roadmap.node(0)));

  // The arm reaching out on either side of the wall, where it does not fit the tunnel.
  VectorX from = scene->start.robot, to = scene->goal.robot;
  VectorX reach(6);
  reach << 0.0, -1.2, 1.0, -1.4, -1.5708, 0.0;
  from.tail(6) = reach;
  to.tail(6) = reach;
  ASSERT_TRUE(ctx.robotValid(from));
  ASSERT_TRUE(ctx.robotValid(to));
  ConnectionQuery q;
  q.from = from;
  q.to = to;
  q.object = ObjectState::absent();
  q.budgetSeconds = 60.0;
  const ConnectionResult r = planner.plan(q, ctx, StopCondition());
  ASSERT_TRUE(r.solved()) << toString(r.status);
  std::string why;
  EXPECT_TRUE(pathValid(ctx, planner.motionMetric(), r.path, q.object, kValidationResolution * scene->planner.stepSize, &why))
      << why;
  // The robot drives through the tunnel (y = 0) stowed, on the roadmap.
  int crossings = 0;
  for (std::size_t i = 1; i < r.path.size(); ++i)
    if (r.path[i - 1][1] * r.path[i][1] <= 0.0) {
      ++crossings;
      EXPECT_EQ(r.path[i - 1], stowed(r.path[i - 1])) << r.path[i - 1].transpose();
      EXPECT_EQ(r.path[i], stowed(r.path[i])) << r.path[i].transpose();
    }
  EXPECT_GE(crossings, 1);
  EXPECT_EQ(r.repairs, 0);
  // Without the posture the roadmap crosses only by the chain its component-joining RRT-Connect
  // laid, and the query repairs its way there.
  auto bare = std::make_shared<Scene>(*scene);
  bare->stow.clear();
  CollisionWorld bareWorld(bare);
  CollisionContext bareCtx(bareWorld);
  ConnectionPlanner barePlanner(bareWorld, bare->planner, 3);
  barePlanner.buildStaticRoadmap(bareCtx, StopCondition());
  const ConnectionResult r2 = barePlanner.plan(q, bareCtx, StopCondition());
  EXPECT_LT(r.checks, r2.checks) << toString(r2.status);
}

}  // namespace
}  // namespace regrasp

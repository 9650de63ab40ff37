#include <gtest/gtest.h>

#include <functional>
#include <random>

#include "regrasp/cgcp/sampler.h"
#include "regrasp/cgcp/type1.h"
#include "regrasp/manip/path_validator.h"
#include "regrasp/manip/planner.h"
#include "../test_support.h"

using namespace regrasp;
using namespace regrasp::test;

namespace {

std::shared_ptr<const Scene> scene(const std::string& name) { return loadScene(sourcePath("scenes/" + name + "/scene.yaml")); }

// Seed 1 of scene s (unless `change` sets another) with `change` applied to its settings, under a
// generous time limit: CI machines are slower than the figures in docs/benchmarks.md.
PlanResult solveSeed1(const std::shared_ptr<const Scene>& s, const std::function<void(PlannerSettings&)>& change = {}) {
  PlannerSettings p = s->planner;
  p.seed = 1;
  p.timeLimit = 300;
  if (change) change(p);
  ManipulationPlanner planner(s, p);
  return planner.solve(StopCondition());
}

PlanResult solveWall(double alpha, std::uint64_t seed) {
  auto s = scene("wall");
  PlannerSettings p = s->planner;
  p.alpha = alpha;
  p.seed = seed;
  p.timeLimit = 120;
  ManipulationPlanner planner(s, p);
  return planner.solve(StopCondition());
}

// A valid solution shared by the validator tests (solved once).
const PlanResult& wallSolution() {
  static const PlanResult r = solveWall(0.9, 1);
  return r;
}

}  // namespace

TEST(ManipulationGraph, ComponentsMergeAndRoutesFollowEdges) {
  ManipulationGraph g;
  for (int i = 0; i < 4; ++i) g.addNode(MgNode{});
  EXPECT_EQ(g.componentCount(), 4);
  MgEdge e;
  e.a = 2;
  e.b = 1;
  e.cost = 1.0;
  g.addEdge(e);
  e.a = 3;
  e.b = 2;
  g.addEdge(e);
  EXPECT_EQ(g.componentCount(), 2);
  EXPECT_EQ(g.component(3), 1);  // smallest id represents the component
  EXPECT_FALSE(g.connected(0, 3));
  auto route = g.shortestRoute({1}, {3});
  ASSERT_TRUE(route);
  ASSERT_EQ(route->edges.size(), 2u);
  EXPECT_FALSE(route->edges[0].second);  // edge 0 is 2 -> 1, walked 1 -> 2
  EXPECT_FALSE(g.shortestRoute({0}, {3}));
}

TEST(ManipulationGraph, RemovingAnEdgeSplitsItsComponentAndReroutes) {
  // 0 - 1 - 2 in a line, and 0 - 2 directly but dearer: dropping 0 - 1 keeps one component and
  // sends the route from 0 to 2 along the dear edge; dropping that one too splits 0 from 1 and 2.
  ManipulationGraph g;
  for (int i = 0; i < 3; ++i) g.addNode(MgNode{});
  auto edge = [&](int a, int b, double cost) {
    MgEdge e;
    e.a = a;
    e.b = b;
    e.cost = cost;
    return g.addEdge(e);
  };
  edge(0, 1, 1.0);
  edge(1, 2, 1.0);
  edge(0, 2, 5.0);
  ASSERT_EQ(g.componentCount(), 1);
  ASSERT_EQ(g.shortestRoute({0}, {2})->edges.size(), 2u);
  g.removeEdge(0);
  ASSERT_EQ(g.edges().size(), 2u);
  EXPECT_EQ(g.edges()[0].a, 1);  // the later edges moved down
  EXPECT_EQ(g.componentCount(), 1);
  auto route = g.shortestRoute({0}, {2});
  ASSERT_TRUE(route);
  ASSERT_EQ(route->edges.size(), 1u);
  EXPECT_EQ(route->edges[0].first, 1);  // 0 - 2, now edge 1
  g.removeEdge(1);
  EXPECT_EQ(g.componentCount(), 2);
  EXPECT_TRUE(g.connected(1, 2));
  EXPECT_FALSE(g.connected(0, 2));
  EXPECT_EQ(g.component(2), 1);  // the smallest id of its component
  EXPECT_FALSE(g.shortestRoute({0}, {2}));
  EXPECT_THROW(g.removeEdge(1), std::out_of_range);
}

TEST(ManipulationPlanner, SolvesTheWallSceneWithAValidPath) {
  const PlanResult& r = wallSolution();
  ASSERT_TRUE(r.solved) << r.status << ": " << r.reason;
  EXPECT_GE(r.path.segments.size(), 3u);  // transit, transfer, transit at least
  EXPECT_EQ(r.path.segments.front().kind, Segment::Kind::Transit);
  EXPECT_EQ(r.path.segments.back().kind, Segment::Kind::Transit);
  for (const char* key : {"total_time_s", "cgcp_time_s", "connection_time_s", "collision_checks", "local_cgcp_paths",
                          "transit_transfer_paths", "dynamic_updates", "manipulation_nodes", "manipulation_paths",
                          "regrasps", "segments", "path_length", "seed", "alpha"})
    EXPECT_TRUE(r.stats.contains(key)) << key;
  PathValidator v(scene("wall"));
  const ValidationReport report = v.validate(r);
  EXPECT_TRUE(report.valid) << report.first.describe();
  EXPECT_FALSE(report.stopped);
  // Stopped after 10 states: neither valid nor a violation of the path.
  std::uint64_t polls = 0;
  const ValidationReport cut = v.validate(r, StopCondition::predicate([&] { return ++polls > 10; }));
  EXPECT_TRUE(cut.stopped);
  EXPECT_FALSE(cut.valid);
  EXPECT_EQ(cut.statesChecked, 10u);
  EXPECT_LT(cut.statesChecked, report.statesChecked);
}

TEST(ManipulationPlanner, AlphaZeroStillSolves) {
  const PlanResult r = solveWall(0.0, 2);
  ASSERT_TRUE(r.solved) << r.status << ": " << r.reason;
  EXPECT_EQ(r.stats["alpha"].get<double>(), 0.0);
}

TEST(ManipulationPlanner, SameSeedSameResult) {
  const PlanResult a = solveWall(0.9, 3), b = solveWall(0.9, 3);
  auto s = scene("wall");
  nlohmann::json ja = toJson(*s, a), jb = toJson(*s, b);
  for (auto* j : {&ja, &jb})
    for (const char* t : {"total_time_s", "cgcp_time_s", "connection_time_s", "static_roadmap_time_s", "smoothing_time_s"})
      (*j)["stats"].erase(t);
  EXPECT_EQ(ja.dump(), jb.dump());
}

TEST(ManipulationPlanner, DichotomyTurnsASlideIntoTransitsAndTransfers) {
  // A hand-made Type1 path: the bar slides on the floor while sliding in the gripper, the hand
  // staying put (as through the Cage's passage).
  auto s = scene("cage");
  CollisionWorld world(s);
  CollisionContext ctx(world);
  ClosedChainSampler sampler(world, s->planner);
  std::mt19937_64 rng(4);
  VectorX qgA(1), qgB(1), qpA(3), qpB(3);
  qpA << 0.45, -0.02, kPi / 2;
  qgA << 0.02;
  qpB << 0.45, 0.06, kPi / 2;  // 8 cm further along +y
  qgB << -0.06;                // the same point of space on the bar
  auto as = sampler.close(0, qgA, 0, qpA, ctx, rng);
  ASSERT_FALSE(as.empty());
  auto b = sampler.closeNear(0, qgB, 0, qpB, as[0].q, ctx);
  ASSERT_TRUE(b);
  Type1LocalPlanner type1(world, s->planner);
  ASSERT_TRUE(type1.connect(as[0], *b, ctx)) << toString(type1.lastOutcome());

  ManipulationPlanner planner(s, s->planner);
  auto segs = planner.transformType1(as[0], *b);
  ASSERT_TRUE(segs);
  ASSERT_GE(segs->size(), 2u);
  // Alternating kinds; re-grasps through the passage.
  for (std::size_t k = 1; k < segs->size(); ++k) EXPECT_NE((*segs)[k].kind, (*segs)[k - 1].kind);
  // Valid as a manipulation path between the two ends.
  PlanResult r;
  r.solved = true;
  r.path.segments = *segs;
  r.start.robot = as[0].q;
  r.start.mode = segs->front().kind == Segment::Kind::Transfer ? ManipulationState::Mode::Grasped : ManipulationState::Mode::Placed;
  r.start.domain = 0;
  r.start.params = r.start.mode == ManipulationState::Mode::Grasped ? qgA : qpA;
  r.goal.robot = b->q;
  r.goal.mode = segs->back().kind == Segment::Kind::Transfer ? ManipulationState::Mode::Grasped : ManipulationState::Mode::Placed;
  r.goal.domain = 0;
  r.goal.params = r.goal.mode == ManipulationState::Mode::Grasped ? qgB : qpB;
  PathValidator v(s);
  const auto report = v.validate(r);
  EXPECT_TRUE(report.valid) << report.first.describe();
}

class ValidatorRejects : public ::testing::Test {
protected:
  void SetUp() override {
    ASSERT_TRUE(wallSolution().solved);
    result = wallSolution();
    s = scene("wall");
  }
  std::string verdict(const PlanResult& r) {
    PathValidator v(s);
    const auto report = v.validate(r);
    return report.valid ? "valid" : report.first.describe();
  }
  int transferIndex() const {
    for (std::size_t k = 0; k < result.path.segments.size(); ++k)
      if (result.path.segments[k].kind == Segment::Kind::Transfer) return static_cast<int>(k);
    return -1;
  }
  PlanResult result;
  std::shared_ptr<const Scene> s;
};

TEST_F(ValidatorRejects, AWaypointInCollision) {
  Segment& seg = result.path.segments.front();
  VectorX bad = seg.waypoints.front();
  bad[0] = 0.0;
  bad[1] = -2.8;  // upper arm reaching forward and down
  bad[2] = -1.5708;  // forearm pointing down from the elbow, into the floor
  seg.waypoints.insert(seg.waypoints.begin() + 1, bad);
  EXPECT_NE(verdict(result).find("collision"), std::string::npos) << verdict(result);
}

TEST_F(ValidatorRejects, AGraspChangeInsideATransfer) {
  const int k = transferIndex();
  ASSERT_GE(k, 0);
  Segment second = result.path.segments[k];
  Segment& first = result.path.segments[k];
  ASSERT_GE(first.waypoints.size(), 2u);
  // Split the transfer in two at its second waypoint with a different grasp for the second part.
  second.waypoints.erase(second.waypoints.begin());
  first.waypoints.resize(2);
  second.waypoints.insert(second.waypoints.begin(), first.waypoints.back());
  second.params[0] += 0.05;
  result.path.segments.insert(result.path.segments.begin() + k + 1, second);
  EXPECT_NE(verdict(result).find("grasp changed inside a transfer"), std::string::npos) << verdict(result);
}

TEST_F(ValidatorRejects, AnObjectMoveInsideATransit) {
  Segment& t = result.path.segments.front();
  ASSERT_EQ(t.kind, Segment::Kind::Transit);
  Segment second = t;
  second.waypoints.assign(t.waypoints.end() - 1, t.waypoints.end());
  second.waypoints.insert(second.waypoints.begin(), t.waypoints.back());
  second.params[1] += 0.1;  // the bar jumps 10 cm while nobody holds it
  result.path.segments.insert(result.path.segments.begin() + 1, second);
  EXPECT_NE(verdict(result).find("object moved"), std::string::npos) << verdict(result);
}

TEST_F(ValidatorRejects, ADiscontinuity) {
  const int k = transferIndex();
  result.path.segments[k].waypoints.front()[0] += 0.05;
  EXPECT_NE(verdict(result).find("discontinuity"), std::string::npos) << verdict(result);
}

TEST_F(ValidatorRejects, AJointLimitViolation) {
  Segment& seg = result.path.segments.back();
  VectorX q = seg.waypoints.front();
  q[2] = 0.5;  // the Cage and Wall scenes bound the elbow to [-pi, 0]
  seg.waypoints.insert(seg.waypoints.begin() + 1, q);
  EXPECT_NE(verdict(result).find("joint limits"), std::string::npos) << verdict(result);
}

TEST(ManipulationPlanner, InvalidStartIsReported) {
  std::string text = readFile(sourcePath("scenes/wall/scene.yaml"));
  text.replace(text.find("../../resources/"), 16, sourcePath("resources/"));
  const std::string from = "params: [0.55, 0.45, 0.6]";
  text.replace(text.find(from), from.size(), "params: [0.0, -0.42, 0.0]");  // through the wall
  auto s = loadScene(writeTemp("bad_start.yaml", text));
  ManipulationPlanner planner(s, s->planner);
  const PlanResult r = planner.solve(StopCondition());
  EXPECT_FALSE(r.solved);
  EXPECT_EQ(r.status, "invalid_start");
  EXPECT_NE(r.reason.find("long_wall"), std::string::npos) << r.reason;
}

TEST(ManipulationPlanner, ResultJsonRoundTrips) {
  const PlanResult& r = wallSolution();
  auto s = scene("wall");
  const std::string file = writeTemp("wall_result.json", toJson(*s, r).dump());
  const PlanResult back = readPlanResult(*s, file);
  ASSERT_EQ(back.path.segments.size(), r.path.segments.size());
  EXPECT_EQ(toJson(*s, back)["segments"], toJson(*s, r)["segments"]);
}

TEST(ManipulationPlanner, SolvesTheCageWithRegraspsThroughThePassage) {
  auto s = scene("cage");
  const PlanResult r = solveSeed1(s);
  ASSERT_TRUE(r.solved) << r.status << ": " << r.reason;
  PathValidator v(s);
  const auto report = v.validate(r);
  EXPECT_TRUE(report.valid) << report.first.describe();
  // Count the releases with the bar still under the cage's roof (|x - 0.45| < 0.06, y < 0.24):
  // each is a re-grasp through the passage.
  int inCage = 0;
  for (std::size_t k = 1; k < r.path.segments.size(); ++k) {  // segment 0 starts there: no release
    const Segment& seg = r.path.segments[k];
    if (seg.kind != Segment::Kind::Transit) continue;
    const Vec3 at = s->placements[seg.domain].objectPose(seg.params).translation();
    if (std::abs(at.x() - 0.45) < 0.06 && at.y() < 0.24 && at.y() > -0.25) ++inCage;
  }
  EXPECT_GE(r.path.regrasps(), 3);
  EXPECT_GE(inCage, 3) << "the bar was released inside the cage only " << inCage << " times";
  // Smoothing tried to remove re-grasps (connection queries) and shortcut the motions: its share
  // of the checks and the time is reported apart, part of the totals.
  const auto smoothing = r.stats.at("smoothing_checks").get<std::uint64_t>();
  EXPECT_GT(smoothing, 0u);
  EXPECT_LT(smoothing, r.stats.at("collision_checks").get<std::uint64_t>() -
                           r.stats.at("static_roadmap_checks").get<std::uint64_t>());
  EXPECT_GT(r.stats.at("smoothing_time_s").get<double>(), 0.0);
  EXPECT_LT(r.stats.at("smoothing_time_s").get<double>(), r.stats.at("total_time_s").get<double>());
}

TEST(ManipulationPlanner, LazyStaticRoadmapChecksTheEdgesItsQueriesUse) {
  // The Cage sets static_roadmap_lazy: true. The same seed with an eager roadmap checks all its
  // edges at build time, where the lazy one checks the nodes and then the few edges queries reach.
  auto s = scene("cage");
  ASSERT_TRUE(s->planner.staticRoadmapLazy);
  const PlanResult lazy = solveSeed1(s), eager = solveSeed1(s, [](PlannerSettings& p) { p.staticRoadmapLazy = false; });
  PathValidator v(s);
  for (const PlanResult* r : {&lazy, &eager}) {
    ASSERT_TRUE(r->solved) << r->status << ": " << r->reason;
    EXPECT_TRUE(v.validate(*r).valid);
  }
  auto stat = [](const PlanResult& r, const char* key) { return r.stats.at(key).get<std::uint64_t>(); };
  EXPECT_LT(stat(lazy, "static_roadmap_checks") * 10, stat(eager, "static_roadmap_checks"));
  EXPECT_GT(stat(lazy, "static_roadmap_lazy_edges"), 0u);
  EXPECT_GT(stat(lazy, "static_roadmap_lazy_checks"), 0u);
  EXPECT_EQ(stat(eager, "static_roadmap_lazy_edges"), 0u);
  EXPECT_LT(stat(lazy, "collision_checks"), stat(eager, "collision_checks"));
}

TEST(ManipulationPlanner, TrappedEndsAreNotTriedAgainWhileExpanding) {
  // The Cage sets trapped_end_failures 3: the same seeds without the limit plan every query the
  // expansion draws, however often its end has left RRT-Connect's tree at its root before. What
  // the limit saves is the long runs' repeated failures, so the checks are compared over four
  // seeds (one seed alone may go either way: seed 1 takes 29,911 with it and 22,030 without).
  auto s = scene("cage");
  ASSERT_EQ(s->planner.trappedEndFailures, 3);
  std::uint64_t limitedChecks = 0, unlimitedChecks = 0;
  const auto checks = [](const PlanResult& r) { return r.stats.at("collision_checks").get<std::uint64_t>(); };
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const PlanResult limited = solveSeed1(s, [&](PlannerSettings& p) { p.seed = seed; });
    const PlanResult unlimited = solveSeed1(s, [&](PlannerSettings& p) {
      p.seed = seed;
      p.trappedEndFailures = 0;
    });
    ASSERT_TRUE(limited.solved) << "seed " << seed << ": " << limited.reason;
    ASSERT_TRUE(unlimited.solved) << "seed " << seed << ": " << unlimited.reason;
    EXPECT_TRUE(PathValidator(s).validate(limited).valid) << "seed " << seed;
    EXPECT_EQ(unlimited.stats.at("skipped_queries").get<int>(), 0);
    EXPECT_GT(limited.stats.at("skipped_queries").get<int>(), 0) << "seed " << seed;
    limitedChecks += checks(limited);
    unlimitedChecks += checks(unlimited);
  }
  EXPECT_LT(limitedChecks, unlimitedChecks);
}

TEST(ManipulationPlanner, DropsARouteEdgeItCannotCertifyAndPlansOn) {
  // MobM, seed 67: an edge of the first route holds a motion that is not valid at the
  // validator's resolution and that certification cannot re-plan there. The planner drops that
  // edge and expands until another route connects start and goal (before, it returned
  // transform_failed with most of its time left). The seed is this planner's: a change to what
  // the expansion checks may certify its first route at once, and then another seed whose
  // regrasp bench row shows dropped_edges >= 1 replaces it here.
  auto s = scene("mobm");
  const PlanResult r = solveSeed1(s, [](PlannerSettings& p) { p.seed = 67; });
  ASSERT_TRUE(r.solved) << r.status << ": " << r.reason;
  EXPECT_GE(r.stats.at("dropped_edges").get<int>(), 1);
  EXPECT_TRUE(PathValidator(s).validate(r).valid);
}

TEST(ManipulationPlanner, AlphaZeroStillSolvesTheCageMoreSlowly) {
  // Without Type1 (CG∩CP) expansions every component is joined by transit/transfer tests
  // alone: the paper's Figure 10 says it still works, at a higher cost.
  auto s = scene("cage");
  auto solve = [&](double alpha, std::uint64_t seed) {
    PlannerSettings p = s->planner;
    p.seed = seed;
    p.alpha = alpha;
    p.timeLimit = 300;
    ManipulationPlanner planner(s, p);
    return planner.solve(StopCondition());
  };
  // Iterations count expansions, which the check budgets make machine-independent. One seed can
  // go either way (seed 1: 65 at alpha 0 against 70 at 0.9); over six the gap is wide (450
  // against 304 with the certificates' local model, 691 against 444 at 5b2ed0e, 681 against 489
  // at 2579aa2, 1,048 against 292 at d609381).
  int zeroIterations = 0, ninetyIterations = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const PlanResult zero = solve(0.0, seed), ninety = solve(0.9, seed);
    ASSERT_TRUE(zero.solved) << "seed " << seed << ": " << zero.status << ": " << zero.reason;
    ASSERT_TRUE(ninety.solved) << "seed " << seed << ": " << ninety.status << ": " << ninety.reason;
    EXPECT_TRUE(PathValidator(s).validate(zero).valid) << "seed " << seed;
    EXPECT_GE(zero.path.regrasps(), 3) << "seed " << seed;
    zeroIterations += zero.stats["iterations"].get<int>();
    ninetyIterations += ninety.stats["iterations"].get<int>();
  }
  EXPECT_GT(zeroIterations, ninetyIterations);
}

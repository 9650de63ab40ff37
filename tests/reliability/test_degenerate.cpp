// Infeasible and degenerate problems, from the command line: each must end with a specific
// status and a reason naming the stage and why (`regrasp plan` exits 1 and prints `reason:`),
// by itself, before its time limit; empty regions in a scene are bad input (exit 2).
#include <gtest/gtest.h>

#include <regex>

#include "regrasp/manip/manipulation_path.h"
#include "reliability_support.h"

using namespace regrasp;
using namespace regrasp::test;

namespace {

struct Plan {
  CliRun cli;
  nlohmann::json result;
};

Plan plan(const std::string& scene) {
  const std::string out = testDir() + "/result.json";
  Plan p;
  std::vector<std::string> args{"plan", dataPath("reliability/" + scene), "--quiet", "--out", out};
  // The scenes' 30 s limit is far above the planner's time on them in an optimised build; a
  // sanitizer build gets a proportionate one, so that "ended on its own" is tested there too.
  if (kSanitizerSlowdown > 1.0) args.insert(args.end(), {"--time-limit", std::to_string(30.0 * kSanitizerSlowdown)});
  p.cli = runRegrasp(args);
  if (exists(out)) p.result = nlohmann::json::parse(readFile(out));
  return p;
}

// Exit 1, NOT SOLVED (status), a `reason:` line, and the result file saying the same; the
// planner ended on its own (not on its time limit).
void expectFailure(const Plan& p, const std::string& status, const std::vector<std::string>& reasonWords) {
  EXPECT_EQ(p.cli.code, 1) << p.cli.out << p.cli.err;
  EXPECT_NE(p.cli.out.find("NOT SOLVED (" + status + ")"), std::string::npos) << p.cli.out;
  const auto at = p.cli.out.find("  reason: ");
  ASSERT_NE(at, std::string::npos) << p.cli.out;
  const std::string reason = p.cli.out.substr(at + 10, p.cli.out.find('\n', at) - at - 10);
  for (const auto& w : reasonWords) {
    // A word starting with `~` is a regular expression (counts depend on the planner's tuning).
    if (w[0] == '~')
      EXPECT_TRUE(std::regex_search(reason, std::regex(w.substr(1)))) << "/" << w.substr(1) << "/ not in: " << reason;
    else
      EXPECT_NE(reason.find(w), std::string::npos) << "'" << w << "' not in: " << reason;
  }
  ASSERT_TRUE(p.result.is_object()) << "no result file written";
  EXPECT_EQ(p.result["status"], status);
  EXPECT_EQ(p.result["reason"], reason);
  EXPECT_FALSE(p.result["solved"].get<bool>());
  EXPECT_TRUE(p.result["segments"].empty());
}

}  // namespace

TEST(Infeasible, RobotInCollisionAtStart) {
  const Plan p = plan("robot_in_collision.yaml");
  expectFailure(p, "invalid_start", {"start state in collision (link forearm_link vs obstacle floor)"});
}

TEST(Infeasible, GoalObjectOutOfReach) {
  const Plan p = plan("unreachable_goal.yaml");
  expectFailure(p, "not_connected", {"query anchors: no CG∩CP configuration at the goal (object on placement 'far_table')",
                                     "~of ([0-9]+) grasp draws \\(along_bar\\), \\1 out of the arm's reach"});
  // The start was fine: its anchors joined the graph, so the reason names the goal alone.
  EXPECT_EQ(p.cli.out.find("at the start"), std::string::npos) << p.cli.out;
}

TEST(Infeasible, GraspDomainThatNeverClosesTheChain) {
  const Plan p = plan("grasp_never_closes.yaml");
  expectFailure(p, "not_connected", {"query anchors: no CG∩CP configuration at the start", "at the goal",
                                     "~of ([0-9]+) grasp draws \\(along_bar\\), \\1 out of the arm's reach"});
}

TEST(Infeasible, EmptyPlacementRegion) {
  const Plan p = plan("empty_placement.yaml");
  expectFailure(p, "not_connected", {"at the start (object in grasp 'along_bar')",
                                     "~of ([0-9]+) placement draws \\(inside_block\\), 0 out of the arm's reach, 0 without an IK solution, \\1 only in collision"});
}

TEST(Degenerate, PlacementRangeOffItsFaceIsBadInput) {
  const std::string dir = testDir();
  const std::string scene = writeFileAt(
      dir + "/scene.yaml",
      replaced(baseScene(), "- {name: x, type: translation, axis: [1, 0, 0]}",
               "- {name: x, type: translation, axis: [1, 0, 0], range: [1.0, 1.2]}"));
  const CliRun r = runRegrasp({"plan", scene});
  EXPECT_TRUE(isLoadErrorLine(r, scene + ":", "'placements[0].joints[0].range': empty once clipped to the support face")) << r.err;
}

TEST(Degenerate, NegativeSurfaceIsBadInput) {
  const std::string dir = testDir();
  const std::string scene =
      writeFileAt(dir + "/scene.yaml", replaced(baseScene(), "size: [1.6, 1.6]", "size: [1.6, -0.1]"));
  const CliRun r = runRegrasp({"plan", scene});
  EXPECT_TRUE(isLoadErrorLine(r, scene + ":", "'placements[0].surface.size': must be >= 0")) << r.err;
}

TEST(Degenerate, EmptyGraspRangeIsBadInput) {
  const std::string dir = testDir();
  const std::string scene =
      writeFileAt(dir + "/scene.yaml", replaced(baseScene(), "range: [-0.12, 0.12]", "range: [0.12, -0.12]"));
  const CliRun r = runRegrasp({"plan", scene});
  EXPECT_TRUE(isLoadErrorLine(r, scene + ":", "'grasps[0].joints[0].range': empty range")) << r.err;
}

// `regrasp bench-connect` end to end on a small batch, and its bad-input exits.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli.h"
#include "test_support.h"
#include "connect_fixtures.h"

namespace regrasp {
namespace {

using test::runCli;


TEST(CliBenchConnect, WritesTheThreePlannersSideBySide) {
  const std::string scene = testing::cageScene();
  if (scene.empty()) GTEST_SKIP() << "scenes/cage/scene.yaml is not in the tree yet";
  const std::string file =
      (std::filesystem::temp_directory_path() / ("regrasp-bench-connect-" + std::to_string(::getpid()) + ".json")).string();
  std::string out, err;
  ASSERT_EQ(runCli({"bench-connect", scene, "--queries", "4", "--seed", "3", "--budget", "20", "--out", file}, &out, &err),
            0)
      << err;
  // The table's times are in milliseconds: a query of tens of microseconds must not print as 0.
  ASSERT_NE(out.find("median_ms"), std::string::npos) << out;
  const std::size_t row = out.find("\nlabelled_roadmap ");
  ASSERT_NE(row, std::string::npos) << out;
  std::istringstream fields(out.substr(row + 1));
  std::string name, solved;
  double meanMs = 0.0, medianMs = 0.0;
  fields >> name >> solved >> meanMs >> medianMs;
  EXPECT_EQ(solved, "4/4");
  EXPECT_GT(medianMs, 0.0) << out;
  std::ifstream f(file);
  ASSERT_TRUE(f.good());
  const nlohmann::json j = nlohmann::json::parse(f);
  EXPECT_EQ(j.at("queries"), 4);
  EXPECT_EQ(j.at("transit_queries"), 2);
  EXPECT_GT(j.at("roadmap_build_time_s").get<double>(), 0.0);
  std::vector<std::string> planners{"labelled_roadmap", "rrt_connect"};
  if (!j.at("ompl_rrt_connect").is_null()) planners.push_back("ompl_rrt_connect");
  for (const std::string& p : planners) {
    const nlohmann::json& s = j.at(p);
    for (const char* key : {"success", "mean_time_s", "median_time_s", "mean_collision_checks"})
      EXPECT_TRUE(s.contains(key)) << p << " lacks " << key;
    EXPECT_EQ(s.at("solved"), s.at("valid")) << p << ": a solved path failed the re-check";
    EXPECT_GT(s.at("mean_collision_checks").get<double>(), 0.0);
  }
  std::filesystem::remove(file);
}

// The planners take turns on each query and which one goes first rotates (it differs with and
// without OMPL's): what each one finds must not depend on that order, only its time may.
TEST(CliBenchConnect, ResultsDoNotDependOnWhichPlannerGoesFirst) {
  const std::string scene = testing::cageScene();
  if (scene.empty()) GTEST_SKIP() << "scenes/cage/scene.yaml is not in the tree yet";
  const std::string base = (std::filesystem::temp_directory_path() /
                            ("regrasp-bench-connect-order-" + std::to_string(::getpid()))).string();
  auto perQuery = [&](bool ompl) {
    const std::string file = base + (ompl ? "-ompl.json" : "-no-ompl.json");
    std::vector<std::string> args{"bench-connect", scene, "--queries", "6", "--seed", "2", "--per-query", "--out", file};
    if (!ompl) args.push_back("--no-ompl");
    std::string err;
    EXPECT_EQ(runCli(args, nullptr, &err), 0) << err;
    std::ifstream f(file);
    const nlohmann::json j = nlohmann::json::parse(f);
    std::filesystem::remove(file);
    return j;
  };
  const nlohmann::json with = perQuery(true), without = perQuery(false);
  if (with.at("ompl_rrt_connect").is_null()) GTEST_SKIP() << "built without OMPL: one turn order only";
  ASSERT_EQ(with.at("per_query").size(), 6u);
  ASSERT_EQ(without.at("per_query").size(), 6u);
  for (std::size_t i = 0; i < 6; ++i)
    for (const char* planner : {"labelled_roadmap", "rrt_connect"}) {
      const nlohmann::json& a = with.at("per_query")[i].at(planner);
      const nlohmann::json& b = without.at("per_query")[i].at(planner);
      EXPECT_EQ(a.at("status"), b.at("status")) << planner << ", query " << i;
      EXPECT_EQ(a.at("checks"), b.at("checks")) << planner << ", query " << i;
      EXPECT_EQ(a.at("path_states"), b.at("path_states")) << planner << ", query " << i;
    }
}

TEST(CliBenchConnect, BadInputExitsTwo) {
  std::string err;
  EXPECT_EQ(runCli({"bench-connect"}, nullptr, &err), 2);
  EXPECT_EQ(runCli({"bench-connect", testing::connectData("missing.yaml")}, nullptr, &err), 2);
  EXPECT_NE(err.find("missing.yaml"), std::string::npos);
  const std::string scene = testing::connectData("planar_door.yaml");
  EXPECT_EQ(runCli({"bench-connect", scene, "--queries", "0"}, nullptr, &err), 2);
  EXPECT_NE(err.find("--queries"), std::string::npos);
  EXPECT_EQ(runCli({"bench-connect", scene, "--budget", "-1"}, nullptr, &err), 2);
  EXPECT_EQ(runCli({"bench-connect", scene, "--step-size", "7"}, nullptr, &err), 2);
}

}  // namespace
}  // namespace regrasp

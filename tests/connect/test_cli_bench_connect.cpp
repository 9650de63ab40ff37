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
  EXPECT_NE(out.find("labelled_roadmap"), std::string::npos);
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

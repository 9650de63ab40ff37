// `regrasp explore SCENE`: the CG∩CP roadmap as JSON, exit codes on bad input.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli.h"

namespace regrasp::test {
namespace {

int runCli(const std::vector<std::string>& args, std::string& out, std::string& err) {
  std::vector<const char*> argv{"regrasp"};
  for (const auto& a : args) argv.push_back(a.c_str());
  std::ostringstream o, e;
  const int code = cli::run(static_cast<int>(argv.size()), argv.data(), o, e);
  out = o.str();
  err = e.str();
  return code;
}

const std::string kScene = TEST_DATA_DIR "/cgcp/arm_bar.yaml";

TEST(CliExplore, PrintsAndWritesTheRoadmapSummary) {
  const std::string file = testing::TempDir() + "/explore_arm.json";
  std::string out, err;
  ASSERT_EQ(runCli({"explore", kScene, "--seed", "3", "--ntry", "5", "--out", file}, out, err), 0) << err;
  const auto j = nlohmann::json::parse(out);
  for (const char* key : {"components", "nodes", "guards", "connectors", "local_paths", "collision_checks", "time_s",
                          "component_list", "status"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["status"], "covered");
  EXPECT_EQ(j["seed"], 3);
  EXPECT_EQ(j["ntry"], 5);
  EXPECT_EQ(j["components"].get<std::size_t>(), j["component_list"].size());
  EXPECT_EQ(j["nodes"].get<int>(), j["guards"].get<int>() + j["connectors"].get<int>());
  int nodes = 0;
  for (const auto& c : j["component_list"]) {
    nodes += c["nodes"].get<int>();
    ASSERT_FALSE(c["pairs"].empty());
    EXPECT_EQ(c["pairs"][0]["grasp_name"], "along");
    EXPECT_EQ(c["pairs"][0]["placement_name"], "floor");
  }
  EXPECT_EQ(nodes, j["nodes"].get<int>());
  EXPECT_GT(j["local_paths"].get<int>(), 0);
  EXPECT_GT(j["collision_checks"].get<int>(), 0);
  std::ifstream f(file);
  ASSERT_TRUE(f.good());
  const auto written = nlohmann::json::parse(f);
  EXPECT_EQ(written, j);
  std::remove(file.c_str());
}

TEST(CliExplore, NodesFlagListsNodesAndEdges) {
  std::string out, err;
  ASSERT_EQ(runCli({"explore", kScene, "--ntry", "3", "--nodes"}, out, err), 0) << err;
  const auto j = nlohmann::json::parse(out);
  ASSERT_EQ(j["node_list"].size(), j["nodes"].get<std::size_t>());
  EXPECT_EQ(j["edge_list"].size(), j["edges"].get<std::size_t>());
  EXPECT_EQ(j["node_list"][0]["q"].size(), 6u);
  EXPECT_EQ(j["node_list"][0]["q_place"].size(), 3u);
}

TEST(CliExplore, QueryDrawsPutNodesAtTheStartPlacement) {
  std::string out, err;
  ASSERT_EQ(runCli({"explore", kScene, "--ntry", "3", "--query-draws", "2", "--nodes"}, out, err), 0) << err;
  const auto j = nlohmann::json::parse(out);
  EXPECT_EQ(j["query_draws"], 2);
  ASSERT_FALSE(j["node_list"].empty());
  // The first guard comes from a draw at the start placement [0.1, 0.4, 0].
  const auto& first = j["node_list"][0];
  EXPECT_EQ(first["kind"], "guard");
  EXPECT_DOUBLE_EQ(first["q_place"][0].get<double>(), 0.1);
  EXPECT_DOUBLE_EQ(first["q_place"][1].get<double>(), 0.4);
}

TEST(CliExplore, NoConfigurationIsAFailure) {
  std::string out, err;
  EXPECT_EQ(runCli({"explore", TEST_DATA_DIR "/cgcp/arm_out_of_reach.yaml"}, out, err), 1);
  EXPECT_EQ(nlohmann::json::parse(out)["status"], "exhausted");
}

TEST(CliExplore, BadInputExitsTwoWithOneErrorLine) {
  const std::vector<std::vector<std::string>> cases = {
      {"explore"},
      {"explore", TEST_DATA_DIR "/cgcp/no_such_scene.yaml"},
      {"explore", kScene, "--ntry", "many"},
      {"explore", kScene, "--ntry", "0"},
      {"explore", kScene, "--seed", "1.5"},
      {"explore", kScene, "--query-draws", "-1"},
      {"explore", kScene, "--time-limit", "-3"},
      {"explore", kScene, "--bogus", "1"},
      {"explore", kScene, kScene},
  };
  for (const auto& c : cases) {
    std::string out, err;
    EXPECT_EQ(runCli(c, out, err), 2) << c.back();
    EXPECT_EQ(err.rfind("error: ", 0), 0u) << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  }
}

}  // namespace
}  // namespace regrasp::test

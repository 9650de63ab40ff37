#include <gtest/gtest.h>

#include <sstream>

#include "cli.h"
#include "test_support.h"

using namespace regrasp;
using namespace regrasp::test;

TEST(CliInfo, CageIsValid) {
  std::string out;
  EXPECT_EQ(runCli({"info", sourcePath("scenes/cage/scene.yaml")}, &out), 0);
  EXPECT_NE(out.find("6 DoF"), std::string::npos);
  EXPECT_NE(out.find("along_bar"), std::string::npos);
  EXPECT_NE(out.find("start: object placed on 'floor'"), std::string::npos);
  EXPECT_NE(out.find("-> valid"), std::string::npos);
}

TEST(CliInfo, InvalidStartExitsOne) {
  std::string text = readFile(sourcePath("scenes/cage/scene.yaml"));
  text.replace(text.find("../../resources/"), 16, sourcePath("resources/"));
  // The bar placed through the long wall.
  const std::string startParams = "params: [0.45, -0.02, 1.5708]";
  text.replace(text.find(startParams), startParams.size(), "params: [0.0, -0.42, 0.0]");
  std::string out;
  EXPECT_EQ(runCli({"info", writeTemp("invalid_start.yaml", text)}, &out), 1);
  EXPECT_NE(out.find("INVALID: in collision: object bar vs obstacle long_wall"), std::string::npos) << out;
}

TEST(CliInfo, BadInputIsOneErrorLineAndExitTwo) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"/nonexistent.yaml", "not found"},
      {writeTemp("garbage.yaml", "robot: [unclosed\n"), "YAML syntax error"},
      {writeTemp("list.yaml", "- 1\n- 2\n"), "YAML mapping"},
  };
  for (const auto& [file, what] : cases) {
    std::string err;
    EXPECT_EQ(runCli({"info", file}, nullptr, &err), 2) << file;
    EXPECT_EQ(err.rfind("error: " + file, 0), 0u) << err;
    EXPECT_NE(err.find(what), std::string::npos) << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  }
}

TEST(CliInfo, UsageErrors) {
  std::string err;
  EXPECT_EQ(runCli({}, nullptr, &err), 2);
  EXPECT_EQ(runCli({"frobnicate"}, nullptr, &err), 2);
  EXPECT_NE(err.find("unknown command"), std::string::npos);
  EXPECT_EQ(runCli({"info"}, nullptr, &err), 2);
  EXPECT_EQ(runCli({"info", "a", "--bogus"}, nullptr, &err), 2);
  EXPECT_NE(err.find("unknown option --bogus"), std::string::npos);
}

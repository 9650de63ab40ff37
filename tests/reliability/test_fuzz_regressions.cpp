// Every input kept in fuzz/regressions/ (each once crashed, hung or ran away with memory, see
// fuzz/regressions/README.md), replayed through the fuzz targets' own entry points: each must
// now load or be refused with a LoadError.
#include <dirent.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "fuzz_inputs.h"
#include "regrasp/error.h"
#include "reliability_support.h"

using namespace regrasp;
using namespace regrasp::test;

namespace {

std::vector<std::string> inputs(const std::string& kind) {
  std::vector<std::string> out;
  const std::string dir = sourcePath("fuzz/regressions/" + kind);
  if (DIR* d = ::opendir(dir.c_str())) {
    while (const dirent* e = ::readdir(d))
      if (e->d_name[0] != '.') out.push_back(dir + "/" + e->d_name);
    ::closedir(d);
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string paramName(const ::testing::TestParamInfo<std::string>& info) {
  std::string n = info.param.substr(info.param.find_last_of('/') + 1);
  for (char& c : n)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return n;
}

class SceneRegression : public ::testing::TestWithParam<std::string> {};
class ResultRegression : public ::testing::TestWithParam<std::string> {};

}  // namespace

TEST_P(SceneRegression, LoadsOrIsRefused) {
  const std::string input = readFile(GetParam());
  ASSERT_FALSE(input.empty()) << GetParam();
  fuzz::SceneSandbox box(testDir());
  EXPECT_NO_THROW(fuzz::runSceneInput(box, reinterpret_cast<const std::uint8_t*>(input.data()), input.size()));
}

TEST_P(ResultRegression, ReadsOrIsRefused) {
  const std::string input = readFile(GetParam());
  ASSERT_FALSE(input.empty()) << GetParam();
  static const auto scene = fuzz::resultFuzzScene(REGRASP_SOURCE_DIR);
  fuzz::SceneSandbox box(testDir());
  EXPECT_NO_THROW(fuzz::runResultInput(*scene, box, reinterpret_cast<const std::uint8_t*>(input.data()), input.size()));
}

INSTANTIATE_TEST_SUITE_P(Fuzz, SceneRegression, ::testing::ValuesIn(inputs("scene")), paramName);
INSTANTIATE_TEST_SUITE_P(Fuzz, ResultRegression, ::testing::ValuesIn(inputs("result")), paramName);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(SceneRegression);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(ResultRegression);

// The seeds themselves load: the harness writes what the loader expects.
TEST(FuzzHarness, BundledSceneSeedLoads) {
  std::string scene = readFile(sourcePath("scenes/wall/scene.yaml"));
  scene = replaced(scene, "urdf: ../../resources/robots/regrasp_arm.urdf", "urdf: robot.urdf");
  const std::string input = scene + fuzz::kUrdfSeparator + readFile(sourcePath("resources/robots/regrasp_arm.urdf"));
  fuzz::SceneSandbox box(testDir());
  EXPECT_EQ(fuzz::runSceneInput(box, reinterpret_cast<const std::uint8_t*>(input.data()), input.size()),
            fuzz::InputOutcome::Loaded);
  // Without its URDF part the same scene is refused (empty robot.urdf), not a crash.
  EXPECT_EQ(fuzz::runSceneInput(box, reinterpret_cast<const std::uint8_t*>(scene.data()), scene.size()),
            fuzz::InputOutcome::Refused);
}

TEST(FuzzHarness, ResultSeedsRead) {
  const auto scene = fuzz::resultFuzzScene(REGRASP_SOURCE_DIR);
  fuzz::SceneSandbox box(testDir());
  for (const char* name : {"minimal-solved.json", "unsolved.json"}) {
    const std::string input = readFile(sourcePath(std::string("fuzz/seeds/result/") + name));
    EXPECT_EQ(fuzz::runResultInput(*scene, box, reinterpret_cast<const std::uint8_t*>(input.data()), input.size()),
              fuzz::InputOutcome::Loaded)
        << name;
  }
}

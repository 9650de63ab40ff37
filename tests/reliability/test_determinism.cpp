// Same scene + parameters + seed => the same result JSON apart from the timing fields, on one
// thread, over every bundled scene. Runs are bounded by a count of EXPAND_MANIP_GRAPH
// iterations (not by time, which would make them depend on the machine): a scene that solves
// within the bound compares its solution, one that does not compares its unsolved result and
// statistics, which must be just as reproducible.
#include <dirent.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <iterator>
#include <string>
#include <vector>

#include "regrasp/error.h"
#include "regrasp/manip/planner.h"
#include "reliability_support.h"

using namespace regrasp;
using namespace regrasp::test;

namespace {

constexpr int kIterations = 10;       // EXPAND_MANIP_GRAPH iterations per run at most
constexpr int kRoadmapNodes = 100;    // a smaller static roadmap than some scenes ask for: quicker

std::vector<std::string> bundledScenes() {
  std::vector<std::string> out;
  const std::string dir = sourcePath("scenes");
  if (DIR* d = ::opendir(dir.c_str())) {
    while (const dirent* e = ::readdir(d)) {
      const std::string path = dir + "/" + e->d_name + "/scene.yaml";
      if (e->d_name[0] != '.' && exists(path)) out.push_back(e->d_name);
    }
    ::closedir(d);
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Counts iterations on the planner's thread; the stop predicate reads it on the same thread.
class IterationCount : public PlannerObserver {
public:
  void onExpansion(const ExpansionEvent&) override { ++n; }
  int n = 0;
};

nlohmann::json run(const std::string& name, std::uint64_t seed) {
  std::shared_ptr<const Scene> scene;
  try {
    scene = loadScene(sourcePath("scenes/" + name + "/scene.yaml"));
  } catch (const LoadError& e) {
    // Scenes of real robots name files outside the project (installed packages).
    if (std::string(e.what()).find("not found") != std::string::npos) return nlohmann::json();
    throw;
  }
  PlannerSettings settings = scene->planner;
  settings.seed = seed;
  settings.timeLimit = 1e6;  // the iteration bound ends the run, not the clock
  settings.staticRoadmapNodes = std::min(settings.staticRoadmapNodes, kRoadmapNodes);
  ManipulationPlanner planner(scene, settings);
  IterationCount count;
  planner.setObserver(&count);
  const PlanResult r = planner.solve(StopCondition::predicate([&] { return count.n >= kIterations; }));
  nlohmann::json j = toJson(*scene, r);
  // Timing fields are the stats named *_time_s (total, CG∩CP, connection, static roadmap, ...).
  nlohmann::json& stats = j["stats"];
  for (auto it = stats.begin(); it != stats.end();) {
    const std::string& key = it.key();
    it = key.size() > 7 && key.compare(key.size() - 7, 7, "_time_s") == 0 ? stats.erase(it) : std::next(it);
  }
  return j;
}

class Determinism : public ::testing::TestWithParam<std::string> {};

std::string firstDifference(const nlohmann::json& a, const nlohmann::json& b) {
  const nlohmann::json patch = nlohmann::json::diff(a, b);
  return patch.empty() ? "" : patch[0].dump().substr(0, 400);
}

}  // namespace

TEST_P(Determinism, SameSeedSameResult) {
  const nlohmann::json a = run(GetParam(), 11);
  if (a.is_null()) GTEST_SKIP() << GetParam() << ": a file the scene names is not installed";
  const nlohmann::json b = run(GetParam(), 11);
  EXPECT_EQ(a, b) << GetParam() << ": first difference " << firstDifference(a, b);
  EXPECT_GT(a["stats"]["collision_checks"].get<std::uint64_t>(), 0u);
  RecordProperty("result_status", a["status"].get<std::string>());
}

TEST(DeterminismGuard, ADifferentSeedChangesTheRun) {
  // Guards the comparison above against two constant outputs.
  nlohmann::json a = run("wall", 11)["stats"], c = run("wall", 12)["stats"];
  a.erase("seed");
  c.erase("seed");
  EXPECT_NE(a, c);
}

INSTANTIATE_TEST_SUITE_P(BundledScenes, Determinism, ::testing::ValuesIn(bundledScenes()),
                         [](const ::testing::TestParamInfo<std::string>& i) { return i.param; });

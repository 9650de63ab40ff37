#pragma once
// Scenes the CG∩CP tests run on: the bundled arm and mobile manipulator (always present) and
// the Panda from ../shared/robots (skipped with a message where absent).
#include <sys/stat.h>

#include <memory>
#include <string>
#include <vector>

#include "regrasp/cgcp/sampler.h"
#include "regrasp/scene.h"

namespace regrasp::test {

struct CgcpTestScene {
  std::string name;
  std::string path;
  std::string sharedRobot;  // folder under REGRASP_SHARED_ROBOTS the scene needs ("" = none)
  ActiveSampling strategy = ActiveSampling::None;
  int activeVariables = 0;
};

inline void PrintTo(const CgcpTestScene& s, std::ostream* os) { *os << s.name; }

inline bool directoryExists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

inline std::vector<CgcpTestScene> cgcpTestScenes() {
  return {
      {"arm", TEST_DATA_DIR "/cgcp/arm_bar.yaml", "", ActiveSampling::None, 0},
      {"mobile", TEST_DATA_DIR "/cgcp/mobile_bar.yaml", "", ActiveSampling::PlanarBase, 3},
      {"panda", TEST_DATA_DIR "/cgcp/panda_bar.yaml", "panda", ActiveSampling::Rejection, 1},
  };
}

/// Empty when the scene's shared robot is present, else the reason to skip.
inline std::string missingSharedRobot(const CgcpTestScene& s) {
  if (s.sharedRobot.empty()) return {};
  const std::string dir = std::string(REGRASP_SHARED_ROBOTS) + "/" + s.sharedRobot;
  if (directoryExists(dir)) return {};
  return "real robot models not found at " + dir + " (../shared/robots beside the project)";
}

inline std::shared_ptr<const Scene> loadCgcpTestScene(const CgcpTestScene& s) {
  SceneLoadOptions options;
  options.loadVisualMeshes = false;
  if (!s.sharedRobot.empty())
    options.packagePath.push_back("example-robot-data=" + std::string(REGRASP_SHARED_ROBOTS) + "/" + s.sharedRobot);
  return loadScene(s.path, options);
}

inline std::string sceneName(const testing::TestParamInfo<CgcpTestScene>& info) { return info.param.name; }

}  // namespace regrasp::test

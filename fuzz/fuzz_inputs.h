#pragma once
// The two hostile-input entry points shared by the libFuzzer targets and the regression tests
// that replay every input in fuzz/regressions/.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "regrasp/scene.h"

namespace regrasp::fuzz {

/// Splits one scene-fuzzer input into the scene YAML (before) and the URDF text (after).
/// A YAML comment, so an input without the URDF part is still a plain scene file.
inline constexpr const char* kUrdfSeparator = "\n#@@ robot.urdf @@\n";

/// Where a scene input is written: DIR/scene.yaml and DIR/robot.urdf (the seeds name
/// `urdf: robot.urdf`). The directory is created once and reused for every input.
class SceneSandbox {
public:
  /// Creates a fresh directory under `parent` (TMPDIR or /tmp when empty).
  explicit SceneSandbox(const std::string& parent = "");
  ~SceneSandbox();
  SceneSandbox(const SceneSandbox&) = delete;
  SceneSandbox& operator=(const SceneSandbox&) = delete;
  const std::string& dir() const { return dir_; }
  std::string scenePath() const { return dir_ + "/scene.yaml"; }
  std::string urdfPath() const { return dir_ + "/robot.urdf"; }
  std::string resultPath() const { return dir_ + "/result.json"; }

private:
  std::string dir_;
};

/// What a hostile input may legitimately do: load, or be refused with a LoadError.
enum class InputOutcome { Loaded, Refused };

/// Writes the input into the sandbox and runs loadScene on it. Returns Loaded or Refused;
/// any other exception propagates (the fuzz targets turn it into a crash: a finding).
InputOutcome runSceneInput(const SceneSandbox& box, const std::uint8_t* data, std::size_t size);

/// Reads the input as a result file (readPlanResult, which parses JSON and then calls
/// planResultFromJson) against `scene`, written to the sandbox's result.json first. Same
/// contract as above.
InputOutcome runResultInput(const Scene& scene, const SceneSandbox& box, const std::uint8_t* data, std::size_t size);

/// The scene the result fuzzer reads results against (scenes/wall, visual meshes skipped).
std::shared_ptr<const Scene> resultFuzzScene(const std::string& sourceDir);

}  // namespace regrasp::fuzz

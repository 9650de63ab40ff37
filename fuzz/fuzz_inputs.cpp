#include "fuzz_inputs.h"

#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "regrasp/error.h"
#include "regrasp/manip/manipulation_path.h"

namespace regrasp::fuzz {

namespace {

void writeFile(const std::string& path, const char* data, std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(data, static_cast<std::streamsize>(size));
  if (!out) throw std::runtime_error("fuzz sandbox: cannot write " + path);
}

}  // namespace

SceneSandbox::SceneSandbox(const std::string& parent) {
  std::string base = parent;
  if (base.empty()) {
    const char* tmp = std::getenv("TMPDIR");
    base = tmp && *tmp ? tmp : "/tmp";
  }
  std::string tmpl = base + "/regrasp-fuzz-XXXXXX";
  if (!::mkdtemp(tmpl.data())) throw std::runtime_error("fuzz sandbox: cannot create a directory in " + base);
  dir_ = tmpl;
}

SceneSandbox::~SceneSandbox() {
  // Only the files this sandbox writes (an input may not create others: loading never writes).
  ::unlink(scenePath().c_str());
  ::unlink(urdfPath().c_str());
  ::unlink(resultPath().c_str());
  ::rmdir(dir_.c_str());
}

InputOutcome runSceneInput(const SceneSandbox& box, const std::uint8_t* data, std::size_t size) {
  const char* text = reinterpret_cast<const char*>(data);
  const std::string all(text, size);
  const auto cut = all.find(kUrdfSeparator);
  const std::size_t sceneSize = cut == std::string::npos ? size : cut;
  const std::size_t urdfStart = cut == std::string::npos ? size : cut + std::strlen(kUrdfSeparator);
  writeFile(box.scenePath(), text, sceneSize);
  writeFile(box.urdfPath(), text + urdfStart, size - urdfStart);
  try {
    SceneLoadOptions options;
    options.loadVisualMeshes = true;  // visual meshes are parsed (and may be missing) too
    auto scene = loadScene(box.scenePath(), options);
    // Touch what the loader promises: a scene is usable once loaded.
    if (scene->robot.dof() < 0 || scene->grasps.empty() || scene->placements.empty()) std::abort();
    return InputOutcome::Loaded;
  } catch (const LoadError&) {
    return InputOutcome::Refused;
  }
}

InputOutcome runResultInput(const Scene& scene, const SceneSandbox& box, const std::uint8_t* data, std::size_t size) {
  const std::string file = box.resultPath();
  writeFile(file, reinterpret_cast<const char*>(data), size);
  try {
    const PlanResult r = readPlanResult(scene, file);
    // A result that reads back must write out again (the studio and `validate` do both).
    (void)toJson(scene, r).dump();
    return InputOutcome::Loaded;
  } catch (const LoadError&) {
    return InputOutcome::Refused;
  }
}

std::shared_ptr<const Scene> resultFuzzScene(const std::string& sourceDir) {
  SceneLoadOptions options;
  options.loadVisualMeshes = false;
  return loadScene(sourceDir + "/scenes/wall/scene.yaml", options);
}

}  // namespace regrasp::fuzz

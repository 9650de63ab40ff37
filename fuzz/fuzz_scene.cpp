// libFuzzer target: the scene loader (YAML scene + the URDF it references) on hostile text.
// One input is `scene YAML` + kUrdfSeparator + `URDF`; the seeds say `urdf: robot.urdf`.
// Loading or a LoadError is fine; any other exception, a crash, a hang or a runaway
// allocation is a finding (docs/reliability.md).
#include <cstdio>
#include <exception>
#include <memory>

#include "fuzz_inputs.h"

namespace {
regrasp::fuzz::SceneSandbox* sandbox = nullptr;
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  static regrasp::fuzz::SceneSandbox box;  // lives until exit; libFuzzer has no teardown hook
  sandbox = &box;
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    regrasp::fuzz::runSceneInput(*sandbox, data, size);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_scene: loadScene threw a non-LoadError exception: %s\n", e.what());
    std::abort();
  }
  return 0;
}

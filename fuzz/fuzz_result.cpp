// libFuzzer target: the result-file reader (readPlanResult -> planResultFromJson) on hostile
// text, against the Wall scene. A result or a LoadError is fine; anything else is a finding.
#include <cstdio>
#include <exception>
#include <memory>

#include "fuzz_inputs.h"

namespace {
std::shared_ptr<const regrasp::Scene> scene;
regrasp::fuzz::SceneSandbox* sandbox = nullptr;
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  static regrasp::fuzz::SceneSandbox box;
  sandbox = &box;
  scene = regrasp::fuzz::resultFuzzScene(REGRASP_SOURCE_DIR);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    regrasp::fuzz::runResultInput(*scene, *sandbox, data, size);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_result: readPlanResult threw a non-LoadError exception: %s\n", e.what());
    std::abort();
  }
  return 0;
}

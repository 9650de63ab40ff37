# libFuzzer targets over the hostile-input boundaries: the scene loader and the result reader
# (docs/reliability.md). Needs clang. Configure with -DREGRASP_FUZZ=ON and, to catch memory
# errors rather than only crashes, -DREGRASP_SANITIZE=address,undefined (scripts/fuzz.sh).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "REGRASP_FUZZ needs clang (configure with -DCMAKE_CXX_COMPILER=clang++)")
endif()
if(NOT REGRASP_SANITIZE)
  message(WARNING "REGRASP_FUZZ without REGRASP_SANITIZE finds crashes only, not memory errors")
endif()

# Coverage feedback from the code under test: the core library (the parsers are there). The
# system libraries (yaml-cpp, tinyxml2, urdfdom, assimp) are not instrumented, so libFuzzer
# steers by our own code's branches. Executables that link the core without libFuzzer get the
# sanitizer runtime's no-op coverage callbacks.
target_compile_options(regrasp_core PRIVATE -fsanitize=fuzzer-no-link)

function(regrasp_fuzzer name)
  add_executable(${name} ${ARGN} fuzz_inputs.cpp)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE regrasp_core)
  target_compile_definitions(${name} PRIVATE REGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

regrasp_fuzzer(fuzz_scene fuzz_scene.cpp)
regrasp_fuzzer(fuzz_result fuzz_result.cpp)
add_custom_target(fuzzers DEPENDS fuzz_scene fuzz_result)

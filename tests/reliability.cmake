# Tests of the reliability area (issue 8, docs/reliability.md): hostile inputs, the fuzz
# regression inputs, degenerate and infeasible problems, determinism; and, in an executable of
# its own (the ThreadSanitizer job builds only it and test_foundation), cancellation latency.
regrasp_test(test_reliability
  reliability/test_hostile_inputs.cpp
  reliability/test_fuzz_regressions.cpp
  reliability/test_degenerate.cpp
  reliability/test_determinism.cpp
  reliability/test_fixes.cpp
  ${PROJECT_SOURCE_DIR}/fuzz/fuzz_inputs.cpp
)
target_include_directories(test_reliability PRIVATE ${PROJECT_SOURCE_DIR}/fuzz)

# Latency measurements: run alone (RUN_SERIAL), never beside other CPU-bound tests.
add_executable(test_cancellation reliability/test_cancellation.cpp)
target_link_libraries(test_cancellation PRIVATE regrasp_cli GTest::gtest GTest::gtest_main)
target_compile_definitions(test_cancellation PRIVATE
  REGRASP_SOURCE_DIR="${REGRASP_SOURCE_DIR}"
  TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  REGRASP_SHARED_ROBOTS="${REGRASP_SHARED_ROBOTS}")
gtest_discover_tests(test_cancellation DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE LABELS "timing")

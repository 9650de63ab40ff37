# Google Benchmark microbenchmarks of the kernels (not run by ctest; see docs/benchmarks.md).
find_package(benchmark REQUIRED)
set(REGRASP_BENCH_SOURCES bench_foundation.cpp)
include(${CMAKE_CURRENT_SOURCE_DIR}/cgcp.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/connect.cmake OPTIONAL)
add_executable(regrasp-microbench ${REGRASP_BENCH_SOURCES})
target_link_libraries(regrasp-microbench PRIVATE regrasp_core benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(regrasp-microbench PRIVATE REGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

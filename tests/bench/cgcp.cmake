# Microbenchmarks of the cgcp area: CG∩CP closed-chain sampling and Type1 local paths.
list(APPEND REGRASP_BENCH_SOURCES bench_cgcp.cpp)

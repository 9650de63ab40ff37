# CLI command of the scenes/bench area: regrasp bench (Table 1 and the alpha sweep of Figure 10).
list(APPEND REGRASP_CLI_SOURCES cli/cmd_bench.cpp)
# regrasp disable-pairs: the self-collision pairs a real arm need not check (scenes/kr5).
list(APPEND REGRASP_CLI_SOURCES cli/cmd_disable_pairs.cpp)
# The OMPL benchmark log names the program version on its first line.
set_source_files_properties(cli/cmd_bench.cpp PROPERTIES
  COMPILE_DEFINITIONS REGRASP_VERSION_STRING="${PROJECT_VERSION}")

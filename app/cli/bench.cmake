# CLI command of the scenes/bench area: regrasp bench (Table 1 and the alpha sweep of Figure 10).
list(APPEND REGRASP_CLI_SOURCES cli/cmd_bench.cpp)
# The OMPL benchmark log names the program version on its first line.
set_source_files_properties(cli/cmd_bench.cpp PROPERTIES
  COMPILE_DEFINITIONS REGRASP_VERSION_STRING="${PROJECT_VERSION}")

# CLI commands of the cgcp area: list(APPEND REGRASP_CLI_SOURCES cli/...)
list(APPEND REGRASP_CLI_SOURCES cli/cmd_explore.cpp)

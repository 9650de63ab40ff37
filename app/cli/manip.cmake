# CLI commands of the manip area: list(APPEND REGRASP_CLI_SOURCES cli/...)

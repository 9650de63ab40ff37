# CLI commands of the connect area: list(APPEND REGRASP_CLI_SOURCES cli/...)

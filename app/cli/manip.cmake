# CLI commands of the manip area: plan, validate.
list(APPEND REGRASP_CLI_SOURCES cli/cmd_plan.cpp cli/planner_options.cpp)

# Sources of the manip area (paths relative to core/): paper §3-§5.3.4.
list(APPEND REGRASP_CORE_SOURCES
  manip/manipulation_graph.cpp
  manip/manipulation_path.cpp
  manip/path_validator.cpp
  manip/planner.cpp
)

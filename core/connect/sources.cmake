# Sources of the connect area (paths relative to core/).
list(APPEND REGRASP_CORE_SOURCES
  connect/joint_metric.cpp
  connect/nearest_neighbors.cpp
  connect/rrt_connect.cpp
  connect/shortcut.cpp
  connect/validity.cpp
  connect/static_roadmap.cpp
  connect/connection_planner.cpp
  connect/query_sampler.cpp
)

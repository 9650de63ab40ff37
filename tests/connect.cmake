# Tests of the connect area (use regrasp_test(name files...)).
regrasp_test(test_connect
  connect/test_nearest_neighbors.cpp
  connect/test_rrt_connect.cpp
  connect/test_connection_planner.cpp
  connect/test_cli_bench_connect.cpp
)

# Tests of the scenes/bench area: bundled scenes load with valid start and goal; regrasp bench.
regrasp_test(test_scenes scenes/test_scenes.cpp scenes/test_bench.cpp scenes/test_robot_shapes.cpp)

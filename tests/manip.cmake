# Tests of the manip area: manipulation graph, planner, dichotomy, validator.
regrasp_test(test_manip manip/test_manip.cpp)

# Tests of the manip area (use regrasp_test(name files...)).

# Tests of the connect area (use regrasp_test(name files...)).

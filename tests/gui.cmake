# Tests of the gui area (use regrasp_test(name files...)).

# Tests of the cgcp area (use regrasp_test(name files...)).
